// glint export (docs/engines.md), GLSL and HLSL targets: the exported shader, compiled as
// an engine would (GLSL as is; HLSL through glslangValidator's HLSL front end to SPIR-V and
// spirv-cross back to GLSL 4.50), rendered in Glint's headless EGL context over a sphere
// that is ray-cast per pixel, against Glint's own direct lookup computed on the CPU for
// the same pixels (tests/unit/frame_reference.hpp: the lookup's text, core/src/rule/,
// compiled as C++ and reading the same data block). Label engines.
#include <epoxy/gl.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

#include "glint/bake/baker.hpp"
#include "glint/bake/direction_table.hpp"
#include "glint/bake/layer_masks.hpp"
#include "glint/error.hpp"
#include "glint/export/engine_export.hpp"
#include "glint/graph/evaluate.hpp"
#include "glint/graph/preset.hpp"
#include "glint/io/image.hpp"
#include "glint/io/mesh.hpp"
#include "glint/math/angles.hpp"
#include "glint/math/shading.hpp"
#include "glint/math/texture_space.hpp"
#include "glint/render/headless.hpp"
#include "../unit/frame_reference.hpp"
#include "engine_gl.hpp"
#include "engine_matrix.hpp"
#include "engine_test_support.hpp"

namespace fs = std::filesystem;

namespace glint {
namespace {

using namespace engines_test;

constexpr int kSize = 128;       // the test images: kSize x kSize
constexpr int kMaskHeight = 256;

render::HeadlessContext& glContext() {
    static render::HeadlessContext ctx;
    return ctx;
}

GLuint compileShader(GLenum type, const std::string& source, const std::string& name) {
    std::string error;
    const GLuint s = compileGlShader(type, source, error);
    if (!s) ADD_FAILURE() << name << " does not compile:\n" << error << "\n--- source ---\n" << source;
    return s;
}

// A program from a fragment shader; the vertex shader covers the viewport with one
// triangle and hands the fragment the pixel position in [-1, 1]^2 (location 0).
GLuint buildProgram(const std::string& version, const std::string& fragment, const std::string& name) {
    const std::string vertex = version +
                               "\nlayout(location = 0) out vec2 vScreen;\n"
                               "void main() {\n"
                               "    vec2 p = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2)) * 2.0 - 1.0;\n"
                               "    vScreen = p;\n"
                               "    gl_Position = vec4(p, 0.0, 1.0);\n"
                               "}\n";
    const GLuint vs = compileShader(GL_VERTEX_SHADER, vertex, name + " (vertex)");
    const GLuint fs = compileShader(GL_FRAGMENT_SHADER, fragment, name);
    if (!vs || !fs) return 0;
    const GLuint p = glCreateProgram();
    glAttachShader(p, vs);
    glAttachShader(p, fs);
    glLinkProgram(p);
    glDeleteShader(vs);
    glDeleteShader(fs);
    GLint ok = 0;
    glGetProgramiv(p, GL_LINK_STATUS, &ok);
    if (!ok) {
        std::array<char, 8192> log{};
        glGetProgramInfoLog(p, static_cast<GLsizei>(log.size()), nullptr, log.data());
        ADD_FAILURE() << name << " does not link:\n" << log.data();
        glDeleteProgram(p);
        return 0;
    }
    return p;
}

// One view of the test sphere: a unit sphere around `centre` (not O, so that the
// pseudonormal differs from the normal), seen orthographically from `eye`.
struct View {
    std::string name;
    glm::dvec3 eye;
    Light light;
};

struct Basis {
    glm::dvec3 right, up, back;
};

Basis basisFor(const glm::dvec3& eye, const glm::dvec3& centre) {
    Basis b;
    b.back = glm::normalize(eye - centre);
    const glm::dvec3 worldUp = std::fabs(b.back.y) > 0.99 ? glm::dvec3(0.0, 0.0, -1.0) : glm::dvec3(0.0, 1.0, 0.0);
    b.right = glm::normalize(glm::cross(worldUp, b.back));
    b.up = glm::cross(b.back, b.right);
    return b;
}

std::string vec3Text(const glm::dvec3& v, const char* type) {
    char s[160];
    std::snprintf(s, sizeof s, "%s(%.9g, %.9g, %.9g)", type, v.x, v.y, v.z);
    return s;
}

std::string lightText(const Light& l, const char* type) {
    const glm::dvec3 v = l.kind == Light::Kind::Point ? l.position : l.direction;
    char s[160];
    std::snprintf(s, sizeof s, "%s(%.9g, %.9g, %.9g, %s)", type, v.x, v.y, v.z, l.kind == Light::Kind::Point ? "1.0" : "0.0");
    return s;
}

// The wrapper's main, the same steps in GLSL and HLSL: the sphere point under the pixel,
// its normal, then the exported glintHighlight.
std::string glslMain(const View& v, const glm::dvec3& centre) {
    const Basis b = basisFor(v.eye, centre);
    std::ostringstream s;
    s << "layout(location = 0) in vec2 vScreen;\nlayout(location = 0) out vec4 fragColor;\n"
      << "void main() {\n"
      << "    float r2 = dot(vScreen, vScreen);\n"
      << "    if (r2 >= 1.0) { fragColor = vec4(0.0); return; }\n"
      << "    vec3 n = vScreen.x * " << vec3Text(b.right, "vec3") << " + vScreen.y * " << vec3Text(b.up, "vec3")
      << " + sqrt(1.0 - r2) * " << vec3Text(b.back, "vec3") << ";\n"
      << "    vec3 p = " << vec3Text(centre, "vec3") << " + n;\n"
      << "    vec4 h = glintHighlight(p, n, " << vec3Text(v.eye, "vec3") << ", " << lightText(v.light, "vec4") << ");\n"
      << "    fragColor = vec4(h.x, h.y, h.z, 1.0);\n"
      << "}\n";
    return s.str();
}

// `call`: the float4 the pixel shows, from p and n; empty: glintHighlight for the view.
std::string hlslMain(const View& v, const glm::dvec3& centre, const std::string& call = "") {
    const Basis b = basisFor(v.eye, centre);
    std::ostringstream s;
    s << "float4 main(float4 position : SV_Position, float2 screen : TEXCOORD0) : SV_Target {\n"
      << "    float r2 = dot(screen, screen);\n"
      << "    if (r2 >= 1.0) return float4(0.0, 0.0, 0.0, 0.0);\n"
      << "    float3 n = screen.x * " << vec3Text(b.right, "float3") << " + screen.y * " << vec3Text(b.up, "float3")
      << " + sqrt(1.0 - r2) * " << vec3Text(b.back, "float3") << ";\n"
      << "    float3 p = " << vec3Text(centre, "float3") << " + n;\n"
      << "    float4 h = "
      << (call.empty() ? "glintHighlight(p, n, " + vec3Text(v.eye, "float3") + ", " + lightText(v.light, "float4") + ")" : call)
      << ";\n"
      << "    return float4(h.x, h.y, h.z, 1.0);\n"
      << "}\n";
    return s.str();
}

// A float RGBA image, rows from the bottom (as GL reads them).
using Image = std::vector<float>;

struct Gpu {
    GLuint fbo = 0, color = 0, masks = 0, ubo = 0, vao = 0;
    Gpu() {
        glContext().makeCurrent();
        glGenFramebuffers(1, &fbo);
        glGenTextures(1, &color);
        glBindTexture(GL_TEXTURE_2D, color);
        glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, kSize, kSize, 0, GL_RGBA, GL_FLOAT, nullptr);
        glBindFramebuffer(GL_FRAMEBUFFER, fbo);
        glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, color, 0);
        glGenTextures(1, &masks);
        glGenBuffers(1, &ubo);
        glGenVertexArrays(1, &vao);
    }
    ~Gpu() {
        glDeleteFramebuffers(1, &fbo);
        glDeleteTextures(1, &color);
        glDeleteTextures(1, &masks);
        glDeleteBuffers(1, &ubo);
        glDeleteVertexArrays(1, &vao);
    }
    Gpu(const Gpu&) = delete;
    Gpu& operator=(const Gpu&) = delete;

    // glint_masks.png as stored (R of each texel), texel row 0 = the file's top row.
    void loadMasks(const fs::path& png) { uploadMaskAtlas(masks, png); }

