// Compound document edits of the node editor: rename, extract (copy) and merge (paste).
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "glint/graph/edit_ops.hpp"
#include "glint/graph/preset.hpp"
#include "graph_test_support.hpp"

using namespace glint;

TEST(EditOps, RenameKeepsConnectionsOrderCurvesAndOutput) {
    Document d = test::chainDocument();
    d.addNode("b", "highlight", glm::dvec2(10.0, 20.0));
    d.connect({"b", "layer", "sphere", "layers"}, 0);   // b below a
    d.setParam("b", "alpha_view", 0.5);
    d.setKey("b", "alpha_view", 1.0, 0.25);
    d.output = "shade";
    renameNode(d, "b", "rim");
    renameNode(d, "shade", "final");

    ASSERT_EQ(d.nodes().size(), 4u);
    EXPECT_EQ(d.nodes()[3].id, "rim");
    EXPECT_EQ(d.nodes()[2].id, "final");
    EXPECT_EQ(d.nodes()[3].position, glm::dvec2(10.0, 20.0));
    EXPECT_EQ(std::get<double>(*d.param("rim", "alpha_view")), 0.5);
    ASSERT_NE(d.curve("rim", "alpha_view"), nullptr);
    EXPECT_EQ(d.curve("rim", "alpha_view")->keys().front().value, 0.25);
    const auto layers = d.inputsOf("sphere", "layers");
    ASSERT_EQ(layers.size(), 2u);
    EXPECT_EQ(layers[0].fromNode, "rim");
    EXPECT_EQ(layers[1].fromNode, "a");
    EXPECT_EQ(d.inputsOf("final", "environment").size(), 1u);
    EXPECT_EQ(d.output, std::optional<std::string>("final"));

    // Renaming back gives the same document.
    renameNode(d, "rim", "b");
    renameNode(d, "final", "shade");
    Document again = test::chainDocument();
    again.addNode("b", "highlight", glm::dvec2(10.0, 20.0));
    again.connect({"b", "layer", "sphere", "layers"}, 0);
    again.setParam("b", "alpha_view", 0.5);
    again.setKey("b", "alpha_view", 1.0, 0.25);
    again.output = "shade";
    EXPECT_TRUE(d == again);
}

TEST(EditOps, RenameRefusesBadAndTakenIdsAndChangesNothing) {
    Document d = test::chainDocument();
    const Document before = d;
    EXPECT_TRUE(checkRenameNode(d, "a", "sphere").has_value());
    EXPECT_TRUE(checkRenameNode(d, "a", "9lives").has_value());
    EXPECT_TRUE(checkRenameNode(d, "nope", "x").has_value());
    EXPECT_FALSE(checkRenameNode(d, "a", "a").has_value());
    EXPECT_THROW(renameNode(d, "a", "sphere"), InputError);
    EXPECT_THROW(renameNode(d, "a", "has space"), InputError);
    EXPECT_TRUE(d == before);
}

TEST(EditOps, ExtractKeepsInnerConnectionsAndRoundTripsThroughJson) {
    Document d = test::chainDocument();
    d.setPosition("a", glm::dvec2(1.0, 2.0));
    d.setKey("a", "beta_view", 5.0, 1.0);
    const std::vector<std::string> ids{"a", "sphere"};
    const Document part = extractNodes(d, ids);
    ASSERT_EQ(part.nodes().size(), 2u);
    ASSERT_EQ(part.connections().size(), 1u);
    EXPECT_EQ(part.connections()[0], (Connection{"a", "layer", "sphere", "layers"}));

    const Document back = presetFromJson(presetToJson(part), "clipboard");
    EXPECT_TRUE(back == part);
}

TEST(EditOps, MergeRenamesCollidingIdsOffsetsPositionsAndIsAllOrNothing) {
    Document d = test::chainDocument();
    d.setPosition("a", glm::dvec2(1.0, 2.0));
    const std::vector<std::string> ids{"a", "sphere"};
    const Document part = extractNodes(d, ids);

    const auto added = mergeNodes(d, part, glm::dvec2(30.0, 40.0));
    EXPECT_EQ(added, (std::vector<std::string>{"a_2", "sphere_2"}));
    ASSERT_EQ(d.nodes().size(), 5u);
    EXPECT_EQ(d.findNode("a_2")->position, glm::dvec2(31.0, 42.0));
    EXPECT_FALSE(d.findNode("sphere_2")->position.has_value());
    ASSERT_EQ(d.inputsOf("sphere_2", "layers").size(), 1u);
    EXPECT_EQ(d.inputsOf("sphere_2", "layers")[0].fromNode, "a_2");
    EXPECT_EQ(d.inputsOf("sphere", "layers").size(), 1u);   // the original is untouched

    // Into an empty document the ids are kept.
    Document empty;
    EXPECT_EQ(mergeNodes(empty, part), (std::vector<std::string>{"a", "sphere"}));

    // Unknown types are refused and nothing is added.
    NodeTypeRegistry withPass = test::registryWithPassNode();
    Document other(withPass);
    other.addNode("p", "pass");
    Document target = test::chainDocument();
    const Document before = target;
    EXPECT_THROW(mergeNodes(target, other), InputError);
    EXPECT_TRUE(target == before);
}
