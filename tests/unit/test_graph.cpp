// The document graph: node type registry, editing operations (add, connect, params)
// and evaluation into SphereSpec / ShadingSpec / SceneSpec.
#include <limits>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "glint/graph/document.hpp"
#include "glint/graph/evaluate.hpp"
#include "glint/graph/node_type.hpp"
#include "graph_test_support.hpp"

using namespace glint;
using ::testing::HasSubstr;

namespace {

// The message of the InputError that `fn` throws ("" if it throws none).
template <class F>
std::string refusal(F&& fn) {
    try {
        fn();
    } catch (const InputError& e) {
        return e.diagnostics().front().message;
    }
    return {};
}

Shape square(double u0, double v0, double size) {
    Shape s;
    s.outlines.push_back({{{{u0, v0}}, {{u0 + size, v0}}, {{u0 + size, v0 + size}}, {{u0, v0 + size}}}});
    return s;
}

Document chain() { return test::chainDocument(); }

}  // namespace

// --- registry ----------------------------------------------------------------------------

TEST(GraphRegistry, BuiltinTypesAreTheThreeStepsAndTheOperations) {
    const auto& r = builtinNodeTypes();
    EXPECT_EQ(r.names(), (std::vector<std::string>{"highlight", "guide_sphere", "toon_shading", "translate", "rotate",
                                                   "scale", "split", "square", "bend"}));
    for (const auto& t : r.types()) EXPECT_TRUE(t.evaluate) << t.name;

    const NodeType* h = r.find("highlight");
    ASSERT_NE(h, nullptr);
    EXPECT_EQ(h->category, "Highlight");
    EXPECT_FALSE(h->displayName.empty());
    EXPECT_FALSE(h->description.empty());
    ASSERT_EQ(h->outputs.size(), 1u);
    EXPECT_EQ(h->outputs[0].type, PortType::Layer);
    EXPECT_TRUE(h->inputs.empty());
    std::vector<std::string> names;
    for (const auto& p : h->params) names.push_back(p.name);
    EXPECT_EQ(names, (std::vector<std::string>{"shape", "alpha_view", "alpha_light", "beta_view", "beta_light",
                                               "dv_min", "dv_max", "color", "intensity", "softness", "blend"}));
    EXPECT_EQ(std::get<double>(*h->param("alpha_view")->defaultValue), 0.0);
    EXPECT_EQ(std::get<double>(*h->param("dv_min")->defaultValue), -1.0);
    EXPECT_EQ(std::get<double>(*h->param("dv_max")->defaultValue), 1.0);
    EXPECT_EQ(std::get<double>(*h->param("intensity")->defaultValue), 1.0);
    EXPECT_EQ(std::get<double>(*h->param("softness")->defaultValue), 0.004);
    EXPECT_EQ(*h->param("softness")->max, 0.5);
    EXPECT_EQ(std::get<glm::dvec3>(*h->param("color")->defaultValue), glm::dvec3(1.0));
    EXPECT_EQ(*h->param("color")->min, 0.0);
    EXPECT_EQ(h->param("color")->kind, ParamKind::Color);
    EXPECT_EQ(std::get<std::string>(*h->param("blend")->defaultValue), "add");
    EXPECT_EQ(h->param("blend")->choices, (std::vector<std::string>{"add", "screen", "over"}));
    for (const auto& p : h->params) EXPECT_FALSE(p.description.empty()) << p.name;

    const NodeType* g = r.find("guide_sphere");
    ASSERT_NE(g, nullptr);
    EXPECT_EQ(g->category, "Sphere");
    ASSERT_EQ(g->inputs.size(), 1u);
    EXPECT_EQ(g->inputs[0].name, "layers");
    EXPECT_TRUE(g->inputs[0].multi);
    EXPECT_EQ(g->inputs[0].type, PortType::Layer);
    EXPECT_EQ(g->outputs.at(0).type, PortType::Cubemap);
    EXPECT_FALSE(g->param("center")->defaultValue.has_value());

    const NodeType* t = r.find("toon_shading");
    ASSERT_NE(t, nullptr);
    EXPECT_EQ(t->category, "Shading");
    EXPECT_EQ(t->input("environment")->type, PortType::Cubemap);
    EXPECT_FALSE(t->input("environment")->multi);
    EXPECT_EQ(t->outputs.at(0).type, PortType::Shading);
    EXPECT_EQ(*t->param("gamma")->min, 0.0);
    EXPECT_EQ(*t->param("gamma")->max, 1.0);
    EXPECT_EQ(*t->param("threshold")->min, -1.0);
    for (const char* n : {"gamma", "lit_color", "shadow_color", "threshold", "softness", "base_color"}) {
        EXPECT_NE(t->param(n), nullptr) << n;
    }
    EXPECT_EQ(r.find("nope"), nullptr);
    EXPECT_EQ(portTypeName(PortType::Cubemap), "cubemap");
    EXPECT_EQ(paramKindName(ParamKind::Shape), "shape");
}

