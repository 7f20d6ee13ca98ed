// Characters (glint/io/character.hpp, glint/graph/character_rig.hpp): the tests' own
// skinned glTF (character_fixture.hpp) read through Assimp, posed, deformed on the CPU,
// bound to a shot (head, front, hair, O), its VRM copies, and bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <memory>
#include <string>

#include <glm/gtc/matrix_transform.hpp>

#include "character_fixture.hpp"
#include "glint/error.hpp"
#include "glint/graph/character_rig.hpp"
#include "glint/graph/evaluate.hpp"
#include "glint/graph/pose_fit.hpp"
#include "glint/graph/preset.hpp"
#include "glint/graph/scene.hpp"
#include "glint/io/character.hpp"
#include "glint/io/image.hpp"
#include "glint/io/scene_import.hpp"
#include "pose_test_support.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using namespace glint;
using test::Json;

namespace {

constexpr double kPiD = 3.14159265358979323846;

// A fresh test character in its own folder.
fs::path kit(const std::string& dir, const test::TestCharacterOptions& o = {}) {
    return test::writeTestCharacter(test::scratchDir(dir), "kit", o);
}

std::size_t subMeshIndex(const Character& c, const std::string& name) {
    const auto s = findSubMesh(c.mesh, name);
    EXPECT_TRUE(s.has_value()) << name;
    return s.value_or(0);
}

// The world position of vertex `v` under a deformation (model frame = world).
glm::dvec3 deformed(const Character& c, const CharacterPose& pose, std::size_t v) {
    return glm::dvec3(deformMesh(c.mesh, c.skin, deformation(c, pose)).positions[v]);
}

glm::dvec3 rotateAboutHead(const glm::dvec3& p, double yawDegrees) {
    const glm::dvec3 head(0.0, 1.55, 0.0);
    const glm::dmat4 r = glm::rotate(glm::dmat4(1.0), yawDegrees * kPiD / 180.0, glm::dvec3(0, 1, 0));
    return head + glm::dvec3(r * glm::dvec4(p - head, 0.0));
}

std::string loadError(const fs::path& file) {
    try {
        (void)loadCharacter(file);
    } catch (const InputError& e) {
        EXPECT_FALSE(e.diagnostics().empty());
        if (!e.diagnostics().empty()) {
            EXPECT_EQ(e.diagnostics().front().file, file.string());
        }
        return e.what();
    }
    ADD_FAILURE() << "no InputError for " << file;
    return {};
}

// The test character's JSON, changed by `edit`, written as a GLB.
template <class Edit>
fs::path editedKit(const std::string& dir, Edit&& edit) {
    auto [g, bin] = test::testCharacterGltf({});
    edit(g, bin);
    const fs::path file = test::scratchDir(dir) / "kit.glb";
    test::writeBytes(file, test::glbBytes(g, bin));
    return file;
}

// Overwrites the float at `accessor`'s element `k`, component `c` (tightly packed views).
void setFloat(const Json& g, std::vector<std::uint8_t>& bin, int accessor, std::size_t k, std::size_t c, float value,
              std::size_t components) {
    const Json& a = g["accessors"][static_cast<std::size_t>(accessor)];
    const Json& v = g["bufferViews"][a["bufferView"].get<std::size_t>()];
    const std::size_t at = v["byteOffset"].get<std::size_t>() + (k * components + c) * sizeof(float);
    std::memcpy(bin.data() + at, &value, sizeof value);
}

}  // namespace

// ---- loading ---------------------------------------------------------------------------------

TEST(Character, LoadsMeshesMaterialsNodesSkinAndAnimation) {
    const Character c = loadCharacter(kit("character_load"));
    ASSERT_EQ(c.mesh.subMeshes.size(), 3u);
    EXPECT_EQ(c.mesh.subMeshes[0].name, "Body");
    EXPECT_EQ(c.mesh.subMeshes[1].name, "Face");
    EXPECT_EQ(c.mesh.subMeshes[2].name, "Hair");
    EXPECT_EQ(c.mesh.subMeshes[2].node, "Hair");
    EXPECT_EQ(c.mesh.subMeshes[2].material, "HairMat");
    EXPECT_NEAR(c.mesh.subMeshes[2].baseColor.x, 0.35, 1e-6);
    EXPECT_NEAR(c.mesh.subMeshes[0].baseColor.z, 0.6, 1e-6);
    ASSERT_TRUE(c.findNode("Head").has_value());
    EXPECT_EQ(c.nodes[*c.findNode("Head")].gltfIndex, 4u);
    EXPECT_TRUE(c.isSkinned());
    const std::vector<std::string> joints = c.jointNames();
    EXPECT_EQ(joints.size(), 11u);
    EXPECT_NE(std::find(joints.begin(), joints.end(), "HairR3"), joints.end());

    // Every vertex: weights that sum to 1, the largest first; the hair's 8 influences.
    ASSERT_EQ(c.skin.influences.size(), c.mesh.positions.size());
    for (const VertexInfluences& vi : c.skin.influences) {
        float sum = 0.0f;
        for (std::size_t k = 0; k < 8; ++k) {
            sum += vi.weights[k];
            if (k > 0) {
                EXPECT_GE(vi.weights[k - 1], vi.weights[k]);
            }
        }
        EXPECT_NEAR(sum, 1.0f, 1e-5f);
    }
    const SubMesh& hair = c.mesh.subMeshes[subMeshIndex(c, "Hair")];
    const glm::uvec3 t = c.mesh.triangles[hair.firstTriangle];
    const VertexInfluences& h = c.skin.influences[t.x];
    EXPECT_GT(h.weights[7], 0.0f) << "a hair vertex has 8 influences";
    EXPECT_EQ(c.nodes[c.skin.joints[h.joints[0]].node].name, "Head");

    // Morph targets on the face, with their names and default weights.
    ASSERT_EQ(c.skin.morphs.size(), 2u);
    EXPECT_EQ(c.skin.morphs[0].name, "smile");
    EXPECT_EQ(c.skin.morphs[1].name, "blink");
    EXPECT_EQ(c.skin.morphs[0].subMesh, subMeshIndex(c, "Face"));
    EXPECT_FLOAT_EQ(c.skin.morphs[1].defaultWeight, 0.25f);

    ASSERT_EQ(c.animations.size(), 1u);
    EXPECT_EQ(c.animations[0].name, "Turn");
    EXPECT_EQ(c.animations[0].nodes.size(), 2u);
    EXPECT_EQ(c.animations[0].morphs.size(), 1u);
    const AnimationSpan span = animationSpan(c);
    EXPECT_TRUE(span.animated);
    EXPECT_NEAR(span.start, 0.0, 1e-9);
    EXPECT_NEAR(span.end, 23.0 / 24.0, 1e-6);
    EXPECT_NEAR(span.keySpacing, 1.0 / 24.0, 1e-6);
}