    // Draws `program` with one frame's data block: as the uniform array glintData (GLSL)
    // or as the uniform block at binding 0 (the HLSL cbuffer, 16-byte float4s).
    Image draw(GLuint program, const std::vector<float>& data, bool uniformBlock) {
        glBindFramebuffer(GL_FRAMEBUFFER, fbo);
        glViewport(0, 0, kSize, kSize);
        glClearColor(0.0f, 0.0f, 0.0f, 0.0f);
        glClear(GL_COLOR_BUFFER_BIT);
        glUseProgram(program);
        bindGlintInputs(program, masks, uniformBlock ? ubo : 0, data);
        glBindVertexArray(vao);
        glDrawArrays(GL_TRIANGLES, 0, 3);
        Image out(static_cast<std::size_t>(kSize) * kSize * 4);
        glReadPixels(0, 0, kSize, kSize, GL_RGBA, GL_FLOAT, out.data());
        EXPECT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));
        return out;
    }
};

// Glint's own direct lookup for the same pixels: the CPU reference.
Image referenceImage(const SphereSpec& sphere, const ShadingSpec& shading, const View& v, const glm::dvec3& centre) {
    SceneSpec scene;
    scene.eye = v.eye;
    scene.light = v.light;
    const test::FrameReference ref(sphere, shading, scene, kMaskHeight);
    const Basis b = basisFor(v.eye, centre);
    Image out(static_cast<std::size_t>(kSize) * kSize * 4, 0.0f);
    for (int j = 0; j < kSize; ++j)
        for (int i = 0; i < kSize; ++i) {
            const double sx = (i + 0.5) / kSize * 2.0 - 1.0, sy = (j + 0.5) / kSize * 2.0 - 1.0;
            const double r2 = sx * sx + sy * sy;
            if (r2 >= 1.0) continue;
            const glm::dvec3 n = sx * b.right + sy * b.up + std::sqrt(1.0 - r2) * b.back;
            const glm::vec4 o = ref.highlight(centre + n, n);
            float* px = &out[(static_cast<std::size_t>(j) * kSize + static_cast<std::size_t>(i)) * 4];
            px[0] = o.x;
            px[1] = o.y;
            px[2] = o.z;
            px[3] = 1.0f;
        }
    return out;
}

struct Fixture {
    std::vector<ExportFrame> frames;
    glm::dvec3 centre;
    std::vector<View> views;
};

// The bundled angel ring at its frame (frame 1), and the same ring at "frame 2" with a
// rotate operation, gamma 0.6 and light weights, so that every part of the shader runs.
Fixture angelRing() {
    Fixture f;
    const fs::path preset = fs::path(GLINT_RESOURCE_DIR) / "angel_ring.json";
    const Document doc = loadPreset(preset);
    EvalContext ctx;
    ctx.file = preset.string();
    ctx.defaultOrigin = boundingBox(loadMesh(fs::path(GLINT_RESOURCE_DIR) / "hair_sample.obj")).centre();
    ctx.frame = 1;
    const Evaluated e = evaluate(doc, ctx);
    f.frames.push_back(exportFrame(e, 1));
    ExportFrame two = exportFrame(e, 2);
    two.shading.gamma = 0.6;
    LayerSpec& l = two.sphere.layers.at(0);
    l.motion.alphaLight = 0.3;
    l.motion.betaLight = 0.15;
    l.color = {0.9, 0.7, 0.5};
    LayerOp rotate;
    rotate.kind = LayerOpKind::Rotate;
    rotate.pivot = {0.5, 0.62};
    rotate.angle = 25.0;
    l.ops.push_back(rotate);
    f.frames.push_back(two);
    // A second layer on both frames: the ring moved down and split, screened in blue, so
    // that two layers compose and a translate and a split run too.
    for (ExportFrame& fr : f.frames) {
        LayerSpec second = e.sphere.layers.at(0);
        second.name = "lower";
        second.blend = BlendMode::Screen;
        second.color = {0.3, 0.5, 1.0};
        LayerOp down;
        down.kind = LayerOpKind::Translate;
        down.offset = {0.0, -0.16};
        LayerOp split;
        split.kind = LayerOpKind::Split;
        split.pivot = {0.5, 0.46};
        split.angle = 90.0;
        split.gap = fr.frame == 1 ? 0.03 : 0.06;
        second.ops = {down, split};
        fr.sphere.layers.push_back(second);
    }
    const glm::dvec3 o = e.sphere.origin;
    f.centre = o + glm::dvec3(0.12, 0.05, 0.0);
    const Light sun = Light::directional({-0.4, -0.6, -0.7});
    const Light lamp = Light::point(o + glm::dvec3(2.0, 3.0, 1.0));
    f.views = {{"front", o + glm::dvec3(0.0, 0.3, 4.0), sun},
               {"side", o + glm::dvec3(4.0, 0.4, 0.2), sun},
               {"behind", o + glm::dvec3(0.5, 0.6, -4.0), lamp},     // theta near pi: the ring across the u seam
               {"above", o + glm::dvec3(0.0, 4.0, 0.6), lamp}};      // theta_y near pi/2: dv clamped at dv_max
    return f;
}

TEST(EngineExport, GlslAndHlslMatchGlintsDirectLookup) {
    requireTool("glslangValidator");
    requireTool("spirv-cross");
    const Fixture fx = angelRing();
    // The views do what they are named for: from behind the ring's shift takes it across
    // the seam u = 0 = 1, from above dv is held at dv_max.
    for (const ExportFrame& f : fx.frames) {
        const LayerSpec& l = f.sphere.layers.at(0);
        const Offset behind = computeOffset(l.motion, fx.views[2].eye, fx.views[2].light, f.sphere.origin);
        EXPECT_GT(std::fabs(behind.du), 0.4) << "frame " << f.frame;
        const Offset above = computeOffset(l.motion, fx.views[3].eye, fx.views[3].light, f.sphere.origin);
        EXPECT_EQ(above.dv, l.motion.dvMax) << "frame " << f.frame;
    }
    Gpu gpu;
    for (const ExportTarget target : {ExportTarget::Glsl, ExportTarget::Hlsl}) {
        const bool hlsl = target == ExportTarget::Hlsl;
        const fs::path dir = scratch(hlsl ? "angel_hlsl" : "angel_glsl");
        EngineExportOptions options;
        options.target = target;
        options.maskHeight = kMaskHeight;
        options.presetName = "angel ring";
        exportEnginePackage(fx.frames, options, dir);
        const std::string shader = readText(dir / (hlsl ? "glint_highlight.hlsl" : "glint_highlight.glsl"));
        ASSERT_FALSE(shader.empty());
        const nlohmann::json params = nlohmann::json::parse(readText(dir / "glint_params.json"));
        ASSERT_EQ(params["frames"].size(), fx.frames.size());
        gpu.loadMasks(dir / "glint_masks.png");
        for (const View& v : fx.views) {
            GLuint program = 0;
            if (hlsl) {
                const std::string glsl = hlslToGlsl(shader + hlslMain(v, fx.centre), dir, "view_" + v.name);
                ASSERT_FALSE(glsl.empty());
                program = buildProgram("#version 450 core", glsl, "HLSL " + v.name);
            } else {
                program = buildProgram("#version 410 core", "#version 410 core\n" + shader + glslMain(v, fx.centre), "GLSL " + v.name);
            }
            ASSERT_NE(program, 0u);
            for (std::size_t k = 0; k < fx.frames.size(); ++k) {
                const std::vector<float> data = params["frames"][k]["data"].get<std::vector<float>>();
                const Image got = gpu.draw(program, data, hlsl);
                const Image want = referenceImage(fx.frames[k].sphere, fx.frames[k].shading, v, fx.centre);
                const Comparison c = compareHighlight(got.data(), want.data(), kSize, kSize, 4);
                const std::string what = std::string(hlsl ? "hlsl " : "glsl ") + v.name + " frame " + std::to_string(fx.frames[k].frame);
                printComparison(what, c);
                EXPECT_GT(c.regionPixels, 20) << what << ": the view shows no highlight";
                EXPECT_GE(c.iou, 0.95) << what;
                EXPECT_LE(c.centroidError, 0.01) << what;
                EXPECT_LE(c.interiorError, 2.0) << what;
            }
            glDeleteProgram(program);
        }
    }
}

