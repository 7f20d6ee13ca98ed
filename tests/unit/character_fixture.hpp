#pragma once
// The tests' own character, written as glTF 2.0 by the tests themselves (no downloaded
// asset): "Kit", a body, a head and a hair cap on an armature whose head turns.
//
//   Root (0,0,0) -> Hips (0,1,0) -> Spine (0,0.2,0) -> Neck (0,0.25,0) -> Head (0,0.1,0)
//   Head -> HairBack (0,0.06,-0.08), HairL1..L3, HairR1..R3 (small offsets; the hair's
//   8 influences)
//   Body   a box 0.36 x 0.5 x 0.22 from y 0.95 to 1.45, weighted to Hips and Spine
//   Face   a sphere of radius 0.1 about (0,1.65,0), weighted to Head, with the morph
//          targets "smile" (the lower front moves up and forward) and "blink"
//   Hair   a cap of radius 0.115 about (0,1.67,0) (latitudes above -25 degrees), every
//          vertex weighted to all 8 hair joints (Head most)
//   Camera (0,1.62,1.3) looking down -Z, yfov 0.5 rad, aspect 4:3, znear 0.05, zfar 20
//   Sun    a directional light travelling along (0,-0.5,-0.866)
//   "Turn" keys at k/24 s, k = 0..23: Head yaw = turn * sin(pi k / 23) about +Y; HairBack
//          sways; the "smile" weight goes 0 -> 1 -> 0.
//
// Materials: "Skin" (Face), "HairMat" (Hair), "Cloth" (Body; optionally with the base
// colour texture body.png). Sub-mesh names are the mesh names: Body, Face, Hair.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <nlohmann/json.hpp>

namespace glint::test {

using Json = nlohmann::json;

// ---- writing glTF --------------------------------------------------------------------------

// A glTF buffer under construction: one buffer view and accessor per array.
struct GltfBuffer {
    std::vector<std::uint8_t> bytes;
    Json views = Json::array();
    Json accessors = Json::array();