TEST(Character, PoseTurnsTheHeadAndDeformsItsVertices) {
    const test::TestCharacterOptions o;
    const Character c = loadCharacter(kit("character_pose", o));
    const std::size_t head = *c.findNode("Head");
    const std::size_t face = subMeshIndex(c, "Face");
    const std::size_t v = c.mesh.triangles[c.mesh.subMeshes[face].firstTriangle + 7].y;
    for (const int k : {0, 5, 11, 17}) {
        const double t = k / 24.0;
        const double yaw = test::testHeadYawDegrees(o, t);
        const glm::dmat4 w = nodeWorldAt(c, head, t);
        EXPECT_NEAR(w[3].y, 1.55, 1e-6);
        EXPECT_NEAR(std::atan2(w[2].x, w[2].z) * 180.0 / kPiD, yaw, 1e-3) << "frame " << k;
        // A face vertex turns with the head (its morph offsets: 0 for this vertex or known).
        const CharacterPose pose = poseAt(c, t);
        glm::dvec3 bindPos = glm::dvec3(c.mesh.positions[v]);
        for (std::size_t m = 0; m < c.skin.morphs.size(); ++m) {
            const MorphTarget& target = c.skin.morphs[m];
            if (v >= target.firstVertex && v < target.firstVertex + target.vertexCount)
                bindPos += double(pose.morphWeights[m]) * glm::dvec3(target.positionDeltas[v - target.firstVertex]);
        }
        const glm::dvec3 got = deformed(c, pose, v);
        const glm::dvec3 want = rotateAboutHead(bindPos, yaw);
        EXPECT_NEAR(glm::length(got - want), 0.0, 1e-5) << "frame " << k;
    }
    // The smile's weight follows its channel: 0 -> 1 -> 0.
    EXPECT_NEAR(poseAt(c, 0.0).morphWeights[0], 0.0f, 1e-6f);
    EXPECT_NEAR(poseAt(c, 11.5 / 24.0).morphWeights[0], 1.0f, 0.01f);
    EXPECT_NEAR(poseAt(c, 0.5).morphWeights[1], 0.25f, 1e-6f);
}

TEST(Character, DeformationInANonUniformlyScaledModelFrameKeepsNormalsPerpendicular) {
    const Character c = loadCharacter(kit("character_scale"));
    const glm::dmat4 model = glm::scale(glm::translate(glm::dmat4(1.0), {0.3, 1.5, -0.2}), {2.0, 0.5, 1.5}) *
                             glm::rotate(glm::dmat4(1.0), 0.4, glm::dvec3(0, 1, 0));
    const CharacterPose pose = poseAt(c, 9.0 / 24.0);
    const MeshDeformation d = deformation(c, pose, model);
    const MeshData local = deformMesh(c.mesh, c.skin, d);
    const MeshData world = deformMesh(c.mesh, c.skin, deformation(c, pose));
    const glm::dmat4 toModel = glm::inverse(model);
    for (std::size_t v = 0; v < local.positions.size(); v += 7) {
        const glm::dvec3 want = glm::dvec3(toModel * glm::dvec4(glm::dvec3(world.positions[v]), 1.0));
        EXPECT_NEAR(glm::length(glm::dvec3(local.positions[v]) - want), 0.0, 1e-5);
        const glm::dvec3 p(local.positions[v]);
        for (int a = 0; a < 3; ++a) {
            EXPECT_LE(d.bounds.min[a], p[a] + 1e-6);
            EXPECT_GE(d.bounds.max[a], p[a] - 1e-6);
        }
    }
    // Normals: unit and perpendicular to the deformed triangles of the box (flat faces).
    const SubMesh& body = local.subMeshes[0];
    for (std::size_t t = body.firstTriangle; t < body.firstTriangle + body.triangleCount; ++t) {
        const glm::uvec3 tri = local.triangles[t];
        const glm::dvec3 a(local.positions[tri.x]), b(local.positions[tri.y]), e(local.positions[tri.z]);
        const glm::dvec3 faceNormal = glm::normalize(glm::cross(b - a, e - a));
        const glm::dvec3 n(local.normals[tri.x]);
        EXPECT_NEAR(glm::length(n), 1.0, 1e-5);
        if (c.skin.influences[tri.x].weights[1] == 0.0f) {
            EXPECT_GT(glm::dot(n, faceNormal), 0.9999) << "triangle " << t;
        }
    }
}