// Unreal's Custom node (docs/engines.md, "Unreal"): unreal/GlintHighlight.ush and the
// node's Code in a stand-in for the function Unreal's material compiler writes around it
// (the inputs as parameters, each Texture Object as a Texture2D and its SamplerState),
// compiled as HLSL and drawn; the data block comes from unreal/glint_data.exr, one row per
// exported frame, chosen by the node's Frame input. Each row against Glint's own lookup of
// its frame. Not a test in Unreal (which does not run here).
TEST(EngineExport, UnrealCustomNodeMatchesGlintsDirectLookup) {
    requireTool("glslangValidator");
    requireTool("spirv-cross");
    const Fixture fx = angelRing();
    const fs::path dir = scratch("angel_unreal");
    EngineExportOptions options;
    options.target = ExportTarget::Hlsl;
    options.maskHeight = kMaskHeight;
    exportEnginePackage(fx.frames, options, dir);
    const std::string include = readText(dir / "unreal" / "GlintHighlight.ush");
    const std::string code = readText(dir / "unreal" / "GlintCustomNode.hlsl");
    ASSERT_FALSE(include.empty());
    ASSERT_FALSE(code.empty());
    // The data texture holds exactly the frames' data blocks, in order.
    const nlohmann::json params = nlohmann::json::parse(readText(dir / "glint_params.json"));
    const StoredImage table = readStoredImage(dir / "unreal" / "glint_data.exr");
    ASSERT_EQ(table.channels, 4);
    ASSERT_EQ(table.width, params["data_vec4s"].get<int>());
    ASSERT_EQ(table.height, static_cast<int>(fx.frames.size()));
    for (std::size_t k = 0; k < fx.frames.size(); ++k) {
        const std::vector<float> data = params["frames"][k]["data"].get<std::vector<float>>();
        ASSERT_EQ(data.size(), static_cast<std::size_t>(table.width) * 4);
        for (std::size_t i = 0; i < data.size(); ++i)
            ASSERT_EQ(table.pixels[k * data.size() + i], data[i]) << "glint_data.exr row " << k << " float " << i;
    }
    Gpu gpu;
    gpu.loadMasks(dir / "glint_masks.png");
    GLuint dataTexture = 0;
    glGenTextures(1, &dataTexture);
    glActiveTexture(GL_TEXTURE2);
    glBindTexture(GL_TEXTURE_2D, dataTexture);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, table.width, table.height, 0, GL_RGBA, GL_FLOAT, table.pixels.data());
    glActiveTexture(GL_TEXTURE0);
    const std::string standIn =
        "Texture2D<float4> glintMasksTex : register(t0);\n"
        "Texture2D<float4> glintDataTex : register(t2);\n"
        "SamplerState glintStandInSampler : register(s0);\n"
        "float3 CustomExpression0(float3 Position, float3 Normal, float3 Eye, float4 Light, float Frame, float HighlightOnly,\n"
        "                         Texture2D Masks, SamplerState MasksSampler, Texture2D Data, SamplerState DataSampler) {\n" +
        code + "}\n";
    // Frame 1's row for the front and behind views, frame 2's for the side and above ones;
    // and once frame 2's row against frame 1's picture, which must not pass.
    struct Draw {
        std::size_t view, row, reference;
    };
    for (const Draw d : {Draw{0, 0, 0}, Draw{1, 1, 1}, Draw{2, 0, 0}, Draw{3, 1, 1}, Draw{0, 1, 0}}) {
        const View& v = fx.views.at(d.view);
        const bool wrong = d.row != d.reference;
        const std::string call = "float4(CustomExpression0(p, n, " + vec3Text(v.eye, "float3") + ", " + lightText(v.light, "float4") +
                                 ", " + std::to_string(d.row) + ".0, 1.0, glintMasksTex, glintStandInSampler, glintDataTex, "
                                 "glintStandInSampler), 1.0)";
        const std::string what = "unreal " + v.name + " row " + std::to_string(d.row) + " vs frame " +
                                 std::to_string(fx.frames[d.reference].frame) + (wrong ? " (wrong row)" : "");
        const std::string glsl = hlslToGlsl(include + standIn + hlslMain(v, fx.centre, call), dir,
                                            "unreal_" + v.name + "_" + std::to_string(d.row));
        ASSERT_FALSE(glsl.empty()) << what;
        const GLuint program = buildProgram("#version 450 core", glsl, what);
        ASSERT_NE(program, 0u);
        // The data texture at unit 2, whatever name spirv-cross gave its sampler.
        glUseProgram(program);
        pointSamplers(program, [](const std::string& name, GLenum) { return name.find("glintDataTex") != std::string::npos; }, 2);
        glActiveTexture(GL_TEXTURE2);
        glBindTexture(GL_TEXTURE_2D, dataTexture);
        glActiveTexture(GL_TEXTURE0);
        const Image got = gpu.draw(program, {}, true);
        const Image want = referenceImage(fx.frames[d.reference].sphere, fx.frames[d.reference].shading, v, fx.centre);
        const Comparison c = compareHighlight(got.data(), want.data(), kSize, kSize, 4);
        printComparison(what, c);
        if (wrong) {
            EXPECT_FALSE(c.passes()) << what << ": the Frame input does not choose the row";
        } else {
            EXPECT_GT(c.regionPixels, 20) << what << ": the view shows no highlight";
            EXPECT_TRUE(c.passes()) << what;
        }
        glDeleteProgram(program);
    }
    glDeleteTextures(1, &dataTexture);
}

// The same check on a deliberately wrong export (du's sign flipped in the shader) fails.
TEST(EngineExport, WrongDuSignFailsTheCheck) {
    requireTool("glslangValidator");
    requireTool("spirv-cross");
    const Fixture fx = angelRing();
    Gpu gpu;
    const fs::path dir = scratch("angel_wrong");
    EngineExportOptions options;
    options.target = ExportTarget::Hlsl;
    options.maskHeight = kMaskHeight;
    exportEnginePackage(fx.frames, options, dir);
    std::string shader = readText(dir / "glint_highlight.hlsl");
    const std::string good = "real du = (";
    const std::size_t at = shader.find(good);
    ASSERT_NE(at, std::string::npos);
    shader.replace(at, good.size(), "real du = -(");
    gpu.loadMasks(dir / "glint_masks.png");
    const std::vector<float> data = nlohmann::json::parse(readText(dir / "glint_params.json"))["frames"][0]["data"].get<std::vector<float>>();
    int failed = 0;
    for (const View& v : fx.views) {
        const std::string glsl = hlslToGlsl(shader + hlslMain(v, fx.centre), dir, "wrong_" + v.name);
        ASSERT_FALSE(glsl.empty());
        const GLuint program = buildProgram("#version 450 core", glsl, "wrong HLSL " + v.name);
        ASSERT_NE(program, 0u);
        const Image got = gpu.draw(program, data, true);
        const Image want = referenceImage(fx.frames[0].sphere, fx.frames[0].shading, v, fx.centre);
        const Comparison c = compareHighlight(got.data(), want.data(), kSize, kSize, 4);
        printComparison("wrong du sign, " + v.name, c);
        failed += !c.passes();
        glDeleteProgram(program);
    }
    // Seen from the front du is 0 whatever its sign; from the side and from behind it is not.
    EXPECT_GE(failed, 2) << "flipping du's sign must fail the comparison";
}

// ---- The shots on the hair, against glint render ------------------------------------

GLuint buildMeshProgram(const std::string& version, const std::string& fragment, const std::string& name) {
    std::string error;
    const GLuint p = linkGlProgram(version + "\n" + kMeshVertex, fragment, error);
    EXPECT_NE(p, 0u) << name << ": " << error;
    return p;
}