TEST(GraphRegistry, RegisterTypeAddsAndRejectsBadTypes) {
    NodeTypeRegistry r = makeBuiltinRegistry();
    NodeType t;
    t.name = "tint";
    t.category = "Highlight";
    t.inputs = {{"in", PortType::Layer, false, ""}};
    t.outputs = {{"out", PortType::Layer, false, ""}};
    t.params = {numberParam("amount", 0.5, 0.0, 1.0, "how much")};
    NodeType noBehaviour = t;
    EXPECT_THROW(r.registerType(noBehaviour), std::invalid_argument);   // no evaluate function
    t.evaluate = [](const NodeEval& n, std::string_view) -> NodeValue { return n.inputs("in").front(); };
    const NodeType& added = r.registerType(t);
    EXPECT_EQ(&added, r.find("tint"));
    EXPECT_EQ(r.names().back(), "tint");
    EXPECT_THROW(r.registerType(t), std::invalid_argument);   // taken
    NodeType bad = t;
    bad.name = "bad";
    bad.params[0].defaultValue = ParamValue{2.0};   // outside its own range
    EXPECT_THROW(r.registerType(bad), std::invalid_argument);
    NodeType dup = t;
    dup.name = "dup";
    dup.params.push_back(dup.params[0]);
    EXPECT_THROW(r.registerType(dup), std::invalid_argument);
    EXPECT_EQ(builtinNodeTypes().find("tint"), nullptr);   // a separate registry
}

TEST(GraphRegistry, FormatsValuesAndNumbers) {
    EXPECT_EQ(formatNumber(1.0), "1");
    EXPECT_EQ(formatNumber(0.1), "0.1");
    EXPECT_EQ(formatNumber(-0.0), "-0.0");
    EXPECT_EQ(formatNumber(0.004), "0.004");
    EXPECT_EQ(std::stod(formatNumber(0.1 + 0.2)), 0.1 + 0.2);
    EXPECT_EQ(formatParamValue(ParamValue{glm::dvec3(1.0, 0.96, 0.88)}), "[1, 0.96, 0.88]");
    EXPECT_EQ(formatParamValue(ParamValue{std::string("add")}), "add");
    EXPECT_EQ(formatParamValue(ParamValue{square(0, 0, 1)}), "1 outline");
}

// --- editing -----------------------------------------------------------------------------

TEST(GraphDocument, AddAndRemoveNodes) {
    Document d = chain();
    EXPECT_EQ(d.nodes().size(), 3u);
    EXPECT_THAT(refusal([&] { d.addNode("a", "highlight"); }), HasSubstr("duplicate node id 'a'"));
    EXPECT_THAT(refusal([&] { d.addNode("9lives", "highlight"); }), HasSubstr("invalid node id"));
    EXPECT_THAT(refusal([&] { d.addNode("has space", "highlight"); }), HasSubstr("invalid node id"));
    EXPECT_THAT(refusal([&] { d.addNode("b", "sparkle"); }),
                HasSubstr("unknown node type 'sparkle' (known types: highlight, guide_sphere, toon_shading, translate, rotate, scale, "
                          "split, square, bend)"));
    EXPECT_EQ(d.uniqueNodeId("a"), "a_2");
    EXPECT_EQ(d.uniqueNodeId("new node"), "new_node");
    EXPECT_EQ(d.uniqueNodeId("2x"), "n2x");

    const Node& b = d.addNode("b", "highlight", glm::dvec2(10, 20));
    EXPECT_EQ(b.position, glm::dvec2(10, 20));
    d.setPosition("b", glm::dvec2(30, 40));
    EXPECT_EQ(d.findNode("b")->position, glm::dvec2(30, 40));

    d.output = "sphere";
    EXPECT_TRUE(d.removeNode("sphere"));
    EXPECT_FALSE(d.output.has_value());
    EXPECT_TRUE(d.connections().empty());   // both of its connections went with it
    EXPECT_FALSE(d.removeNode("sphere"));
    EXPECT_EQ(d.nodes().size(), 3u);
}

