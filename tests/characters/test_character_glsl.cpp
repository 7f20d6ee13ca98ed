// The GLSL and HLSL packages on the tests' character, following its head bone (docs/
// engines.md, "On a skinned character"): this test is the engine. It skins the character
// itself each frame (core's CPU reference of the deformation: world-space positions and
// normals), takes the head joint's world transform from its own skeleton (the character's
// node tree at the frame's time) times the package's head.front as glintHeadToWorld, and
// draws with the package's glintHighlightOnHead in Glint's headless EGL context (HLSL
// through glslangValidator and spirv-cross, as the engines tests compile it). The head shot
// (character_kit.hpp) must match glint render's at every frame; the package exported
// without the head, drawn in the world frame, must not where the head has turned.
#include <epoxy/gl.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "character_kit.hpp"
#include "glint/graph/character_rig.hpp"
#include "glint/graph/document.hpp"
#include "glint/io/character.hpp"
#include "glint/render/headless.hpp"
#include "../engines/engine_gl.hpp"

using namespace glint;
using namespace glint::character_test;

namespace {

glm::dmat4 jsonMatrix(const nlohmann::json& a) {
    glm::dmat4 m(1.0);
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) m[c][r] = a[static_cast<std::size_t>(4 * c + r)].get<double>();
    return m;
}

glm::dvec3 jsonVec3(const nlohmann::json& j) { return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()}; }

std::string num(double x) {
    char b[40];
    std::snprintf(b, sizeof b, "%.9g", x);
    std::string s = b;
    if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
    return s;
}

// A matrix as a GLSL mat4 (columns) or an HLSL float4x4 used with mul(M, v) (rows).
std::string matrixText(const glm::dmat4& m, bool hlsl) {
    std::string s = hlsl ? "float4x4(" : "mat4(";
    for (int i = 0; i < 16; ++i) {
        const int a = i / 4, b = i % 4;
        s += (i ? ", " : "") + num(hlsl ? m[b][a] : m[a][b]);
    }
    return s + ")";
}

std::string vecText(const glm::dvec3& v, double w, bool four, bool hlsl) {
    std::string s = std::string(hlsl ? "float" : "vec") + (four ? "4(" : "3(") + num(v.x) + ", " + num(v.y) + ", " + num(v.z);
    if (four) s += ", " + num(w);
    return s + ")";
}

// The fragment main: world-space p and n from the vertex stage; sub-meshes other than the
// hair come with zero normals (the test's mesh) and are drawn black, hiding what they cover.
std::string fragmentMain(bool hlsl, const std::string& call) {
    std::ostringstream s;
    if (hlsl)
        s << "float4 main(float4 position : SV_Position, float3 p : TEXCOORD0, float3 nIn : TEXCOORD1, bool front : SV_IsFrontFace) : SV_Target {\n"
          << "    if (dot(nIn, nIn) < 0.25) return float4(0.0, 0.0, 0.0, 1.0);\n"
          << "    float3 n = normalize(nIn);\n    if (!front) n = -n;\n"
          << "    float4 h = " << call << ";\n    return float4(h.x, h.y, h.z, 1.0);\n}\n";
    else
        s << "layout(location = 0) in vec3 vPos;\nlayout(location = 1) in vec3 vNormal;\nlayout(location = 0) out vec4 fragColor;\n"
          << "void main() {\n    if (dot(vNormal, vNormal) < 0.25) { fragColor = vec4(0.0, 0.0, 0.0, 1.0); return; }\n"
          << "    vec3 p = vPos;\n    vec3 n = normalize(vNormal);\n    if (!gl_FrontFacing) n = -n;\n"
          << "    vec4 h = " << call << ";\n    fragColor = vec4(h.x, h.y, h.z, 1.0);\n}\n";
    return s.str();
}