// The fragment main of the mesh programs in GLSL or HLSL: p and n model-local (model =
// world here), the normal flipped on back faces as Glint's renderer does, then `call` (an
// expression of p and n giving the highlight, premultiplied RGBA) as the colour.
std::string meshMain(bool hlsl, const std::string& call) {
    std::ostringstream s;
    if (hlsl)
        s << "float4 main(float4 position : SV_Position, float3 p : TEXCOORD0, float3 nIn : TEXCOORD1, bool front : SV_IsFrontFace) : SV_Target {\n"
          << "    float3 n = normalize(nIn);\n    if (!front) n = -n;\n"
          << "    float4 h = " << call << ";\n    return float4(h.x, h.y, h.z, 1.0);\n}\n";
    else
        s << "layout(location = 0) in vec3 vPos;\nlayout(location = 1) in vec3 vNormal;\nlayout(location = 0) out vec4 fragColor;\n"
          << "void main() {\n    vec3 p = vPos;\n    vec3 n = normalize(vNormal);\n    if (!gl_FrontFacing) n = -n;\n"
          << "    vec4 h = " << call << ";\n    fragColor = vec4(h.x, h.y, h.z, 1.0);\n}\n";
    return s.str();
}

// The direct lookup's call for a frame's eye and light.
std::string directCall(bool hlsl, const glm::dvec3& eye, const Light& light) {
    return "glintHighlight(p, n, " + vec3Text(eye, hlsl ? "float3" : "vec3") + ", " + lightText(light, hlsl ? "float4" : "vec4") + ")";
}

glm::dvec3 jsonVec3(const nlohmann::json& j) { return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()}; }

Light jsonLight(const nlohmann::json& j) {
    return j["type"] == "point" ? Light::point(jsonVec3(j["position"])) : Light::directional(jsonVec3(j["direction"]));
}

glm::mat4 viewProjection(const nlohmann::json& camera, const Aabb& bounds) {
    return glintViewProjection(jsonVec3(camera["eye"]), jsonVec3(camera["target"]), jsonVec3(camera["up"]),
                               camera["fov_y_deg"].get<double>(), static_cast<double>(kShotWidth) / kShotHeight, bounds);
}

// The check: the package's GLSL and HLSL on the bundled hair, the six shots
// (front, side, behind across the seam, above with dv clamped, alpha_view keyed), against
// glint render of the same frames; and the same with du's sign flipped fails.
TEST(EngineExport, ShotsOnTheHairMatchGlintRender) {
    requireTool("glslangValidator");
    requireTool("spirv-cross");
    const fs::path dir = scratch("shots_glsl_hlsl");
    const fs::path preset = prepareShots(dir);
    renderGlintShots(preset, dir);
    const MeshData mesh = loadMesh(dir / "hair_sample.obj");
    const Aabb bounds = boundingBox(mesh);
    glContext().makeCurrent();
    MeshGpu gpu(mesh, kShotWidth, kShotHeight);
    for (const std::string target : {"glsl", "hlsl"}) {
        const bool hlsl = target == "hlsl";
        const fs::path pkg = exportShots(preset, target, dir / target);
        const std::string shader = readText(pkg / ("glint_highlight." + target));
        ASSERT_FALSE(shader.empty());
        const nlohmann::json params = nlohmann::json::parse(readText(pkg / "glint_params.json"));
        ASSERT_EQ(params["frames"].size(), static_cast<std::size_t>(kShotFrames));
        gpu.loadMasks(pkg / "glint_masks.png");
        std::string wrong = shader;
        const std::string du = "real du = (";
        ASSERT_NE(wrong.find(du), std::string::npos);
        wrong.replace(wrong.find(du), du.size(), "real du = -(");
        int wrongFailed = 0;
        for (int k = 0; k < kShotFrames; ++k) {
            const nlohmann::json& f = params["frames"][static_cast<std::size_t>(k)];
            const glm::dvec3 eye = jsonVec3(f["camera"]["eye"]);
            const Light light = jsonLight(f["light"]);
            const StoredImage want = readStoredImage(glintShot(dir, f["frame"].get<int>()));
            ASSERT_EQ(want.width, kShotWidth);
            std::vector<float> wantRgb;
            for (int y = 0; y < want.height; ++y)
                for (int x = 0; x < want.width; ++x)
                    for (int c = 0; c < 3; ++c) wantRgb.push_back(want.at(x, y, c));
            for (const bool flipped : {false, true}) {
                const std::string text = flipped ? wrong : shader;
                const std::string name = target + " " + kShotNames[k] + (flipped ? " (du flipped)" : "");
                GLuint program = 0;
                if (hlsl) {
                    const std::string glsl = hlslToGlsl(text + meshMain(true, directCall(true, eye, light)), dir / target,
                                                        std::string("shot_") + kShotNames[k] + (flipped ? "_wrong" : ""));
                    ASSERT_FALSE(glsl.empty());
                    program = buildMeshProgram("#version 450 core", glsl, name);
                } else {
                    program = buildMeshProgram("#version 410 core", "#version 410 core\n" + text + meshMain(false, directCall(false, eye, light)), name);
                }
                ASSERT_NE(program, 0u);
                const std::vector<float> got = gpu.draw(program, viewProjection(f["camera"], bounds),
                                                        f["data"].get<std::vector<float>>(), hlsl);
                glDeleteProgram(program);
                const Comparison c = compareHighlight(got.data(), wantRgb.data(), kShotWidth, kShotHeight, 3);
                printComparison(name, c);
                if (flipped) {
                    wrongFailed += !c.passes();
                    continue;
                }
                EXPECT_GT(c.regionPixels, 40) << name << ": the shot shows no highlight";
                EXPECT_GE(c.iou, 0.95) << name;
                EXPECT_LE(c.centroidError, 0.01) << name;
                EXPECT_LE(c.interiorError, 2.0) << name;
            }
        }
        // From the front du is 0 whatever its sign; the other shots turn the ring.
        EXPECT_GE(wrongFailed, 2) << target << ": flipping du's sign must fail the comparison";
    }
}

// Baked mode: the package's GLSL and HLSL look the frame's exported cube faces up (loaded
// as an engine would: sRGB texture, linear filtering, seamless) on the hair, against
// glint render --lookup cube of the same frames with faces of the same size.
TEST(EngineExport, BakedShotsOnTheHairMatchGlintRender) {
    requireTool("glslangValidator");
    requireTool("spirv-cross");
    constexpr int kCube = 128;
    const fs::path dir = scratch("shots_baked");
    const fs::path preset = prepareShots(dir);
    ASSERT_EQ(renderShots(preset, dir, "glint", "highlight", "cube", kCube), 0) << readText(dir / "glint.log");
    const MeshData mesh = loadMesh(dir / "hair_sample.obj");
    const Aabb bounds = boundingBox(mesh);
    glContext().makeCurrent();
    MeshGpu gpu(mesh, kShotWidth, kShotHeight);
    for (const std::string target : {"glsl", "hlsl"}) {
        const bool hlsl = target == "hlsl";
        const fs::path pkg = exportShots(preset, target, dir / target, "--mode baked --cube-size " + std::to_string(kCube));
        const std::string shader = readText(pkg / ("glint_highlight." + target));
        ASSERT_NE(shader.find("glintBakedHighlight"), std::string::npos);
        const nlohmann::json params = nlohmann::json::parse(readText(pkg / "glint_params.json"));
        ASSERT_EQ(params["mode"], "baked");
        const std::string mainText = meshMain(hlsl, "glintBakedHighlight(p, n)");
        GLuint program = 0;
        if (hlsl) {
            const std::string glsl = hlslToGlsl(shader + mainText, dir / target, "baked");
            ASSERT_FALSE(glsl.empty());
            program = buildMeshProgram("#version 450 core", glsl, "baked HLSL");
        } else {
            program = buildMeshProgram("#version 410 core", "#version 410 core\n" + shader + mainText, "baked GLSL");
        }
        ASSERT_NE(program, 0u);
        int wrongFailed = 0;
        for (int k = 0; k < kShotFrames; ++k) {
            const nlohmann::json& f = params["frames"][static_cast<std::size_t>(k)];
            std::vector<fs::path> faces;
            for (const auto& name : f["cube"]) faces.push_back(pkg / name.get<std::string>());
            ASSERT_EQ(faces.size(), 6u);
            gpu.loadCube(faces);
            const std::vector<float> got = gpu.draw(program, viewProjection(f["camera"], bounds), f["data"].get<std::vector<float>>(), hlsl);
            const StoredImage want = readStoredImage(glintShot(dir, f["frame"].get<int>()));
            std::vector<float> wantRgb;
            for (int y = 0; y < want.height; ++y)
                for (int x = 0; x < want.width; ++x)
                    for (int c = 0; c < 3; ++c) wantRgb.push_back(want.at(x, y, c));
            const Comparison c = compareHighlight(got.data(), wantRgb.data(), kShotWidth, kShotHeight, 3);
            const std::string name = target + " baked " + kShotNames[k];
            printComparison(name, c);
            EXPECT_GT(c.regionPixels, 40) << name << ": the shot shows no highlight";
            EXPECT_TRUE(c.passes()) << name;
            // The faces loaded wrongly (+X and -X swapped) fail where the ring is on a side.
            std::swap(faces[0], faces[1]);
            gpu.loadCube(faces);
            const std::vector<float> swapped =
                gpu.draw(program, viewProjection(f["camera"], bounds), f["data"].get<std::vector<float>>(), hlsl);
            const Comparison w = compareHighlight(swapped.data(), wantRgb.data(), kShotWidth, kShotHeight, 3);
            printComparison(name + " (+X/-X swapped)", w);
            wrongFailed += !w.passes();
        }
        EXPECT_GE(wrongFailed, 1) << target << ": faces swapped must fail the comparison";
        glDeleteProgram(program);
    }
}