TEST(Character, LoadMeshIsTheRestPose) {
    const fs::path file = kit("character_rest");
    const Character c = loadCharacter(file);
    const MeshData rest = loadMesh(file);
    const MeshData want = restMesh(c);
    ASSERT_EQ(rest.positions.size(), want.positions.size());
    for (std::size_t v = 0; v < rest.positions.size(); ++v) EXPECT_EQ(rest.positions[v], want.positions[v]);
    // At rest the joints are at their bind pose: only the blink (default weight 0.25) moves.
    const MorphTarget& blink = c.skin.morphs[1];
    for (std::size_t k = 0; k < blink.vertexCount; ++k) {
        const glm::vec3 expect = c.mesh.positions[blink.firstVertex + k] + 0.25f * blink.positionDeltas[k];
        EXPECT_NEAR(glm::length(rest.positions[blink.firstVertex + k] - expect), 0.0f, 1e-5f);
    }
}

TEST(Character, ObjFilesAreRigidCharacters) {
    const Character c = loadCharacter(test::resourceDir() / "hair_sample.obj");
    EXPECT_TRUE(c.skin.empty());
    EXPECT_TRUE(c.nodes.empty());
    EXPECT_FALSE(c.isSkinned());
    EXPECT_FALSE(animationSpan(c).animated);
    const CharacterRig rig(std::make_shared<const Character>(c), {}, ShotClock{});
    EXPECT_FALSE(rig.headNode());
    EXPECT_TRUE(rig.hair().empty());
    EXPECT_NEAR(glm::length(rig.defaultOrigin() - boundingBox(c.mesh).centre()), 0.0, 1e-12);
}

// ---- VRM ----------------------------------------------------------------------------------------

TEST(Character, VrmFilesNameTheirHeadAndFront) {
    const fs::path dir = test::scratchDir("character_vrm");
    const fs::path glb = test::writeTestCharacter(dir, "kit");
    test::writeVrmCopy(glb, dir / "kit1.vrm", 1);
    const auto c1 = std::make_shared<const Character>(loadCharacter(dir / "kit1.vrm"));
    ASSERT_TRUE(c1->vrm.has_value());
    EXPECT_EQ(c1->vrm->version, 1);
    ASSERT_TRUE(c1->vrm->headNode.has_value());
    EXPECT_EQ(c1->nodes[*c1->vrm->headNode].name, "Head");
    EXPECT_EQ(c1->vrm->headPath, "extensions.VRMC_vrm.humanoid.humanBones.head.node");
    const CharacterRig r1(c1, {}, ShotClock{});
    EXPECT_EQ(r1.headName(), "Head");
    EXPECT_EQ(r1.front(), FrontAxis::PlusZ);
    ASSERT_EQ(r1.hair().size(), 1u);
    EXPECT_EQ(c1->mesh.subMeshes[r1.hair()[0]].name, "Hair");
    std::string said;
    for (const std::string& line : r1.choices()) said += line + "\n";
    EXPECT_NE(said.find("head: 'Head'"), std::string::npos) << said;
    EXPECT_NE(said.find("hair: 'Hair'"), std::string::npos) << said;

    // VRM 0.x characters face -Z: the front turns the model frame half round.
    test::TestCharacterOptions back;
    back.faceMinusZ = true;
    const fs::path glb0 = test::writeTestCharacter(dir, "kit0", back);
    test::writeVrmCopy(glb0, dir / "kit0.vrm", 0);
    const auto c0 = std::make_shared<const Character>(loadCharacter(dir / "kit0.vrm"));
    ASSERT_TRUE(c0->vrm.has_value());
    EXPECT_EQ(c0->vrm->version, 0);
    EXPECT_EQ(c0->vrm->headPath, "extensions.VRM.humanoid.humanBones[1].node");
    const CharacterRig r0(c0, {}, ShotClock{});
    EXPECT_EQ(r0.front(), FrontAxis::MinusZ);
    // The model frame's +Z (Glint's front) is the character's front, world -Z, at rest.
    const glm::dmat4 m = r0.modelAt(1.0);
    EXPECT_NEAR(m[2].z, -1.0, 1e-9);
    EXPECT_NEAR(m[1].y, 1.0, 1e-9);
    // The options override what the file says.
    RigOptions o;
    o.front = FrontAxis::PlusZ;
    EXPECT_EQ(CharacterRig(c0, o, ShotClock{}).front(), FrontAxis::PlusZ);
}

TEST(Character, BadVrmHumanoidsAreRefusedWithTheirJsonPath) {
    const fs::path dir = test::scratchDir("character_vrm_bad");
    const fs::path glb = test::writeTestCharacter(dir, "kit");
    auto [j, bin] = test::readGlb(glb);
    j["extensions"]["VRMC_vrm"] = {{"humanoid", {{"humanBones", {{"head", {{"node", 99}}}}}}}};
    test::writeBytes(dir / "bad.vrm", test::glbBytes(j, bin));
    const std::string e = loadError(dir / "bad.vrm");
    EXPECT_NE(e.find("extensions.VRMC_vrm.humanoid.humanBones.head.node"), std::string::npos) << e;
    EXPECT_NE(e.find("nodes[99]"), std::string::npos) << e;
    j["extensions"]["VRMC_vrm"] = {{"humanoid", {{"humanBones", Json::array()}}}};
    test::writeBytes(dir / "bad2.vrm", test::glbBytes(j, bin));
    EXPECT_NE(loadError(dir / "bad2.vrm").find("must be an object"), std::string::npos);
}

