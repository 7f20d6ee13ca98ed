// A frame of a --scene shot maps to the same time whatever range is baked
// (docs/scene-import.md, "Frames and time"): chunks of a --scene bake equal the whole
// bake byte for byte, every frame's offsets are those of the shot's own key at that
// frame, and a preset whose fps does not match the shot's keys gets a warning.
//
// The shot is written by the test the way Blender 3.4 exports one: a glTF with an
// external .bin buffer, one key per frame at time frame / 24 s for frames 1..24 (so the
// first key is at 1/24 s), a camera orbiting the head, a point light moving, and the
// head turning 20 degrees a frame (past 180, so the Euler angles unwrap).

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/mat4x4.hpp>
#include <nlohmann/json.hpp>

#include "glint/graph/bake_job.hpp"
#include "glint/graph/evaluate.hpp"
#include "glint/graph/preset.hpp"
#include "glint/graph/scene.hpp"
#include "glint/math/angles.hpp"
#include "test_support.hpp"

namespace glint {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr int kShotFrames = 24;
constexpr double kShotFps = 24.0;

double radians(double degrees) { return degrees * kPi / 180.0; }

// The analytic shot at Blender frame f.
double cameraYaw(int f) { return radians(15.0 * (f - 1)); }
glm::dvec3 cameraPosition(int f) {
    const double a = cameraYaw(f);
    return {4.0 * std::sin(a), 2.1, 4.0 * std::cos(a)};
}
glm::dvec3 lightPosition(int f) { return {2.0 * std::cos(0.25 * f), 3.0, 2.0 * std::sin(0.25 * f)}; }
double headYaw(int f) { return radians(20.0 * (f - 1)); }
glm::dmat4 headMatrix(int f) {
    return glm::rotate(glm::translate(glm::dmat4(1.0), glm::dvec3(0.0, 1.6, 0.0)), headYaw(f), glm::dvec3(0, 1, 0));
}

// Writes shot.gltf + shot.bin into `dir` with keys at f / fps for
// f = 1..24; returns the .gltf path.
fs::path writeShot(const fs::path& dir, double fps = kShotFps) {
    std::vector<float> data;
    json views = json::array(), accessors = json::array();
    const auto add = [&](const std::vector<float>& values, const char* type, std::size_t count, bool minMax) {
        json view = {{"buffer", 0}, {"byteOffset", data.size() * sizeof(float)}, {"byteLength", values.size() * sizeof(float)}};
        data.insert(data.end(), values.begin(), values.end());
        views.push_back(view);
        json acc = {{"bufferView", views.size() - 1}, {"componentType", 5126}, {"count", count}, {"type", type}};
        if (minMax) {
            acc["min"] = {values.front()};
            acc["max"] = {values.back()};
        }
        accessors.push_back(acc);
        return static_cast<int>(accessors.size() - 1);
    };
    std::vector<float> times, camT, camR, lightT, headR;
    for (int f = 1; f <= kShotFrames; ++f) {
        times.push_back(static_cast<float>(f / fps));
        for (double v : {cameraPosition(f).x, cameraPosition(f).y, cameraPosition(f).z}) camT.push_back(static_cast<float>(v));
        for (double v : {0.0, std::sin(cameraYaw(f) / 2), 0.0, std::cos(cameraYaw(f) / 2)}) camR.push_back(static_cast<float>(v));
        for (double v : {lightPosition(f).x, lightPosition(f).y, lightPosition(f).z}) lightT.push_back(static_cast<float>(v));
        for (double v : {0.0, std::sin(headYaw(f) / 2), 0.0, std::cos(headYaw(f) / 2)}) headR.push_back(static_cast<float>(v));
    }
    const std::size_t n = kShotFrames;
    const int tIn = add(times, "SCALAR", n, true);
    const int channels[] = {add(camT, "VEC3", n, false), add(camR, "VEC4", n, false), add(lightT, "VEC3", n, false),
                            add(headR, "VEC4", n, false)};
    const std::pair<int, const char*> targets[] = {{0, "translation"}, {0, "rotation"}, {1, "translation"}, {2, "rotation"}};
    json samplers = json::array(), animChannels = json::array();
    for (int i = 0; i < 4; ++i) {
        samplers.push_back({{"input", tIn}, {"output", channels[i]}, {"interpolation", "LINEAR"}});
        animChannels.push_back({{"sampler", i}, {"target", {{"node", targets[i].first}, {"path", targets[i].second}}}});
    }
    json g;
    g["asset"] = {{"version", "2.0"}, {"generator", "glint tests (Blender 3.4 style)"}};
    g["extensionsUsed"] = {"KHR_lights_punctual"};
    g["extensions"]["KHR_lights_punctual"]["lights"] = {{{"type", "point"}, {"name", "LampData"}}};
    g["cameras"] = {{{"type", "perspective"}, {"perspective", {{"yfov", 0.6}, {"znear", 0.1}}}}};
    g["nodes"] = {{{"name", "Camera"}, {"camera", 0}},
                  {{"name", "Lamp"}, {"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}},
                  {{"name", "Head"}, {"translation", {0, 1.6, 0}}}};
    g["scene"] = 0;
    g["scenes"] = {{{"nodes", {0, 1, 2}}}};
    g["animations"] = {{{"name", "Shot"}, {"samplers", samplers}, {"channels", animChannels}}};
    g["bufferViews"] = views;
    g["accessors"] = accessors;
    g["buffers"] = {{{"uri", "shot.bin"}, {"byteLength", data.size() * sizeof(float)}}};
    std::ofstream(dir / "shot.bin", std::ios::binary)
        .write(reinterpret_cast<const char*>(data.data()), static_cast<std::streamsize>(data.size() * sizeof(float)));
    std::ofstream(dir / "shot.gltf") << g.dump(1);
    return dir / "shot.gltf";
}

// A one-layer preset following view and light, guide sphere at the head's origin.
Document shotPreset(double fps) {
    const json p = {
        {"format", "glint-preset"}, {"version", 2}, {"name", "timing"}, {"fps", fps}, {"frame_range", {1, kShotFrames}},
        {"nodes",
         {{{"id", "spot"}, {"type", "highlight"},
           {"params", {{"alpha_view", 1}, {"alpha_light", 0.5}, {"beta_view", 1}, {"beta_light", 0.5},
                       {"dv_min", -0.3}, {"dv_max", 0.3}, {"color", {1, 0.9, 0.8}},
                       {"shape", {{{"points", {{0.40, 0.55}, {0.60, 0.55}, {0.60, 0.70}, {0.40, 0.70}}}}}}}}},
          {{"id", "sphere"}, {"type", "guide_sphere"}, {"params", {{"center", {0, 0, 0}}}},
           {"inputs", {{"layers", {"spot"}}}}}}}};
    return presetFromJson(p.dump(), "timing.json");
}

std::string bytesOf(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

BakeJob shotJob(const fs::path& shot, const fs::path& out, std::vector<int> frames) {
    BakeJob j;
    j.size = 12;
    j.layout = CubeLayout::ExrCube;
    j.depth = SampleDepth::Float;   // every bit of the bake shows
    j.out = (out / "ring.####.exr").string();
    j.frames = std::move(frames);
    j.threads = 2;
    j.scene = shot.string();
    j.sceneNode = "Head";
    return j;
}

std::vector<int> range(int a, int b) {
    std::vector<int> f;
    for (int i = a; i <= b; ++i) f.push_back(i);
    return f;
}

// du is periodic (turns): the difference on the circle.
double turnDistance(double a, double b) { return std::abs(a - b - std::round(a - b)); }

class SceneTiming : public ::testing::Test {
protected:
    void SetUp() override {
        dir = test::scratchDir(std::string("scene_timing_") +
                               ::testing::UnitTest::GetInstance()->current_test_info()->name());
        shot = writeShot(dir);
    }
    fs::path dir, shot;
    EvalContext ctx;
};

TEST_F(SceneTiming, ChunksEqualTheWholeBakeByteForByte) {
    const Document doc = shotPreset(kShotFps);
    const PreparedBakeJob whole = prepareBakeJob(doc, ctx, shotJob(shot, dir / "whole", range(1, 24)));
    EXPECT_TRUE(whole.warnings.empty()) << whole.warnings.front().format();
    ASSERT_EQ(runBakeJob(doc, ctx, whole).baked, 24u);
    for (const auto& [a, b] : {std::pair{1, 8}, std::pair{9, 16}, std::pair{17, 24}}) {
        const PreparedBakeJob chunk = prepareBakeJob(doc, ctx, shotJob(shot, dir / "chunks", range(a, b)));
        EXPECT_EQ(runBakeJob(doc, ctx, chunk).baked, static_cast<std::size_t>(b - a + 1));
    }
    std::string previous;
    for (int f = 1; f <= 24; ++f) {
        const std::string name = "ring." + std::string(f < 10 ? "000" : "00") + std::to_string(f) + ".exr";
        const std::string w = bytesOf(dir / "whole" / name);
        ASSERT_FALSE(w.empty()) << name;
        EXPECT_EQ(w, bytesOf(dir / "chunks" / name)) << name << " of a chunk differs from the whole bake";
        EXPECT_NE(w, previous) << name << ": the shot moves, so every frame differs from the one before";
        previous = w;
    }
}

TEST_F(SceneTiming, OffsetsAreThoseOfTheShotsKeyAtEachFrame) {
    const Document doc = shotPreset(kShotFps);
    // The whole shot and a late chunk alone: frame f is Blender frame f in both (the
    // shot's first key, 1/24 s, is the preset's first frame).
    for (const std::vector<int>& frames : {range(1, 24), range(17, 24)}) {
        const PreparedBakeJob p = prepareBakeJob(doc, ctx, shotJob(shot, dir / "unused", frames));
        ASSERT_TRUE(p.sceneDocument.has_value());
        for (const int f : frames) {
            EvalContext c = ctx;
            c.frame = f;
            const Evaluated ev = evaluate(*p.sceneDocument, c);
            const glm::dmat4 toLocal = glm::inverse(headMatrix(f));
            const glm::dvec3 eye(toLocal * glm::dvec4(cameraPosition(f), 1.0));
            const glm::dvec3 lamp(toLocal * glm::dvec4(lightPosition(f), 1.0));
            const std::string what = "frame " + std::to_string(f) + " of " + std::to_string(frames.front()) + "-" +
                                     std::to_string(frames.back());
            ASSERT_EQ(ev.scene.light.kind, Light::Kind::Point) << what;
            for (int k = 0; k < 3; ++k) {
                EXPECT_NEAR(ev.scene.eye[k], eye[k], 1e-5) << what;
                EXPECT_NEAR(ev.scene.light.position[k], lamp[k], 1e-5) << what;
            }
            ASSERT_EQ(ev.sphere.layers.size(), 1u);
            const MotionParams& m = ev.sphere.layers[0].motion;
            const Offset got = computeOffset(m, ev.scene.eye, ev.scene.light, ev.sphere.origin);
            const Offset want = computeOffset(m, eye, Light::point(lamp), glm::dvec3(0.0));
            EXPECT_LT(turnDistance(got.du, want.du), 1e-6) << what;
            EXPECT_NEAR(got.dv, want.dv, 1e-6) << what;
        }
    }
}

TEST_F(SceneTiming, FrameOffsetUsesTheFilesOwnNumbering) {
    const Document doc = shotPreset(kShotFps);
    // Keys at f / 24 s: with offset 0 frame f is the file's frame f (here the same as the
    // default); with offset 100 the file's frame 1 is frame 101.
    for (const double offset : {0.0, 100.0}) {
        BakeJob j = shotJob(shot, dir / "unused", {static_cast<int>(offset) + 5});
        j.sceneFrameOffset = offset;
        const PreparedBakeJob p = prepareBakeJob(doc, ctx, j);
        EvalContext c = ctx;
        c.frame = static_cast<int>(offset) + 5;
        const Evaluated ev = evaluate(*p.sceneDocument, c);
        const glm::dvec3 eye(glm::inverse(headMatrix(5)) * glm::dvec4(cameraPosition(5), 1.0));
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(ev.scene.eye[k], eye[k], 1e-5) << "offset " << offset;
        EXPECT_TRUE(p.warnings.empty()) << "offset " << offset;
    }
    // With offset 100 the shot's keyed frames are 101-124: frame 5 is before them.
    BakeJob early = shotJob(shot, dir / "unused", {5});
    early.sceneFrameOffset = 100.0;
    const PreparedBakeJob before = prepareBakeJob(doc, ctx, early);
    ASSERT_EQ(before.warnings.size(), 1u);
    EXPECT_NE(before.warnings[0].message.find("outside the shot's keyed frames 101-124"), std::string::npos)
        << before.warnings[0].message;
    BakeJob bad = shotJob(shot, dir / "bad", {1});
    bad.sceneFrameOffset = std::nan("");
    try {
        (void)prepareBakeJob(doc, ctx, bad);
        ADD_FAILURE() << "a NaN offset was accepted";
    } catch (const InputError& e) {
        EXPECT_EQ(e.diagnostics().front().where, "--scene-frame-offset");
    }
    EXPECT_FALSE(fs::exists(dir / "bad"));
}

TEST_F(SceneTiming, PresetFpsThatMissesTheShotsKeysIsWarnedAbout) {
    // A 24 fps shot read by a 30 fps preset: the keys fall between frames.
    const PreparedBakeJob p = prepareBakeJob(shotPreset(30.0), ctx, shotJob(shot, dir / "unused", range(1, 24)));
    ASSERT_FALSE(p.warnings.empty());
    const std::string msg = p.warnings.front().format();
    EXPECT_NE(msg.find("between frames at 30 fps"), std::string::npos) << msg;
    EXPECT_NE(msg.find("which is 24 fps"), std::string::npos) << msg;
    EXPECT_NE(msg.find(shot.string()), std::string::npos) << msg;
    // A 24 fps preset baking beyond the shot's 24 frames: told that the scene holds still.
    const PreparedBakeJob late = prepareBakeJob(shotPreset(24.0), ctx, shotJob(shot, dir / "unused", range(20, 30)));
    ASSERT_EQ(late.warnings.size(), 1u);
    EXPECT_NE(late.warnings[0].message.find("outside the shot's keyed frames 1-24"), std::string::npos)
        << late.warnings[0].message;
}

// The CLI: a glint bake --scene chunk equals the whole bake, glint import-scene of a late
// range samples the same times, and the fps warning reaches stderr.
TEST_F(SceneTiming, CliChunksImportSceneAndFpsWarning) {
    const std::string glint = GLINT_CLI_PATH;
    const fs::path preset = dir / "timing.json";
    savePreset(shotPreset(kShotFps), preset);
    const std::string common = " --size 8 --layout exr-cube --depth float -q --scene " + shot.string() + " --scene-node Head";
    ASSERT_EQ(test::runCommand(glint + " bake " + preset.string() + common + " --frames 1-24 --out " +
                               (dir / "whole" / "r.####.exr").string()).code, 0);
    ASSERT_EQ(test::runCommand(glint + " bake " + preset.string() + common + " --frames 9-16 --out " +
                               (dir / "chunk" / "r.####.exr").string()).code, 0);
    for (int f = 9; f <= 16; ++f) {
        const std::string name = "r.00" + std::string(f < 10 ? "0" : "") + std::to_string(f) + ".exr";
        const std::string chunk = bytesOf(dir / "chunk" / name);
        ASSERT_FALSE(chunk.empty()) << name;
        EXPECT_EQ(bytesOf(dir / "whole" / name), chunk) << name;
    }

    const test::CliRun imported = test::runCommand(glint + " import-scene " + preset.string() + " --scene " +
                                                   shot.string() + " --node Head --frames 5-8 --out " +
                                                   (dir / "imported.json").string());
    ASSERT_EQ(imported.code, 0) << imported.output;
    const Document doc = loadPreset(dir / "imported.json");
    EvalContext c = ctx;
    c.frame = 5;
    const glm::dvec3 eye(glm::inverse(headMatrix(5)) * glm::dvec4(cameraPosition(5), 1.0));
    const Evaluated ev = evaluate(doc, c);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(ev.scene.eye[k], eye[k], 1e-5) << "import-scene --frames 5-8, frame 5";

    Document fast = shotPreset(30.0);
    savePreset(fast, dir / "fast.json");
    const test::CliRun warned = test::runCommand(glint + " bake " + (dir / "fast.json").string() + common +
                                                 " --frames 3 --out " + (dir / "fast" / "r.####.exr").string());
    EXPECT_EQ(warned.code, 0) << warned.output;
    EXPECT_NE(warned.output.find("glint: warning: " + shot.string()), std::string::npos) << warned.output;
}

// glint import-scene writes 21 curves of one key per frame: a range longer than a preset
// may hold is refused before the shot is sampled, exit 2, nothing written. `--frames
// 1-100000` (the frame range's limit) used 1.28 GB and 7.7 s, then refused a 152 MB
// preset: the bound is now what fits in the file limit (maxImportedSceneFrames).
TEST_F(SceneTiming, ImportSceneRefusesMoreFramesThanAPresetHolds) {
    const std::string glint = GLINT_CLI_PATH;
    const fs::path preset = dir / "timing.json";
    savePreset(shotPreset(kShotFps), preset);
    const int most = maxImportedSceneFrames(loadPreset(preset));
    EXPECT_GT(most, 15000);
    EXPECT_LT(most, limits::kMaxFrameRangeLength);
    const fs::path out = dir / "long.json";
    const auto start = std::chrono::steady_clock::now();
    const test::CliRun r = test::runCommand(glint + " import-scene " + preset.string() + " --scene " + shot.string() +
                                            " --frames 1-100000 --out " + out.string());
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("--frames: frames 1-100000 (100000) are more than a preset can hold as scene tracks: at most " +
                            std::to_string(most) + " frames"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("64 MiB"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(out));
    std::cout << "import-scene refused 100000 frames in " << seconds << " s\n";   // it sampled none
    const test::CliRun ok = test::runCommand(glint + " import-scene " + preset.string() + " --scene " + shot.string() +
                                             " --frames 1-30 --out " + out.string());
    EXPECT_EQ(ok.code, 0) << ok.output;
}

// The bound holds for the longest keys the writer prints: frames of ten digits and values
// of seventeen significant digits with an exponent, for every curve the import writes.
TEST_F(SceneTiming, MaxImportedSceneFramesBoundsThePresetsSize) {
    Document doc = shotPreset(kShotFps);
    const int most = maxImportedSceneFrames(doc);
    const std::size_t before = presetToJson(doc).size();
    ImportedScene imported;
    constexpr int kFrames = 40;
    for (int i = 0; i < kFrames; ++i) {
        SceneSample s;
        s.frame = -999'999'000 + i;
        const double v = -1.2345678901234567e-300 * (1.0 + 1e-15 * i);
        s.eye = {v, 3.0 + v, v};
        s.target = {v, v, -v};
        s.up = {v, 1.0, v};
        s.light = Light::point({v, -v, 7.0 + v});
        s.model = glm::dmat4(1.0);
        s.model[3] = glm::dvec4(-1.2345678901234567e+300, 2.2345678901234567e+299, v, 1.0);
        imported.samples.push_back(s);
    }
    applyImportedScene(doc, imported);
    const double perFrame = static_cast<double>(presetToJson(doc).size() - before) / kFrames;
    // What the bound allows per frame: the room it assumes, spread over its frames.
    const double allowed = static_cast<double>(limits::kMaxPresetFileBytes - before) / most;
    EXPECT_LE(perFrame, allowed) << "a frame of keys takes " << perFrame << " bytes, the bound allows " << allowed;
}

}  // namespace
}  // namespace glint
