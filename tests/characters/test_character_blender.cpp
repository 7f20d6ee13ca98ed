// The Blender package on the tests' character, following its head bone (issue: engine
// packages follow the head; docs/engines/blender.md, "On a skinned character"): Blender's
// glTF importer brings the GLB in, the package's setup_character puts the material on the
// hair and an empty on the armature's head bone, whose world transform drives the group's
// model frame; Cycles renders the head shot (character_kit.hpp), which must match Glint's
// render at every frame, and the same package with the head empty frozen at the first
// frame (a package that ignores the bone's motion) must not where the head has turned.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "character_kit.hpp"

using namespace glint;
using namespace glint::character_test;

TEST_F(BlenderCharacter, BlenderPackageFollowsTheHead) {
    const fs::path folder = dir() / "blender_head";
    fs::remove_all(folder);
    const fs::path presetFile = headShotPreset(folder, true);
    renderHeadShot(presetFile, folder);
    const fs::path package = exportHeadShot(presetFile, "blender", folder);
    ASSERT_TRUE(fs::exists(package / "glint_blender.py"));
    // The head with its front turned to +X (a front rotation F other than the identity).
    const fs::path turned = headShotPreset(folder, true, "+X"), turnedFolder = folder / "front_x";
    fs::create_directories(turnedFolder);
    renderHeadShot(turned, turnedFolder);
    const fs::path turnedPackage = exportHeadShot(turned, "blender", turnedFolder);
    char size[32];
    std::snprintf(size, sizeof size, "%d %d", kHeadWidth, kHeadHeight);
    const fs::path log = folder / "blender.log";
    const int code = engines_test::run(
        "blender -b --factory-startup --python-exit-code 1 -P '" + std::string(GLINT_ENGINE_SOURCE_DIR) +
            "/blender/render_character.py' -- --glb '" + (folder / "kit.glb").string() + "' --frames " + headFrameList() +
            " --size " + size + " --job '" + package.string() + "' '" + (folder / "blender.####.png").string() +
            "' --job '" + turnedPackage.string() + "' '" + (turnedFolder / "blender.####.png").string() + "' --frozen-job '" +
            package.string() + "' '" + (folder / "frozen.####.png").string() + "'",
        log);
    ASSERT_EQ(code, 0) << engines_test::readText(log);
    const std::string out = engines_test::readText(log);
    EXPECT_NE(out.find("all simple expressions: True"), std::string::npos) << out;

    const std::vector<engines_test::Comparison> follows = compareHeadShot(folder, "blender", "blender (head bone)");
    const std::vector<engines_test::Comparison> frozen = compareHeadShot(folder, "frozen", "blender (head frozen)");
    const std::vector<engines_test::Comparison> front = compareHeadShot(turnedFolder, "blender", "blender (head, front +X)");
    for (std::size_t i = 0; i < front.size(); ++i) {
        EXPECT_TRUE(headShotMatches(front[i])) << "front +X, frame " << kHeadFrames[i] << ": IoU " << front[i].iou;
        EXPECT_LE(front[i].interiorError, 2.0) << "front +X, frame " << kHeadFrames[i];
    }
    ASSERT_EQ(follows.size(), std::size(kHeadFrames));
    for (std::size_t i = 0; i < follows.size(); ++i) {
        EXPECT_GT(follows[i].regionPixels, 100) << "frame " << kHeadFrames[i] << ": Glint's highlight is too small to measure";
        EXPECT_TRUE(headShotMatches(follows[i])) << "frame " << kHeadFrames[i] << ": IoU " << follows[i].iou << ", centroid "
                                                 << follows[i].centroidError;
        // Cycles at pixel centres and Glint's rasterizer see the same triangles: the colours
        // inside the highlight agree to the 8-bit step, as on the rigid shots.
        EXPECT_LE(follows[i].interiorError, 2.0) << "frame " << kHeadFrames[i];
    }
    // Frozen at frame 1: the same picture there, not where the head has turned by 60 degrees.
    EXPECT_TRUE(headShotMatches(frozen.front())) << "frame 1: IoU " << frozen.front().iou;
    EXPECT_FALSE(headShotMatches(frozen.back())) << "frame 12 with the head frozen: IoU " << frozen.back().iou << ", centroid "
                                                 << frozen.back().centroidError;
}