TEST(GraphDocument, ConnectChecksTypesAndArity) {
    Document d = chain();
    d.addNode("b", "highlight");
    d.addNode("sphere2", "guide_sphere");

    // layer output into a cubemap input
    const Connection wrongType{"b", "layer", "shade", "environment"};
    EXPECT_THAT(d.checkConnection(wrongType).value_or(""),
                HasSubstr("cannot connect 'b.layer' (layer) to 'shade.environment' (cubemap)"));
    EXPECT_THAT(refusal([&] { d.connect(wrongType); }), HasSubstr("(layer)"));
    // a second connection into a non-multi input
    EXPECT_THAT(refusal([&] { d.connect({"sphere2", "cubemap", "shade", "environment"}); }),
                HasSubstr("takes one connection and already has one (from 'sphere.cubemap')"));
    // unknown node / ports, duplicates
    EXPECT_THAT(refusal([&] { d.connect({"zz", "layer", "sphere", "layers"}); }), HasSubstr("unknown node 'zz'"));
    EXPECT_THAT(refusal([&] { d.connect({"b", "out", "sphere", "layers"}); }),
                HasSubstr("has no output 'out' (its outputs: layer)"));
    EXPECT_THAT(refusal([&] { d.connect({"b", "layer", "sphere", "in"}); }),
                HasSubstr("has no input 'in' (its inputs: layers)"));
    EXPECT_THAT(refusal([&] { d.connect({"a", "layer", "sphere", "layers"}); }), HasSubstr("already connected"));

    // multi input keeps order; insert at a position
    d.connect({"b", "layer", "sphere", "layers"});
    d.addNode("c", "highlight");
    d.connect({"c", "layer", "sphere", "layers"}, 0);
    auto in = d.inputsOf("sphere", "layers");
    ASSERT_EQ(in.size(), 3u);
    EXPECT_EQ(in[0].fromNode, "c");
    EXPECT_EQ(in[1].fromNode, "a");
    EXPECT_EQ(in[2].fromNode, "b");
    EXPECT_EQ(d.outputsOf("a").size(), 1u);

    EXPECT_TRUE(d.disconnect({"a", "layer", "sphere", "layers"}));
    EXPECT_FALSE(d.disconnect({"a", "layer", "sphere", "layers"}));
    in = d.inputsOf("sphere", "layers");
    ASSERT_EQ(in.size(), 2u);
    EXPECT_EQ(in[0].fromNode, "c");
    EXPECT_EQ(in[1].fromNode, "b");
}

TEST(GraphDocument, RefusesCycles) {
    NodeTypeRegistry r = test::registryWithPassNode();
    Document d(r);
    d.addNode("p", "pass");
    d.addNode("q", "pass");
    d.addNode("s", "pass");
    d.connect({"p", "out", "q", "in"});
    d.connect({"q", "out", "s", "in"});
    EXPECT_THAT(refusal([&] { d.connect({"s", "out", "p", "in"}); }), HasSubstr("would make a cycle"));
    EXPECT_THAT(refusal([&] { d.connect({"p", "out", "p", "in"}); }), HasSubstr("would make a cycle"));
    EXPECT_EQ(d.connections().size(), 2u);
}

TEST(GraphDocument, SetParamValidatesAgainstSpecs) {
    Document d = chain();
    EXPECT_EQ(std::get<double>(*d.param("a", "dv_min")), -1.0);   // default
    d.setParam("a", "alpha_view", 0.75);
    EXPECT_EQ(std::get<double>(*d.param("a", "alpha_view")), 0.75);
    EXPECT_FALSE(d.param("shade", "gamma") == std::nullopt);

    EXPECT_THAT(refusal([&] { d.setParam("shade", "gamma", 1.5); }), HasSubstr("must be in [0, 1], got 1.5"));
    EXPECT_THAT(refusal([&] { d.setParam("a", "softness", -0.1); }), HasSubstr("must be in [0, 0.5]"));
    EXPECT_THAT(refusal([&] { d.setParam("a", "color", glm::dvec3(1, -1, 1)); }), HasSubstr("[1]: must be >= 0"));
    EXPECT_THAT(refusal([&] { d.setParam("a", "blend", std::string("multiply")); }),
                HasSubstr("unknown blend 'multiply' (expected one of: add, screen, over)"));
    EXPECT_THAT(refusal([&] { d.setParam("a", "alpha_view", std::string("1")); }), HasSubstr("expected a number"));
    EXPECT_THAT(refusal([&] { d.setParam("a", "alpha_view", std::numeric_limits<double>::infinity()); }),
                HasSubstr("finite"));
    EXPECT_THAT(refusal([&] { d.setParam("a", "nope", 1.0); }), HasSubstr("highlight has no parameter 'nope'"));
    EXPECT_THAT(refusal([&] { d.setParam("a", "dv_min", 2.0); }),
                HasSubstr("dv_min (2) must not be greater than dv_max (1)"));
    Shape two;
    two.outlines.push_back({{{{0.1, 0.1}}, {{0.2, 0.2}}}});
    EXPECT_THAT(refusal([&] { d.setParam("a", "shape", two); }), HasSubstr("at least 3 points, got 2"));

    // both ends of the dv window moved together
    d.setParams("a", {{"dv_min", 2.0}, {"dv_max", 3.0}});
    EXPECT_EQ(std::get<double>(*d.param("a", "dv_min")), 2.0);
    EXPECT_THAT(refusal([&] { d.setParams("a", {{"dv_min", 5.0}, {"alpha_view", 0.0}}); }),
                HasSubstr("must not be greater"));
    EXPECT_EQ(std::get<double>(*d.param("a", "alpha_view")), 0.75);   // all or nothing

    EXPECT_TRUE(d.resetParam("a", "alpha_view"));
    EXPECT_EQ(std::get<double>(*d.param("a", "alpha_view")), 0.0);
    EXPECT_FALSE(d.resetParam("a", "alpha_view"));
}