// The Unity wrapper of the HLSL target: its HLSLPROGRAM compiles with glslang's HLSL
// front end (vertex and fragment), Unity's include stood in for by the declarations it
// uses. Unity itself does not run here: the wrapper is marked untested.
TEST(EngineExport, UnityWrapperCompiles) {
    requireTool("glslangValidator");
    const fs::path dir = scratch("unity_wrapper");
    const fs::path preset = prepareShots(dir);
    const fs::path pkg = exportShots(preset, "hlsl", dir / "export");
    const std::string shader = readText(pkg / "unity" / "GlintHighlight.shader");
    const std::string script = readText(pkg / "unity" / "GlintHighlight.cs");
    ASSERT_FALSE(shader.empty());
    EXPECT_NE(script.find("SetVectorArray(\"glintData\""), std::string::npos);
    const std::size_t begin = shader.find("HLSLPROGRAM"), end = shader.find("ENDHLSL");
    ASSERT_NE(begin, std::string::npos);
    ASSERT_NE(end, std::string::npos);
    std::string program = shader.substr(begin + 11, end - begin - 11);
    const std::string include = "#include \"UnityCG.cginc\"";
    ASSERT_NE(program.find(include), std::string::npos);
    program.replace(program.find(include), include.size(),
                    "float4x4 unity_ObjectToWorld; float4x4 unity_WorldToObject; float4x4 unity_MatrixVP;\n"
                    "float3 _WorldSpaceCameraPos; float4 _WorldSpaceLightPos0;\n"
                    "struct appdata_base { float4 vertex : POSITION; float3 normal : NORMAL; };\n"
                    "float4 UnityObjectToClipPos(float4 v) { return mul(unity_MatrixVP, mul(unity_ObjectToWorld, v)); }\n");
    // #pragma lines are ShaderLab's; the include resolves next to the package's HLSL.
    std::string body;
    std::istringstream in(program);
    for (std::string line; std::getline(in, line);)
        if (line.find("#pragma") == std::string::npos) body += line + "\n";
    writeText(pkg / "unity_program.hlsl", body);
    const fs::path log = dir / "glslang.log";
    for (const char* stage : {"vert", "frag"}) {
        const int rc = run(std::string("glslangValidator -D -V -S ") + stage + " -e " + stage + " -I'" + pkg.string() +
                               "' -o '" + (dir / (std::string(stage) + ".spv")).string() + "' '" +
                               (pkg / "unity_program.hlsl").string() + "'",
                           log);
        EXPECT_EQ(rc, 0) << "the Unity wrapper's " << stage << " program does not compile:\n" << readText(log);
    }
}

// The formulas written twice, in C++ (computeOffset, uvFromDirection) and in the exported
// shader (glintOffset, glintUv), agree on a spread of inputs.
TEST(EngineExport, OffsetAndLatLongParity) {
    glContext().makeCurrent();
    struct Case {
        MotionParams m;
        glm::dvec3 eye, origin;
        Light light;
        glm::dvec3 dir;
    };
    std::vector<Case> cases;
    const std::array<glm::dvec3, 8> dirs{glm::dvec3(0, 0, 1), {1, 0.2, 0}, {-0.3, 0.5, -1}, {0.01, -0.2, -1},
                                         {-0.01, 0.1, -1}, {0.2, 3, 0.1}, {-1, -0.4, 0.3}, {0.6, -2, -0.5}};
    for (std::size_t i = 0; i < dirs.size(); ++i) {
        Case c;
        c.m = {1.0, 0.3 * static_cast<double>(i % 3), 1.0 - 0.2 * static_cast<double>(i), 0.25, -0.3, 0.2};
        c.origin = {0.1 * static_cast<double>(i), 1.5, -0.2};
        c.eye = c.origin + 4.0 * dirs[i];
        c.light = i % 2 ? Light::point(c.origin + dirs[(i + 3) % dirs.size()] * 2.0) : Light::directional(-dirs[(i + 5) % dirs.size()]);
        c.dir = dirs[(i + 1) % dirs.size()];
        cases.push_back(c);
    }
    const std::string lib = exportShaderSource(ShaderTarget::Glsl, 1, 1, 2 * kMaskHeight, kMaskHeight);
    std::ostringstream s;
    s << "#version 410 core\n" << lib << "layout(location = 0) in vec2 vScreen;\nlayout(location = 0) out vec4 fragColor;\n"
      << "uniform vec4 cW[8]; uniform vec2 cL[8]; uniform vec3 cE[8]; uniform vec4 cLight[8]; uniform vec3 cO[8]; uniform vec3 cD[8];\n"
      << "void main() {\n    int i = int(gl_FragCoord.x);\n"
      << "    vec2 o = glintOffset(cW[i], cL[i], cE[i], cLight[i], cO[i]);\n"
      << "    vec2 uv = glintUv(cD[i]);\n    fragColor = vec4(o, uv);\n}\n";
    const GLuint program = buildProgram("#version 410 core", s.str(), "parity");
    ASSERT_NE(program, 0u);
    glUseProgram(program);
    for (std::size_t i = 0; i < cases.size(); ++i) {
        const Case& c = cases[i];
        const auto name = [&](const char* n) { return glGetUniformLocation(program, (std::string(n) + "[" + std::to_string(i) + "]").c_str()); };
        const auto f = [](double x) { return static_cast<float>(x); };
        glUniform4f(name("cW"), f(c.m.alphaView), f(c.m.alphaLight), f(c.m.betaView), f(c.m.betaLight));
        glUniform2f(name("cL"), f(c.m.dvMin), f(c.m.dvMax));
        glUniform3f(name("cE"), f(c.eye.x), f(c.eye.y), f(c.eye.z));
        const glm::dvec3 lv = c.light.kind == Light::Kind::Point ? c.light.position : c.light.direction;
        glUniform4f(name("cLight"), f(lv.x), f(lv.y), f(lv.z), c.light.kind == Light::Kind::Point ? 1.0f : 0.0f);
        glUniform3f(name("cO"), f(c.origin.x), f(c.origin.y), f(c.origin.z));
        glUniform3f(name("cD"), f(c.dir.x), f(c.dir.y), f(c.dir.z));
    }
    GLuint fbo = 0, tex = 0, vao = 0;
    glGenFramebuffers(1, &fbo);
    glGenTextures(1, &tex);
    glGenVertexArrays(1, &vao);
    glBindTexture(GL_TEXTURE_2D, tex);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, 8, 1, 0, GL_RGBA, GL_FLOAT, nullptr);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, tex, 0);
    glViewport(0, 0, 8, 1);
    glBindVertexArray(vao);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    std::vector<float> out(32);
    glReadPixels(0, 0, 8, 1, GL_RGBA, GL_FLOAT, out.data());
    for (std::size_t i = 0; i < cases.size(); ++i) {
        const Case& c = cases[i];
        const Offset want = computeOffset(c.m, c.eye, c.light, c.origin);
        const glm::dvec2 uv = uvFromDirection(c.dir);
        EXPECT_NEAR(out[4 * i], want.du, 1e-5) << "du, case " << i;
        EXPECT_NEAR(out[4 * i + 1], want.dv, 1e-5) << "dv, case " << i;
        // u is periodic: 0 and 1 are the same seam.
        const double du = std::fabs(static_cast<double>(out[4 * i + 2]) - uv.x);
        EXPECT_LT(std::min(du, 1.0 - du), 1e-5) << "u, case " << i;
        EXPECT_NEAR(out[4 * i + 3], uv.y, 1e-5) << "v, case " << i;
    }
    glDeleteFramebuffers(1, &fbo);
    glDeleteTextures(1, &tex);
    glDeleteVertexArrays(1, &vao);
    glDeleteProgram(program);
}

