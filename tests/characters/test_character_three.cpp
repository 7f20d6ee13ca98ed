// The three.js package on the tests' Blender character (docs/engines/three.md, "On a
// skinned character"): the head shot of character_kit.hpp drawn by three.js 0.170 in
// headless Chromium (WebGL2 through ANGLE on Mesa's llvmpipe, as test_three.cpp draws) on
// kit.glb as GLTFLoader imports it: three.js skins and morphs the character (the package's
// vertex stage uses three.js's own chunks), an AnimationMixer plays every clip at frame /
// 24, and the package takes the skinned hair, the camera and the light into the frame of
// the head bone of three.js's skeleton (Bone.matrixWorld times the package's front).
// tests/engines/three/character.js renders the packages in one Chromium launch: the head
// shot's (which must match glint render at every frame, also with the whole shot under a
// parent moved, turned and scaled non-uniformly), the same baked (against glint render's
// cube lookup) and the same shot exported without a head (its model frame the mesh's own:
// it must fail where the head has turned).
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "character_kit.hpp"
#include "../engines/engine_test_support.hpp"

namespace fs = std::filesystem;
using namespace glint;
using namespace glint::character_test;

namespace {

const fs::path kHarness = fs::path(GLINT_ENGINE_SOURCE_DIR) / "three";
const fs::path kThree = fs::path(GLINT_ENGINE_SOURCE_DIR) / "web" / "node_modules" / "three";

// The head shot baked (the package's --mode baked, cubes of 128 for the exported camera and
// head motion) into folder / "package", and glint render's cube lookup of the same cubes'
// size as folder / "glint.NNNN.png" (the reference of GlintBakedMaterial).
void bakedHeadShot(const fs::path& folder) {
    const fs::path preset = headShotPreset(folder, true);
    char size[32];
    std::snprintf(size, sizeof size, "%dx%d", kHeadWidth, kHeadHeight);
    const std::string fov = std::to_string(kHeadFov);
    int code = 0;
    std::string log = runGlint("render '" + preset.string() + "' --frames " + headFrameList() + " --size " + size + " --fov " + fov +
                                   " --view highlight --lookup cube --cube-size 128 --samples 1 --no-outline --background 0,0,0 -q --out '" +
                                   (folder / "glint.####.png").string() + "'",
                               &code);
    ASSERT_EQ(code, 0) << log;
    log = runGlint("export '" + preset.string() + "' --target three --mode baked --cube-size 128 --frames " + headFrameList() +
                       " --fov " + fov + " --out '" + (folder / "package").string() + "' --force -q",
                   &code);
    ASSERT_EQ(code, 0) << log;
}

}  // namespace