// ---- the rig: head, hair, O, time ---------------------------------------------------------------

TEST(Character, RigTakesTheHeadFrameAndPutsOAtTheHairsCentreInIt) {
    const test::TestCharacterOptions opt;
    const auto c = std::make_shared<const Character>(loadCharacter(kit("character_rig", opt)));
    RigOptions o;
    o.head = "Head";
    ShotClock clock;   // 24 fps, frame 1 = 0 s
    const CharacterRig rig(c, o, clock);
    EXPECT_EQ(rig.headName(), "Head");
    EXPECT_EQ(rig.headChoice(), "--head");
    ASSERT_EQ(rig.hair().size(), 1u);
    // O: the hair's bind-pose box centre, from the head joint at (0, 1.55, 0).
    const Aabb box = boundingBox(c->mesh, rig.hair()[0]);
    const glm::dvec3 want = box.centre() - glm::dvec3(0.0, 1.55, 0.0);
    EXPECT_NEAR(glm::length(rig.defaultOrigin() - want), 0.0, 1e-6);
    // The model frame is the head's world transform at t(f) = (f - 1) / 24.
    for (const int f : {1, 6, 12}) {
        const glm::dmat4 m = rig.modelAt(f);
        EXPECT_NEAR(std::atan2(m[2].x, m[2].z) * 180.0 / kPiD, test::testHeadYawDegrees(opt, (f - 1) / 24.0), 1e-3);
    }
    // O in the world follows the head: frame 12's hair centre (CPU deformed) is O there.
    const glm::dmat4 m12 = rig.modelAt(12);
    const MeshData posed = deformMesh(c->mesh, c->skin, rig.deformationAt(12, glm::dmat4(1.0)));
    const glm::dvec3 oWorld = glm::dvec3(m12 * glm::dvec4(rig.defaultOrigin(), 1.0));
    const Aabb posedHair = boundingBox(posed, rig.hair()[0]);
    EXPECT_NEAR(oWorld.y, posedHair.centre().y, 0.01);
    // A front other than +Z turns the model frame and O with it.
    o.front = FrontAxis::PlusX;
    const CharacterRig side(c, o, clock);
    const glm::dmat4 ms = side.modelAt(1);
    EXPECT_NEAR(ms[2].x, 1.0, 1e-9);   // model +Z = head +X
    EXPECT_NEAR(glm::length(glm::dvec3(ms * glm::dvec4(side.defaultOrigin(), 1.0)) - box.centre()), 0.0, 1e-6);
}

// A file whose nodes rest in another pose than the one its skin was bound in (an FBX
// from Maya or Max often rests in a pose of its own; here the neck leans 40 degrees and
// the hair's back joint swings 90): O by default is still the hair's bind-pose centre in
// the head's bind frame, the same point of the head as for the file that rests at bind.
TEST(Character, DefaultOriginIsTheBindPoseHairCentreWhateverPoseTheNodesRestIn) {
    RigOptions o;
    o.head = std::string("Head");
    const ShotClock clock;
    const auto atBind = std::make_shared<const Character>(loadCharacter(kit("character_origin_bind")));
    const CharacterRig bindRig(atBind, o, clock);
    const glm::dvec3 want = bindRig.defaultOrigin();
    const fs::path leaning = editedKit("character_origin_rest", [](Json& g, std::vector<std::uint8_t>&) {
        const double lean = 40.0 * kPiD / 180.0, swing = 90.0 * kPiD / 180.0;
        g["nodes"][1 + test::kit::kNeck]["rotation"] = {0.0, 0.0, std::sin(lean / 2), std::cos(lean / 2)};
        g["nodes"][1 + test::kit::kHairBack]["rotation"] = {std::sin(swing / 2), 0.0, 0.0, std::cos(swing / 2)};
    });
    const auto c = std::make_shared<const Character>(loadCharacter(leaning));
    const CharacterRig rig(c, o, clock);
    EXPECT_NEAR(glm::length(rig.defaultOrigin() - want), 0.0, 1e-9);
    // The rest pose's hair box, in the head's rest frame, is elsewhere: the edit matters.
    const std::size_t hair = rig.hair().at(0);
    const glm::dvec3 restCentre = boundingBox(restMesh(*c), hair).centre();
    const std::size_t head = c->findNode("Head").value();
    const glm::dvec3 restInHead = glm::dvec3(glm::inverse(restPose(*c).world[head]) * glm::dvec4(restCentre, 1.0));
    EXPECT_GT(glm::length(restInHead - want), 2e-3);
    // And it rides the head: at the rest pose, O in the world is inside the resting hair.
    const Aabb restHair = boundingBox(restMesh(*c), hair);
    const glm::dvec3 oWorld = glm::dvec3(restPose(*c).world[head] * glm::dvec4(rig.defaultOrigin(), 1.0));
    for (int k = 0; k < 3; ++k) {
        EXPECT_GT(oWorld[k], restHair.min[k]) << k;
        EXPECT_LT(oWorld[k], restHair.max[k]) << k;
    }
}