// The picture (sRGB-encoded RGB, rows from the top, as MeshGpu::draw gives it) as a PNG,
// for looking at.
void writePng(const fs::path& path, const std::vector<float>& rgb, int width, int height) {
    std::vector<std::uint8_t> rgba;
    rgba.reserve(rgb.size() / 3 * 4);
    for (std::size_t i = 0; i < rgb.size(); i += 3) {
        for (std::size_t c = 0; c < 3; ++c) rgba.push_back(static_cast<std::uint8_t>(std::lround(rgb[i + c] * 255.0f)));
        rgba.push_back(255);
    }
    writeDisplayImage(path, width, height, rgba.data());
}

}  // namespace

TEST_F(BlenderCharacter, GlslAndHlslPackagesFollowTheHead) {
    engines_test::requireTool("glslangValidator");
    engines_test::requireTool("spirv-cross");
    const fs::path folder = dir() / "glsl_head";
    fs::remove_all(folder);
    const fs::path withHead = headShotPreset(folder, true), withoutHead = headShotPreset(folder, false);
    renderHeadShot(withHead, folder);
    // The same head with its front turned to +X (F a quarter turn): Glint's pictures of it.
    const fs::path turned = headShotPreset(folder, true, "+X");
    const fs::path turnedFolder = folder / "front_x";
    fs::create_directories(turnedFolder);
    renderHeadShot(turned, turnedFolder);
    EXPECT_FALSE(headShotMatches(engines_test::compareHighlightFiles(headFrameFile(turnedFolder, "glint", 1), headFrameFile(folder, "glint", 1))))
        << "the front +X must move the highlight (F is not tested otherwise)";

    // The engine's own character: its skeleton and skin, posed at each frame's time.
    const Character character = loadCharacter(folder / "kit.glb");
    const std::optional<std::size_t> head = character.findNode("Head");
    ASSERT_TRUE(head.has_value());
    Document doc;
    doc.setFps(24.0);
    doc.setFrameRange(FrameRange{1, 24});
    const ShotClock clock = characterClock(character, doc, std::nullopt);
    std::size_t hairMesh = character.mesh.subMeshes.size();
    for (std::size_t s = 0; s < character.mesh.subMeshes.size(); ++s)
        if (character.mesh.subMeshes[s].name == "Hair") hairMesh = s;
    ASSERT_LT(hairMesh, character.mesh.subMeshes.size());

    render::HeadlessContext gl;
    gl.makeCurrent();
    for (const bool hlsl : {false, true}) {
        const std::string target = hlsl ? "hlsl" : "glsl";
        for (const int variant : {0, 1, 2}) {   // the head, the world frame, the head with front +X
            const bool follows = variant != 1;
            const fs::path reference = variant == 2 ? turnedFolder : folder;
            const fs::path work = folder / (target + (variant == 0 ? "_head" : variant == 1 ? "_world" : "_head_front_x"));
            const fs::path pkg = exportHeadShot(variant == 0 ? withHead : variant == 1 ? withoutHead : turned, target, work);
            const nlohmann::json params = nlohmann::json::parse(engines_test::readText(pkg / "glint_params.json"));
            ASSERT_EQ(params.contains("head"), follows) << pkg;
            const std::string shader = engines_test::readText(pkg / ("glint_highlight." + target));
            const glm::dmat4 front = follows ? jsonMatrix(params["head"]["front"]) : glm::dmat4(1.0);
            std::vector<engines_test::Comparison> results;
            for (const int f : kHeadFrames) {
                const nlohmann::json* frame = nullptr;
                for (const nlohmann::json& x : params["frames"])
                    if (x["frame"].get<int>() == f) frame = &x;
                ASSERT_NE(frame, nullptr) << "frame " << f;
                const double t = clock.seconds(f);
                MeshData mesh = deformMesh(character.mesh, character.skin, deformation(character, poseAt(character, t)));
                for (std::size_t s = 0; s < mesh.subMeshes.size(); ++s) {
                    if (s == hairMesh) continue;
                    const SubMesh& sm = mesh.subMeshes[s];
                    for (std::size_t k = sm.firstTriangle; k < sm.firstTriangle + sm.triangleCount; ++k)
                        for (int c = 0; c < 3; ++c) mesh.normals[mesh.triangles[k][c]] = glm::vec3(0.0f);
                }
                // The shot's camera and light, put in the world by the frame's model matrix.
                const glm::dmat4 model = jsonMatrix((*frame)["model_matrix"]);
                const nlohmann::json& cam = (*frame)["camera"];
                const glm::dvec3 eye(model * glm::dvec4(jsonVec3(cam["eye"]), 1.0));
                const glm::dvec3 aim(model * glm::dvec4(jsonVec3(cam["target"]), 1.0));
                const glm::dvec3 up(model * glm::dvec4(jsonVec3(cam["up"]), 0.0));
                const nlohmann::json& l = (*frame)["light"];
                const bool point = l["type"] == "point";
                const glm::dvec3 lw = point ? glm::dvec3(model * glm::dvec4(jsonVec3(l["position"]), 1.0))
                                            : glm::dvec3(model * glm::dvec4(jsonVec3(l["direction"]), 0.0));
                std::string call;
                if (follows) {
                    // glintHeadToWorld from the engine's skeleton: the head joint now, times F.
                    const glm::dmat4 headToWorld = nodeWorldAt(character, *head, t) * front;
                    call = "glintHighlightOnHead(" + matrixText(headToWorld, hlsl) + ", p, n, " + vecText(eye, 0, false, hlsl) +
                           ", " + vecText(lw, point ? 1.0 : 0.0, true, hlsl) + ")";
                } else {
                    call = "glintHighlight(p, n, " + vecText(eye, 0, false, hlsl) + ", " + vecText(lw, point ? 1.0 : 0.0, true, hlsl) + ")";
                }
                std::string error, fragment;
                if (hlsl) {
                    fragment = engines_test::hlslToGlsl(shader + fragmentMain(true, call), work, "frame_" + std::to_string(f));
                    ASSERT_FALSE(fragment.empty());
                } else {
                    fragment = "#version 410 core\n" + shader + fragmentMain(false, call);
                }
                const std::string version = hlsl ? "#version 450 core" : "#version 410 core";
                const GLuint program = engines_test::linkGlProgram(version + "\n" + engines_test::kMeshVertex, fragment, error);
                ASSERT_NE(program, 0u) << target << ": " << error;
                engines_test::MeshGpu gpu(mesh, kHeadWidth, kHeadHeight);
                gpu.loadMasks(pkg / "glint_masks.png");
                const glm::mat4 viewProj = engines_test::glintViewProjection(
                    eye, aim, up, cam["fov_y_deg"].get<double>(), static_cast<double>(kHeadWidth) / kHeadHeight, boundingBox(mesh));
                const std::vector<float> rgb = gpu.draw(program, viewProj, (*frame)["data"].get<std::vector<float>>(), hlsl);
                glDeleteProgram(program);
                writePng(headFrameFile(work, "gpu", f), rgb, kHeadWidth, kHeadHeight);
                const StoredImage want = readStoredImage(headFrameFile(reference, "glint", f));
                std::vector<float> wantRgb;
                for (int y = 0; y < want.height; ++y)
                    for (int x = 0; x < want.width; ++x)
                        for (int c = 0; c < 3; ++c) wantRgb.push_back(want.at(x, y, c));
                results.push_back(engines_test::compareHighlight(rgb.data(), wantRgb.data(), kHeadWidth, kHeadHeight, 3));
                engines_test::printComparison(target + (variant == 0 ? " (head bone)" : variant == 1 ? " (world frame)" : " (head, front +X)") +
                                                  " frame " + std::to_string(f),
                                              results.back());
            }
            if (follows) {
                for (std::size_t i = 0; i < results.size(); ++i) {
                    EXPECT_GT(results[i].regionPixels, 100) << target << " frame " << kHeadFrames[i];
                    EXPECT_TRUE(headShotMatches(results[i])) << target << " frame " << kHeadFrames[i] << ": IoU " << results[i].iou
                                                             << ", centroid " << results[i].centroidError;
                    EXPECT_LE(results[i].interiorError, 2.0) << target << " frame " << kHeadFrames[i];
                }
            } else {
                EXPECT_FALSE(headShotMatches(results.back())) << target << " without the head, frame 12: IoU " << results.back().iou;
            }
        }
    }
}