// What direct mode cannot export is refused before anything is written.
TEST(EngineExport, RefusesWhatDirectModeCannotExport) {
    Fixture fx = angelRing();
    const fs::path dir = scratch("refused");
    EngineExportOptions options;
    options.maskHeight = 64;
    // Points with weights other than 1: the shape changes with (du, dv).
    std::vector<ExportFrame> weighted = fx.frames;
    for (ExportFrame& f : weighted) f.sphere.layers.at(0).shape.outlines.at(0).points.at(0).weight = 0.5;
    EXPECT_THROW(exportEnginePackage(weighted, options, dir), InputError);
    // A shape keyed within the frames: one static mask cannot hold it.
    std::vector<ExportFrame> animated = fx.frames;
    animated.at(1).sphere.layers.at(0).shape.outlines.at(0).points.at(0).uv.y += 0.01;
    EXPECT_THROW(exportEnginePackage(animated, options, dir), InputError);
    EXPECT_FALSE(fs::exists(dir));
    for (const fs::directory_entry& e : fs::directory_iterator(dir.parent_path()))
        EXPECT_EQ(e.path().filename().string().find(".refused.tmp"), std::string::npos) << e.path();
}

// glint export on the command line: the package's files, and a refused non-empty folder.
TEST(EngineExport, CommandWritesThePackage) {
    const fs::path dir = scratch("cli_package");
    const fs::path preset = fs::path(GLINT_RESOURCE_DIR) / "angel_ring_animated.json";
    const std::string cmd = std::string("'") + GLINT_CLI_PATH + "' export '" + preset.string() + "' --target hlsl --frames 1-3 -q --out '" + dir.string() + "'";
    const fs::path log = dir.string() + ".log";
    ASSERT_EQ(run(cmd, log), 0) << readText(log);
    for (const char* f : {"glint_highlight.hlsl", "glint_masks.png", "masks/layer_00.png", "glint_params.json", "README.txt"})
        EXPECT_TRUE(fs::exists(dir / f)) << f;
    const nlohmann::json j = nlohmann::json::parse(readText(dir / "glint_params.json"));
    EXPECT_EQ(j["frames"].size(), 3u);
    EXPECT_EQ(j["frames"][0]["data"].size(), 4u * j["data_vec4s"].get<std::size_t>());
    // The shot of each frame, as glint render draws it: the orbiting camera and the light
    // (angel_ring_animated.json orbits from azimuth -90 at frame 1: the eye on -X).
    const nlohmann::json& f1 = j["frames"][0];
    EXPECT_LT(f1["camera"]["eye"][0].get<double>(), -4.0);
    EXPECT_EQ(f1["camera"]["target"], nlohmann::json::array({0.0, 1.6, 0.0}));
    EXPECT_EQ(f1["camera"]["fov_y_deg"], 30.0);
    EXPECT_EQ(f1["light"]["type"], "directional");
    EXPECT_EQ(f1["model_matrix"].size(), 16u);
    // A folder that is not empty is refused (exit 2), and left as it was.
    EXPECT_EQ(run(cmd, log), 2);
    EXPECT_NE(readText(log).find("--force"), std::string::npos) << readText(log);
    EXPECT_EQ(run(cmd + " --force", log), 0) << readText(log);
    // Baked: the cubes of the three frames, listed per frame; a bad cube size is refused
    // and the package written before is left as it was.
    EXPECT_EQ(run(cmd + " --force --mode baked --cube-size 16", log), 0) << readText(log);
    const nlohmann::json baked = nlohmann::json::parse(readText(dir / "glint_params.json"));
    EXPECT_EQ(baked["mode"], "baked");
    ASSERT_EQ(baked["frames"][2]["cube"].size(), 6u);
    EXPECT_TRUE(fs::exists(dir / baked["frames"][2]["cube"][5].get<std::string>()));
    const StoredImage face = readStoredImage(dir / "cubes" / "frame_0003_nz.exr");   // half floats: values above 1 kept
    EXPECT_EQ(face.width, 16);
    EXPECT_EQ(face.channels, 4);
    const std::string before = readText(dir / "glint_params.json");
    std::string godot = cmd;
    godot.replace(godot.find("--target hlsl"), 13, "--target godot");
    EXPECT_EQ(run(godot + " --force --mode baked --cube-size 0", log), 2);
    EXPECT_NE(readText(log).find("--cube-size"), std::string::npos) << readText(log);
    EXPECT_EQ(readText(dir / "glint_params.json"), before);
    // No temporary folder left next to it.
    for (const fs::directory_entry& e : fs::directory_iterator(dir.parent_path()))
        EXPECT_EQ(e.path().filename().string().find(".cli_package.tmp"), std::string::npos) << e.path();
}

// A picture (RGB in [0, 1], already sRGB-encoded, rows from the top) as an 8-bit PNG, its
// values as they are.
void writeRgbPng(const fs::path& file, int width, int height, const std::vector<float>& rgb) {
    std::vector<float> rgba(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4, 1.0f);
    for (std::size_t i = 0; i < static_cast<std::size_t>(width) * static_cast<std::size_t>(height); ++i)
        for (std::size_t c = 0; c < 3; ++c) rgba[i * 4 + c] = rgb[i * 3 + c];
    ImageWriteOptions png;
    png.format = ImageFormat::Png;
    png.depth = SampleDepth::U8;
    png.encoding = ColorEncoding::Linear;
    writeImage(file, width, height, rgba.data(), png);
}

// The camera of a frame of glint_params.json (model-local, put in the world by the frame's
// model matrix) for the matrix's pictures.
glm::mat4 matrixViewProjection(const nlohmann::json& frame, const Aabb& bounds) {
    glm::dmat4 model(1.0);
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) model[c][r] = frame["model_matrix"][static_cast<std::size_t>(4 * c + r)].get<double>();
    const nlohmann::json& cam = frame["camera"];
    return glintViewProjection(jsonVec3(cam["eye"]), jsonVec3(cam["target"]), jsonVec3(cam["up"]), cam["fov_y_deg"].get<double>(),
                               static_cast<double>(kMatrixWidth) / kMatrixHeight, bounds, model);
}

fs::path matrixShot(const fs::path& dir, const MatrixPackage& p, int frame) {
    char name[96];
    std::snprintf(name, sizeof name, "%s.%04d.png", p.name.c_str(), frame);
    return dir / name;
}

// ---- The shot matrix (engine_matrix.hpp): GLSL and HLSL in Glint's EGL context ----------

// The picture of every shot of `p` drawn by the package for `target` ("glsl" or "hlsl"),
// written to out/NAME.NNNN.png. The frame's eye and light reach the shader as uniforms
// (GLSL) or a second cbuffer (HLSL, b1); the mesh is drawn through the frame's model
// matrix. `masks` and `faces`, when given, replace the package's own (the negative tests).
struct MatrixDraw {
    int maskBits = 16;                  // 8: the masks rounded to 8 bits
    bool cropRows = false;              // the masks' rows beyond v in [0, 1] left out
    bool eightBitFaces = false;         // baked: the faces as 8-bit sRGB, clamped
    int onlyFrame = 0;                  // > 0: that frame alone
};

