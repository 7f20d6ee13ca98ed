// Frame time of glint export's direct-mode material (issue: engine export, "Performance"):
// the exported GLSL drawing the bundled hair with toon diffuse + Glint's highlight
// (glintShade), against the same package's toon diffuse alone (glintToon: the plain
// material), same mesh, view and size, in Glint's headless EGL context (Mesa llvmpipe on
// machines without a GPU). Besides: the exported material with the frame's angles from
// the vertex stage (glintFrameAngles, glintShadeAngles); the shader of a package whose
// layers have operations (its operations loop kept); and the floor of any direct lookup,
// the toon diffuse plus the lookup direction and its lat-long (u, v), no layers.
// docs/engines.md, "Performance". Run:
//   build/tests/bench/glint_bench --benchmark_filter=EngineMaterial --benchmark_repetitions=10
//       --benchmark_enable_random_interleaving=true --benchmark_report_aggregates_only=true
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>

#include <benchmark/benchmark.h>
#include <nlohmann/json.hpp>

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

// One material of the benchmark: its program and the data block it reads.
struct Material {
    const char* label;
    GLuint program = 0;
    const std::vector<float>* data = nullptr;
};

struct EngineScene {
    render::HeadlessContext context;
    MeshData mesh;
    std::unique_ptr<engines_test::MeshGpu> gpu;
    glm::mat4 viewProj{1.0f};
    std::vector<float> data, dataWithOps;
    std::vector<Material> materials;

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
        std::ifstream paramsFile(dir / "glint_params.json");
        const nlohmann::json params = nlohmann::json::parse(paramsFile);
        const int maxOps = params.at("max_ops").get<int>();
        const int maskWidth = params.at("mask").at("width").get<int>(), maskHeight = params.at("mask").at("height").get<int>();
        std::ifstream f(dir / "glint_highlight.glsl");
        std::stringstream packageText;
        packageText << f.rdbuf();
        // The package's shader, and the same for a package whose layers have operations
        // (its operations loop kept; the angel ring's layer has none, so it runs no turn).
        const std::string text = packageText.str();
        const std::string textWithOps = exportShaderSource(ShaderTarget::Glsl, 1, std::max(1, maxOps), maskWidth, maskHeight);
        const ExportFrame& fr = frames.front();
        std::ostringstream eye, light;
        eye << "vec3(" << fr.camera.eye.x << ", " << fr.camera.eye.y << ", " << fr.camera.eye.z << ")";
        const glm::dvec3 l = fr.light.kind == Light::Kind::Point ? fr.light.position : fr.light.direction;
        light << "vec4(" << l.x << ", " << l.y << ", " << l.z << ", " << (fr.light.kind == Light::Kind::Point ? "1.0" : "0.0") << ")";
        const std::string head = "layout(location = 0) in vec3 vPos;\nlayout(location = 1) in vec3 vNormal;\n"
                                 "layout(location = 2) flat in vec4 vAngles;\n"
                                 "layout(location = 0) out vec4 fragColor;\nvoid main() {\n    vec3 n = normalize(vNormal);\n"
                                 "    if (!gl_FrontFacing) n = -n;\n";
        const std::string base = "vec3(glintData[3].x, glintData[3].y, glintData[3].z)";
        const std::string toon = head + "    fragColor = vec4(glintToon(vPos, n, " + light.str() + ", " + base + "), 1.0);\n}\n";
        const std::string floorShade =
            head + "    vec3 origin = vec3(glintData[0].x, glintData[0].y, glintData[0].z);\n"
                   "    vec2 uv = glintUv(glintLookupDirection(vPos, n, origin, glintData[0].w));\n"
                   "    fragColor = vec4(glintApplyMap(glintToon(vPos, n, " + light.str() + ", " + base +
                   "), vec4(uv, 0.0, 0.0) * 0.001), 1.0);\n}\n";
        const std::string shade = head + "    fragColor = vec4(glintShade(vPos, n, " + eye.str() + ", " + light.str() + "), 1.0);\n}\n";
        const std::string anglesShade = head + "    fragColor = vec4(glintShadeAngles(vPos, n, vAngles, " + light.str() + "), 1.0);\n}\n";
        // The vertex stage: model-space position and normal, and the frame's angles, flat.
        const std::string vertex =
            "layout(location = 0) in vec3 aPos;\nlayout(location = 1) in vec3 aNormal;\nuniform mat4 uViewProj;\n"
            "layout(location = 0) out vec3 vPos;\nlayout(location = 1) out vec3 vNormal;\nlayout(location = 2) flat out vec4 vAngles;\n"
            "void main() {\n    vPos = aPos;\n    vNormal = aNormal;\n    vAngles = glintFrameAngles(" + eye.str() + ", " + light.str() +
            ");\n    gl_Position = uViewProj * vec4(aPos, 1.0);\n}\n";
        context.makeCurrent();
        gpu = std::make_unique<engines_test::MeshGpu>(mesh, kWidth, kHeight);
        gpu->loadMasks(dir / "glint_masks.png");
        viewProj = engines_test::glintViewProjection(fr.camera.eye, fr.camera.target, fr.camera.up, fr.camera.fovYDegrees,
                                                     static_cast<double>(kWidth) / kHeight, bounds);
        data = params.at("frames").at(0).at("data").get<std::vector<float>>();
        // The same block with the operation slots of the package with operations (the
        // one layer is the last in the block; its operation count stays 0).
        dataWithOps = data;
        dataWithOps.resize(4 * static_cast<std::size_t>(exportDataVec4Count(1, std::max(1, maxOps))), 0.0f);
        fs::remove_all(dir);
        auto add = [&](const char* label, const std::string& shaderText, const std::string& fragmentMain,
                       const std::vector<float>& block) {
            const std::string version = "#version 410 core\n";
            std::string error;
            const GLuint program = engines_test::linkGlProgram(version + shaderText + vertex, version + shaderText + fragmentMain, error);
            if (!program) throw std::runtime_error(std::string(label) + ": " + error);
            materials.push_back({label, program, &block});
        };
        add("plain_toon", text, toon, data);
        add("glint_direct_export", text, shade, data);
        add("floor_lookup_direction_latlong", text, floorShade, data);
        add("glint_direct_export_vertex_angles", text, anglesShade, data);
        add("glint_direct_export_with_operations_loop", textWithOps, shade, dataWithOps);
    }
};

EngineScene& engineScene() {
    static EngineScene s;
    return s;
}

// 0: the plain toon material; 1: the exported material (toon + Glint's highlight, du, dv
// per fragment); 2: the floor (toon + the lookup direction and lat-long, no layers); 3: the
// exported material with the frame's angles from the vertex stage; 4: as 1, but the shader
// of a package whose layers have operations (the loop kept, here with no turn to run).
void BM_EngineMaterial(benchmark::State& state) {
    EngineScene& s = engineScene();
    s.context.makeCurrent();
    const Material& m = s.materials.at(static_cast<std::size_t>(state.range(0)));
    for (auto _ : state) {
        s.gpu->render(m.program, s.viewProj, *m.data, false);
        glFinish();
    }
    state.SetLabel(m.label);
}

}  // namespace

BENCHMARK(BM_EngineMaterial)->DenseRange(0, 4)->ArgName("material")->Unit(benchmark::kMillisecond)->UseRealTime();
