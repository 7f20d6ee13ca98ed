// The tests' Blender character (tests/characters/make_character.py, run once by Blender 3.4
// for all the tests here: the CTest fixture blender_character) in Glint: its GLB and FBX
// read alike, `glint render` on it with the hair's highlight riding the turning head
// (measured in the head frame), and VRM copies of it (the VRMC_vrm and the VRM 0.x humanoid
// added to the GLB) whose head and hair Glint finds by itself. Label engines (a real
// client); not in the sanitizer pass, where the unit tests cover the same loader on the
// tests' own glTF (tests/unit/test_character.cpp).
//
// The engine packages on this character (Blender, Godot, three.js following the head
// bone) are tested in test_character_<engine>.cpp, with the shot of character_kit.hpp.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "character_kit.hpp"
#include "../unit/character_fixture.hpp"
#include "../unit/character_measure.hpp"
#include "glint/graph/character_rig.hpp"
#include "glint/io/character.hpp"
#include "glint/io/image.hpp"
#include "glint/io/scene_import.hpp"

namespace fs = std::filesystem;
using namespace glint;
using namespace glint::character_test;

// Blender 3.4 builds the tests' character and exports its GLB and FBX (the fixture the
// other tests here read; defined first, so a whole run of the program makes it first too).
TEST(BlenderCharacterKit, BlenderExportsTheCharacter) { makeKit(); }

// Blender's glTF and FBX exports of one character: the same meshes, materials, rest pose
// and head motion in Glint (FBX's centimetres in metres, its keys on the same frames).
TEST_F(BlenderCharacter, GlbAndFbxReadAlike) {
    const Character g = loadCharacter(glb());
    const Character f = loadCharacter(fbx());
    for (const Character* c : {&g, &f}) {
        ASSERT_EQ(c->mesh.subMeshes.size(), 3u) << c->file;
        EXPECT_TRUE(c->isSkinned());
        EXPECT_TRUE(c->findNode("Head").has_value());
        EXPECT_EQ(c->skin.morphs.size(), 1u);
        EXPECT_EQ(c->mesh.subMeshes[2].material, "HairMat");
    }
    const Aabb a = boundingBox(restMesh(g)), b = boundingBox(restMesh(f));
    EXPECT_NEAR(glm::length(a.min - b.min), 0.0, 1e-4);
    EXPECT_NEAR(glm::length(a.max - b.max), 0.0, 1e-4);
    EXPECT_NEAR(a.max.y, 1.785, 1e-4);
    // The vertices as stored are the bind pose in the world in both (each FBX sub-mesh was
    // in its mesh node's frame once), the head's bind frame is the same, and so is the
    // default O: the hair's bind-pose box centre in the head's frame.
    for (std::size_t s = 0; s < 3; ++s) {
        const Aabb sg = boundingBox(g.mesh, s), sf = boundingBox(f.mesh, s);
        EXPECT_NEAR(glm::length(sg.min - sf.min), 0.0, 1e-4) << g.mesh.subMeshes[s].name;
        EXPECT_NEAR(glm::length(sg.max - sf.max), 0.0, 1e-4) << g.mesh.subMeshes[s].name;
    }
    const glm::dmat4 bg = bindWorld(g, *g.findNode("Head")), bf = bindWorld(f, *f.findNode("Head"));
    for (int c = 0; c < 4; ++c) EXPECT_NEAR(glm::length(bg[c] - bf[c]), 0.0, 1e-4) << "head bind frame, column " << c;
    Document doc;
    doc.setFps(24.0);
    doc.setFrameRange(FrameRange{1, 24});
    const ShotClock cg = characterClock(g, doc, std::nullopt), cf = characterClock(f, doc, std::nullopt);
    RigOptions head;
    head.head = "Head";
    const CharacterRig rg(std::make_shared<const Character>(g), head, cg), rf(std::make_shared<const Character>(f), head, cf);
    EXPECT_NEAR(glm::length(rg.defaultOrigin() - rf.defaultOrigin()), 0.0, 1e-4);
    EXPECT_GT(rg.defaultOrigin().y, 0.1) << "O above the head joint, in the hair";
    for (const int frame : {1, 6, 12, 18}) {
        const glm::dmat4 hg = nodeWorldAt(g, *g.findNode("Head"), cg.seconds(frame));
        const glm::dmat4 hf = nodeWorldAt(f, *f.findNode("Head"), cf.seconds(frame));
        EXPECT_NEAR(std::atan2(hg[2].x, hg[2].z) * 180.0 / 3.14159265358979323846, headYaw(frame), 0.01) << "frame " << frame;
        for (int c = 0; c < 4; ++c) EXPECT_NEAR(glm::length(hg[c] - hf[c]), 0.0, 1e-4) << "frame " << frame << ", column " << c;
        EXPECT_NEAR(poseAt(g, cg.seconds(frame)).morphWeights[0], poseAt(f, cf.seconds(frame)).morphWeights[0], 1e-4);
    }
}