TEST(Character, EvaluationTakesCameraAndLightIntoTheHeadFrame) {
    const fs::path file = kit("character_eval");
    const auto c = std::make_shared<const Character>(loadCharacter(file));
    const fs::path presetFile = file.parent_path() / "kit.json";
    test::writeFileBytes(presetFile, test::testCharacterPreset("kit.glb", 1.0, R"({"head": "Head"})"));
    const Document doc = loadPreset(presetFile);
    ASSERT_EQ(doc.scene.head, std::optional<std::string>("Head"));
    const RigOptions o = rigOptions(doc, {});
    EXPECT_EQ(o.headSource, "scene.head");
    const auto rig = std::make_shared<const CharacterRig>(c, o, characterClock(*c, doc, std::nullopt));
    EvalContext ctx;
    ctx.defaultOrigin = rig->defaultOrigin();
    ctx.modelFrame = rig;
    ctx.frame = 12.0;
    const Evaluated e = evaluate(doc, ctx);
    const glm::dmat4 m = rig->modelAt(12.0);
    const glm::dvec3 eyeWorld(0.0, 1.62, 1.3);
    const glm::dvec3 want = glm::dvec3(glm::inverse(m) * glm::dvec4(eyeWorld, 1.0));
    EXPECT_NEAR(glm::length(e.scene.eye - want), 0.0, 1e-9);
    EXPECT_NEAR(glm::length(e.sphere.origin - rig->defaultOrigin()), 0.0, 1e-12);
    EXPECT_EQ(e.sceneState.model, m);
}

TEST(Character, UnknownHeadListsTheJointsAndUnmatchedHairListsTheSubMeshes) {
    const auto c = std::make_shared<const Character>(loadCharacter(kit("character_names")));
    RigOptions o;
    o.head = "Heda";
    try {
        CharacterRig rig(c, o, ShotClock{});
        ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
        const std::string m = e.what();
        EXPECT_EQ(e.diagnostics().front().where, "--head");
        EXPECT_NE(m.find("no joint named 'Heda'"), std::string::npos) << m;
        EXPECT_NE(m.find("'Hips', 'Spine', 'Neck', 'Head', 'HairBack'"), std::string::npos) << m;
    }
    RigOptions h;
    h.hair = "Fur*";
    h.hairSource = "scene.hair";
    try {
        CharacterRig rig(c, h, ShotClock{});
        ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
        const std::string m = e.what();
        EXPECT_EQ(e.diagnostics().front().where, "scene.hair");
        EXPECT_NE(m.find("'Fur*' matches no sub-mesh"), std::string::npos) << m;
        EXPECT_NE(m.find("'Hair' (material 'HairMat')"), std::string::npos) << m;
    }
    // Patterns match sub-mesh, node and material names, case-insensitively, several at once.
    h.hair = "hairmat";
    EXPECT_EQ(CharacterRig(c, h, ShotClock{}).hair(), std::vector<std::size_t>{2});
    h.hair = "F?ce, b[o]dy";
    EXPECT_EQ(CharacterRig(c, h, ShotClock{}).hair(), (std::vector<std::size_t>{0, 1}));
    RigOptions s;
    s.subMesh = "Nope";
    EXPECT_THROW(CharacterRig(c, s, ShotClock{}), InputError);
    RigOptions a;
    a.animation.animation = "Walk";
    try {
        CharacterRig rig(c, a, ShotClock{});
        ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("the file has \"Turn\""), std::string::npos) << e.what();
    }
}

TEST(Character, HairPatterns) {
    EXPECT_TRUE(matchesHairPattern("hair*", "Hair_Front"));
    EXPECT_TRUE(matchesHairPattern("*HAIR*", "Kit_hair_back"));
    EXPECT_TRUE(matchesHairPattern("Face, Hair", "hair"));
    EXPECT_TRUE(matchesHairPattern("H?ir", "Hair"));
    EXPECT_TRUE(matchesHairPattern("Hair[0-9]", "Hair3"));
    EXPECT_FALSE(matchesHairPattern("Hair[0-9]", "HairX"));
    EXPECT_TRUE(matchesHairPattern("Hair[!0-9]", "HairX"));
    EXPECT_FALSE(matchesHairPattern("Hair", "Hairband"));
    EXPECT_FALSE(matchesHairPattern("", "Hair"));
    EXPECT_TRUE(matchesHairPattern("a[b", "a[b"));
}

TEST(Character, ClockFollowsTheShotsTimingRules) {
    const auto c = loadCharacter(kit("character_clock"));
    Document doc;
    doc.setFps(24.0);
    doc.setFrameRange(FrameRange{101, 124});
    const ShotClock a = characterClock(c, doc, std::nullopt);
    EXPECT_EQ(a.startFrame, 101.0);
    EXPECT_NEAR(a.seconds(101), 0.0, 1e-12);
    EXPECT_NEAR(a.seconds(113), 0.5, 1e-12);
    const ShotClock b = characterClock(c, doc, 1.0);   // the file's own numbering from frame 1
    EXPECT_NEAR(b.seconds(1), 0.0, 1e-12);
    EXPECT_NEAR(b.seconds(25), 1.0, 1e-12);
}

// ---- presets ------------------------------------------------------------------------------------

