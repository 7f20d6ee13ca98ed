// The shape operations as Layer -> Layer nodes (docs/operations.md), one node type per
// operation of the registry (glint/bake/operation.hpp, one file each in
// core/src/bake/operations/): its parameters become the node's, and each node appends
// one LayerOp to the layer that comes in; the CPU baker and the renderer apply them
// (glint/bake/layer_ops.hpp).
#include <string>

#include "glint/bake/operation.hpp"
#include "graph/builtin_nodes.hpp"

namespace glint::detail {

namespace {

ParamSpec paramSpec(const OperationParam& p) {
    ParamSpec spec = numberParam(p.name, p.value, p.min, p.max, p.description);
    return withUi(std::move(spec), p.label, p.uiMin, p.uiMax, p.unit,
                  p.colour != 0 ? std::optional<std::uint32_t>(p.colour) : std::nullopt);
}

NodeType nodeType(const OperationType& op) {
    NodeType t;
    t.name = op.name;
    t.displayName = op.displayName;
    t.category = "Operation";
    t.description = op.description;
    t.inputs = {{"layer", PortType::Layer, false, "the layer to change"}};
    t.outputs = {{"layer", PortType::Layer, false, "the changed layer"}};
    for (const OperationParam& p : op.params) t.params.push_back(paramSpec(p));
    // The incoming layer with one more operation, its fields set from the node's values.
    t.evaluate = [&op](const NodeEval& n, std::string_view) -> NodeValue {
        LayerSpec l = layerInput(n);
        if (l.ops.size() >= limits::kMaxLayerOps) {
            n.fail("layer '" + l.name + "' already has " + std::to_string(l.ops.size()) +
                   " operations, the most one layer may have");
        }
        LayerOp layerOp;
        layerOp.kind = op.kind;
        layerOp.node = n.node().id;
        for (const OperationParam& p : op.params) p.set(layerOp, n.number(p.name));
        l.ops.push_back(layerOp);
        return l;
    };
    return t;
}

}  // namespace

void registerOperationTypes(NodeTypeRegistry& r) {
    for (const OperationType* op : operationTypes()) r.registerType(nodeType(*op));
}

}  // namespace glint::detail