// glint render on Blender's GLB with --head Head: a spot that follows nothing stays at the
// front of the head frame while the head turns by 60 degrees; one that follows the view
// turns by -yaw in the head frame (it keeps facing the still camera). VRM copies (1.0 and
// 0.x's humanoid on the same GLB) find the head and hair themselves and draw the same bytes.
TEST_F(BlenderCharacter, TheRingRidesTheTurningHeadAndVrmCopiesFindTheirHead) {
    test::writeVrmCopy(glb(), dir() / "kit.vrm", 1);
    for (const double alpha : {0.0, 1.0}) {
        const std::string tag = alpha == 0.0 ? "fixed" : "view";
        const fs::path p = preset("kit_" + tag + ".json", "kit.glb", alpha);
        const std::string common = " " + p.string() + " --head Head --size 192x144 --fov 12 --samples 1 --lookup direct "
                                   "--frames 1,6,12 -q --no-outline";
        int code = 0;
        std::string out = runGlint("render" + common + " --view highlight --out " + (dir() / (tag + "_h.####.png")).string(), &code);
        ASSERT_EQ(code, 0) << out;
        out = runGlint("render" + common + " --view pseudonormals --out " + (dir() / (tag + "_n.####.png")).string(), &code);
        ASSERT_EQ(code, 0) << out;
        std::vector<test::HighlightDirection> m;
        for (const int f : {1, 6, 12}) {
            m.push_back(test::highlightDirection(test::frameFile(dir(), tag + "_h", f), test::frameFile(dir(), tag + "_n", f)));
            ASSERT_GT(m.back().pixels, 20) << tag << " frame " << f;
        }
        EXPECT_NEAR(m[0].azimuth, 0.0, 3.0);
        const int frames[] = {1, 6, 12};
        for (std::size_t i = 0; i < 3; ++i)
            EXPECT_NEAR(m[i].azimuth, m[0].azimuth - alpha * headYaw(frames[i]), 3.0) << tag << " frame " << frames[i];
    }
    // The VRM copy: the same picture without --head (its humanoid names the head).
    const fs::path pg = preset("kit_glb.json", "kit.glb", 1.0);
    const fs::path pv = preset("kit_vrm.json", "kit.vrm", 1.0);
    int code = 0;
    std::string out = runGlint("render " + pg.string() + " --head Head --size 96x72 --samples 1 --frame 9 --out " +
                                (dir() / "glb.png").string(),
                            &code);
    ASSERT_EQ(code, 0) << out;
    out = runGlint("render " + pv.string() + " --size 96x72 --samples 1 --frame 9 --out " + (dir() / "vrm.png").string(), &code);
    ASSERT_EQ(code, 0) << out;
    EXPECT_NE(out.find("head: 'Head', the VRM 1.0 humanoid's head bone"), std::string::npos) << out;
    const StoredImage a = readStoredImage(dir() / "glb.png"), b = readStoredImage(dir() / "vrm.png");
    ASSERT_EQ(a.width, b.width);
    for (std::size_t i = 0; i < a.pixels.size(); ++i) ASSERT_EQ(a.pixels[i], b.pixels[i]) << "sample " << i;
}

// The FBX export drawn by glint render: the same picture as the GLB within rasterization.
TEST_F(BlenderCharacter, FbxRendersLikeGlb) {
    const fs::path pg = preset("fbx_glb.json", "kit.glb", 1.0, R"({"head": "Head"})");
    const fs::path pf = preset("fbx_fbx.json", "kit.fbx", 1.0, R"({"head": "Head"})");
    int code = 0;
    std::string out = runGlint("render " + pg.string() + " --size 96x72 --samples 1 --frame 10 -q --view highlight --out " +
                                (dir() / "fbx_g.png").string(),
                            &code);
    ASSERT_EQ(code, 0) << out;
    out = runGlint("render " + pf.string() + " --size 96x72 --samples 1 --frame 10 -q --view highlight --out " +
                    (dir() / "fbx_f.png").string(),
                &code);
    ASSERT_EQ(code, 0) << out;
    const StoredImage a = readStoredImage(dir() / "fbx_g.png"), b = readStoredImage(dir() / "fbx_f.png");
    int both = 0, either = 0;
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x) {
            const bool ha = a.at(x, y, 0) > 0.5f, hb = b.at(x, y, 0) > 0.5f;
            both += ha && hb;
            either += ha || hb;
        }
    ASSERT_GT(either, 10);
    EXPECT_GE(double(both) / either, 0.9) << "highlight IoU of the FBX against the GLB";
}