TEST(Character, PresetsKeepHeadFrontAndHair) {
    const std::string text = test::testCharacterPreset("kit.glb", 1.0, R"({"head": "Head", "front": "-z", "hair": "Hair*"})");
    const Document doc = presetFromJson(text, "kit.json");
    EXPECT_EQ(doc.scene.head, std::optional<std::string>("Head"));
    EXPECT_EQ(doc.scene.front, std::optional<FrontAxis>(FrontAxis::MinusZ));
    EXPECT_EQ(doc.scene.hair, std::optional<std::string>("Hair*"));
    EXPECT_EQ(presetVersionFor(doc), 4);
    const std::string written = presetToJson(doc);
    EXPECT_NE(written.find("\"front\": \"-Z\""), std::string::npos) << written;
    EXPECT_EQ(presetFromJson(written, "again.json"), doc);

    const auto errorOf = [](const std::string& json) {
        try {
            (void)presetFromJson(json, "p.json");
        } catch (const InputError& e) {
            return std::string(e.what());
        }
        return std::string("(no error)");
    };
    Json j = Json::parse(text);
    j["version"] = 3;
    EXPECT_NE(errorOf(j.dump()).find("scene.head: the character's 'head' is new in version 4"), std::string::npos)
        << errorOf(j.dump());
    j["version"] = 4;
    j["scene"]["front"] = "up";
    EXPECT_NE(errorOf(j.dump()).find("scene.front: unknown front axis 'up'"), std::string::npos) << errorOf(j.dump());
    j["scene"]["front"] = "+Y";
    j["scene"]["model"] = {{"rotation", {0, 90, 0}}};
    EXPECT_NE(errorOf(j.dump()).find("scene.model: the scene has a head bone"), std::string::npos) << errorOf(j.dump());
    j["scene"].erase("model");
    j["scene"]["hair"] = "";
    EXPECT_NE(errorOf(j.dump()).find("scene.hair: must not be empty"), std::string::npos) << errorOf(j.dump());
}

// ---- the shot from the same file: its camera's lens --------------------------------------------

TEST(Character, SceneImportReadsTheCameraLensAndVrmFiles) {
    const fs::path dir = test::scratchDir("character_lens");
    const fs::path glb = test::writeTestCharacter(dir, "kit");
    test::writeVrmCopy(glb, dir / "kit.vrm", 1);
    for (const fs::path& file : {glb, dir / "kit.vrm"}) {
        SceneImportOptions so;
        so.firstFrame = 1;
        so.lastFrame = 3;
        so.node = "Head";
        const ImportedScene s = importScene(file, so);
        ASSERT_TRUE(s.lens.has_value()) << file;
        EXPECT_NEAR(s.lens->fovYDegrees, 0.5 * 180.0 / kPiD, 1e-6);
        EXPECT_NEAR(*s.lens->aspect, 4.0 / 3.0, 1e-9);
        EXPECT_NEAR(*s.lens->nearPlane, 0.05, 1e-12);
        EXPECT_NEAR(*s.lens->farPlane, 20.0, 1e-12);
        EXPECT_NEAR(s.samples[0].eye.z, 1.3, 1e-6);
        EXPECT_TRUE(s.samples[0].light.has_value());
    }
}

// ---- bad input (docs/characters.md, "Errors") ---------------------------------------------------

TEST(Character, BadSkinsAreRefusedWithTheirJsonPath) {
    // Face is mesh 1 (accessors in the order the fixture adds them).
    const auto faceAttr = [](const Json& g, const char* name) {
        return g["meshes"][1]["primitives"][0]["attributes"][name].get<int>();
    };
    {
        const fs::path f = editedKit("character_bad_joint", [&](Json& g, std::vector<std::uint8_t>& bin) {
            const int a = faceAttr(g, "JOINTS_0");
            const Json& v = g["bufferViews"][g["accessors"][static_cast<std::size_t>(a)]["bufferView"].get<std::size_t>()];
            const std::uint16_t bad = 11;
            std::memcpy(bin.data() + v["byteOffset"].get<std::size_t>() + 8 * 5, &bad, 2);   // vertex 5, slot 0
        });
        const std::string e = loadError(f);
        EXPECT_NE(e.find("meshes[1].primitives[0].attributes.JOINTS_0"), std::string::npos) << e;
        EXPECT_NE(e.find("vertex 5 refers to joint 11 but skins[0]"), std::string::npos) << e;
        EXPECT_NE(e.find("has 11 joints (index out of range)"), std::string::npos) << e;
    }
    {
        const fs::path f = editedKit("character_bad_weight", [&](Json& g, std::vector<std::uint8_t>& bin) {
            setFloat(g, bin, faceAttr(g, "WEIGHTS_0"), 3, 0, std::nanf(""), 4);
        });
        const std::string e = loadError(f);
        EXPECT_NE(e.find("meshes[1].primitives[0].attributes.WEIGHTS_0"), std::string::npos) << e;
        EXPECT_NE(e.find("vertex 3: weight 0 is not finite"), std::string::npos) << e;
    }
    {
        const fs::path f = editedKit("character_zero_weight", [&](Json& g, std::vector<std::uint8_t>& bin) {
            setFloat(g, bin, faceAttr(g, "WEIGHTS_0"), 4, 0, 0.0f, 4);
        });
        const std::string e = loadError(f);
        EXPECT_NE(e.find("vertex 4: its weights sum to 0"), std::string::npos) << e;
    }
    {
        const fs::path f = editedKit("character_singular", [&](Json& g, std::vector<std::uint8_t>& bin) {
            const int ibm = g["skins"][0]["inverseBindMatrices"].get<int>();
            for (std::size_t c = 0; c < 16; ++c) setFloat(g, bin, ibm, 3, c, c == 15 ? 1.0f : 0.0f, 16);
        });
        const std::string e = loadError(f);
        EXPECT_NE(e.find("skins[0].inverseBindMatrices"), std::string::npos) << e;
        EXPECT_NE(e.find("matrix 3 (joint nodes[4] 'Head') is singular"), std::string::npos) << e;
    }
    {
        const fs::path f = editedKit("character_short_ibm", [&](Json& g, std::vector<std::uint8_t>&) {
            g["skins"][0]["joints"].push_back(0);   // 12 joints, 11 matrices
        });
        const std::string e = loadError(f);
        EXPECT_NE(e.find("skins[0].inverseBindMatrices"), std::string::npos) << e;
        EXPECT_NE(e.find("11 matrices for 12 joints"), std::string::npos) << e;
    }
    {
        const fs::path f = editedKit("character_outside", [&](Json& g, std::vector<std::uint8_t>&) {
            g["nodes"].push_back({{"name", "Stray"}});
            g["skins"][0]["joints"][10] = g["nodes"].size() - 1;
        });
        const std::string e = loadError(f);
        EXPECT_NE(e.find("skins[0].joints[10]"), std::string::npos) << e;
        EXPECT_NE(e.find("nodes[17] 'Stray' is not in the scene"), std::string::npos) << e;
    }
    {
        const fs::path f = editedKit("character_cycle", [&](Json& g, std::vector<std::uint8_t>&) {
            g["nodes"][5]["children"] = Json::array({2});   // HairBack -> Spine: Spine .. HairBack loop
            g["nodes"][1]["children"] = Json::array();      // Hips no longer Spine's parent
        });
        const std::string e = loadError(f);
        EXPECT_NE(e.find("the node hierarchy has a cycle"), std::string::npos) << e;
        EXPECT_NE(e.find("a joint of skins[0]"), std::string::npos) << e;
    }
}