TEST_F(BlenderCharacter, ThreePackageFollowsTheHead) {
    engines_test::requireTool("chromium");
    engines_test::requireTool("python3");
    ASSERT_TRUE(fs::exists(kThree / "build" / "three.module.js"))
        << kThree << ": three.js is not installed: run scripts/setup-deps.sh (npm ci in tests/engines/web)";
    if (HasFatalFailure()) return;

    // The shots side by side under one served root: head/ (scene.head), no_head/ (the same
    // without it), front_x/ (the head's front +X), baked/ (the head shot baked) and bad/ (a
    // broken copy of head/'s package).
    const fs::path root = dir() / "three_follows_head";
    fs::remove_all(root);
    const std::vector<std::string> names = {"head", "no_head", "baked", "front_x"};
    for (const std::string name : {"head", "no_head", "front_x"}) {
        const fs::path folder = root / name;
        // front_x: the head with its front turned to +X (head.front a quarter turn, not the identity).
        const fs::path preset = headShotPreset(folder, name != "no_head", name == "front_x" ? "+X" : "");
        renderHeadShot(preset, folder);
        if (HasFatalFailure()) return;
        const fs::path package = exportHeadShot(preset, "three", folder);
        ASSERT_TRUE(fs::exists(package / "glint_highlight.js")) << package;
    }
    bakedHeadShot(root / "baked");
    if (HasFatalFailure()) return;
    const std::string params = engines_test::readText(root / "head" / "package" / "glint_params.json");
    EXPECT_NE(params.find("\"head\""), std::string::npos) << "the head shot's package has no head";
    EXPECT_EQ(engines_test::readText(root / "no_head" / "package" / "glint_params.json").find("\"head\""), std::string::npos);

    // A copy of the head package whose head.front has 15 numbers: loadGlintPackage refuses it.
    fs::copy(root / "head" / "package", root / "bad", fs::copy_options::recursive);
    {
        test::Json p = test::Json::parse(params);
        p["head"]["front"].erase(p["head"]["front"].size() - 1);
        engines_test::writeText(root / "bad" / "glint_params.json", p.dump());
    }

    // One Chromium launch for the four packages, every head frame (and head/ moved: world).
    char size[64];
    std::snprintf(size, sizeof size, "&w=%d&h=%d", kHeadWidth, kHeadHeight);
    const std::string query = "glb=/head/kit.glb&pkgs=/head/package/,/no_head/package/,/baked/package/,/front_x/package/&names=head,no_head,baked,front_x&frames=" +
                              headFrameList() + "&fps=24&hair=Hair&world=head&bad=/bad/" + size;
    const fs::path out = root / "three";
    const fs::path log = root / "run_page.log";
    const int rc = engines_test::run("python3 '" + (kHarness / "run_page.py").string() + "' --script character.js --root '" +
                                         root.string() + "' --three '" + kThree.string() + "' --out '" + out.string() +
                                         "' --angle gl-egl --query '" + query + "'",
                                     log);
    const std::string text = engines_test::readText(log);
    std::printf("%s", text.c_str());
    ASSERT_EQ(rc, 0) << "the three.js page failed:\n" << text << "\nsee " << (out / "dom.html") << " and " << (out / "chromium.log");
    EXPECT_NE(engines_test::readText(out / "renderer.txt").find("llvmpipe"), std::string::npos)
        << "the page did not get Mesa's llvmpipe: " << engines_test::readText(out / "renderer.txt");
    for (const std::string& name : names) std::printf("%s: %s", name.c_str(), engines_test::readText(out / ("note." + name + ".txt")).c_str());

    // three.js's skeleton (GLTFLoader) puts the head bone at its bind pose exactly where the
    // package's head.bind_world (Glint's) has it: no turn or scale between the two worlds.
    const std::string note = engines_test::readText(out / "note.head.txt");
    const std::string by = "differs from head.bind_world by ";
    ASSERT_NE(note.find(by), std::string::npos) << note;
    EXPECT_LT(std::stod(note.substr(note.find(by) + by.size())), 1e-5) << note;
    // Every animation clip played (the armature's and the shape keys').
    EXPECT_NE(note.find("ArmatureAction"), std::string::npos) << note;
    EXPECT_NE(note.find("KeyAction"), std::string::npos) << note;
    // A mesh without the head bone, a skeleton whose head is named otherwise (listing its
    // bones), the model matrix put on the character: clear errors; the bone passed by hand
    // works, and a rigid mesh under the head bone finds it.
    const std::string errors = engines_test::readText(out / "note.head-errors.txt");
    std::printf("errors:\n%s", errors.c_str());
    EXPECT_NE(errors.find("head.joint: the package follows the joint 'Head', but Mesh '' is not a THREE.SkinnedMesh, has none below "
                          "it and no ancestor of that name: pass the head bone as { head }"),
              std::string::npos)
        << errors;
    EXPECT_NE(errors.find("a mesh under the bone follows 'Head'"), std::string::npos) << errors;
    EXPECT_NE(errors.find("head.joint: no bone named 'Head' on the skeleton of SkinnedMesh 'Hair'; its bones are 'Hips', 'Spine', "
                          "'Neck', 'NotTheHead', 'HairBack'"),
              std::string::npos)
        << errors;
    EXPECT_NE(errors.find("place: the package follows the head joint 'Head'"), std::string::npos) << errors;
    EXPECT_NE(errors.find("\nno error"), std::string::npos) << errors;
    const std::string bad = engines_test::readText(out / "note.bad0.txt");
    EXPECT_NE(bad.find("/bad/glint_params.json: head.front: expected 16 finite numbers"), std::string::npos) << bad;

    // The pictures beside Glint's: head/three.NNNN.png (the head package), no_head/three.NNNN.png
    // and head/three_no_head.NNNN.png (the package that ignores the head, beside the head
    // shot's Glint pictures).
    for (const std::string& name : names)
        for (const int f : kHeadFrames) {
            const fs::path from = headFrameFile(out, "three." + name, f);
            ASSERT_TRUE(fs::exists(from)) << from << " was not written";
            fs::copy_file(from, headFrameFile(root / name, "three", f), fs::copy_options::overwrite_existing);
            if (name == "no_head")
                fs::copy_file(from, headFrameFile(root / "head", "three_no_head", f), fs::copy_options::overwrite_existing);
            if (name == "head") {
                const fs::path moved = headFrameFile(out, "three.head-world", f);
                ASSERT_TRUE(fs::exists(moved)) << moved << " was not written";
                fs::copy_file(moved, headFrameFile(root / "head", "three_world", f), fs::copy_options::overwrite_existing);
            }
        }

    const std::vector<engines_test::Comparison> head = compareHeadShot(root / "head", "three", "three.js, head package");
    ASSERT_EQ(head.size(), std::size(kHeadFrames));
    for (std::size_t i = 0; i < head.size(); ++i)
        EXPECT_TRUE(headShotMatches(head[i])) << "frame " << kHeadFrames[i] << ": IoU " << head[i].iou << ", centroid "
                                              << head[i].centroidError << " W";

    // The head's front turned to +X: M = bone.matrixWorld · F with F a quarter turn.
    const std::vector<engines_test::Comparison> front = compareHeadShot(root / "front_x", "three", "three.js, head package, front +X");
    ASSERT_EQ(front.size(), std::size(kHeadFrames));
    for (std::size_t i = 0; i < front.size(); ++i)
        EXPECT_TRUE(headShotMatches(front[i])) << "front +X, frame " << kHeadFrames[i] << ": IoU " << front[i].iou << ", centroid "
                                               << front[i].centroidError << " W";

    // The same shot with the character, camera and light under one parent that moves, turns
    // and scales them non-uniformly (1.5, 0.8, 1.2): the head bone's matrixWorld carries the
    // parent, so the model frame, and the picture, are the same.
    const std::vector<engines_test::Comparison> world =
        compareHeadShot(root / "head", "three_world", "three.js, head package, the shot moved in the world");
    ASSERT_EQ(world.size(), std::size(kHeadFrames));
    for (std::size_t i = 0; i < world.size(); ++i)
        EXPECT_TRUE(headShotMatches(world[i])) << "frame " << kHeadFrames[i] << ": IoU " << world[i].iou << ", centroid "
                                               << world[i].centroidError << " W";

    // The baked package (GlintBakedMaterial: the cube's lookup direction from the skinned p
    // and n in the head frame) against glint render's lookup into the same cubes.
    const std::vector<engines_test::Comparison> baked = compareHeadShot(root / "baked", "three", "three.js, baked head package");
    ASSERT_EQ(baked.size(), std::size(kHeadFrames));
    for (std::size_t i = 0; i < baked.size(); ++i)
        EXPECT_TRUE(headShotMatches(baked[i])) << "frame " << kHeadFrames[i] << ": IoU " << baked[i].iou << ", centroid "
                                               << baked[i].centroidError << " W";

    // The package that ignores the head (its model frame the hair mesh's own, inside which
    // the head turns) fails the same test where the head has turned: the spot that rides the
    // head stays behind and the ring measures the view from the world's front.
    const std::vector<engines_test::Comparison> ignoring =
        compareHeadShot(root / "head", "three_no_head", "three.js, the package that ignores the head");
    ASSERT_EQ(ignoring.size(), std::size(kHeadFrames));
    EXPECT_FALSE(headShotMatches(ignoring.back())) << "the package that ignores the head matched at frame " << kHeadFrames[3]
                                                   << ": IoU " << ignoring.back().iou << ", centroid " << ignoring.back().centroidError;
    // ... while it draws its own shot (glint render of the preset without a head) as Glint
    // does: the failure is the frame, not the drawing.
    const std::vector<engines_test::Comparison> own = compareHeadShot(root / "no_head", "three", "three.js, no-head package vs its own shot");
    ASSERT_EQ(own.size(), std::size(kHeadFrames));
    for (std::size_t i = 0; i < own.size(); ++i)
        EXPECT_TRUE(headShotMatches(own[i])) << "frame " << kHeadFrames[i] << ": IoU " << own[i].iou << ", centroid "
                                             << own[i].centroidError << " W";
}