std::vector<fs::path> drawMatrixPackage(const MatrixPackage& p, const std::string& target, const fs::path& out,
                                        const MatrixDraw& how = {}) {
    const bool hlsl = target == "hlsl";
    const fs::path pkg = p.package(target);
    const nlohmann::json params = nlohmann::json::parse(readText(pkg / "glint_params.json"));
    const std::string shader = readText(pkg / ("glint_highlight." + target));
    const std::string call = p.baked() ? "glintBakedHighlight(p, n)"
                                       : (hlsl ? "glintHighlight(p, n, glintEyeIn.xyz, glintLightIn)"
                                               : "glintHighlight(p, n, glintEyeIn.xyz, glintLightIn)");
    const std::string inputs = hlsl ? "cbuffer GlintFrame : register(b1) { float4 glintEyeIn; float4 glintLightIn; };\n"
                                    : "uniform vec4 glintEyeIn;\nuniform vec4 glintLightIn;\n";
    GLuint program = 0;
    if (hlsl) {
        const std::string glsl = hlslToGlsl(shader + inputs + meshMain(true, call), out, p.name + "_hlsl");
        if (glsl.empty()) return {};
        program = buildMeshProgram("#version 450 core", glsl, p.name + " HLSL");
    } else {
        program = buildMeshProgram("#version 410 core", "#version 410 core\n" + shader + inputs + meshMain(false, call), p.name + " GLSL");
    }
    if (!program) return {};
    const MeshData mesh = loadMesh(p.meshFile());
    const Aabb bounds = boundingBox(mesh);
    MeshGpu gpu(mesh, kMatrixWidth, kMatrixHeight);
    if (!p.baked()) {
        if (how.cropRows) {
            const StoredImage atlas = readStoredImage(pkg / "glint_masks.png");
            const int h = params["mask"]["height"].get<int>(), row0 = params["mask"]["row0"].get<int>(), rows = params["mask"]["rows"].get<int>();
            std::vector<float> r(static_cast<std::size_t>(atlas.width) * static_cast<std::size_t>(atlas.height));
            for (int y = 0; y < atlas.height; ++y) {
                const int j = row0 + rows - 1 - y % rows;   // the mask row of atlas row y
                for (int x = 0; x < atlas.width; ++x)
                    r[static_cast<std::size_t>(y) * static_cast<std::size_t>(atlas.width) + static_cast<std::size_t>(x)] =
                        j >= 0 && j < h ? atlas.at(x, y, 0) : 0.0f;
            }
            uploadMaskTexels(gpu.masks, atlas.width, atlas.height, r);
        } else {
            gpu.loadMasks(pkg / "glint_masks.png", how.maskBits);
        }
    }
    GLuint frameUbo = 0;
    glGenBuffers(1, &frameUbo);
    std::vector<fs::path> written;
    for (const nlohmann::json& f : params["frames"]) {
        const int frame = f["frame"].get<int>();
        if (how.onlyFrame > 0 && frame != how.onlyFrame) continue;
        if (p.baked()) {
            std::vector<fs::path> faces;
            for (const auto& name : f["cube"]) faces.push_back(pkg / name.get<std::string>());
            gpu.loadCube(faces, how.eightBitFaces);
        }
        const glm::dvec3 eye = jsonVec3(f["camera"]["eye"]);
        const Light light = jsonLight(f["light"]);
        const glm::dvec3 lv = light.kind == Light::Kind::Point ? light.position : light.direction;
        const float frameData[8] = {static_cast<float>(eye.x), static_cast<float>(eye.y), static_cast<float>(eye.z), 0.0f,
                                    static_cast<float>(lv.x), static_cast<float>(lv.y), static_cast<float>(lv.z),
                                    light.kind == Light::Kind::Point ? 1.0f : 0.0f};
        glUseProgram(program);
        if (hlsl) {
            glBindBuffer(GL_UNIFORM_BUFFER, frameUbo);
            glBufferData(GL_UNIFORM_BUFFER, sizeof frameData, frameData, GL_STATIC_DRAW);
            glBindBufferBase(GL_UNIFORM_BUFFER, 1, frameUbo);
        } else {
            glUniform4fv(glGetUniformLocation(program, "glintEyeIn"), 1, frameData);
            glUniform4fv(glGetUniformLocation(program, "glintLightIn"), 1, frameData + 4);
        }
        const glm::mat4 viewProj = matrixViewProjection(f, bounds);
        const std::vector<float> rgb = gpu.draw(program, viewProj, f["data"].get<std::vector<float>>(), hlsl);
        char name[96];
        std::snprintf(name, sizeof name, "%s.%04d.png", p.name.c_str(), frame);
        writeRgbPng(out / name, kMatrixWidth, kMatrixHeight, rgb);
        written.push_back(out / name);
    }
    glDeleteBuffers(1, &frameUbo);
    glDeleteProgram(program);
    return written;
}

const MatrixPackage& matrixPackage(const std::string& name) {
    static const std::vector<MatrixPackage> all = matrixPackages();
    for (const MatrixPackage& p : all)
        if (p.name == name) return p;
    throw std::logic_error("no matrix package " + name);
}

// Every shot of the matrix, direct and baked, in the package's GLSL and in its HLSL
// compiled as an engine would (glslang's HLSL front end, spirv-cross), against glint render.
TEST(EngineMatrix, GlslAndHlslMatchGlintRender) {
    requireTool("glslangValidator");
    requireTool("spirv-cross");
    glContext().makeCurrent();
    for (const std::string target : {"glsl", "hlsl"}) {
        const fs::path out = scratch("matrix_" + target);
        fs::create_directories(out);
        for (const MatrixPackage& p : matrixPackages()) drawMatrixPackage(p, target, out);
        expectMatrixMatches(target, [&](const MatrixPackage& p, int f) { return matrixShot(out, p, f); }, matrixPackages());
    }
}

// Defect 3 of issue 27: the masks held only the rows of v in [0, 1], so a shape drawn below
// v = 0 and brought up by dv lost its part beyond the sphere. The package holds those rows
// now (mask row0 < 0); the same shot with them left out fails.
TEST(EngineMatrix, MasksHoldTheRowsBeyondTheSphere) {
    glContext().makeCurrent();
    const MatrixPackage& p = matrixPackage("sphere_dir");
    const nlohmann::json params = nlohmann::json::parse(readText(p.package("glsl") / "glint_params.json"));
    EXPECT_LT(params["mask"]["row0"].get<int>(), 0) << "the layer drawn below v = 0 needs rows below 0";
    const fs::path out = scratch("matrix_cropped");
    fs::create_directories(out);
    const int frame = 4;   // from above: dv brings the shape drawn at v -0.12 .. 0.06 up
    MatrixDraw cropped;
    cropped.cropRows = true;
    cropped.onlyFrame = frame;
    drawMatrixPackage(p, "glsl", out, cropped);
    const Comparison c = compareHighlightFiles(matrixShot(out, p, frame), p.reference(frame));
    printComparison("glsl, rows beyond the sphere dropped", c);
    EXPECT_FALSE(matrixPasses(c)) << "the shape's part beyond v in [0, 1] does not show in this shot";
}

// Defect 4: 8-bit faces clamped a layer brighter than 1. The half-float faces hold it; the
// same faces as 8-bit sRGB fail the shots where the bright layer is seen.
TEST(EngineMatrix, BakedFacesHoldValuesAboveOne) {
    glContext().makeCurrent();
    const MatrixPackage& p = matrixPackage("sphere_baked");
    const fs::path out = scratch("matrix_8bit_faces");
    fs::create_directories(out);
    MatrixDraw eight;
    eight.eightBitFaces = true;
    drawMatrixPackage(p, "glsl", out, eight);
    int failed = 0;
    for (int f = 1; f <= kMatrixFrames; ++f) {
        const Comparison c = compareHighlightFiles(matrixShot(out, p, f), p.reference(f));
        printComparison("glsl baked, 8-bit faces, frame " + std::to_string(f), c);
        failed += !matrixPasses(c);
    }
    EXPECT_GE(failed, 1) << "8-bit faces clamp the layer of intensity 2.2: some shot must fail";
}

// Defect 5: 8-bit masks moved soft edges by several /255 after the sRGB curve. With the
// masks rounded to 8 bits some shot of the matrix fails the interior check.
TEST(EngineMatrix, MasksKeepMoreThanEightBits) {
    glContext().makeCurrent();
    const fs::path out = scratch("matrix_8bit_masks");
    fs::create_directories(out);
    int failed = 0;
    double worst = 0.0;
    MatrixDraw eight;
    eight.maskBits = 8;
    for (const MatrixPackage& p : matrixPackages()) {
        if (p.baked()) continue;
        drawMatrixPackage(p, "glsl", out, eight);
        for (int f = 1; f <= kMatrixFrames; ++f) {
            const Comparison c = compareHighlightFiles(matrixShot(out, p, f), p.reference(f));
            worst = std::max(worst, c.interiorError);
            failed += !matrixPasses(c);
        }
    }
    std::printf("8-bit masks: %d shots fail, interior max %.3f/255\n", failed, worst);
    EXPECT_GE(failed, 1) << "masks rounded to 8 bits pass every shot";
}