TEST(GraphDocument, EqualityIgnoresInterleavingOfInputs) {
    Document x;
    x.addNode("a", "highlight");
    x.addNode("b", "highlight");
    x.addNode("s", "guide_sphere");
    x.addNode("t", "guide_sphere");
    Document y = x;
    x.connect({"a", "layer", "s", "layers"});
    x.connect({"b", "layer", "t", "layers"});
    x.connect({"b", "layer", "s", "layers"});
    y.connect({"b", "layer", "t", "layers"});
    y.connect({"a", "layer", "s", "layers"});
    y.connect({"b", "layer", "s", "layers"});
    EXPECT_EQ(x, y);
    Document z = x;
    z.disconnect({"a", "layer", "s", "layers"});
    z.connect({"a", "layer", "s", "layers"});   // now after b: a different order
    EXPECT_FALSE(x == z);
}

// --- evaluation --------------------------------------------------------------------------

TEST(GraphEvaluate, FillsSpecsFromNodes) {
    Document d = chain();
    d.setParams("a", {{"shape", square(0.4, 0.6, 0.1)}, {"alpha_view", 1.0}, {"alpha_light", 0.25},
                      {"beta_view", 0.5}, {"beta_light", -0.5}, {"dv_min", -0.2}, {"dv_max", 0.3},
                      {"color", glm::dvec3(0.5, 0.6, 0.7)}, {"intensity", 2.0}, {"softness", 0.01},
                      {"blend", std::string("screen")}});
    d.setParams("shade", {{"gamma", 0.5}, {"threshold", 0.1}, {"softness", 0.05},
                          {"lit_color", glm::dvec3(0.9)}, {"shadow_color", glm::dvec3(0.2)},
                          {"base_color", glm::dvec3(0.3, 0.2, 0.1)}});
    d.scene.camera.eye = {1, 2, 3};
    d.scene.light = Light::point({4, 5, 6});

    const Evaluated e = evaluate(d);
    EXPECT_EQ(e.sphereNode, "sphere");
    EXPECT_EQ(e.shadingNode, "shade");
    EXPECT_EQ(e.sphere.origin, glm::dvec3(0, 1.5, 0));
    ASSERT_EQ(e.sphere.layers.size(), 1u);
    const LayerSpec& l = e.sphere.layers[0];
    EXPECT_EQ(l.name, "a");
    EXPECT_EQ(l.shape, square(0.4, 0.6, 0.1));
    EXPECT_EQ(l.motion.alphaView, 1.0);
    EXPECT_EQ(l.motion.alphaLight, 0.25);
    EXPECT_EQ(l.motion.betaView, 0.5);
    EXPECT_EQ(l.motion.betaLight, -0.5);
    EXPECT_EQ(l.motion.dvMin, -0.2);
    EXPECT_EQ(l.motion.dvMax, 0.3);
    EXPECT_EQ(l.color, glm::dvec3(0.5, 0.6, 0.7));
    EXPECT_EQ(l.intensity, 2.0);
    EXPECT_EQ(l.softness, 0.01);
    EXPECT_EQ(l.blend, BlendMode::Screen);
    EXPECT_EQ(e.shading.gamma, 0.5);
    EXPECT_EQ(e.shading.toon.threshold, 0.1);
    EXPECT_EQ(e.shading.toon.softness, 0.05);
    EXPECT_EQ(e.shading.toon.litColor, glm::dvec3(0.9));
    EXPECT_EQ(e.shading.toon.shadowColor, glm::dvec3(0.2));
    EXPECT_EQ(e.shading.baseColor, glm::dvec3(0.3, 0.2, 0.1));
    EXPECT_EQ(e.scene.eye, glm::dvec3(1, 2, 3));
    EXPECT_EQ(e.scene.light.kind, Light::Kind::Point);
    EXPECT_EQ(e.scene.light.position, glm::dvec3(4, 5, 6));
}