TEST(Character, MorphTargetsWhoseCountsDoNotMatchAreRefused) {
    {
        const fs::path f = editedKit("character_morph_weights", [&](Json& g, std::vector<std::uint8_t>&) {
            g["meshes"][1]["weights"] = Json::array({0.0});
        });
        const std::string e = loadError(f);
        EXPECT_NE(e.find("meshes[1].weights: has 1 weights for 2 morph targets"), std::string::npos) << e;
    }
    {
        const fs::path f = editedKit("character_morph_prims", [&](Json& g, std::vector<std::uint8_t>&) {
            Json p = g["meshes"][1]["primitives"][0];
            p["targets"].erase(1);
            g["meshes"][1]["primitives"].push_back(p);
        });
        const std::string e = loadError(f);
        EXPECT_NE(e.find("meshes[1].primitives[1].targets: has 1 morph targets but primitives[0] has 2"), std::string::npos) << e;
    }
    {
        const fs::path f = editedKit("character_morph_anim", [&](Json& g, std::vector<std::uint8_t>&) {
            g["meshes"][1]["primitives"][0]["targets"].erase(1);
            g["meshes"][1]["weights"] = Json::array({0.0});
            g["meshes"][1]["extras"]["targetNames"] = Json::array({"smile"});
        });
        const std::string e = loadError(f);
        EXPECT_NE(e.find("animations[0].samplers[2].output"), std::string::npos) << e;
        EXPECT_NE(e.find("24 keys of 1 morph weights need 24 (the counts do not match)"), std::string::npos) << e;
    }
    {
        const fs::path f = editedKit("character_morph_count", [&](Json& g, std::vector<std::uint8_t>&) {
            g["meshes"][1]["primitives"][0]["targets"][0]["POSITION"] = g["meshes"][0]["primitives"][0]["attributes"]["POSITION"];
        });
        const std::string e = loadError(f);
        EXPECT_NE(e.find("meshes[1].primitives[0].targets[0].POSITION"), std::string::npos) << e;
        EXPECT_NE(e.find("elements but POSITION has"), std::string::npos) << e;
    }
}

// ---- glint bake follows the head ---------------------------------------------------------------

TEST(Character, BakeTakesTheViewInTheHeadFrame) {
    const fs::path file = kit("character_bake");
    const fs::path dir = file.parent_path();
    test::writeFileBytes(dir / "head.json", test::testCharacterPreset("kit.glb", 1.0, R"({"head": "Head"})"));
    test::writeFileBytes(dir / "still.json", test::testCharacterPreset("kit.glb", 1.0));
    const auto bake = [&](const std::string& preset, const std::string& extra) {
        return test::runCommand(std::string(GLINT_CLI_PATH) + " bake " + (dir / preset).string() +
                                " --size 32 --layout hcross -q --frames 1,12 " + extra);
    };
    ASSERT_EQ(bake("head.json", "--out " + (dir / "h.####.png").string()).code, 0);
    ASSERT_EQ(bake("still.json", "--out " + (dir / "s.####.png").string()).code, 0);
    // The head turns by 60 degrees between frames 1 and 12: the eye's direction in the head
    // frame turns, and the spot that follows it moves on the cube map.
    const auto pixels = [&](const char* name) { return readStoredImage(dir / name).pixels; };
    EXPECT_TRUE(pixels("h.0001.png") != pixels("h.0012.png"));
    // Without the head the world is the model frame: nothing moves in it.
    EXPECT_TRUE(pixels("s.0001.png") == pixels("s.0012.png"));
    const auto both = bake("head.json", "--scene " + file.string() + " --scene-node Neck --out " + (dir / "x.####.png").string());
    EXPECT_EQ(both.code, 2) << both.output;
    EXPECT_NE(both.output.find("--scene-node"), std::string::npos) << both.output;
}

// ---- glint export and glint fit bind the character as bake and render do ----------------------

