#pragma once
// What the character tests share (tests/characters/, label engines): the tests' Blender
// character (make_character.py, exported once by the fixture blender_character), running
// glint on it, and the head-following shot every engine package draws on it
// (docs/characters.md, "In an engine"): Glint's own picture of it and the comparison.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "../engines/engine_test_support.hpp"
#include "../unit/character_fixture.hpp"

namespace glint::character_test {

namespace fs = std::filesystem;

inline int run(const std::string& command, std::string* output = nullptr) {
    const std::string cmd = command + " 2>&1";
    FILE* pipe = popen(cmd.c_str(), "r");
    if (pipe == nullptr) return -1;
    std::string out;
    char buf[4096];
    std::size_t n = 0;
    while ((n = fread(buf, 1, sizeof buf, pipe)) > 0) out.append(buf, n);
    const int status = pclose(pipe);
    if (output) *output = out;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

inline fs::path dir() { return fs::path(GLINT_SCRATCH_DIR) / "blender_character"; }
inline fs::path glb() { return dir() / "kit.glb"; }
inline fs::path fbx() { return dir() / "kit.fbx"; }

// make_character.py: the head's yaw at Blender frame f (linear keys 0 at 1, 60 at 12, 0 at 24).
inline double headYaw(int f) { return f <= 12 ? 60.0 * (f - 1) / 11.0 : 60.0 * (24 - f) / 12.0; }

// Blender exports the character into dir(), afresh. CTest runs this once, as the test
// BlenderCharacterKit.BlenderExportsTheCharacter (the fixture blender_character,
// tests/CMakeLists.txt), before any BlenderCharacter test, and never beside one: each test
// is a process of its own, and one that wiped and rewrote the shared kit under another
// that was reading it (the suite's set-up used to) made that one fail at random under -j.
inline void makeKit() {
    fs::remove_all(dir());
    fs::create_directories(dir());
    std::string out;
    const int code = run("blender -b --factory-startup --python-exit-code 1 --python " +
                             std::string(GLINT_CHARACTER_SOURCE_DIR) + "/make_character.py -- " + glb().string() + " " +
                             fbx().string(),
                         &out);
    ASSERT_EQ(code, 0) << out;
    for (const fs::path& f : {glb(), fbx()}) {
        ASSERT_TRUE(fs::exists(f)) << f << "\n" << out;
        ASSERT_GT(fs::file_size(f), 0u) << f;
    }
}

class BlenderCharacter : public testing::Test {
protected:
    // Run by hand with a filter that leaves out BlenderCharacterKit, the program makes the
    // kit itself; under CTest the fixture has made it and the tests only read it (each
    // writes its own files beside it, under names no other test uses).
    static void SetUpTestSuite() {
        if (!fs::exists(glb()) || !fs::exists(fbx())) makeKit();
    }
};

inline std::string runGlint(const std::string& args, int* code = nullptr) {
    std::string out;
    const int c = run(std::string(GLINT_CLI_PATH) + " " + args, &out);
    if (code) *code = c;
    return out;
}

// A preset for the character in `file` with a small spot at the front of the guide sphere
// that follows the view by alpha (and beta) = `alpha`, frames 1-24 at 24 fps.
inline fs::path preset(const std::string& name, const std::string& file, double alpha, const std::string& scene = {}) {
    test::Json p = test::Json::parse(test::testCharacterPreset(file, alpha, scene));
    p["nodes"][0]["params"]["shape"] =
        test::Json::array({{{"points", test::Json::array({{0.46, 0.58}, {0.54, 0.58}, {0.54, 0.68}, {0.46, 0.68}})}}});
    const fs::path out = dir() / name;
    std::ofstream(out) << p.dump(1);
    return out;
}

// ---- The head shot: what every engine package draws on the character -----------------
// Two layers on the hair: a spot right of the front that follows nothing (it rides the
// head: the head frame's test) and the ring, following the view by 0.5 (the view angle
// measured in the head frame). Frames 1, 6, 9 and 12: the head's yaw 0, 27, 44 and 60
// degrees. The camera and the light of the preset (a directional light); the package's
// frames carry them, model-local, with the head's transform (glint_params.json).
inline constexpr int kHeadFrames[] = {1, 6, 9, 12};
inline constexpr int kHeadWidth = 256;
inline constexpr int kHeadHeight = 192;
inline constexpr double kHeadFov = 16.0;

// The head shot's preset in `folder` (next to a copy of kit.glb, which it names):
// `withHead` false writes the same shot without scene.head, whose package follows no
// bone (its model frame is the world), the package every engine test shows failing.
// `front` ("-Z", "+X", ...) sets scene.front (a front rotation F other than the identity;
// the file then has another name).
inline fs::path headShotPreset(const fs::path& folder, bool withHead, const std::string& front = {}) {
    fs::create_directories(folder);
    fs::copy_file(glb(), folder / "kit.glb", fs::copy_options::overwrite_existing);
    // The camera a little above the face, so that the whole hair cap is in the picture.
    const std::string camera = R"("camera": {"eye": [0, 1.68, 1.3], "target": [0, 1.68, 0]})";
    test::Json p = test::Json::parse(test::testCharacterPreset(
        "kit.glb", 0.5, withHead ? "{\"head\": \"Head\", " + camera + "}" : "{\"hair\": \"Hair\", " + camera + "}"));
    test::Json ring = test::Json::array();   // a band as wide as the pictures' rasterization allows for an IoU
    for (int k = 0; k <= 16; ++k) ring.push_back({0.25 + 0.5 * k / 16.0, 0.56});
    for (int k = 16; k >= 0; --k) ring.push_back({0.25 + 0.5 * k / 16.0, 0.72});
    p["nodes"][0]["params"]["shape"] = test::Json::array({{{"points", ring}}});
    test::Json spot = p["nodes"][0];
    spot["id"] = "spot";
    spot["params"]["shape"] =
        test::Json::array({{{"points", test::Json::array({{0.53, 0.42}, {0.66, 0.42}, {0.66, 0.56}, {0.53, 0.56}})}}});
    for (const char* k : {"alpha_view", "alpha_light", "beta_view", "beta_light"}) spot["params"][k] = 0.0;
    spot["params"]["color"] = {0.9, 0.5, 0.3};
    p["nodes"].push_back(spot);
    p["nodes"][1]["inputs"]["layers"] = test::Json::array({"ring", "spot"});
    if (!front.empty()) p["scene"]["front"] = front;
    const fs::path out = folder / ((withHead ? "head_shot" : "no_head_shot") + (front.empty() ? std::string() : "_front" + front) + ".json");
    std::ofstream(out) << p.dump(1);
    return out;
}

inline std::string headFrameList() {
    std::string s;
    for (const int f : kHeadFrames) s += (s.empty() ? "" : ",") + std::to_string(f);
    return s;
}

// glint render of the head shot as the clients draw it: the highlight term alone (every
// other sub-mesh black), one sample, no outline, a black background, 8-bit sRGB PNGs
// folder / "glint.NNNN.png". The masks Glint samples as tall as the package's (glint
// export's default --mask-size 256): --cube-size 128.
inline void renderHeadShot(const fs::path& presetFile, const fs::path& folder) {
    char size[32];
    std::snprintf(size, sizeof size, "%dx%d", kHeadWidth, kHeadHeight);
    int code = 0;
    const std::string out = runGlint("render '" + presetFile.string() + "' --frames " + headFrameList() + " --size " + size +
                                         " --fov " + std::to_string(kHeadFov) +
                                         " --view highlight --lookup direct --cube-size 128 --samples 1 --no-outline --background 0,0,0 -q --out '" +
                                         (folder / "glint.####.png").string() + "'",
                                     &code);
    ASSERT_EQ(code, 0) << out;
}

// glint export of the head shot for `target` into folder / "package": frames 1-12.
inline fs::path exportHeadShot(const fs::path& presetFile, const std::string& target, const fs::path& folder) {
    const fs::path out = folder / "package";
    int code = 0;
    const std::string log = runGlint("export '" + presetFile.string() + "' --target " + target + " --out '" + out.string() +
                                         "' --frames 1-12 --fov " + std::to_string(kHeadFov) + " --force -q",
                                     &code);
    EXPECT_EQ(code, 0) << log;
    return out;
}

inline fs::path headFrameFile(const fs::path& folder, const std::string& stem, int frame) {
    char name[64];
    std::snprintf(name, sizeof name, "%s.%04d.png", stem.c_str(), frame);
    return folder / name;
}

// The issue's measure of an engine's picture of the head shot against Glint's: the hair
// highlight's IoU >= 0.95 and centroid within 1% of the width, at every frame.
inline bool headShotMatches(const engines_test::Comparison& c) { return c.iou >= 0.95 && c.centroidError <= 0.01; }

// Compares folder / "STEM.NNNN.png" with folder / "glint.NNNN.png" at every head frame,
// printing each; returns the comparisons in kHeadFrames order.
inline std::vector<engines_test::Comparison> compareHeadShot(const fs::path& folder, const std::string& stem,
                                                             const std::string& what) {
    std::vector<engines_test::Comparison> out;
    for (const int f : kHeadFrames) {
        const fs::path got = headFrameFile(folder, stem, f), want = headFrameFile(folder, "glint", f);
        EXPECT_TRUE(fs::exists(got)) << got;
        EXPECT_TRUE(fs::exists(want)) << want;
        if (!fs::exists(got) || !fs::exists(want)) {
            out.emplace_back();
            continue;
        }
        out.push_back(engines_test::compareHighlightFiles(got, want));
        engines_test::printComparison(what + " frame " + std::to_string(f) + " (yaw " +
                                          std::to_string(static_cast<int>(std::lround(headYaw(f)))) + ")",
                                      out.back());
    }
    return out;
}

}  // namespace glint::character_test
