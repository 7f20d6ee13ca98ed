#pragma once
// Helpers of the renderer tests: one headless GL context per test program, presets
// evaluated with their meshes, and a CPU ray caster that gives the surface point and
// interpolated normal under a pixel (the reference the GPU frames are checked against).

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <optional>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec4.hpp>

#include "glint/bake/baker.hpp"
#include "glint/graph/evaluate.hpp"
#include "glint/graph/preset.hpp"
#include "glint/io/mesh.hpp"
#include "glint/math/ray.hpp"
#include "glint/math/cube.hpp"
#include "glint/render/headless.hpp"
#include "glint/render/renderer.hpp"

namespace glint::test {

// The context is made once and kept current for the whole program.
inline render::HeadlessContext& glContext() {
    static render::HeadlessContext ctx;
    return ctx;
}

struct LoadedPreset {
    Document doc;
    MeshData mesh;
    EvalContext ctx;
};

inline LoadedPreset loadPresetWithMesh(const std::filesystem::path& preset) {
    LoadedPreset p{loadPreset(preset), {}, {}};
    p.mesh = loadMesh(resolveMeshPath(p.doc, preset));
    p.ctx.defaultOrigin = boundingBox(p.mesh).centre();
    p.ctx.file = preset.string();
    return p;
}

struct SurfaceHit {
    glm::dvec3 p{0.0};
    glm::dvec3 n{0.0};   // interpolated vertex normal, normalized, facing the ray
    double t = 0.0;
};

// The nearest triangle hit by the ray through pixel position (x, y) (rows from the top;
// pixel centres at +0.5) of a width x height image drawn with clip = proj * view * p.
// Triangles are binned by their screen-space bounds once, so each ray tests only the
// triangles that can cover its pixel (those crossing the near plane are tested always).
class PixelCaster {
public:
    PixelCaster(const MeshData& mesh, const glm::dmat4& proj, const glm::dmat4& view, int width, int height)
        : mesh_(mesh), inv_(glm::inverse(proj * view)), width_(width), height_(height),
          cols_((width + kCell - 1) / kCell), rows_((height + kCell - 1) / kCell),
          bins_(static_cast<std::size_t>(cols_ * rows_)) {
        const glm::dmat4 pv = proj * view;
        for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
            double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
            bool behind = false;
            for (int k = 0; k < 3; ++k) {
                const glm::dvec4 c = pv * glm::dvec4(glm::dvec3(mesh.positions[mesh.triangles[t][k]]), 1.0);
                if (c.w <= 1e-9) {
                    behind = true;
                    break;
                }
                const double px = (c.x / c.w * 0.5 + 0.5) * width, py = (0.5 - c.y / c.w * 0.5) * height;
                x0 = std::min(x0, px);
                x1 = std::max(x1, px);
                y0 = std::min(y0, py);
                y1 = std::max(y1, py);
            }
            if (behind) {
                always_.push_back(t);
                continue;
            }
            if (x1 < 0 || y1 < 0 || x0 > width || y0 > height) continue;
            const int cx0 = std::clamp(static_cast<int>(std::floor(x0 - 1)) / kCell, 0, cols_ - 1);
            const int cx1 = std::clamp(static_cast<int>(std::floor(x1 + 1)) / kCell, 0, cols_ - 1);
            const int cy0 = std::clamp(static_cast<int>(std::floor(y0 - 1)) / kCell, 0, rows_ - 1);
            const int cy1 = std::clamp(static_cast<int>(std::floor(y1 + 1)) / kCell, 0, rows_ - 1);
            for (int cy = cy0; cy <= cy1; ++cy)
                for (int cx = cx0; cx <= cx1; ++cx) bins_[static_cast<std::size_t>(cy * cols_ + cx)].push_back(t);
        }
    }

    std::optional<SurfaceHit> cast(double x, double y) const {
        const double ndcX = (x + 0.5) / width_ * 2.0 - 1.0;
        const double ndcY = 1.0 - (y + 0.5) / height_ * 2.0;
        const glm::dvec4 a = inv_ * glm::dvec4(ndcX, ndcY, -1.0, 1.0);
        const glm::dvec4 b = inv_ * glm::dvec4(ndcX, ndcY, 1.0, 1.0);
        const glm::dvec3 o = glm::dvec3(a) / a.w;
        const glm::dvec3 d = glm::normalize(glm::dvec3(b) / b.w - o);
        std::optional<SurfaceHit> best;
        const int cx = std::clamp(static_cast<int>(std::floor(x + 0.5)) / kCell, 0, cols_ - 1);
        const int cy = std::clamp(static_cast<int>(std::floor(y + 0.5)) / kCell, 0, rows_ - 1);
        for (const std::size_t t : bins_[static_cast<std::size_t>(cy * cols_ + cx)]) test(t, o, d, best);
        for (const std::size_t t : always_) test(t, o, d, best);
        return best;
    }

private:
    static constexpr int kCell = 4;

