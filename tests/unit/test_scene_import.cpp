// importScene: glTF 2.0 / GLB scenes written by the tests themselves (JSON with an
// embedded base64 buffer, and the same as a binary GLB container), compared with the
// transforms worked out by hand.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/mat4x4.hpp>
#include <nlohmann/json.hpp>

#include "glint/error.hpp"
#include "glint/io/scene_import.hpp"
#include "glint/math/angles.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
using glint::ImportedScene;
using glint::importScene;
using glint::InputError;
using glint::kPi;
using glint::SceneImportOptions;
using glint::SceneSample;
using nlohmann::json;

constexpr double kTol = 1e-5;

// ---- writing glTF files ------------------------------------------------------------------

std::string base64(const std::vector<std::uint8_t>& bytes) {
    static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    std::size_t i = 0;
    for (; i + 2 < bytes.size(); i += 3) {
        const unsigned v = (unsigned(bytes[i]) << 16) | (unsigned(bytes[i + 1]) << 8) | unsigned(bytes[i + 2]);
        out += kAlphabet[(v >> 18) & 63u];
        out += kAlphabet[(v >> 12) & 63u];
        out += kAlphabet[(v >> 6) & 63u];
        out += kAlphabet[v & 63u];
    }
    if (i + 1 == bytes.size()) {
        const unsigned v = unsigned(bytes[i]) << 16;
        out += kAlphabet[(v >> 18) & 63u];
        out += kAlphabet[(v >> 12) & 63u];
        out += "==";
    } else if (i + 2 == bytes.size()) {
        const unsigned v = (unsigned(bytes[i]) << 16) | (unsigned(bytes[i + 1]) << 8);
        out += kAlphabet[(v >> 18) & 63u];
        out += kAlphabet[(v >> 12) & 63u];
        out += kAlphabet[(v >> 6) & 63u];
        out += '=';
    }
    return out;
}

// A glTF buffer under construction: float data, one buffer view and accessor per array.
struct BufferBuilder {
    std::vector<std::uint8_t> bytes;
    json views = json::array();
    json accessors = json::array();

    // Adds `values` (count * components floats) and returns the accessor index.
    int add(const std::vector<float>& values, int components, bool withMinMax = false) {
        const std::size_t offset = bytes.size();
        bytes.resize(offset + values.size() * sizeof(float));
        std::memcpy(bytes.data() + offset, values.data(), values.size() * sizeof(float));
        views.push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", values.size() * sizeof(float)}});
        static const char* kTypes[] = {"", "SCALAR", "VEC2", "VEC3", "VEC4"};
        json accessor = {{"bufferView", views.size() - 1},
                         {"componentType", 5126},
                         {"count", values.size() / static_cast<std::size_t>(components)},
                         {"type", kTypes[components]}};
        if (withMinMax) {
            accessor["min"] = {*std::min_element(values.begin(), values.end())};
            accessor["max"] = {*std::max_element(values.begin(), values.end())};
        }
        accessors.push_back(accessor);
        return static_cast<int>(accessors.size() - 1);
    }
};

// Quaternion (x, y, z, w) for a rotation by `angle` radians about `axis` (unit).
std::array<float, 4> quat(double angle, const glm::dvec3& axis) {
    const double s = std::sin(angle / 2.0);
    return {static_cast<float>(axis.x * s), static_cast<float>(axis.y * s), static_cast<float>(axis.z * s),
            static_cast<float>(std::cos(angle / 2.0))};
}

std::vector<float> flatten(const std::vector<std::array<float, 4>>& qs) {
    std::vector<float> out;
    for (const auto& q : qs) out.insert(out.end(), q.begin(), q.end());
    return out;
}

double deg(double d) { return d * kPi / 180.0; }