TEST(GraphEvaluate, LayersComeInConnectionOrder) {
    Document d = chain();
    d.addNode("b", "highlight");
    d.connect({"b", "layer", "sphere", "layers"});
    d.addNode("c", "highlight");
    d.connect({"c", "layer", "sphere", "layers"}, 1);
    const Evaluated e = evaluate(d);
    ASSERT_EQ(e.sphere.layers.size(), 3u);
    EXPECT_EQ(e.sphere.layers[0].name, "a");
    EXPECT_EQ(e.sphere.layers[1].name, "c");
    EXPECT_EQ(e.sphere.layers[2].name, "b");
    EXPECT_EQ(evaluateSphere(d, "sphere").layers.size(), 3u);
}

TEST(GraphEvaluate, CentreDefaultsToTheCallersOrigin) {
    Document d = chain();
    d.resetParam("sphere", "center");
    EvalContext ctx;
    ctx.file = "hair.json";
    try {
        (void)evaluate(d, ctx);
        FAIL() << "expected an InputError";
    } catch (const InputError& e) {
        const Diagnostic& dg = e.diagnostics().front();
        EXPECT_EQ(dg.file, "hair.json");
        EXPECT_EQ(dg.where, "nodes[1]");
        EXPECT_EQ(dg.message, "guide_sphere 'sphere': center not set and no mesh to take it from");
    }
    ctx.defaultOrigin = glm::dvec3(0, 1.6, -0.05);
    EXPECT_EQ(evaluate(d, ctx).sphere.origin, glm::dvec3(0, 1.6, -0.05));
    d.setParam("sphere", "center", glm::dvec3(1, 2, 3));
    EXPECT_EQ(evaluate(d, ctx).sphere.origin, glm::dvec3(1, 2, 3));   // an explicit centre wins
}

TEST(GraphEvaluate, PicksTheOutputNode) {
    Document d = chain();
    d.addNode("sphere2", "guide_sphere");
    d.setParam("sphere2", "center", glm::dvec3(9, 9, 9));
    d.addNode("z", "highlight");
    d.connect({"z", "layer", "sphere2", "layers"});
    // the only toon_shading node wins
    EXPECT_EQ(evaluate(d).sphereNode, "sphere");
    // an explicit guide_sphere output: default shading
    d.output = "sphere2";
    Evaluated e = evaluate(d);
    EXPECT_EQ(e.sphereNode, "sphere2");
    EXPECT_FALSE(e.shadingNode.has_value());
    EXPECT_EQ(e.shading.gamma, ShadingSpec{}.gamma);
    EXPECT_EQ(e.sphere.layers.at(0).name, "z");
    d.output = "z";
    EXPECT_THAT(refusal([&] { (void)evaluate(d); }), HasSubstr("highlight 'z': can't be the output"));
    d.output = "gone";
    EXPECT_THAT(refusal([&] { (void)evaluate(d); }), HasSubstr("no node 'gone'"));
    // two shading nodes and no output
    d.output.reset();
    d.addNode("shade2", "toon_shading");
    EXPECT_THAT(refusal([&] { (void)evaluate(d); }),
                HasSubstr("2 toon_shading nodes ('shade', 'shade2') and no \"output\""));
}

TEST(GraphEvaluate, MissingInputsNameTheNode) {
    Document d;
    EXPECT_THAT(refusal([&] { (void)evaluate(d); }), HasSubstr("nothing to evaluate"));
    d.addNode("shade", "toon_shading");
    EXPECT_THAT(refusal([&] { (void)evaluate(d); }),
                HasSubstr("toon_shading 'shade': input 'environment' is not connected"));
    d.addNode("sphere", "guide_sphere");
    d.setParam("sphere", "center", glm::dvec3(0.0));
    d.connect({"sphere", "cubemap", "shade", "environment"});
    EXPECT_THAT(refusal([&] { (void)evaluate(d); }), HasSubstr("guide_sphere 'sphere': input 'layers' is not connected"));
    EXPECT_THAT(refusal([&] { (void)evaluateSphere(d, "shade"); }), HasSubstr("expected a guide_sphere node"));
    const auto all = checkEvaluable(d);
    ASSERT_EQ(all.size(), 1u);   // the same problem found twice is reported once
    EXPECT_EQ(all[0].where, "nodes[1]");
}
