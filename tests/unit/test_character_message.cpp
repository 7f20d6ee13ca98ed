// The bytes a Character travels in from Assimp's reading process to Glint's
// (core/src/io/character_message.hpp, assimp_process.cpp): a character arrives whole, and
// a message cut short, padded or describing a character that does not hold together is
// refused with the reason, never read past its end.
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "character_fixture.hpp"
#include "glint/io/character.hpp"
#include "io/character_message.hpp"
#include "test_support.hpp"

using namespace glint;
using namespace glint::detail;

namespace {

std::string bytesOf(const Character& c) {
    MessageWriter w;
    writeCharacter(w, c);
    return w.bytes;
}

// The test character as loaded (through the reading process), with what the fixture does
// not have added: warnings, morph normal offsets and an animation of morph weights.
Character fullCharacter() {
    Character c = loadCharacter(test::writeTestCharacter(test::scratchDir("character_message"), "kit", {}));
    c.mesh.warnings = {"first warning", "second"};
    // An embedded image, as a GLB's bufferView gives one (any bytes: the message does not decode).
    c.mesh.images.push_back(EmbeddedImage{"", "embedded texture 0", "png", std::make_shared<const std::string>(std::string("\x89PNG\0\1\2", 7))});
    c.mesh.subMeshes[0].baseColorImage = 0;
    MorphTarget t;
    t.name = "smile";
    t.subMesh = 1;
    t.firstVertex = c.mesh.triangles[c.mesh.subMeshes[1].firstTriangle].x;
    t.vertexCount = 2;
    t.positionDeltas = {{0.1f, 0.2f, 0.3f}, {-1.0f, 0.0f, 2.5f}};
    t.normalDeltas = {{0.0f, 0.5f, 0.0f}, {0.25f, 0.0f, 0.0f}};
    t.node = c.subMeshNodes[1];
    t.slot = 0;
    t.defaultWeight = 0.75f;
    c.skin.morphs.push_back(t);
    CharacterAnimation a;
    a.name = "blink";
    a.morphs.push_back(MorphChannel{c.subMeshNodes[1], {0.0, 0.5, 1.25}, {{0.0f}, {1.0f}, {0.5f}}});
    NodeChannel n;
    n.node = c.nodes.size() - 1;
    n.position = {{0.0, {0, 1, 2}}, {2.0, {3, 4, 5}}};
    n.rotation = {{1.0, glm::dquat(0.5, 0.5, 0.5, 0.5)}};
    a.nodes.push_back(n);
    c.animations.push_back(a);
    return c;
}

std::string readBack(const std::string& bytes, Character& out) {
    MessageReader r(bytes, 0);
    return readCharacter(r, out);
}

}  // namespace

