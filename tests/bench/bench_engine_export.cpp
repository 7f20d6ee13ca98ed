// Frame time of glint export's direct-mode material (issue: engine export, "Performance"):
// the exported GLSL drawing the bundled hair with toon diffuse + Glint's highlight
// (glintShade), against the same package's toon diffuse alone (glintToon: the plain
// material), same mesh, view and size, in Glint's headless EGL context (Mesa llvmpipe on
// machines without a GPU). Run:
//   build/tests/bench/glint_bench --benchmark_filter=EngineMaterial --benchmark_repetitions=3
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>

#include <benchmark/benchmark.h>

#include "../engines/engine_gl.hpp"
#include "glint/export/engine_export.hpp"
#include "glint/graph/evaluate.hpp"
#include "glint/graph/preset.hpp"
#include "glint/io/mesh.hpp"
#include "glint/render/headless.hpp"

using namespace glint;
namespace fs = std::filesystem;

namespace {

constexpr int kWidth = 1280, kHeight = 720;

struct EngineScene {
    render::HeadlessContext context;
    MeshData mesh;
    std::unique_ptr<engines_test::MeshGpu> gpu;
    glm::mat4 viewProj{1.0f};
    std::vector<float> data;
    GLuint plain = 0, glint = 0;

    EngineScene() {
        const fs::path preset = fs::path(GLINT_RESOURCE_DIR) / "angel_ring.json";
        mesh = loadMesh(fs::path(GLINT_RESOURCE_DIR) / "hair_sample.obj");
        const Aabb bounds = boundingBox(mesh);
        const Document doc = loadPreset(preset);
        EvalContext ctx;
        ctx.file = preset.string();
        ctx.defaultOrigin = bounds.centre();
        const std::vector<ExportFrame> frames = exportFrames(doc, ctx, {1});
        const fs::path dir = fs::temp_directory_path() / ("glint_bench_engine_" + std::to_string(::getpid()));
        EngineExportOptions options;
        options.force = true;
        exportEnginePackage(frames, options, dir);
        std::ifstream f(dir / "glint_highlight.glsl");
        std::stringstream text;
        text << f.rdbuf();
        const ExportFrame& fr = frames.front();
        std::ostringstream eye, light;
        eye << "vec3(" << fr.camera.eye.x << ", " << fr.camera.eye.y << ", " << fr.camera.eye.z << ")";
        const glm::dvec3 l = fr.light.kind == Light::Kind::Point ? fr.light.position : fr.light.direction;
        light << "vec4(" << l.x << ", " << l.y << ", " << l.z << ", " << (fr.light.kind == Light::Kind::Point ? "1.0" : "0.0") << ")";
        const std::string head = "#version 410 core\n" + text.str() +
                                 "layout(location = 0) in vec3 vPos;\nlayout(location = 1) in vec3 vNormal;\n"
                                 "layout(location = 0) out vec4 fragColor;\nvoid main() {\n    vec3 n = normalize(vNormal);\n"
                                 "    if (!gl_FrontFacing) n = -n;\n";
        const std::string toon = head + "    fragColor = vec4(glintToon(vPos, n, " + light.str() +
                                 ", vec3(glintData[3].x, glintData[3].y, glintData[3].z)), 1.0);\n}\n";
        const std::string shade = head + "    fragColor = vec4(glintShade(vPos, n, " + eye.str() + ", " + light.str() + "), 1.0);\n}\n";
        context.makeCurrent();
        gpu = std::make_unique<engines_test::MeshGpu>(mesh, kWidth, kHeight);
        gpu->loadMasks(dir / "glint_masks.png");
        std::string error;
        plain = engines_test::linkGlProgram(std::string("#version 410 core\n") + engines_test::kMeshVertex, toon, error);
        if (!plain) throw std::runtime_error("the plain material: " + error);
        glint = engines_test::linkGlProgram(std::string("#version 410 core\n") + engines_test::kMeshVertex, shade, error);
        if (!glint) throw std::runtime_error("the exported material: " + error);
        viewProj = engines_test::glintViewProjection(fr.camera.eye, fr.camera.target, fr.camera.up, fr.camera.fovYDegrees,
                                                     static_cast<double>(kWidth) / kHeight, bounds);
        data = exportFrameData(fr.sphere, fr.shading, {0}, 1);
        fs::remove_all(dir);
    }
};

EngineScene& engineScene() {
    static EngineScene s;
    return s;
}

// 0: the plain toon material; 1: the exported material (toon + Glint's highlight).
void BM_EngineMaterial(benchmark::State& state) {
    EngineScene& s = engineScene();
    s.context.makeCurrent();
    const GLuint program = state.range(0) == 0 ? s.plain : s.glint;
    for (auto _ : state) {
        s.gpu->render(program, s.viewProj, s.data, false);
        glFinish();
    }
    state.SetLabel(state.range(0) == 0 ? "plain_toon" : "glint_direct_export");
}

}  // namespace

BENCHMARK(BM_EngineMaterial)->DenseRange(0, 1)->ArgName("material")->Unit(benchmark::kMillisecond)->UseRealTime();