// The test shot. All animation times are shifted by `timeShift` seconds.
//   CamStatic  camera at (4,1,0) turned +90 deg about Y: looks along -X.
//   CamRig     (0,1,0), scale 2, parent of
//   CamMoving  camera translated (0,0,5) -> (2,0,5) -> (2,0,3) at t = 0, 1, 2 ("CamAction").
//   CamFront   camera at (0,1.6,6), looking down -Z at the head.
//   Sun        directional light turned -45 deg about X: travels along (0,-1,-1)/sqrt 2.
//   Lamp       point light at (1,3,2).   Spot: spot light at (-1,2,0).
//   Body       (0,0,1), parent of
//   Head       (0,1.6,0), rotation about Y 0 -> 90 -> 180 deg at t = 0, 1, 2 ("HeadAction");
//              the later animation "Alt" turns it 0 -> -90 deg over t = 0..2 instead.
// The buffer is embedded as a data: URI, or (glb) left for the GLB's BIN chunk.
json shotJson(BufferBuilder& buf, double timeShift, bool glb) {
    const auto t = [&](std::vector<double> ts) {
        std::vector<float> out;
        for (double v : ts) out.push_back(static_cast<float>(v + timeShift));
        return out;
    };
    const int times3 = buf.add(t({0.0, 1.0, 2.0}), 1, true);
    const int times2 = buf.add(t({0.0, 2.0}), 1, true);
    const int camPath = buf.add({0, 0, 5, 2, 0, 5, 2, 0, 3}, 3);
    const glm::dvec3 y(0, 1, 0);
    const int headRot = buf.add(flatten({quat(0, y), quat(deg(90), y), quat(deg(180), y)}), 4);
    const int altRot = buf.add(flatten({quat(0, y), quat(deg(-90), y)}), 4);

    const auto q = [](double angle, const glm::dvec3& axis) {
        const auto a = quat(angle, axis);
        return json::array({a[0], a[1], a[2], a[3]});
    };
    const json perspective = {{"yfov", 0.8}, {"znear", 0.1}, {"zfar", 100.0}, {"aspectRatio", 1.5}};

    json g;
    g["asset"] = {{"version", "2.0"}, {"generator", "glint tests"}};
    g["extensionsUsed"] = {"KHR_lights_punctual"};
    g["extensions"]["KHR_lights_punctual"]["lights"] = {
        {{"type", "directional"}, {"name", "SunData"}},
        {{"type", "point"}, {"name", "LampData"}},
        {{"type", "spot"}, {"name", "SpotData"}, {"spot", {{"outerConeAngle", 0.5}}}},
    };
    g["cameras"] = {
        {{"type", "perspective"}, {"name", "CameraDataA"}, {"perspective", perspective}},
        {{"type", "perspective"}, {"name", "CameraDataB"}, {"perspective", perspective}},
        {{"type", "perspective"}, {"name", "CameraDataC"}, {"perspective", perspective}},
    };
    g["nodes"] = {
        /*0*/ {{"name", "CamStatic"}, {"camera", 0}, {"translation", {4, 1, 0}}, {"rotation", q(deg(90), y)}},
        /*1*/ {{"name", "CamRig"}, {"translation", {0, 1, 0}}, {"scale", {2, 2, 2}}, {"children", {2}}},
        /*2*/ {{"name", "CamMoving"}, {"camera", 1}},
        /*3*/ {{"name", "CamFront"}, {"camera", 2}, {"translation", {0, 1.6, 6}}},
        /*4*/ {{"name", "Sun"}, {"rotation", q(deg(-45), {1, 0, 0})},
               {"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}},
        /*5*/ {{"name", "Lamp"}, {"translation", {1, 3, 2}}, {"extensions", {{"KHR_lights_punctual", {{"light", 1}}}}}},
        /*6*/ {{"name", "Spot"}, {"translation", {-1, 2, 0}}, {"extensions", {{"KHR_lights_punctual", {{"light", 2}}}}}},
        /*7*/ {{"name", "Body"}, {"translation", {0, 0, 1}}, {"children", {8}}},
        /*8*/ {{"name", "Head"}, {"translation", {0, 1.6, 0}}},
    };
    g["scene"] = 0;
    g["scenes"] = {{{"name", "Shot"}, {"nodes", {0, 1, 3, 4, 5, 6, 7}}}};
    g["animations"] = {
        {{"name", "CamAction"},
         {"samplers", {{{"input", times3}, {"output", camPath}, {"interpolation", "LINEAR"}}}},
         {"channels", {{{"sampler", 0}, {"target", {{"node", 2}, {"path", "translation"}}}}}}},
        {{"name", "HeadAction"},
         {"samplers", {{{"input", times3}, {"output", headRot}, {"interpolation", "LINEAR"}}}},
         {"channels", {{{"sampler", 0}, {"target", {{"node", 8}, {"path", "rotation"}}}}}}},
        {{"name", "Alt"},
         {"samplers", {{{"input", times2}, {"output", altRot}, {"interpolation", "LINEAR"}}}},
         {"channels", {{{"sampler", 0}, {"target", {{"node", 8}, {"path", "rotation"}}}}}}},
    };
    g["bufferViews"] = buf.views;
    g["accessors"] = buf.accessors;
    json buffer = {{"byteLength", buf.bytes.size()}};
    if (!glb) buffer["uri"] = "data:application/octet-stream;base64," + base64(buf.bytes);
    g["buffers"] = {buffer};
    return g;
}

void writeText(const fs::path& p, const std::string& text) {
    std::ofstream out(p, std::ios::binary);
    out << text;
}

void writeBytes(const fs::path& p, const std::vector<std::uint8_t>& bytes) {
    std::ofstream out(p, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

void putU32(std::vector<std::uint8_t>& out, std::uint32_t v) {
    for (int i = 0; i < 4; ++i) out.push_back(static_cast<std::uint8_t>((v >> (8 * i)) & 0xFFu));
}

// The binary container: 12-byte header, a JSON chunk (space-padded), a BIN chunk (zero-padded).
std::vector<std::uint8_t> glbBytes(const std::string& jsonText, std::vector<std::uint8_t> bin) {
    std::string text = jsonText;
    while (text.size() % 4 != 0) text += ' ';
    while (bin.size() % 4 != 0) bin.push_back(0);
    std::vector<std::uint8_t> out;
    putU32(out, 0x46546C67u);  // "glTF"
    putU32(out, 2u);
    putU32(out, static_cast<std::uint32_t>(12 + 8 + text.size() + 8 + bin.size()));
    putU32(out, static_cast<std::uint32_t>(text.size()));
    putU32(out, 0x4E4F534Au);  // "JSON"
    out.insert(out.end(), text.begin(), text.end());
    putU32(out, static_cast<std::uint32_t>(bin.size()));
    putU32(out, 0x004E4942u);  // "BIN\0"
    out.insert(out.end(), bin.begin(), bin.end());
    return out;
}

fs::path writeShotGltf(const fs::path& dir, double timeShift = 0.0, const std::string& name = "shot.gltf") {
    BufferBuilder buf;
    const json g = shotJson(buf, timeShift, false);
    const fs::path p = dir / name;
    writeText(p, g.dump(2));
    return p;
}

fs::path writeShotGlb(const fs::path& dir) {
    BufferBuilder buf;
    const json g = shotJson(buf, 0.0, true);
    const fs::path p = dir / "shot.glb";
    writeBytes(p, glbBytes(g.dump(), buf.bytes));
    return p;
}

// ---- the analytic shot ---------------------------------------------------------------------

glm::dvec3 camMovingLocal(double t) {
    if (t <= 0.0) return {0, 0, 5};
    if (t <= 1.0) return {2 * t, 0, 5};
    if (t <= 2.0) return {2, 0, 5 - 2 * (t - 1)};
    return {2, 0, 3};
}

double headAngle(double t) { return deg(90.0 * std::clamp(t, 0.0, 2.0)); }

glm::dmat4 headMatrix(double angle) {
    return glm::rotate(glm::translate(glm::dmat4(1.0), glm::dvec3(0, 1.6, 1)), angle, glm::dvec3(0, 1, 0));
}

void expectNear(const glm::dvec3& a, const glm::dvec3& b, const std::string& what) {
    EXPECT_NEAR(a.x, b.x, kTol) << what;
    EXPECT_NEAR(a.y, b.y, kTol) << what;
    EXPECT_NEAR(a.z, b.z, kTol) << what;
}

void expectNear(const glm::dmat4& a, const glm::dmat4& b, const std::string& what) {
    for (glm::length_t c = 0; c < 4; ++c)
        for (glm::length_t r = 0; r < 4; ++r) EXPECT_NEAR(a[c][r], b[c][r], kTol) << what << " [" << c << "][" << r << "]";
}

SceneImportOptions frames(int first, int last, double fps = 24.0) {
    SceneImportOptions o;
    o.firstFrame = first;
    o.lastFrame = last;
    o.fps = fps;
    return o;
}

const SceneSample& at(const ImportedScene& s, int frame) {
    for (const auto& x : s.samples)
        if (x.frame == frame) return x;
    throw std::runtime_error("no sample for frame " + std::to_string(frame));
}

// Runs `fn`, expects InputError naming `file`, returns the first message.
template <class Fn>
std::string inputErrorOf(const fs::path& file, Fn fn) {
    try {
        fn();
    } catch (const InputError& e) {
        EXPECT_FALSE(e.diagnostics().empty());
        if (e.diagnostics().empty()) return {};
        EXPECT_EQ(e.diagnostics()[0].file, file.string());
        return e.diagnostics()[0].message;
    } catch (const std::exception& e) {
        ADD_FAILURE() << "expected InputError, got: " << e.what();
        return {};
    }
    ADD_FAILURE() << "expected InputError for " << file;
    return {};
}

// Checks the moving camera, the point lamp and the head against the analytic shot at
// t = (f - 1) / 24 + shift, for frames 1..61 (t = 0..2.5: keys, between keys, past the end).
void checkMovingShot(const ImportedScene& s, double shift = 0.0) {
    ASSERT_EQ(s.samples.size(), 61u);
    for (int f : {1, 4, 7, 13, 19, 25, 31, 37, 43, 49, 55, 61}) {
        const SceneSample& x = at(s, f);
        const double t = (f - 1) / 24.0;
        const std::string what = "frame " + std::to_string(f) + " t=" + std::to_string(t + shift);
        const glm::dvec3 eye = glm::dvec3(0, 1, 0) + 2.0 * camMovingLocal(t);
        expectNear(x.eye, eye, what + " eye");
        expectNear(x.target, eye + glm::dvec3(0, 0, -1), what + " target");
        expectNear(x.up, {0, 1, 0}, what + " up");
        ASSERT_TRUE(x.light.has_value()) << what;
        EXPECT_EQ(x.light->kind, glint::Light::Kind::Point) << what;
        expectNear(x.light->position, {1, 3, 2}, what + " lamp");
        expectNear(x.model, headMatrix(headAngle(t)), what + " head");
    }
}

class SceneImport : public ::testing::Test {
protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir = glint::test::scratchDir(std::string("scene_import_") + info->name());
    }
    fs::path dir;
};

// ---- tests ---------------------------------------------------------------------------------

TEST_F(SceneImport, DefaultsPickTheFirstCameraAndLightAndAnIdentityModel) {
    const fs::path file = writeShotGltf(dir);
    const ImportedScene s = importScene(file, frames(1, 3));
    EXPECT_EQ(s.cameraName, "CamStatic");  // Assimp names cameras and lights after their nodes
    EXPECT_EQ(s.lightName, "Sun");
    EXPECT_EQ(s.nodeName, "");
    ASSERT_EQ(s.samples.size(), 3u);
    for (int f = 1; f <= 3; ++f) {
        const SceneSample& x = at(s, f);
        EXPECT_EQ(x.frame, f);
        // glTF cameras look down -Z of their node; turned +90 deg about Y that is -X.
        expectNear(x.eye, {4, 1, 0}, "eye");
        expectNear(x.target, {3, 1, 0}, "target");
        expectNear(x.up, {0, 1, 0}, "up");
        ASSERT_TRUE(x.light.has_value());
        EXPECT_EQ(x.light->kind, glint::Light::Kind::Directional);
        expectNear(x.light->direction, glm::dvec3(0, -1, -1) / std::sqrt(2.0), "sun direction");
        expectNear(x.model, glm::dmat4(1.0), "model");
    }
}

TEST_F(SceneImport, AnimatedCameraLightAndHeadMatchTheAnalyticPath) {
    const fs::path file = writeShotGltf(dir);
    SceneImportOptions o = frames(1, 61);
    o.camera = "CamMoving";
    o.light = "Lamp";
    o.node = "Head";
    const ImportedScene s = importScene(file, o);
    EXPECT_EQ(s.cameraName, "CamMoving");
    EXPECT_EQ(s.lightName, "Lamp");
    EXPECT_EQ(s.nodeName, "Head");
    // The camera's and the head's channels come from two animations (as Blender writes
    // one per action); the later "Alt" animation of the head is not used.
    EXPECT_EQ(s.animations, (std::vector<std::string>{"CamAction", "HeadAction"}));
    EXPECT_NEAR(s.animationStart, 0.0, 1e-9);
    EXPECT_NEAR(s.animationEnd, 2.0, 1e-9);
    checkMovingShot(s);
}

TEST_F(SceneImport, FractionalTimesBetweenKeysInterpolate) {
    // 10 fps: frame 4 is t = 0.3, frame 18 is t = 1.7.
    const fs::path file = writeShotGltf(dir);
    SceneImportOptions o = frames(1, 18, 10.0);
    o.camera = "CamMoving";
    o.node = "Head";
    const ImportedScene s = importScene(file, o);
    expectNear(at(s, 4).eye, glm::dvec3(0, 1, 0) + 2.0 * glm::dvec3(0.6, 0, 5), "eye t=0.3");
    expectNear(at(s, 18).eye, glm::dvec3(0, 1, 0) + 2.0 * glm::dvec3(2, 0, 3.6), "eye t=1.7");
    expectNear(at(s, 4).model, headMatrix(deg(27)), "head t=0.3");
    expectNear(at(s, 18).model, headMatrix(deg(153)), "head t=1.7");
}

TEST_F(SceneImport, SpotLightIsUsedAsAPointLight) {
    const fs::path file = writeShotGltf(dir);
    SceneImportOptions o = frames(1, 1);
    o.light = "Spot";
    const ImportedScene s = importScene(file, o);
    ASSERT_TRUE(s.samples.at(0).light.has_value());
    EXPECT_EQ(s.samples[0].light->kind, glint::Light::Kind::Point);
    expectNear(s.samples[0].light->position, {-1, 2, 0}, "spot");
}

TEST_F(SceneImport, NamedAnimationOverridesThePerNodeChoice) {
    const fs::path file = writeShotGltf(dir);
    SceneImportOptions o = frames(1, 25);
    o.node = "Head";
    o.animation = "Alt";
    const ImportedScene s = importScene(file, o);
    EXPECT_EQ(s.animations, (std::vector<std::string>{"Alt"}));
    expectNear(at(s, 13).model, headMatrix(deg(-22.5)), "alt t=0.5");
    expectNear(at(s, 25).model, headMatrix(deg(-45)), "alt t=1");
    // The camera is not in "Alt": it keeps its static transform.
    o.camera = "CamMoving";
    const ImportedScene s2 = importScene(file, o);
    expectNear(at(s2, 25).eye, glm::dvec3(0, 1, 0), "CamMoving without its animation");

    o.animation = "Nope";
    const std::string msg = inputErrorOf(file, [&] { importScene(file, o); });
    EXPECT_NE(msg.find("\"Nope\""), std::string::npos) << msg;
    EXPECT_NE(msg.find("\"HeadAction\""), std::string::npos) << msg;
}

TEST_F(SceneImport, FirstFrameMapsToTheStartOfTheAnimation) {
    // Blender writes key times as frame / fps, so a shot starting at frame 1 has its first
    // key at 1/24 s; that key is where firstFrame lands unless startTime says otherwise.
    const double shift = 1.0 / 24.0;
    const fs::path file = writeShotGltf(dir, shift);
    SceneImportOptions o = frames(1, 61);
    o.camera = "CamMoving";
    o.light = "Lamp";
    o.node = "Head";
    const ImportedScene s = importScene(file, o);
    EXPECT_NEAR(s.animationStart, shift, 1e-7);
    EXPECT_NEAR(s.startTime, shift, 1e-7);
    checkMovingShot(s, shift);

    o.startTime = shift + 0.5;  // frame 1 at t = 0.5 of the keys
    o.lastFrame = 1;
    const ImportedScene late = importScene(file, o);
    expectNear(late.samples.at(0).model, headMatrix(deg(45)), "startTime");
}

TEST_F(SceneImport, GlbContainerGivesTheSameSamples) {
    const fs::path file = writeShotGlb(dir);
    SceneImportOptions o = frames(1, 61);
    o.camera = "CamMoving";
    o.light = "Lamp";
    o.node = "Head";
    checkMovingShot(importScene(file, o));
}

TEST_F(SceneImport, HeadTurnedLeftSeesTheFrontCameraOnItsRight) {
    // The head turns +90 deg about Y (its front, +Z, now faces world +X) while CamFront
    // stays in front of where it faced: in the head's local frame the camera is at its
    // right-hand side, -X (DESIGN.md section 1: +X is the character's left).
    const fs::path file = writeShotGltf(dir);
    SceneImportOptions o = frames(1, 25);
    o.camera = "CamFront";
    o.node = "Head";
    const ImportedScene s = importScene(file, o);
    const SceneSample& start = at(s, 1);
    const SceneSample& turned = at(s, 25);
    const glm::dmat4 toLocal0 = glm::inverse(start.model);
    const glm::dmat4 toLocal = glm::inverse(turned.model);
    expectNear(glm::dvec3(toLocal0 * glm::dvec4(start.eye, 1.0)), {0, 0, 5}, "eye at start");
    const glm::dvec3 localEye(toLocal * glm::dvec4(turned.eye, 1.0));
    const glm::dvec3 localTarget(toLocal * glm::dvec4(turned.target, 1.0));
    expectNear(localEye, {-5, 0, 0}, "eye in the head's frame");
    expectNear(localTarget - localEye, {1, 0, 0}, "view direction in the head's frame");
    EXPECT_NEAR(glint::anglesOf(localEye).theta, -kPi / 2.0, kTol);
    EXPECT_NEAR(glint::anglesOf(localEye).thetaY, 0.0, kTol);
}

TEST_F(SceneImport, UnknownNamesListTheNamesTheFileHas) {
    const fs::path file = writeShotGltf(dir);
    SceneImportOptions o = frames(1, 1);
    o.camera = "Cam";
    std::string msg = inputErrorOf(file, [&] { importScene(file, o); });
    for (const char* n : {"\"Cam\"", "\"CamStatic\"", "\"CamMoving\"", "\"CamFront\""})
        EXPECT_NE(msg.find(n), std::string::npos) << n << " in " << msg;

    o = frames(1, 1);
    o.light = "Moon";
    msg = inputErrorOf(file, [&] { importScene(file, o); });
    for (const char* n : {"\"Moon\"", "\"Sun\"", "\"Lamp\"", "\"Spot\""})
        EXPECT_NE(msg.find(n), std::string::npos) << n << " in " << msg;

    o = frames(1, 1);
    o.node = "Neck";
    msg = inputErrorOf(file, [&] { importScene(file, o); });
    for (const char* n : {"\"Neck\"", "\"Head\"", "\"Body\"", "\"CamRig\""})
        EXPECT_NE(msg.find(n), std::string::npos) << n << " in " << msg;
}

TEST_F(SceneImport, UnreadableFilesAreInputErrors) {
    const fs::path missing = dir / "missing.gltf";
    EXPECT_FALSE(inputErrorOf(missing, [&] { importScene(missing, frames(1, 1)); }).empty());

    // Deterministic garbage under both extensions.
    std::vector<std::uint8_t> noise(4096);
    std::uint32_t state = 12345u;
    for (auto& b : noise) {
        state = state * 1664525u + 1013904223u;
        b = static_cast<std::uint8_t>(state >> 24);
    }
    for (const char* name : {"garbage.gltf", "garbage.glb"}) {
        const fs::path p = dir / name;
        writeBytes(p, noise);
        // Refused by the content check before Assimp sees it (docs/scene-import.md).
        const std::string msg = inputErrorOf(p, [&] { importScene(p, frames(1, 1)); });
        EXPECT_NE(msg.find("the content is not"), std::string::npos) << msg;
    }

    const fs::path empty = dir / "empty.gltf";
    writeText(empty, "");
    inputErrorOf(empty, [&] { importScene(empty, frames(1, 1)); });

    const fs::path notGltf = dir / "shot.obj";
    writeText(notGltf, "v 0 0 0\n");
    inputErrorOf(notGltf, [&] { importScene(notGltf, frames(1, 1)); });
}

TEST_F(SceneImport, TruncatedFilesNeverCrash) {
    BufferBuilder buf;
    const std::string text = shotJson(buf, 0.0, false).dump();
    BufferBuilder glbBuf;
    const json glbJson = shotJson(glbBuf, 0.0, true);
    const std::vector<std::uint8_t> glb = glbBytes(glbJson.dump(), glbBuf.bytes);
    for (std::size_t cut : {std::size_t(1), std::size_t(10), std::size_t(100), text.size() / 3, text.size() / 2,
                            text.size() - 2}) {
        const fs::path p = dir / "cut.gltf";
        writeText(p, text.substr(0, cut));
        inputErrorOf(p, [&] { importScene(p, frames(1, 2)); });
    }
    for (std::size_t cut : {std::size_t(8), std::size_t(16), std::size_t(40), glb.size() / 2}) {
        const fs::path p = dir / "cut.glb";
        writeBytes(p, std::vector<std::uint8_t>(glb.begin(), glb.begin() + static_cast<std::ptrdiff_t>(cut)));
        inputErrorOf(p, [&] { importScene(p, frames(1, 2)); });
    }
}

TEST_F(SceneImport, SceneWithoutCameraIsAnInputError) {
    json g;
    g["asset"] = {{"version", "2.0"}};
    g["nodes"] = {{{"name", "Head"}, {"translation", {0, 1.6, 0}}}};
    g["scene"] = 0;
    g["scenes"] = {{{"nodes", {0}}}};
    const fs::path p = dir / "nocamera.gltf";
    writeText(p, g.dump());
    const std::string msg = inputErrorOf(p, [&] { importScene(p, frames(1, 1)); });
    EXPECT_NE(msg.find("no camera"), std::string::npos) << msg;

    // A camera but no lights: fine without a light name, an error with one.
    g["cameras"] = {{{"type", "perspective"}, {"perspective", {{"yfov", 0.8}, {"znear", 0.1}}}}};
    g["nodes"].push_back({{"name", "Cam"}, {"camera", 0}, {"translation", {0, 0, 3}}});
    g["scenes"][0]["nodes"] = {0, 1};
    writeText(p, g.dump());
    const ImportedScene s = importScene(p, frames(1, 1));
    EXPECT_EQ(s.cameraName, "Cam");
    EXPECT_FALSE(s.samples.at(0).light.has_value());
    expectNear(s.samples[0].eye, {0, 0, 3}, "eye counted once");  // not twice (Assimp's mPosition)
    SceneImportOptions o = frames(1, 1);
    o.light = "Sun";
    const std::string noLights = inputErrorOf(p, [&] { importScene(p, o); });
    EXPECT_NE(noLights.find("no lights"), std::string::npos) << noLights;
}

TEST_F(SceneImport, BadFrameOptionsAreInputErrors) {
    const fs::path file = writeShotGltf(dir);
    inputErrorOf(file, [&] { importScene(file, frames(10, 9)); });
    inputErrorOf(file, [&] { importScene(file, frames(1, 2, 0.0)); });
    inputErrorOf(file, [&] { importScene(file, frames(1, 2, std::nan(""))); });
}

}  // namespace

// The CLI end to end: `glint bake --scene` samples the shot at the baked frames, and
// `glint import-scene` writes a preset that bakes to the same bytes without the shot.
TEST_F(SceneImport, CliBakeWithSceneEqualsImportedPreset) {
    const fs::path shot = writeShotGltf(dir);
    const std::string glint = GLINT_CLI_PATH;
    const std::string preset = (glint::test::resourceDir() / "angel_ring.json").string();
    const std::string pick = " --scene-camera CamMoving --scene-node Head";
    const auto run = [](const std::string& cmd) { return std::system((cmd + " >/dev/null 2>&1").c_str()); };
    ASSERT_EQ(run(glint + " bake " + preset + " --scene " + shot.string() + pick + " --frames 1-12x11 --size 16 -q --out " +
                  (dir / "direct" / "{face}.####.exr").string()), 0);
    ASSERT_EQ(run(glint + " import-scene " + preset + " --scene " + shot.string() +
                  " --camera CamMoving --node Head --frames 1-12 --out " + (dir / "imported" / "shot.json").string()), 0);
    // The written preset names the sample's mesh outside its own folder: read with --asset-path.
    ASSERT_EQ(run(glint + " bake " + (dir / "imported" / "shot.json").string() + " --frames 1-12x11 --size 16 -q --out " +
                  (dir / "via_preset" / "{face}.####.exr").string() + " --asset-path " + glint::test::resourceDir().string()), 0);
    int compared = 0;
    for (const auto& e : fs::directory_iterator(dir / "direct")) {
        const fs::path other = dir / "via_preset" / e.path().filename();
        ASSERT_TRUE(fs::exists(other)) << other;
        std::ifstream a(e.path(), std::ios::binary), b(other, std::ios::binary);
        const std::string ta{std::istreambuf_iterator<char>(a), {}}, tb{std::istreambuf_iterator<char>(b), {}};
        EXPECT_EQ(ta, tb) << e.path().filename();
        ++compared;
    }
    EXPECT_EQ(compared, 12);   // frames 1 and 12, six faces each
    // The head turns between the two frames, so the highlight lands elsewhere.
    std::ifstream f1(dir / "direct" / "pz.0001.exr", std::ios::binary), f12(dir / "direct" / "pz.0012.exr", std::ios::binary);
    EXPECT_NE(std::string(std::istreambuf_iterator<char>(f1), {}), std::string(std::istreambuf_iterator<char>(f12), {}));
    EXPECT_EQ(run(glint + " bake " + preset + " --scene " + shot.string() + " --scene-node Nope --size 8 -q --out " +
                  (dir / "bad" / "{face}.png").string()) >> 8, 2);
    EXPECT_FALSE(fs::exists(dir / "bad"));
}
