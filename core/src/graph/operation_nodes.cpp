// The shape operations as Layer -> Layer nodes (docs/operations.md): translate, rotate,
// directional scale, split and square. Each appends one LayerOp to the layer that comes
// in; the CPU baker and the renderer apply them (glint/bake/layer_ops.hpp).
#include <string>

#include "graph/builtin_nodes.hpp"

namespace glint::detail {

namespace {

using namespace node_types;

ParamSpec pivot(const char* axis) {
    const std::string name = std::string("pivot_") + axis;
    return withUi(numberParam(name, 0.5, -limits::kMaxShapeCoordinate, limits::kMaxShapeCoordinate,
                              std::string("the pivot's ") + axis + " on the canvas, where the shape is drawn; it moves with the layer's shift"),
                  std::string("pivot ") + axis, 0.0, 1.0, axis == std::string("u") ? "u" : "v units");
}

ParamSpec angle(const char* what, double uiLimit, std::uint32_t colour) {
    return withUi(numberParam("angle", 0.0, -3600.0, 3600.0, what), "angle", -uiLimit, uiLimit, "deg", colour);
}

NodeType operation(std::string_view name, std::string displayName, std::string description) {
    NodeType t;
    t.name = std::string(name);
    t.displayName = std::move(displayName);
    t.category = "Operation";
    t.description = std::move(description);
    t.inputs = {{"layer", PortType::Layer, false, "the layer to change"}};
    t.outputs = {{"layer", PortType::Layer, false, "the changed layer"}};
    return t;
}

// The evaluation every operation shares: the incoming layer with one more operation.
template <class Fill>
EvaluateFn appendOp(LayerOpKind kind, Fill fill) {
    return [kind, fill](const NodeEval& n, std::string_view) -> NodeValue {
        LayerSpec l = layerInput(n);
        if (l.ops.size() >= limits::kMaxLayerOps) {
            n.fail("layer '" + l.name + "' already has " + std::to_string(l.ops.size()) +
                   " operations, the most one layer may have");
        }
        LayerOp op;
        op.kind = kind;
        op.node = n.node().id;
        fill(n, op);
        l.ops.push_back(op);
        return l;
    };
}

void pivotOf(const NodeEval& n, LayerOp& op) { op.pivot = {n.number("pivot_u"), n.number("pivot_v")}; }

}  // namespace

void registerOperationTypes(NodeTypeRegistry& r) {
    {
        NodeType t = operation(kTranslate, "Translate", "Moves the layer by (du, dv), on top of its view/light offsets.");
        t.params = {
            withUi(numberParam("du", 0.0, -1.0, 1.0, "added to the layer's du (a whole turn is 1)"), "du", -0.5, 0.5, "u",
                   0xf06060),
            withUi(numberParam("dv", 0.0, -1.0, 1.0, "added to the layer's dv; not clamped by its dv limits"), "dv", -0.5,
                   0.5, "v units", 0x70e070),
        };
        t.evaluate = appendOp(LayerOpKind::Translate,
                              [](const NodeEval& n, LayerOp& op) { op.offset = {n.number("du"), n.number("dv")}; });
        r.registerType(std::move(t));
    }
    {
        NodeType t = operation(kRotate, "Rotate", "Turns the layer about a pivot (degrees, counter-clockwise on the canvas).");
        t.params = {pivot("u"), pivot("v"), angle("the turn, counter-clockwise on the canvas", 180.0, 0xff7cc0)};
        t.evaluate = appendOp(LayerOpKind::Rotate, [](const NodeEval& n, LayerOp& op) {
            pivotOf(n, op);
            op.angle = n.number("angle");
        });
        r.registerType(std::move(t));
    }
    {
        NodeType t = operation(kScale, "Directional Scale",
                               "Stretches or squeezes the layer along an axis through a pivot; across the axis nothing changes.");
        t.params = {pivot("u"), pivot("v"), angle("the axis of the scale, from the u direction", 90.0, 0x7cc0ff),
                    withUi(numberParam("scale", 1.0, 0.05, 20.0, "the factor along the axis"), "scale", 0.25, 4.0, {},
                           0xffc07c)};
        t.evaluate = appendOp(LayerOpKind::Scale, [](const NodeEval& n, LayerOp& op) {
            pivotOf(n, op);
            op.angle = n.number("angle");
            op.scale = n.number("scale");
        });
        r.registerType(std::move(t));
    }
    {
        NodeType t = operation(kSplit, "Split",
                               "Cuts the layer along a line through a pivot and pushes the halves apart by a gap.");
        t.params = {pivot("u"), pivot("v"), angle("the cut line, from the u direction", 90.0, 0x7cffc0),
                    withUi(numberParam("gap", 0.0, 0.0, 0.5, "how far the halves move apart, in v units"), "gap", 0.0, 0.15,
                           "v units", 0xffe07c)};
        t.evaluate = appendOp(LayerOpKind::Split, [](const NodeEval& n, LayerOp& op) {
            pivotOf(n, op);
            op.angle = n.number("angle");
            op.gap = n.number("gap");
        });
        r.registerType(std::move(t));
    }
    {
        NodeType t = operation(kSquare, "Square", "Pulls the layer towards its bounding rectangle (0: as drawn, 1: the rectangle).");
        t.params = {withUi(numberParam("amount", 0.0, 0.0, 1.0, "0: the shape as drawn, 1: its bounding rectangle"), "amount",
                           0.0, 1.0, {}, 0xc0ff7c)};
        t.evaluate = appendOp(LayerOpKind::Square, [](const NodeEval& n, LayerOp& op) { op.amount = n.number("amount"); });
        r.registerType(std::move(t));
    }
}

}  // namespace glint::detail
