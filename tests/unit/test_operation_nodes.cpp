// The operation nodes (translate, rotate, scale, split, square; docs/operations.md) in
// documents: evaluation into LayerSpec::ops, insertion into a layer's chain, keys, preset
// round trips, their errors, and the bake they lead to.
#include <gtest/gtest.h>
#include <gmock/gmock.h>

#include "glint/bake/baker.hpp"
#include "glint/graph/edit_ops.hpp"
#include "glint/graph/evaluate.hpp"
#include "glint/graph/preset.hpp"
#include "test_support.hpp"

namespace glint {
namespace {

using ::testing::HasSubstr;

Document angelRing() { return loadPreset(test::sourceResourceDir() / "presets" / "angel_ring.json"); }

EvalContext at(double frame) {
    EvalContext c;
    c.frame = frame;
    c.defaultOrigin = glm::dvec3(0.0, 1.55, 0.0);
    return c;
}

std::string refusal(const std::function<void()>& fn) {
    try {
        fn();
    } catch (const InputError& e) {
        return e.diagnostics().front().format();
    }
    return "(no error)";
}

// The bundled ring with a rotate and a split after it, the split's gap keyed from 0 at
// frame 1 to 0.05 at frame 24 (the walk-through).
Document ringWithRotateAndSplit() {
    Document d = angelRing();
    d.addNode("rotate", std::string(node_types::kRotate));
    EXPECT_TRUE(insertLayerOperation(d, "rotate", "ring"));
    d.addNode("split", std::string(node_types::kSplit));
    EXPECT_TRUE(insertLayerOperation(d, "split", "rotate"));
    d.setParam("rotate", "angle", 12.0);
    d.setParam("split", "angle", 90.0);
    d.setKey("split", "gap", 1.0, 0.0);
    d.setKey("split", "gap", 24.0, 0.05);
    return d;
}

TEST(OperationNodes, InsertGoesIntoTheChainWithThePivotOnTheShape) {
    Document d = angelRing();
    d.addNode("rotate", std::string(node_types::kRotate));
    ASSERT_TRUE(insertLayerOperation(d, "rotate", "ring"));
    const auto into = d.inputsOf("sphere", "layers");
    ASSERT_EQ(into.size(), 1u);
    EXPECT_EQ(into[0].fromNode, "rotate");
    ASSERT_EQ(d.inputsOf("rotate", "layer").size(), 1u);
    EXPECT_EQ(d.inputsOf("rotate", "layer")[0].fromNode, "ring");
    // The pivot: the centre of the ring's control points' rectangle.
    const Shape s = std::get<Shape>(*d.param("ring", "shape"));
    double uMin = 1e9, uMax = -1e9, vMin = 1e9, vMax = -1e9;
    for (const auto& o : s.outlines)
        for (const auto& p : o.points) {
            uMin = std::min(uMin, p.uv.x);
            uMax = std::max(uMax, p.uv.x);
            vMin = std::min(vMin, p.uv.y);
            vMax = std::max(vMax, p.uv.y);
        }
    EXPECT_DOUBLE_EQ(std::get<double>(*d.param("rotate", "pivot_u")), 0.5 * (uMin + uMax));
    EXPECT_DOUBLE_EQ(std::get<double>(*d.param("rotate", "pivot_v")), 0.5 * (vMin + vMax));
    EXPECT_EQ(*layerSourceOf(d, "rotate"), "ring");
    // Not an operation, or already connected: nothing changes.
    const Document before = d;
    EXPECT_FALSE(insertLayerOperation(d, "sphere", "ring"));
    EXPECT_FALSE(insertLayerOperation(d, "rotate", "ring"));
    EXPECT_EQ(presetToJson(d), presetToJson(before));
}

TEST(OperationNodes, InsertKeepsTheLayerOrder) {
    Document d = angelRing();
    d.addNode("top", std::string(node_types::kHighlight));
    d.setParam("top", "shape", *d.param("ring", "shape"));
    d.connect({"top", "layer", "sphere", "layers"});
    d.addNode("sq", std::string(node_types::kSquare));
    ASSERT_TRUE(insertLayerOperation(d, "sq", "ring"));   // the bottom layer
    const auto into = d.inputsOf("sphere", "layers");
    ASSERT_EQ(into.size(), 2u);
    EXPECT_EQ(into[0].fromNode, "sq");
    EXPECT_EQ(into[1].fromNode, "top");
}

TEST(OperationNodes, EvaluateIntoTheLayersOperationsInOrder) {
    const Document d = ringWithRotateAndSplit();
    const Evaluated first = evaluate(d, at(1.0));
    ASSERT_EQ(first.sphere.layers.size(), 1u);
    const LayerSpec& l = first.sphere.layers[0];
    EXPECT_EQ(l.name, "ring");   // the layer keeps the highlight's name
    ASSERT_EQ(l.ops.size(), 2u);
    EXPECT_EQ(l.ops[0].kind, LayerOpKind::Rotate);
    EXPECT_EQ(l.ops[0].node, "rotate");
    EXPECT_EQ(l.ops[0].angle, 12.0);
    EXPECT_EQ(l.ops[1].kind, LayerOpKind::Split);
    EXPECT_EQ(l.ops[1].angle, 90.0);
    EXPECT_EQ(l.ops[1].gap, 0.0);
    EXPECT_EQ(evaluate(d, at(24.0)).sphere.layers[0].ops[1].gap, 0.05);
    const double mid = evaluate(d, at(12.0)).sphere.layers[0].ops[1].gap;
    EXPECT_GT(mid, 0.0);
    EXPECT_LT(mid, 0.05);
    // The operations are the only difference from the ring alone.
    LayerSpec plain = evaluate(angelRing(), at(12.0)).sphere.layers[0];
    LayerSpec withOps = evaluate(d, at(12.0)).sphere.layers[0];
    withOps.ops.clear();
    EXPECT_EQ(plain.shape, withOps.shape);
    EXPECT_EQ(plain.color, withOps.color);
}

TEST(OperationNodes, PresetRoundTripKeepsNodesWiresAndKeys) {
    const Document d = ringWithRotateAndSplit();
    const std::string text = presetToJson(d);
    EXPECT_EQ(presetVersionFor(d), 2);
    const Document back = presetFromJson(text, "ops.json");
    EXPECT_EQ(presetToJson(back), text);
    for (double f : {1.0, 7.5, 24.0}) {
        const auto a = evaluate(d, at(f)).sphere.layers[0].ops;
        const auto b = evaluate(back, at(f)).sphere.layers[0].ops;
        EXPECT_EQ(a, b) << f;
    }
    EXPECT_TRUE(validatePresetText(text, "ops.json").empty());
}

TEST(OperationNodes, BakeMovesWithTheKeysAndEqualsThePlainRingAtRest) {
    const Document d = ringWithRotateAndSplit();
    Document rest = d;
    rest.setParam("rotate", "angle", 0.0);   // with the gap at 0 on frame 1, both are at rest
    Baker baker({1, 0});
    const auto bake = [&](const Document& doc, double f) {
        const Evaluated e = evaluate(doc, at(f));
        return baker.bakeLatLong(e.sphere, e.scene, 128, 64).rgba;
    };
    EXPECT_EQ(bake(rest, 1.0), bake(angelRing(), 1.0));   // operations at rest change no bit
    EXPECT_NE(bake(d, 1.0), bake(angelRing(), 1.0));      // the 12 degree turn
    const auto f1 = bake(d, 1.0), f24 = bake(d, 24.0);
    EXPECT_NE(f1, f24);
    // The gap empties texels: at frame 24 the ring covers less.
    const auto coverage = [](const std::vector<float>& px) {
        double sum = 0.0;
        for (std::size_t i = 3; i < px.size(); i += 4) sum += static_cast<double>(px[i]);
        return sum;
    };
    EXPECT_LT(coverage(f24), coverage(f1));
}

TEST(OperationNodes, ErrorsNameTheNodeAndTheChannel) {
    Document d = angelRing();
    d.addNode("turn", std::string(node_types::kRotate));
    // Unconnected: a clear error only when it is on a sphere's way.
    EXPECT_EQ(refusal([&] { (void)evaluate(d, at(1.0)); }), "(no error)");
    d.disconnect({"ring", "layer", "sphere", "layers"});
    d.connect({"turn", "layer", "sphere", "layers"});
    EXPECT_THAT(refusal([&] { (void)evaluate(d, at(1.0)); }),
                HasSubstr("nodes[3]: rotate 'turn': input 'layer' is not connected"));
    d.connect({"ring", "layer", "turn", "layer"});
    EXPECT_EQ(refusal([&] { (void)evaluate(d, at(1.0)); }), "(no error)");
    // A key outside the parameter's range is refused, naming it.
    d.setKey("turn", "angle", 1.0, 0.0);
    EXPECT_THAT(refusal([&] { d.setKey("turn", "angle", 10.0, 5000.0); }),
                HasSubstr("turn.angle: key 1 (frame 10): angle: must be in [-3600, 3600], got 5000"));
    d.setKey("turn", "angle", 10.0, 90.0);
    EXPECT_TRUE(checkFrames(d, at(1.0), 1, 10).empty());
    // A scale of zero can't be set.
    d.addNode("flat", std::string(node_types::kScale));
    EXPECT_THROW(d.setParam("flat", "scale", 0.0), InputError);
}

TEST(OperationNodes, ALayerHasAtMostSixteenOperations) {
    Document d = angelRing();
    std::string last = "ring";
    for (std::size_t i = 0; i <= limits::kMaxLayerOps; ++i) {
        const std::string id = "t" + std::to_string(i);
        d.addNode(id, std::string(node_types::kTranslate));
        ASSERT_TRUE(insertLayerOperation(d, id, last));
        last = id;
    }
    EXPECT_THAT(refusal([&] { (void)evaluate(d, at(1.0)); }), HasSubstr("translate 't16': layer 'ring' already has 16 operations"));
}

TEST(OperationNodes, TheOutputRuleIsOneFunction) {
    Document d = ringWithRotateAndSplit();
    const OutputNodes out = outputNodes(d);
    EXPECT_EQ(out.output, "shade");
    EXPECT_EQ(*out.shading, "shade");
    EXPECT_EQ(*out.sphere, "sphere");
    const Evaluated e = evaluate(d, at(1.0));
    EXPECT_EQ(e.sphereNode, *out.sphere);
    EXPECT_EQ(*e.shadingNode, *out.shading);
    d.output = "sphere";
    EXPECT_EQ(outputNodes(d).output, "sphere");
    EXPECT_FALSE(outputNodes(d).shading);
    d.output = "split";   // an operation can't be the output
    EXPECT_FALSE(findOutputNodes(d));
    EXPECT_THAT(refusal([&] { (void)outputNodes(d); }), HasSubstr("can't be the output"));
    EXPECT_THAT(refusal([&] { (void)evaluate(d, at(1.0)); }), HasSubstr("can't be the output"));
}

}  // namespace
}  // namespace glint
