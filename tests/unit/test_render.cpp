// The GPU renderer against the CPU reference: the cube map of step II against the bake,
// and rendered frames at chosen pixels against the shading functions of step III.
// Runs on a headless EGL context (Mesa's llvmpipe on machines without a GPU).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "glint/bake/baker.hpp"
#include "render_test_support.hpp"
#include "test_support.hpp"

namespace glint {
namespace {

using test::glContext;

struct CubeDiff {
    double maxAll = 0.0;
    double maxAwayFromEdges = 0.0;
    std::size_t overTolerance = 0;   // texels away from edges with a difference > 1/255
};

// A texel is on a shape edge when the CPU alpha in its 3x3 neighbourhood (same face)
// is not all equal.
CubeDiff compareCubes(const CubeMapImage& cpu, const CubeMapImage& gpu) {
    CubeDiff d;
    const int n = cpu.size;
    for (int f = 0; f < 6; ++f)
        for (int r = 0; r < n; ++r)
            for (int c = 0; c < n; ++c) {
                const auto face = static_cast<CubeFace>(f);
                const glm::vec4 a = cpu.texel(face, c, r), b = gpu.texel(face, c, r);
                double diff = 0.0;
                for (int k = 0; k < 4; ++k) diff = std::max(diff, static_cast<double>(std::abs(a[k] - b[k])));
                d.maxAll = std::max(d.maxAll, diff);
                bool edge = false;
                for (int dr = -1; dr <= 1 && !edge; ++dr)
                    for (int dc = -1; dc <= 1 && !edge; ++dc) {
                        const int rr = std::clamp(r + dr, 0, n - 1), cc = std::clamp(c + dc, 0, n - 1);
                        if (std::abs(cpu.texel(face, cc, rr).w - a.w) > 1e-6f) edge = true;
                    }
                if (edge) continue;
                d.maxAwayFromEdges = std::max(d.maxAwayFromEdges, diff);
                if (diff > 1.0 / 255.0) ++d.overTolerance;
            }
    return d;
}

TEST(GpuCube, AngelRingMatchesCpuBake) {
    glContext();
    const auto preset = test::loadPresetWithMesh(test::resourceDir() / "angel_ring.json");
    const Evaluated ev = evaluate(preset.doc, preset.ctx);
    render::Renderer renderer;
    Baker baker({.threads = 2, .maskHeight = 0});
    const CubeMapImage cpu = baker.bakeCube(ev.sphere, ev.scene, 64);
    const CubeMapImage gpu = renderer.bakeCubeOnGpu(ev.sphere, ev.scene, 64);
    const CubeDiff d = compareCubes(cpu, gpu);
    EXPECT_LE(d.maxAwayFromEdges, 1.0 / 255.0);
    EXPECT_EQ(d.overTolerance, 0u);
    std::printf("max diff %.6f (all texels), %.6f away from edges\n", d.maxAll, d.maxAwayFromEdges);
}

}  // namespace
}  // namespace glint