TEST(CharacterMessage, ACharacterArrivesWhole) {
    const Character c = fullCharacter();
    ASSERT_TRUE(c.isSkinned());
    ASSERT_GE(c.mesh.subMeshes.size(), 2u);
    ASSERT_FALSE(c.animations.empty());
    const std::string bytes = bytesOf(c);
    Character back;
    ASSERT_EQ(readBack(bytes, back), "");
    // Every field that travels (character_message.cpp checks the list against the
    // structs' sizes): the same bytes again from what arrived.
    EXPECT_EQ(bytesOf(back), bytes);
    // And a few by value, so that an encoding that drops a field on both sides shows.
    EXPECT_EQ(back.mesh.positions, c.mesh.positions);
    EXPECT_EQ(back.mesh.uvs, c.mesh.uvs);
    ASSERT_EQ(back.mesh.subMeshes.size(), c.mesh.subMeshes.size());
    for (std::size_t k = 0; k < c.mesh.subMeshes.size(); ++k) {
        EXPECT_EQ(back.mesh.subMeshes[k].name, c.mesh.subMeshes[k].name);
        EXPECT_EQ(back.mesh.subMeshes[k].material, c.mesh.subMeshes[k].material);
        EXPECT_EQ(back.mesh.subMeshes[k].node, c.mesh.subMeshes[k].node);
        EXPECT_EQ(back.mesh.subMeshes[k].baseColor, c.mesh.subMeshes[k].baseColor);
        EXPECT_EQ(back.mesh.subMeshes[k].baseColorImage, c.mesh.subMeshes[k].baseColorImage);
    }
    ASSERT_EQ(back.mesh.images.size(), 1u);
    EXPECT_EQ(back.mesh.images[0].where, "embedded texture 0");
    EXPECT_EQ(back.mesh.images[0].format, "png");
    EXPECT_EQ(*back.mesh.images[0].bytes, *c.mesh.images[0].bytes);
    EXPECT_EQ(back.mesh.warnings, c.mesh.warnings);
    ASSERT_EQ(back.skin.joints.size(), c.skin.joints.size());
    EXPECT_EQ(back.skin.joints.back().inverseBind, c.skin.joints.back().inverseBind);
    EXPECT_EQ(back.skin.joints.back().fromSkin, c.skin.joints.back().fromSkin);
    EXPECT_EQ(back.skin.influences.size(), c.skin.influences.size());
    EXPECT_EQ(back.skin.influences[0].weights, c.skin.influences[0].weights);
    ASSERT_EQ(back.skin.morphs.size(), c.skin.morphs.size());
    EXPECT_EQ(back.skin.morphs.back().normalDeltas, c.skin.morphs.back().normalDeltas);
    EXPECT_EQ(back.skin.morphs.back().defaultWeight, 0.75f);
    ASSERT_EQ(back.nodes.size(), c.nodes.size());
    for (std::size_t k = 0; k < c.nodes.size(); ++k) {
        EXPECT_EQ(back.nodes[k].name, c.nodes[k].name);
        EXPECT_EQ(back.nodes[k].parent, c.nodes[k].parent);
        EXPECT_EQ(back.nodes[k].rest, c.nodes[k].rest);
    }
    ASSERT_EQ(back.animations.size(), c.animations.size());
    EXPECT_EQ(back.animations.back().morphs[0].weights, c.animations.back().morphs[0].weights);
    EXPECT_EQ(back.animations.back().nodes[0].rotation[0].value, c.animations.back().nodes[0].rotation[0].value);
}

TEST(CharacterMessage, CutShortPaddedOrInconsistentMessagesAreRefused) {
    const std::string bytes = bytesOf(fullCharacter());
    // Every cut: the reader stops at the end (the sanitizer pass watches it read).
    for (std::size_t n = 0; n < bytes.size(); n += 1 + n / 64) {
        Character c;
        EXPECT_EQ(readBack(bytes.substr(0, n), c), "it ends before the character does") << n;
    }
    Character c;
    EXPECT_EQ(readBack(bytes + "x", c), "it has bytes after the character");

    // A well-formed message of a character that does not hold together.
    Character bad = fullCharacter();
    bad.skin.influences[3].joints[0] = static_cast<std::uint16_t>(bad.skin.joints.size());
    EXPECT_EQ(readBack(bytesOf(bad), c), "a vertex refers to a joint past the last");
    bad = fullCharacter();
    bad.mesh.triangles[0].y = static_cast<unsigned>(bad.mesh.positions.size());
    EXPECT_EQ(readBack(bytesOf(bad), c), "a triangle refers to a vertex past the last");
    bad = fullCharacter();
    bad.nodes[1].parent = 5;
    EXPECT_EQ(readBack(bytesOf(bad), c), "a node's parent does not come before it");
    bad = fullCharacter();
    bad.animations.back().morphs[0].times = {1.0, 0.5, 2.0};
    EXPECT_EQ(readBack(bytesOf(bad), c), "animation 'blink' has keys that are not finite or not in time order");
    bad = fullCharacter();
    bad.skin.morphs.back().positionDeltas.pop_back();
    EXPECT_EQ(readBack(bytesOf(bad), c), "morph target 'smile' has not one offset per vertex");
    bad = fullCharacter();
    bad.mesh.subMeshes[1].baseColorImage = 1;
    EXPECT_EQ(readBack(bytesOf(bad), c), "sub-mesh '" + bad.mesh.subMeshes[1].name + "' uses an embedded image past the last");
    bad = fullCharacter();
    bad.mesh.images[0].bytes = std::make_shared<const std::string>();
    EXPECT_EQ(readBack(bytesOf(bad), c), "an embedded image (embedded texture 0) has no bytes");
}