// Defect 2 of issue 27: glint render drew the mesh unstretched under a non-uniform model
// scale (its camera taken into the model-local frame, the mesh not through the model
// matrix) while every engine draws it stretched. glint render now draws the mesh through
// the model matrix (docs/conventions.md, "The model transform"); the old picture, made here
// by rendering the frame's model-local camera and light with no model transform, fails
// against the package's own picture of the shot.
TEST(EngineMatrix, NonUniformScaleStretchesTheMesh) {
    glContext().makeCurrent();
    const MatrixPackage& p = matrixPackage("head_dir");
    const int frame = 5;   // scale (1, 1.5, 0.8)
    const fs::path dir = scratch("matrix_unstretched");
    fs::create_directories(dir);
    MatrixDraw one;
    one.onlyFrame = frame;
    drawMatrixPackage(p, "glsl", dir, one);
    const fs::path client = matrixShot(dir, p, frame);
    EXPECT_TRUE(matrixPasses(compareHighlightFiles(client, p.reference(frame))));
    // The old glint render: the scene taken into the model-local frame, no model transform.
    const nlohmann::json params = nlohmann::json::parse(readText(p.package("glsl") / "glint_params.json"));
    const nlohmann::json& f = params["frames"][static_cast<std::size_t>(frame - 1)];
    nlohmann::json preset = nlohmann::json::parse(readText(p.preset()));
    nlohmann::json& scene = preset["scene"];
    scene.erase("animation");
    scene.erase("model");
    scene["camera"] = {{"eye", f["camera"]["eye"]}, {"target", f["camera"]["target"]}, {"up", f["camera"]["up"]}};
    scene["light"] = f["light"];
    fs::copy_file(p.meshFile(), dir / p.meshFile().filename(), fs::copy_options::overwrite_existing);
    writeText(dir / "unstretched.json", preset.dump(1));
    ASSERT_EQ(run("'" + std::string(GLINT_CLI_PATH) + "' render '" + (dir / "unstretched.json").string() + "' --frame " +
                      std::to_string(frame) + " --size 320x240 --view highlight --lookup direct --cube-size 128 --samples 1 "
                      "--no-outline --background 0,0,0 -q --out '" + (dir / "old.####.png").string() + "'",
                  dir / "render.log"),
              0)
        << readText(dir / "render.log");
    char old[32];
    std::snprintf(old, sizeof old, "old.%04d.png", frame);
    const Comparison c = compareHighlightFiles(client, dir / old);
    printComparison("glsl vs the unstretched glint render", c);
    EXPECT_FALSE(matrixPasses(c)) << "the mesh drawn unstretched matched the package's stretched picture";
}

// Defect 6: Blender's baked package held a lat-long image per frame (4N x 2N for cube size
// N), which samples the sphere on another grid than the cube: at the default N = 256 it
// missed the goals. The old lookup reproduced here (the lat-long image baked at its texel
// centres, read bilinearly, wrapping in u and clamped at the poles, at the lookup
// direction's (u, v)) fails against glint render --lookup cube; Blender's package now holds
// the cube's own faces (BlenderMatrix, BlenderExport.BakedMatchesGlintCubeLookupInCyclesAndEevee).
TEST(EngineMatrix, OldBlenderLatLongMisses) {
    glContext().makeCurrent();
    const MatrixPackage& p = matrixPackage("sphere_baked");
    const fs::path dir = scratch("matrix_latlong");
    fs::create_directories(dir);
    const int n = kMatrixCubeSize, w = 4 * n, h = 2 * n;
    const Document doc = loadPreset(p.preset());
    EvalContext ctx;
    ctx.file = p.preset().string();
    std::vector<int> frames;
    for (int f = 1; f <= kMatrixFrames; ++f) frames.push_back(f);
    const std::vector<ExportFrame> shots = exportFrames(doc, ctx, frames);
    std::vector<double> us(static_cast<std::size_t>(w) * static_cast<std::size_t>(h)), vs(us.size());
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x);
            us[i] = (x + 0.5) / w;
            vs[i] = 1.0 - (y + 0.5) / h;
        }
    const DirectionTable table(w, us, vs);
    Baker baker;
    const fs::path pkg = p.package("glsl");
    const nlohmann::json params = nlohmann::json::parse(readText(pkg / "glint_params.json"));
    const std::string main =
        "uniform sampler2D oldLatLong;\n"
        "layout(location = 0) in vec3 vPos;\nlayout(location = 1) in vec3 vNormal;\nlayout(location = 0) out vec4 fragColor;\n"
        "vec4 texelAt(int x, int y) { return texelFetch(oldLatLong, ivec2((x % " + std::to_string(w) + " + " + std::to_string(w) + ") % " +
        std::to_string(w) + ", clamp(y, 0, " + std::to_string(h - 1) + ")), 0); }\n"
        "void main() {\n    vec3 n = normalize(vNormal);\n    if (!gl_FrontFacing) n = -n;\n"
        "    vec3 origin = vec3(glintData[0].x, glintData[0].y, glintData[0].z);\n"
        "    vec2 uv = glintUv(glintLookupDirection(vPos, n, origin, glintData[0].w));\n"
        "    float x = uv.x * " + std::to_string(w) + ".0 - 0.5, y = (1.0 - uv.y) * " + std::to_string(h) + ".0 - 0.5;\n"
        "    int x0 = int(floor(x)), y0 = int(floor(y));\n    float fx = x - floor(x), fy = y - floor(y);\n"
        "    vec4 c = mix(mix(texelAt(x0, y0), texelAt(x0 + 1, y0), fx), mix(texelAt(x0, y0 + 1), texelAt(x0 + 1, y0 + 1), fx), fy);\n"
        "    fragColor = vec4(c.x, c.y, c.z, 1.0);\n}\n";
    const GLuint program = buildMeshProgram("#version 410 core", "#version 410 core\n" + readText(pkg / "glint_highlight.glsl") + main,
                                            "old lat-long");
    ASSERT_NE(program, 0u);
    const MeshData mesh = loadMesh(p.meshFile());
    const Aabb bounds = boundingBox(mesh);
    MeshGpu gpu(mesh, kMatrixWidth, kMatrixHeight);
    GLuint texture = 0;
    glGenTextures(1, &texture);
    std::vector<float> rgba(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4);
    int failed = 0;
    for (const ExportFrame& s : shots) {
        SceneSpec scene;
        scene.eye = s.camera.eye;
        scene.light = s.light;
        baker.bakeInto(table, 2 * n, s.sphere, scene, rgba.data());
        glActiveTexture(GL_TEXTURE2);
        glBindTexture(GL_TEXTURE_2D, texture);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
        glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, w, h, 0, GL_RGBA, GL_FLOAT, rgba.data());
        glActiveTexture(GL_TEXTURE0);
        glUseProgram(program);
        glUniform1i(glGetUniformLocation(program, "oldLatLong"), 2);
        const nlohmann::json& f = params["frames"][static_cast<std::size_t>(s.frame - 1)];
        const glm::mat4 viewProj = matrixViewProjection(f, bounds);
        const std::vector<float> rgb = gpu.draw(program, viewProj, f["data"].get<std::vector<float>>(), false);
        writeRgbPng(matrixShot(dir, p, s.frame), kMatrixWidth, kMatrixHeight, rgb);
        const Comparison c = compareHighlightFiles(matrixShot(dir, p, s.frame), p.reference(s.frame));
        printComparison("old Blender lat-long, frame " + std::to_string(s.frame), c);
        failed += !matrixPasses(c);
    }
    glDeleteTextures(1, &texture);
    glDeleteProgram(program);
    EXPECT_GE(failed, 1) << "the old lat-long lookup passed every baked shot at cube size 256";
}

}  // namespace
}  // namespace glint