namespace {

// The rig glint render binds the preset's character with (no command-line choices).
std::shared_ptr<const CharacterRig> presetRig(const fs::path& preset) {
    const Document doc = loadPreset(preset);
    const auto c = std::make_shared<const Character>(loadCharacter(resolveMeshPath(doc, preset)));
    return std::make_shared<const CharacterRig>(c, rigOptions(doc, {}), characterClock(*c, doc, std::nullopt));
}

}  // namespace

// The exported package's O and model frame are the head's (the hair's bind-pose centre in
// the head frame, the head's turning transform), as glint render and bake evaluate them, not
// the centre of the mesh's box in the world: for a character with scene.head and for a VRM
// 0.x copy that faces -Z and finds its head from the humanoid (the front turns O too).
TEST(Character, ExportTakesOAndTheHeadFrameAsRenderDoes) {
    const fs::path glb = kit("character_export_o");
    const fs::path dir = glb.parent_path();
    test::writeFileBytes(dir / "head.json", test::testCharacterPreset("kit.glb", 1.0, R"({"head": "Head"})"));
    test::TestCharacterOptions back;
    back.faceMinusZ = true;
    test::writeVrmCopy(test::writeTestCharacter(dir, "back", back), dir / "back.vrm", 0);
    test::writeFileBytes(dir / "vrm.json", test::testCharacterPreset("back.vrm", 1.0, R"({"camera": {"eye": [0, 1.62, -1.3], "target": [0, 1.62, 0]}})"));
    for (const char* name : {"head", "vrm"}) {
        SCOPED_TRACE(name);
        const fs::path preset = dir / (std::string(name) + ".json");
        const fs::path out = dir / (std::string(name) + "_pkg");
        const auto run = test::runCommand(std::string(GLINT_CLI_PATH) + " export " + preset.string() + " --target glsl --frames 1,12 -q --out " +
                                          out.string());
        ASSERT_EQ(run.code, 0) << run.output;
        const Json params = Json::parse(test::readFileBytes(out / "glint_params.json"));
        const auto rig = presetRig(preset);
        ASSERT_TRUE(rig->headNode().has_value());
        const glm::dvec3 o = rig->defaultOrigin();
        // The box's centre is far from it: the head is offset from the middle of the mesh.
        EXPECT_GT(glm::length(o - boundingBox(rig->character().mesh).centre()), 0.3);
        ASSERT_EQ(params.at("frames").size(), 2u);
        for (const Json& f : params.at("frames")) {
            const int frame = f.at("frame").get<int>();
            for (int k = 0; k < 3; ++k) EXPECT_NEAR(f.at("origin")[static_cast<std::size_t>(k)].get<double>(), o[k], 1e-6) << "frame " << frame;
            const glm::dmat4 m = rig->modelAt(frame);
            for (int c = 0; c < 4; ++c)
                for (int r = 0; r < 4; ++r) EXPECT_NEAR(f.at("model_matrix")[static_cast<std::size_t>(c * 4 + r)].get<double>(), m[c][r], 1e-6) << "frame " << frame;
        }
        // The head has turned between the two frames: the model frame follows it.
        EXPECT_GT(std::abs(params["frames"][0]["model_matrix"][0].get<double>() - params["frames"][1]["model_matrix"][0].get<double>()), 0.1);
    }
}

// glint fit measures the poses from the head frame's O: poses made by known weights around
// the character's O are fitted back exactly (with the box centre they would not be).
TEST(Character, FitTakesOAsRenderDoes) {
    const fs::path glb = kit("character_fit_o");
    const fs::path dir = glb.parent_path();
    test::writeFileBytes(dir / "head.json", test::testCharacterPreset("kit.glb", 1.0, R"({"head": "Head"})"));
    Document doc = loadPreset(dir / "head.json");
    const auto rig = presetRig(dir / "head.json");
    const EvalContext ctx = characterContext(rig, (dir / "head.json").string());
    const glm::dvec3 o = rig->defaultOrigin();
    const std::array<double, 4> w = {0.7, 0.3, 0.6, 0.2};
    std::vector<Pose> poses;
    for (const test::View& v : test::fourViews()) {
        const Light light = v.light.kind == Light::Kind::Point ? Light::point(o + (v.light.position - test::kO)) : v.light;
        glm::dvec2 anchor = v.anchor;
        anchor.y = 0.64;   // inside the ring band
        poses.push_back(test::poseFrom(doc, test::around(o, v.az, v.el, 2.0), light, anchor, w, ctx, "ring"));
    }
    doc.setPoses("ring", poses);
    savePreset(doc, dir / "posed.json");
    const auto run = test::runCommand(std::string(GLINT_CLI_PATH) + " fit " + (dir / "posed.json").string() + " --layer ring --json");
    ASSERT_EQ(run.code, 0) << run.output;
    const Json j = Json::parse(run.output);
    EXPECT_NEAR(j.at("weights").at("alpha_view").get<double>(), 0.7, 1e-4) << run.output;
    EXPECT_NEAR(j.at("weights").at("alpha_light").get<double>(), 0.3, 1e-4) << run.output;
    EXPECT_NEAR(j.at("weights").at("beta_view").get<double>(), 0.6, 1e-4) << run.output;
    EXPECT_NEAR(j.at("weights").at("beta_light").get<double>(), 0.2, 1e-4) << run.output;
    EXPECT_LT(j.at("rms").get<double>(), 1e-6);
    // Fitted around the mesh box's centre instead, the same poses are not reached.
    EvalContext box;
    box.defaultOrigin = boundingBox(rig->character().mesh).centre();
    EXPECT_GT(fitPoses(loadPreset(dir / "posed.json"), "ring", box).rms, 1e-3);
}
