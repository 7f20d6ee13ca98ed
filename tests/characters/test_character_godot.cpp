// The Godot package following the head bone (docs/engines/godot.md, "On a skinned
// character") on the tests' Blender character, in the real client: Godot 3.2.3 imports
// kit.glb with its own glTF importer (the editor, once, in a scratch project: one launch),
// and one more launch draws the head shot (character_kit.hpp) with both packages
// (tests/engines/godot/render_character.gd): the package's script on the imported Hair mesh,
// highlight only, the other sub-meshes black, the animation at each frame's time, the camera
// and the light at the package's shot (once more with the whole character turned and moved). The package with the head matches glint render at
// every head frame; the package exported without scene.head (its model frame the world)
// must fail at yaw 60.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>

#include "character_kit.hpp"

namespace fs = std::filesystem;
using namespace glint;
using namespace glint::character_test;

namespace {

// Godot under a virtual X server, no audio; its user data under `dir`.
std::string godot(const fs::path& dir) {
    const std::string xdg = (dir / "xdg").string();
    return "XDG_DATA_HOME='" + xdg + "/data' XDG_CONFIG_HOME='" + xdg + "/config' XDG_CACHE_HOME='" + xdg +
           "/cache' xvfb-run -a godot3 --audio-driver Dummy";
}

// The largest number printed after `key` on the lines of `log` that have it (-1: none).
double largestAfter(const std::string& log, const std::string& key, int* count) {
    double most = -1.0;
    *count = 0;
    std::istringstream lines(log);
    for (std::string line; std::getline(lines, line);) {
        const std::size_t at = line.find(key);
        if (at == std::string::npos) continue;
        most = std::max(most, std::atof(line.c_str() + at + key.size()));
        ++*count;
    }
    return most;
}

}  // namespace

TEST_F(BlenderCharacter, GodotPackageFollowsTheHead) {
    engines_test::requireTool("godot3");
    engines_test::requireTool("xvfb-run");
    const fs::path head = dir() / "godot_head", noHead = dir() / "godot_no_head", project = dir() / "godot_head_project";
    for (const fs::path& d : {head, noHead, project}) fs::remove_all(d);
    const fs::path headPreset = headShotPreset(head, true), noHeadPreset = headShotPreset(noHead, false);
    renderHeadShot(headPreset, head);   // what both packages are measured against
    const fs::path headPackage = exportHeadShot(headPreset, "godot", head);
    const fs::path noHeadPackage = exportHeadShot(noHeadPreset, "godot", noHead);

    // One project for both: the add-on (the same in both packages), each package's highlight
    // in a folder of its own, the character, the test's scripts.
    const fs::path highlight = fs::path("addons") / "glint" / "highlights" / "kit_ring";
    ASSERT_TRUE(fs::exists(headPackage / highlight / "glint_frames.tres")) << headPackage;
    ASSERT_NE(engines_test::readText(headPackage / highlight / "glint_frames.tres").find("\nhead = {"), std::string::npos);
    ASSERT_EQ(engines_test::readText(noHeadPackage / highlight / "glint_frames.tres").find("\nhead = "), std::string::npos);
    fs::create_directories(project / "addons");
    fs::copy(headPackage / "addons" / "glint", project / "addons" / "glint", fs::copy_options::recursive);
    fs::remove_all(project / highlight);
    fs::copy(headPackage / highlight, project / "head", fs::copy_options::recursive);
    fs::copy(noHeadPackage / highlight, project / "no_head", fs::copy_options::recursive);
    fs::copy_file(glb(), project / "kit.glb");
    for (const char* script : {"render_character.gd", "shot_viewport.gd"})
        fs::copy_file(fs::path(GLINT_ENGINE_SOURCE_DIR) / "godot" / script, project / script);
    engines_test::writeText(project / "project.godot", "config_version=4\n");
    // Godot's glTF importer resamples animations at its "animation/fps" (15 by default):
    // at the shot's 24 its samples are Glint's frames (docs/engines/godot.md).
    engines_test::writeText(project / "kit.glb.import", "[remap]\n\nimporter=\"scene\"\n\n[params]\n\nanimation/fps=24\n");

    // The editor imports the character. Godot 3.2's editor now and then crashes in a thread
    // as it quits (signal 11, "handle_crash" in its log; seen twice on this machine, both
    // while other tests ran beside it): then the import is tried again, at most twice
    // more, and the crash is reported on stderr. Any other failure, and a third crash,
    // fail the test.
    std::string log;
    int rc = 0;
    for (int attempt = 1; attempt <= 3; ++attempt) {
        rc = run(godot(project) + " --path '" + project.string() + "' --editor --quit", &log);
        if (rc == 0 || log.find("handle_crash: Program crashed") == std::string::npos) break;
        std::cerr << "Godot's editor crashed importing the character (attempt " << attempt << ", exit " << rc << ")\n";
    }
    ASSERT_EQ(rc, 0) << log;
    ASSERT_TRUE(fs::exists(project / ".import")) << "the editor imported nothing:\n" << log;

    // Three runs: the head package; the same with the whole character and the shot turned
    // and moved (only the engine's own skeleton, not the package's matrices, gives the same
    // picture there); the package without the head.
    const std::string runs = "res://head/|" + head.string() + "|godot;res://head/|" + head.string() + "|godot_moved|moved;res://no_head/|" +
                             head.string() + "|godot_no_head";
    rc = run("GLINT_CHARACTER_FRAMES=" + headFrameList() + " GLINT_CHARACTER_RUNS='" + runs + "' " + godot(project) + " --path '" +
                 project.string() + "' -s res://render_character.gd",
             &log);
    ASSERT_EQ(rc, 0) << log;
    EXPECT_EQ(log.find("SCRIPT ERROR"), std::string::npos) << log;
    EXPECT_EQ(log.find("SHADER ERROR"), std::string::npos) << log;
    EXPECT_EQ(log.find("glint: "), std::string::npos) << log;   // the package's own errors (push_error)
    // Godot's bone is the glTF joint: its rest is the joint's bind pose, and the engine's M at
    // each frame (the skeleton posed by the imported animation) is the package's model_matrix.
    int n = 0;
    EXPECT_LT(largestAfter(log, "render_character: bind ", &n), 1e-4) << log;
    EXPECT_EQ(n, 2) << log;
    EXPECT_LT(largestAfter(log, " model ", &n), 1e-4) << log;
    EXPECT_EQ(n, 2 * static_cast<int>(std::size(kHeadFrames))) << log;

    for (const char* stem : {"godot", "godot_moved"}) {
        const auto following = compareHeadShot(head, stem, std::string(stem) + ", head");
        for (std::size_t i = 0; i < following.size(); ++i) {
            EXPECT_GT(following[i].regionPixels, 200) << stem << " frame " << kHeadFrames[i];
            EXPECT_TRUE(headShotMatches(following[i])) << stem << " frame " << kHeadFrames[i] << ": IoU " << following[i].iou
                                                       << ", centroid " << following[i].centroidError << " W";
        }
    }
    // The package that ignores the head (its model frame is the world: the spot and the ring
    // stay where the head was at the bind pose while the hair turns under them) against the
    // same pictures.
    const auto ignoring = compareHeadShot(head, "godot_no_head", "godot, no head");
    ASSERT_EQ(ignoring.size(), std::size(kHeadFrames));
    EXPECT_FALSE(headShotMatches(ignoring.back())) << "the package that ignores the head passed at yaw 60: IoU "
                                                   << ignoring.back().iou << ", centroid " << ignoring.back().centroidError << " W";
}