// The shot from Blender's FBX export of the same scene (camera, sun, animated head): the
// same camera pose, lens (FBX's field of view and aspect, clip planes in metres), light
// and head transform at every frame as from the GLB, and glint render with --scene on
// either file draws the same picture.
TEST_F(BlenderCharacter, FbxShotMatchesGlbShot) {
    SceneImportOptions o;
    o.firstFrame = 1;
    o.lastFrame = 24;
    o.fps = 24.0;
    o.node = "Head";
    const ImportedScene g = importScene(glb(), o), f = importScene(fbx(), o);
    ASSERT_EQ(g.samples.size(), f.samples.size());
    EXPECT_EQ(f.cameraName, "Camera");
    EXPECT_EQ(f.lightName, "Sun");
    ASSERT_TRUE(g.lens.has_value());
    ASSERT_TRUE(f.lens.has_value());
    EXPECT_NEAR(f.lens->fovYDegrees, g.lens->fovYDegrees, 0.01);
    ASSERT_TRUE(f.lens->aspect && g.lens->aspect);
    EXPECT_NEAR(*f.lens->aspect, *g.lens->aspect, 1e-4);
    ASSERT_TRUE(f.lens->nearPlane && f.lens->farPlane);
    EXPECT_NEAR(*f.lens->nearPlane, 0.05, 1e-6);
    EXPECT_NEAR(*f.lens->farPlane, 20.0, 1e-4);
    EXPECT_EQ(f.shotFirstFrame, g.shotFirstFrame);
    EXPECT_EQ(f.shotLastFrame, g.shotLastFrame);
    for (std::size_t i = 0; i < g.samples.size(); ++i) {
        const SceneSample &a = g.samples[i], &b = f.samples[i];
        EXPECT_NEAR(glm::length(a.eye - b.eye), 0.0, 1e-4) << "frame " << a.frame;
        EXPECT_NEAR(glm::length(glm::normalize(a.target - a.eye) - glm::normalize(b.target - b.eye)), 0.0, 1e-4) << "frame " << a.frame;
        EXPECT_NEAR(glm::length(a.up - b.up), 0.0, 1e-4) << "frame " << a.frame;
        ASSERT_TRUE(a.light && b.light);
        EXPECT_EQ(a.light->kind, b.light->kind);
        EXPECT_NEAR(glm::length(a.light->direction - b.light->direction), 0.0, 1e-4) << "frame " << a.frame;
        for (int c = 0; c < 4; ++c) EXPECT_NEAR(glm::length(a.model[c] - b.model[c]), 0.0, 1e-4) << "frame " << a.frame;
    }
    // glint render from each file's own shot, its lens included (no --fov).
    const fs::path p = preset("fbx_shot.json", "kit.glb", 1.0, R"({"head": "Head"})");
    int code = 0;
    for (const auto& [scene, out] : {std::pair{glb(), dir() / "shot_g.png"}, std::pair{fbx(), dir() / "shot_f.png"}}) {
        const std::string log = runGlint("render " + p.string() + " --scene " + scene.string() +
                                             " --size 320x240 --samples 1 --frame 10 -q --view highlight --background 0,0,0 --no-outline --out " + out.string(),
                                         &code);
        ASSERT_EQ(code, 0) << log;
    }
    const engines_test::Comparison c = engines_test::compareHighlightFiles(dir() / "shot_f.png", dir() / "shot_g.png");
    engines_test::printComparison("FBX shot against GLB shot", c);
    EXPECT_GT(c.regionPixels, 100);
    EXPECT_GE(c.iou, 0.99);
    EXPECT_LE(c.centroidError, 0.002);
    // A camera the FBX does not have: named, with the ones it has.
    const std::string log = runGlint("render " + p.string() + " --scene " + fbx().string() + " --scene-camera Nope --frame 1 --out " +
                                         (dir() / "nope.png").string(),
                                     &code);
    EXPECT_NE(code, 0);
    EXPECT_NE(log.find("no camera named \"Nope\"; the scene has \"Camera\""), std::string::npos) << log;
    EXPECT_NE(log.find("kit.fbx"), std::string::npos) << log;
    EXPECT_FALSE(fs::exists(dir() / "nope.png"));
}
