// The built-in node types of the method's three steps (DESIGN.md section 1 in
// docs/architecture.md): their ports, parameters with editor metadata, and what each
// computes. A node type is a NodeType value registered once; nothing else in the code
// base needs to know it (docs/architecture.md, "Adding a node type").
#include "graph/builtin_nodes.hpp"

#include "glint/math/shading.hpp"
#include "graph/layer_span.hpp"

namespace glint::detail {

namespace {

using namespace node_types;

LayerSpec evaluateHighlight(const NodeEval& n) {
    LayerSpec l;
    l.name = n.node().id;
    l.shape = n.shape("shape");
    l.motion.alphaView = n.number("alpha_view");
    l.motion.alphaLight = n.number("alpha_light");
    l.motion.betaView = n.number("beta_view");
    l.motion.betaLight = n.number("beta_light");
    l.motion.dvMin = n.number("dv_min");
    l.motion.dvMax = n.number("dv_max");
    l.color = n.vector("color");
    l.intensity = n.number("intensity");
    l.softness = n.number("softness");
    const auto blend = blendModeFromName(n.choice("blend"));
    if (!blend) n.fail("unknown blend mode");
    l.blend = *blend;
    PointExtent ext;
    ext.add(l.shape);
    const auto animated = [&](std::string_view ch) { return n.animated(ch); };
    if (auto p = spanProblem(ext, l.motion, animated, " at frame " + formatNumber(n.frame()))) {
        n.failParam(p->param, p->message);
    }
    return l;
}

NodeType highlightType() {
    NodeType t;
    t.name = std::string(kHighlight);
    t.displayName = "Highlight";
    t.category = "Highlight";
    t.description = "One highlight layer: a shape drawn on the guide sphere's UV canvas and how it "
                    "follows the camera and the light (step I).";
    t.outputs = {{"layer", PortType::Layer, false, "the highlight layer"}};
    t.params = {
        shapeParam("shape", "closed outlines of control points (u, v) in texture space, filled with the non-zero rule"),
        withUi(numberParam("alpha_view", 0.0, std::nullopt, std::nullopt, "alpha_v: how much du follows the camera's azimuth"),
               "α view", -1.0, 2.0, {}, 0xff5c5c),
        withUi(numberParam("alpha_light", 0.0, std::nullopt, std::nullopt, "alpha_l: how much du follows the light's azimuth"),
               "α light", -1.0, 2.0, {}, 0xffa63c),
        withUi(numberParam("beta_view", 0.0, std::nullopt, std::nullopt, "beta_v: how much dv follows the camera's elevation"),
               "β view", -1.0, 2.0, {}, 0x6cd85c),
        withUi(numberParam("beta_light", 0.0, std::nullopt, std::nullopt, "beta_l: how much dv follows the light's elevation"),
               "β light", -1.0, 2.0, {}, 0x3cd0c0),
        withUi(numberParam("dv_min", -1.0, std::nullopt, std::nullopt, "lower limit of the vertical offset dv"), "dv min",
               -1.0, 1.0, "v units", 0x8c9cff),
        withUi(numberParam("dv_max", 1.0, std::nullopt, std::nullopt, "upper limit of the vertical offset dv"), "dv max",
               -1.0, 1.0, "v units", 0x5c6cff),
        withUi(colorParam("color", {1.0, 1.0, 1.0}, "highlight colour, linear RGB, each >= 0"), "colour"),
        withUi(numberParam("intensity", 1.0, 0.0, std::nullopt, "multiplies the colour"), "intensity", 0.0, 4.0, {},
               0xffe04c),
        withUi(numberParam("softness", 0.004, 0.0, 0.5, "feather width of the mask edge, in v units"), "softness", 0.0,
               0.1, "v units", 0xb0b0b0),
        choiceParam("blend", std::string(blendModeName(BlendMode::Add)),
                    {std::string(blendModeName(BlendMode::Add)), std::string(blendModeName(BlendMode::Screen)),
                     std::string(blendModeName(BlendMode::Over))},
                    "how the layer goes on top of what is below it"),
    };
    t.orderedParams = {{"dv_min", "dv_max"}};
    t.evaluate = [](const NodeEval& n, std::string_view) -> NodeValue { return evaluateHighlight(n); };
    return t;
}

NodeType guideSphereType() {
    NodeType t;
    t.name = std::string(kGuideSphere);
    t.displayName = "Guide Sphere";
    t.category = "Sphere";
    t.description = "The guide sphere at centre O with its highlight layers composed in order, "
                    "as a cube environment map (step II).";
    t.inputs = {{"layers", PortType::Layer, true, "highlight layers, bottom first"}};
    t.outputs = {{"cubemap", PortType::Cubemap, false, "the composed cube map"}};
    ParamSpec center;
    center.name = "center";
    center.kind = ParamKind::Vec3;
    center.description = "O, model-local; default: the bounding-box centre of the preset's mesh";
    center.displayName = "centre O";
    t.params = {center};
    t.evaluate = [](const NodeEval& n, std::string_view) -> NodeValue {
        SphereValue s;
        s.node = n.node().id;
        if (n.has("center")) {
            s.spec.origin = n.vector("center");
        } else if (const auto o = n.defaultOrigin()) {
            s.spec.origin = *o;
        } else {
            n.fail("center not set and no mesh to take it from");
        }
        const auto layers = n.inputs("layers");
        if (layers.empty()) n.fail("input 'layers' is not connected (connect at least one highlight)");
        for (const NodeValue& v : layers) s.spec.layers.push_back(std::get<LayerSpec>(v));
        return s;
    };
    return t;
}

NodeType toonShadingType() {
    const ToonParams toon;
    NodeType t;
    t.name = std::string(kToonShading);
    t.displayName = "Toon Shading";
    t.category = "Shading";
    t.description = "Looks the cube map up with the pseudonormal blend and puts it on a cel-shaded "
                    "diffuse term (step III).";
    t.inputs = {{"environment", PortType::Cubemap, false, "the guide sphere's cube map"}};
    t.outputs = {{"shading", PortType::Shading, false, "the shaded result"}};
    t.params = {
        withUi(numberParam("gamma", 1.0, 0.0, 1.0, "1: sphere-like pseudonormal, 0: the true normals"), "γ", 0.0, 1.0,
               {}, 0xc07cff),
        withUi(colorParam("lit_color", toon.litColor, "diffuse colour on the lit side"), "lit colour"),
        withUi(colorParam("shadow_color", toon.shadowColor, "diffuse colour on the shadow side"), "shadow colour"),
        withUi(numberParam("threshold", toon.threshold, -1.0, 1.0, "dot(n, l) where shadow turns to lit"), "threshold"),
        withUi(numberParam("softness", toon.softness, 0.0, 1.0, "half width of the shadow/lit transition"), "softness",
               0.0, 0.5, {}, 0xb0b0b0),
        withUi(colorParam("base_color", {1.0, 1.0, 1.0}, "albedo multiplying the diffuse term"), "base colour"),
    };
    t.evaluate = [](const NodeEval& n, std::string_view) -> NodeValue {
        ShadingValue s;
        s.node = n.node().id;
        s.spec.gamma = n.number("gamma");
        s.spec.toon.litColor = n.vector("lit_color");
        s.spec.toon.shadowColor = n.vector("shadow_color");
        s.spec.toon.threshold = n.number("threshold");
        s.spec.toon.softness = n.number("softness");
        s.spec.baseColor = n.vector("base_color");
        const auto env = n.inputs("environment");
        if (env.empty()) n.fail("input 'environment' is not connected (connect a guide_sphere)");
        s.sphere = std::get<SphereValue>(env.front());
        return s;
    };
    return t;
}

}  // namespace

LayerSpec layerInput(const NodeEval& node, std::string_view port) {
    const auto in = node.inputs(port);
    if (in.empty()) node.fail("input '" + std::string(port) + "' is not connected (connect a highlight or another operation)");
    return std::get<LayerSpec>(in.front());
}

void registerBuiltinTypes(NodeTypeRegistry& r) {
    r.registerType(highlightType());
    r.registerType(guideSphereType());
    r.registerType(toonShadingType());
    registerOperationTypes(r);
}

}  // namespace glint::detail