    // A buffer view of `size` bytes (4-byte aligned): its index.
    std::size_t view(const void* data, std::size_t size) {
        while (bytes.size() % 4 != 0) bytes.push_back(0);
        const std::size_t offset = bytes.size();
        bytes.resize(offset + size);
        if (size > 0) std::memcpy(bytes.data() + offset, data, size);
        views.push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", size}});
        return views.size() - 1;
    }
    int add(const void* data, std::size_t size, int componentType, std::size_t count, const char* type,
            const Json& extra = Json::object()) {
        view(data, size);
        Json a = {{"bufferView", views.size() - 1}, {"componentType", componentType}, {"count", count}, {"type", type}};
        for (const auto& [k, v] : extra.items()) a[k] = v;
        accessors.push_back(a);
        return static_cast<int>(accessors.size() - 1);
    }
    int floats(const std::vector<float>& v, int components, const char* type, bool minMax = false) {
        Json extra = Json::object();
        if (minMax) {
            std::vector<float> lo(static_cast<std::size_t>(components), 1e30f), hi(static_cast<std::size_t>(components), -1e30f);
            for (std::size_t i = 0; i < v.size(); ++i) {
                const std::size_t c = i % static_cast<std::size_t>(components);
                lo[c] = std::min(lo[c], v[i]);
                hi[c] = std::max(hi[c], v[i]);
            }
            extra = {{"min", lo}, {"max", hi}};
        }
        return add(v.data(), v.size() * sizeof(float), 5126, v.size() / static_cast<std::size_t>(components), type, extra);
    }
    int vec3s(const std::vector<glm::vec3>& v, bool minMax = false) {
        std::vector<float> f;
        for (const glm::vec3& x : v) f.insert(f.end(), {x.x, x.y, x.z});
        return floats(f, 3, "VEC3", minMax);
    }
    int u16(const std::vector<std::uint16_t>& v, int components, const char* type) {
        return add(v.data(), v.size() * sizeof(std::uint16_t), 5123, v.size() / static_cast<std::size_t>(components), type);
    }
    int u32(const std::vector<std::uint32_t>& v) { return add(v.data(), v.size() * sizeof(std::uint32_t), 5125, v.size(), "SCALAR"); }
};

// The GLB container of `gltf` (its "buffers" set to the BIN chunk) and `bin`.
inline std::vector<std::uint8_t> glbBytes(Json gltf, std::vector<std::uint8_t> bin) {
    while (bin.size() % 4 != 0) bin.push_back(0);
    gltf["buffers"] = Json::array({Json{{"byteLength", bin.size()}}});
    std::string text = gltf.dump();
    while (text.size() % 4 != 0) text.push_back(' ');
    std::vector<std::uint8_t> out;
    const auto u32 = [&](std::uint32_t v) {
        for (int k = 0; k < 4; ++k) out.push_back(static_cast<std::uint8_t>(v >> (8 * k)));
    };
    out.insert(out.end(), {'g', 'l', 'T', 'F'});
    u32(2);
    u32(static_cast<std::uint32_t>(12 + 8 + text.size() + 8 + bin.size()));
    u32(static_cast<std::uint32_t>(text.size()));
    out.insert(out.end(), {'J', 'S', 'O', 'N'});
    out.insert(out.end(), text.begin(), text.end());
    u32(static_cast<std::uint32_t>(bin.size()));
    out.insert(out.end(), {'B', 'I', 'N', '\0'});
    out.insert(out.end(), bin.begin(), bin.end());
    return out;
}

inline void writeBytes(const std::filesystem::path& file, const std::vector<std::uint8_t>& bytes) {
    std::ofstream out(file, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

// The JSON and BIN chunk of a GLB file.
inline std::pair<Json, std::vector<std::uint8_t>> readGlb(const std::filesystem::path& file) {
    std::ifstream in(file, std::ios::binary);
    std::vector<std::uint8_t> d{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    const auto u32 = [&](std::size_t at) {
        return static_cast<std::uint32_t>(d[at]) | static_cast<std::uint32_t>(d[at + 1]) << 8 |
               static_cast<std::uint32_t>(d[at + 2]) << 16 | static_cast<std::uint32_t>(d[at + 3]) << 24;
    };
    const std::uint32_t jsonLength = u32(12);
    Json j = Json::parse(std::string(d.begin() + 20, d.begin() + 20 + jsonLength));
    std::vector<std::uint8_t> bin;
    const std::size_t binAt = 20 + jsonLength;
    if (binAt + 8 <= d.size()) {
        const std::uint32_t n = u32(binAt);
        bin.assign(d.begin() + static_cast<std::ptrdiff_t>(binAt + 8), d.begin() + static_cast<std::ptrdiff_t>(binAt + 8 + n));
    }
    return {j, bin};
}

// A copy of a GLB as a VRM: the humanoid extension with the head bone added (version 1:
// VRMC_vrm, version 0: VRM), the node named `head` as its head.
inline void writeVrmCopy(const std::filesystem::path& glb, const std::filesystem::path& vrm, int version,
                         const std::string& head = "Head") {
    auto [j, bin] = readGlb(glb);
    std::size_t headIndex = 0;
    for (std::size_t i = 0; i < j["nodes"].size(); ++i)
        if (j["nodes"][i].value("name", std::string()) == head) headIndex = i;
    if (version == 1) {
        j["extensionsUsed"].push_back("VRMC_vrm");
        j["extensions"]["VRMC_vrm"] = {{"specVersion", "1.0"},
                                       {"meta", {{"name", "Kit"}, {"authors", {"glint tests"}}, {"licenseUrl", "https://vrm.dev/licenses/1.0/"}}},
                                       {"humanoid", {{"humanBones", {{"head", {{"node", headIndex}}}}}}}};
    } else {
        j["extensionsUsed"].push_back("VRM");
        j["extensions"]["VRM"] = {{"specVersion", "0.0"},
                                  {"meta", {{"title", "Kit"}, {"author", "glint tests"}}},
                                  {"humanoid", {{"humanBones", Json::array({{{"bone", "hips"}, {"node", 1}},
                                                                            {{"bone", "head"}, {"node", headIndex}}})}}}};
    }
    writeBytes(vrm, glbBytes(j, bin));
}

// ---- the test character --------------------------------------------------------------------

struct TestCharacterOptions {
    double turnDegrees = 60.0;   // the head's largest yaw
    bool morphs = true;
    bool camera = true;
    bool light = true;
    bool texture = false;        // Body's material gets body.png (written beside the file)
    std::string embeddedTexture;   // not empty: Body's material gets these bytes, stored in a
                                   // bufferView of the GLB (mimeType embeddedMime)
    std::string embeddedMime = "image/png";
    int sphereRings = 10;        // the face's and the hair's resolution
    int sphereSegments = 16;
    bool faceMinusZ = false;     // the whole character turned to face -Z (a VRM 0.x character)
};

inline constexpr int kTestKeys = 24;           // keys at k / 24 s, k = 0..23
inline constexpr double kTestFps = 24.0;

inline double testHeadYawDegrees(const TestCharacterOptions& o, double seconds) {
    const double k = std::clamp(seconds * kTestFps, 0.0, double(kTestKeys - 1));
    return o.turnDegrees * std::sin(3.14159265358979323846 * k / double(kTestKeys - 1));
}

struct TestMesh {
    std::vector<glm::vec3> positions, normals;
    std::vector<glm::vec2> uvs;
    std::vector<std::uint32_t> indices;
    std::vector<std::uint16_t> joints0, joints1;
    std::vector<float> weights0, weights1;
};

// A UV sphere (or the cap of it above latitude `minLat`, degrees) about `centre`.
inline TestMesh testSphere(const glm::vec3& centre, float radius, int rings, int segments, double minLat = -90.0) {
    TestMesh m;
    const double pi = 3.14159265358979323846;
    const double lat0 = minLat * pi / 180.0;
    for (int r = 0; r <= rings; ++r) {
        const double lat = lat0 + (pi / 2 - lat0) * r / rings;
        for (int s = 0; s <= segments; ++s) {
            const double lon = 2.0 * pi * s / segments;
            const glm::vec3 n(static_cast<float>(std::cos(lat) * std::sin(lon)), static_cast<float>(std::sin(lat)),
                              static_cast<float>(std::cos(lat) * std::cos(lon)));
            m.positions.push_back(centre + radius * n);
            m.normals.push_back(n);
            m.uvs.emplace_back(static_cast<float>(s) / static_cast<float>(segments), static_cast<float>(r) / static_cast<float>(rings));
        }
    }
    const auto at = [&](int r, int s) { return static_cast<std::uint32_t>(r * (segments + 1) + s); };
    for (int r = 0; r < rings; ++r)
        for (int s = 0; s < segments; ++s) {
            m.indices.insert(m.indices.end(), {at(r, s), at(r, s + 1), at(r + 1, s + 1)});
            m.indices.insert(m.indices.end(), {at(r, s), at(r + 1, s + 1), at(r + 1, s)});
        }
    return m;
}

// A box with its own vertices per face (flat normals).
inline TestMesh testBox(const glm::vec3& lo, const glm::vec3& hi) {
    TestMesh m;
    const glm::vec3 c[8] = {{lo.x, lo.y, lo.z}, {hi.x, lo.y, lo.z}, {hi.x, hi.y, lo.z}, {lo.x, hi.y, lo.z},
                            {lo.x, lo.y, hi.z}, {hi.x, lo.y, hi.z}, {hi.x, hi.y, hi.z}, {lo.x, hi.y, hi.z}};
    const int faces[6][4] = {{4, 5, 6, 7}, {1, 0, 3, 2}, {5, 1, 2, 6}, {0, 4, 7, 3}, {7, 6, 2, 3}, {0, 1, 5, 4}};
    const glm::vec3 normals[6] = {{0, 0, 1}, {0, 0, -1}, {1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}};
    for (int f = 0; f < 6; ++f) {
        const auto base = static_cast<std::uint32_t>(m.positions.size());
        for (int k = 0; k < 4; ++k) {
            m.positions.push_back(c[faces[f][k]]);
            m.normals.push_back(normals[f]);
            m.uvs.emplace_back(k == 1 || k == 2 ? 1.0f : 0.0f, k >= 2 ? 1.0f : 0.0f);
        }
        m.indices.insert(m.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
    }
    return m;
}

// Joint indices in the skin's "joints" list (node indices are 1 more).
namespace kit {
inline constexpr std::uint16_t kHips = 0, kSpine = 1, kNeck = 2, kHead = 3, kHairBack = 4;
inline constexpr std::uint16_t kHairL1 = 5, kHairR3 = 10;
inline constexpr int kJoints = 11;
}  // namespace kit

// The glTF JSON and buffer of the test character.
inline std::pair<Json, std::vector<std::uint8_t>> testCharacterGltf(const TestCharacterOptions& o) {
    GltfBuffer buf;
    // Joint rest transforms (translations only), parents: Hips<-Root, Spine<-Hips, ...
    const std::vector<std::string> jointNames = {"Hips",   "Spine",  "Neck",   "Head",   "HairBack", "HairL1",
                                                 "HairL2", "HairL3", "HairR1", "HairR2", "HairR3"};
    const std::vector<int> parent = {-1, 0, 1, 2, 3, 3, 3, 3, 3, 3, 3};
    const std::vector<glm::vec3> offset = {{0, 1.0f, 0},          {0, 0.2f, 0},          {0, 0.25f, 0},
                                           {0, 0.1f, 0},          {0, 0.06f, -0.08f},    {0.06f, 0.08f, 0.0f},
                                           {0.09f, 0.02f, -0.03f}, {0.07f, -0.05f, -0.05f}, {-0.06f, 0.08f, 0.0f},
                                           {-0.09f, 0.02f, -0.03f}, {-0.07f, -0.05f, -0.05f}};
    std::vector<glm::vec3> world(jointNames.size());
    for (std::size_t j = 0; j < jointNames.size(); ++j)
        world[j] = offset[j] + (parent[j] < 0 ? glm::vec3(0.0f) : world[static_cast<std::size_t>(parent[j])]);

    // Face and hair are built in a frame that faces +Z, then the whole character is turned
    // when it faces -Z (the root node's rotation would do, but a VRM 0.x file bakes it).
    const float flip = o.faceMinusZ ? -1.0f : 1.0f;
    const auto turn = [&](TestMesh& m) {
        for (glm::vec3& p : m.positions) p = glm::vec3(flip * p.x, p.y, flip * p.z);
        for (glm::vec3& n : m.normals) n = glm::vec3(flip * n.x, n.y, flip * n.z);
    };
    for (glm::vec3& w : world) w = glm::vec3(flip * w.x, w.y, flip * w.z);

    TestMesh body = testBox({-0.18f, 0.95f, -0.11f}, {0.18f, 1.45f, 0.11f});
    turn(body);
    for (const glm::vec3& p : body.positions) {
        const float s = std::clamp((p.y - 1.1f) / 0.2f, 0.0f, 1.0f);   // Hips below, Spine above
        if (s >= 0.5f) {   // the largest weight first, as exporters write it
            body.joints0.insert(body.joints0.end(), {kit::kSpine, kit::kHips, 0, 0});
            body.weights0.insert(body.weights0.end(), {s, 1.0f - s, 0.0f, 0.0f});
        } else {
            body.joints0.insert(body.joints0.end(), {kit::kHips, kit::kSpine, 0, 0});
            body.weights0.insert(body.weights0.end(), {1.0f - s, s, 0.0f, 0.0f});
        }
    }
    TestMesh face = testSphere({0.0f, 1.65f, 0.0f}, 0.1f, o.sphereRings, o.sphereSegments);
    turn(face);
    for (std::size_t v = 0; v < face.positions.size(); ++v) {
        face.joints0.insert(face.joints0.end(), {kit::kHead, 0, 0, 0});
        face.weights0.insert(face.weights0.end(), {1.0f, 0.0f, 0.0f, 0.0f});
    }
    TestMesh hair = testSphere({0.0f, 1.67f, 0.0f}, 0.115f, o.sphereRings, o.sphereSegments, -25.0);
    turn(hair);
    for (const glm::vec3& p : hair.positions) {
        // Head most; HairBack more at the back; the strands a little each: 8 influences.
        const float back = 0.03f + std::clamp(-flip * (p.z) / 0.115f, 0.0f, 1.0f) * 0.2f;
        const float strand = 0.02f;
        const float head = 1.0f - back - 6.0f * strand;
        hair.joints0.insert(hair.joints0.end(), {kit::kHead, kit::kHairBack, kit::kHairL1, static_cast<std::uint16_t>(kit::kHairL1 + 1)});
        hair.joints1.insert(hair.joints1.end(), {static_cast<std::uint16_t>(kit::kHairL1 + 2), static_cast<std::uint16_t>(kit::kHairL1 + 3),
                                                 static_cast<std::uint16_t>(kit::kHairL1 + 4), kit::kHairR3});
        hair.weights0.insert(hair.weights0.end(), {head, back, strand, strand});
        hair.weights1.insert(hair.weights1.end(), {strand, strand, strand, strand});
    }

    Json meshes = Json::array();
    const auto addMesh = [&](const std::string& name, TestMesh& m, int material, const Json& targets, const Json& weights,
                             const Json& targetNames) {
        Json attrs = {{"POSITION", buf.vec3s(m.positions, true)}, {"NORMAL", buf.vec3s(m.normals)}};
        std::vector<float> uv;
        for (const glm::vec2& t : m.uvs) uv.insert(uv.end(), {t.x, 1.0f - t.y});   // glTF's v runs down
        attrs["TEXCOORD_0"] = buf.floats(uv, 2, "VEC2");
        attrs["JOINTS_0"] = buf.u16(m.joints0, 4, "VEC4");
        attrs["WEIGHTS_0"] = buf.floats(m.weights0, 4, "VEC4");
        if (!m.joints1.empty()) {
            attrs["JOINTS_1"] = buf.u16(m.joints1, 4, "VEC4");
            attrs["WEIGHTS_1"] = buf.floats(m.weights1, 4, "VEC4");
        }
        Json prim = {{"attributes", attrs}, {"indices", buf.u32(m.indices)}, {"material", material}};
        Json mesh = {{"name", name}};
        if (!targets.empty()) {
            prim["targets"] = targets;
            mesh["weights"] = weights;
            mesh["extras"] = {{"targetNames", targetNames}};
        }
        mesh["primitives"] = Json::array({prim});
        meshes.push_back(mesh);
    };
    addMesh("Body", body, 2, Json::array(), Json(), Json());
    Json faceTargets = Json::array();
    if (o.morphs) {
        std::vector<glm::vec3> smile(face.positions.size(), glm::vec3(0.0f)), blink(face.positions.size(), glm::vec3(0.0f));
        for (std::size_t v = 0; v < face.positions.size(); ++v) {
            const glm::vec3 p = face.positions[v] - glm::vec3(0.0f, 1.65f, 0.0f);
            if (flip * p.z > 0.05f && p.y < -0.02f) smile[v] = glm::vec3(0.0f, 0.012f, flip * 0.008f);
            if (flip * p.z > 0.06f && p.y > 0.0f && p.y < 0.05f) blink[v] = glm::vec3(0.0f, -0.01f, 0.0f);
        }
        faceTargets.push_back({{"POSITION", buf.vec3s(smile, true)}});
        faceTargets.push_back({{"POSITION", buf.vec3s(blink, true)}});
    }
    addMesh("Face", face, 0, faceTargets, Json::array({0.0, 0.25}), Json::array({"smile", "blink"}));
    addMesh("Hair", hair, 1, Json::array(), Json(), Json());

    // Nodes: 0 Root, 1..11 the joints, 12 Body, 13 Face, 14 Hair (skinned meshes at the
    // scene root), 15 Camera, 16 Sun.
    Json nodes = Json::array();
    Json rootChildren = Json::array({1});
    nodes.push_back({{"name", "Root"}, {"children", rootChildren}});
    for (std::size_t j = 0; j < jointNames.size(); ++j) {
        const glm::vec3 t = world[j] - (parent[j] < 0 ? glm::vec3(0.0f) : world[static_cast<std::size_t>(parent[j])]);
        Json n = {{"name", jointNames[j]}, {"translation", {t.x, t.y, t.z}}};
        Json children = Json::array();
        for (std::size_t c = 0; c < jointNames.size(); ++c)
            if (parent[c] == static_cast<int>(j)) children.push_back(c + 1);
        if (!children.empty()) n["children"] = children;
        nodes.push_back(n);
    }
    for (int m = 0; m < 3; ++m) nodes.push_back({{"name", meshes[static_cast<std::size_t>(m)]["name"]}, {"mesh", m}, {"skin", 0}});
    Json sceneNodes = Json::array({0, 12, 13, 14});
    if (o.camera) {
        nodes.push_back({{"name", "Camera"}, {"camera", 0}, {"translation", {0.0, 1.62, double(flip) * 1.3}}});
        if (o.faceMinusZ) nodes.back()["rotation"] = {0.0, 1.0, 0.0, 0.0};
        sceneNodes.push_back(nodes.size() - 1);
    }
    if (o.light) {
        const double a = -30.0 * 3.14159265358979323846 / 180.0;
        nodes.push_back({{"name", "Sun"}, {"rotation", {std::sin(a / 2), 0.0, 0.0, std::cos(a / 2)}},
                         {"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}});
        sceneNodes.push_back(nodes.size() - 1);
    }

    // The skin: inverse bind matrices = the joints' rest world transforms inverted.
    std::vector<float> ibm;
    for (const glm::vec3& w : world) {
        const glm::mat4 inv = glm::translate(glm::mat4(1.0f), -w);
        const float* e = &inv[0][0];
        ibm.insert(ibm.end(), e, e + 16);
    }
    const int ibmAccessor = buf.floats(ibm, 16, "MAT4");
    Json joints = Json::array();
    for (std::size_t j = 0; j < jointNames.size(); ++j) joints.push_back(j + 1);

    // The animation.
    std::vector<float> times;
    for (int k = 0; k < kTestKeys; ++k) times.push_back(static_cast<float>(k / kTestFps));
    std::vector<float> headRot, backRot, smileWeights;
    for (int k = 0; k < kTestKeys; ++k) {
        const double yaw = testHeadYawDegrees(o, k / kTestFps) * 3.14159265358979323846 / 180.0;
        headRot.insert(headRot.end(), {0.0f, static_cast<float>(std::sin(yaw / 2)), 0.0f, static_cast<float>(std::cos(yaw / 2))});
        const double sway = 0.15 * std::sin(2.0 * 3.14159265358979323846 * k / double(kTestKeys - 1));
        backRot.insert(backRot.end(), {static_cast<float>(std::sin(sway / 2)), 0.0f, 0.0f, static_cast<float>(std::cos(sway / 2))});
        const float s = static_cast<float>(std::sin(3.14159265358979323846 * k / double(kTestKeys - 1)));
        smileWeights.insert(smileWeights.end(), {s, 0.25f});
    }
    const int timeAccessor = buf.floats(times, 1, "SCALAR", true);
    Json samplers = Json::array({{{"input", timeAccessor}, {"output", buf.floats(headRot, 4, "VEC4")}},
                                 {{"input", timeAccessor}, {"output", buf.floats(backRot, 4, "VEC4")}}});
    Json channels = Json::array({{{"sampler", 0}, {"target", {{"node", 1 + kit::kHead}, {"path", "rotation"}}}},
                                 {{"sampler", 1}, {"target", {{"node", 1 + kit::kHairBack}, {"path", "rotation"}}}}});
    if (o.morphs) {
        samplers.push_back({{"input", timeAccessor}, {"output", buf.floats(smileWeights, 1, "SCALAR")}});
        channels.push_back({{"sampler", 2}, {"target", {{"node", 13}, {"path", "weights"}}}});
    }

    Json g;
    g["asset"] = {{"version", "2.0"}, {"generator", "glint tests (tests/unit/character_fixture.hpp)"}};
    g["scene"] = 0;
    g["scenes"] = Json::array({{{"nodes", sceneNodes}}});
    g["nodes"] = nodes;
    g["meshes"] = meshes;
    Json cloth = {{"name", "Cloth"}, {"pbrMetallicRoughness", {{"baseColorFactor", {0.3, 0.35, 0.6, 1.0}}}}};
    if (o.texture || !o.embeddedTexture.empty()) {
        cloth["pbrMetallicRoughness"]["baseColorTexture"] = {{"index", 0}};
        if (o.embeddedTexture.empty()) {
            g["images"] = Json::array({{{"uri", "body.png"}}});
        } else {
            buf.view(o.embeddedTexture.data(), o.embeddedTexture.size());
            g["images"] = Json::array({{{"name", "body"}, {"bufferView", buf.views.size() - 1}, {"mimeType", o.embeddedMime}}});
        }
        g["textures"] = Json::array({{{"source", 0}}});
    }
    g["materials"] = Json::array({{{"name", "Skin"}, {"pbrMetallicRoughness", {{"baseColorFactor", {0.95, 0.8, 0.7, 1.0}}}}},
                                  {{"name", "HairMat"}, {"pbrMetallicRoughness", {{"baseColorFactor", {0.35, 0.2, 0.12, 1.0}}}}},
                                  cloth});
    g["skins"] = Json::array({{{"name", "Armature"}, {"joints", joints}, {"inverseBindMatrices", ibmAccessor}, {"skeleton", 1}}});
    g["animations"] = Json::array({{{"name", "Turn"}, {"samplers", samplers}, {"channels", channels}}});
    if (o.camera)
        g["cameras"] = Json::array({{{"type", "perspective"},
                                     {"perspective", {{"yfov", 0.5}, {"aspectRatio", 4.0 / 3.0}, {"znear", 0.05}, {"zfar", 20.0}}}}});
    if (o.light) {
        g["extensionsUsed"] = Json::array({"KHR_lights_punctual"});
        g["extensions"] = {{"KHR_lights_punctual", {{"lights", Json::array({{{"type", "directional"}, {"name", "Sun"}}})}}}};
    }
    g["accessors"] = buf.accessors;
    g["bufferViews"] = buf.views;
    return {g, buf.bytes};
}

// Writes the test character as DIR/NAME.glb and returns the path.
inline std::filesystem::path writeTestCharacter(const std::filesystem::path& dir, const std::string& name,
                                                const TestCharacterOptions& o = {}) {
    std::filesystem::create_directories(dir);
    auto [g, bin] = testCharacterGltf(o);
    const std::filesystem::path file = dir / (name + ".glb");
    writeBytes(file, glbBytes(g, bin));
    return file;
}

// A preset for the test character: one ring band (v 0.6 .. 0.68) that follows the view by
// `alphaView` (and beta_view alike), the light not at all, the guide sphere without a centre
// (O from the character), 24 fps over frames 1-24.
inline std::string testCharacterPreset(const std::string& mesh, double alphaView, const std::string& extraScene = {}) {
    Json ring = Json::array();
    for (int k = 0; k <= 16; ++k) ring.push_back({0.25 + 0.5 * k / 16.0, 0.6});
    for (int k = 16; k >= 0; --k) ring.push_back({0.25 + 0.5 * k / 16.0, 0.68});
    Json scene = {{"camera", {{"eye", {0.0, 1.62, 1.3}}, {"target", {0.0, 1.62, 0.0}}}},
                  {"light", {{"type", "directional"}, {"direction", {0.0, -0.5, -0.866}}}}};
    if (!extraScene.empty()) {
        const Json extra = Json::parse(extraScene);
        for (const auto& [k, v] : extra.items()) scene[k] = v;
    }
    Json p = {{"format", "glint-preset"},
              {"version", extraScene.empty() ? 2 : 4},
              {"name", "kit ring"},
              {"mesh", mesh},
              {"fps", 24},
              {"frame_range", {1, 24}},
              {"scene", scene},
              {"nodes",
               Json::array({{{"id", "ring"},
                             {"type", "highlight"},
                             {"params",
                              {{"shape", Json::array({{{"points", ring}}})},
                               {"alpha_view", alphaView},
                               {"alpha_light", 0},
                               {"beta_view", alphaView},
                               {"beta_light", 0},
                               {"dv_min", -0.25},
                               {"dv_max", 0.25},
                               {"color", {1.0, 0.95, 0.8}}}}},
                            {{"id", "sphere"}, {"type", "guide_sphere"}, {"inputs", {{"layers", Json::array({"ring"})}}}},
                            {{"id", "shade"}, {"type", "toon_shading"}, {"inputs", {{"environment", "sphere"}}}}})}};
    return p.dump(1);
}

}  // namespace glint::test