    void test(std::size_t index, const glm::dvec3& o, const glm::dvec3& d, std::optional<SurfaceHit>& best) const {
        const glm::uvec3& tri = mesh_.triangles[index];
        const auto hit = intersectTriangle(o, d, glm::dvec3(mesh_.positions[tri.x]), glm::dvec3(mesh_.positions[tri.y]),
                                           glm::dvec3(mesh_.positions[tri.z]));
        if (!hit || (best && hit->t >= best->t)) return;
        const double t = hit->t, u = hit->u, v = hit->v;
        SurfaceHit h;
        h.t = t;
        h.p = o + t * d;
        h.n = glm::normalize((1.0 - u - v) * glm::dvec3(mesh_.normals[tri.x]) + u * glm::dvec3(mesh_.normals[tri.y]) +
                             v * glm::dvec3(mesh_.normals[tri.z]));
        // Seen from behind (a counter-clockwise triangle facing away): the renderer is
        // two-sided and flips the normal.
        if (!hit->front) h.n = -h.n;
        best = h;
    }

    const MeshData& mesh_;
    glm::dmat4 inv_;
    int width_, height_, cols_, rows_;
    std::vector<std::vector<std::size_t>> bins_;
    std::vector<std::size_t> always_;
};


// [SECTION] cube map parity: the CPU bake against the GPU's cube map

struct CubeDiff {
    double maxAll = 0.0;
    double maxAwayFromEdges = 0.0;
    std::size_t overTolerance = 0;   // texels away from edges with a difference > 1/255
    std::size_t covered = 0;         // texels with some highlight
};

// A texel is on a shape edge when the CPU alpha in its 3x3 neighbourhood (same face)
// is not all equal. Texels marked in `skip` (face-major, as the image) are left out.
inline CubeDiff compareCubes(const CubeMapImage& cpu, const CubeMapImage& gpu, const std::vector<bool>& skip = {}) {
    CubeDiff d;
    const int n = cpu.size;
    for (int f = 0; f < 6; ++f)
        for (int r = 0; r < n; ++r)
            for (int c = 0; c < n; ++c) {
                const auto face = static_cast<CubeFace>(f);
                const glm::vec4 a = cpu.texel(face, c, r), b = gpu.texel(face, c, r);
                if (a.w > 0.0f) ++d.covered;
                if (!skip.empty() && skip[static_cast<std::size_t>((f * n + r) * n + c)]) continue;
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

// How many elements of two equally long buffers differ (all of them when the sizes do).
template <typename T>
std::size_t differing(const std::vector<T>& a, const std::vector<T>& b) {
    if (a.size() != b.size()) return std::max(a.size(), b.size());
    std::size_t n = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
        if (!(a[i] == b[i])) ++n;
    return n;
}


// The frame with the cube-map lookup against the frame with the direct lookup, same
// inputs: the mean difference per 8-bit channel and the channels over 3 levels apart.
struct LookupDiff {
    double mean = 0.0;
    int over = 0;
    std::size_t channels = 0;
};
inline LookupDiff cubeAgainstDirect(render::Renderer& renderer, const render::FrameInputs& in,
                                    render::OffscreenTarget& target) {
    render::RenderSettings s;
    s.cubeSize = 512;
    renderer.render(in, s, target.target());
    const render::Rgba8Image cube = target.read();
    s.lookup = render::HighlightLookup::Direct;
    renderer.render(in, s, target.target());
    const render::Rgba8Image direct = target.read();
    LookupDiff d;
    double sum = 0.0;
    for (std::size_t i = 0; i < cube.rgba.size(); ++i) {
        const int x = std::abs(int(cube.rgba[i]) - int(direct.rgba[i]));
        sum += x;
        if (x > 3) ++d.over;
    }
    d.channels = cube.rgba.size();
    d.mean = sum / static_cast<double>(d.channels);
    return d;
}

}  // namespace glint::test
