// Translate (docs/operations.md): the layer moved by (du, dv) on top of its view/light
// offsets. Inverse map: highlight_rule.glsl inverseOp, OP_TRANSLATE; a = (du, dv, 0, 0).
#include "glint/bake/operation.hpp"

#include "rule/highlight_rule.hpp"

namespace glint::operations {

using namespace operation_detail;

const OperationType& translate() {
    static const OperationType type = [] {
        OperationType t;
        t.kind = LayerOpKind{rule::OP_TRANSLATE};
        t.name = "translate";
        t.displayName = "Translate";
        t.description = "Moves the layer by (du, dv), on top of its view/light offsets.";
        t.aroundPivot = false;
        OperationParam du{"du", 0.0, -1.0, 1.0, "du", -0.5, 0.5, "u", 0xf06060, "added to the layer's du (a whole turn is 1)",
                          [](LayerOp& op, double v) { op.offset.x = v; }};
        OperationParam dv{"dv", 0.0, -1.0, 1.0, "dv", -0.5, 0.5, "v units", 0x70e070,
                          "added to the layer's dv; not clamped by its dv limits", [](LayerOp& op, double v) { op.offset.y = v; }};
        t.params = {du, dv};
        t.resolve = [](const LayerOp& op, const OperationContext&, ResolvedOp& r) {
            r.a = packed(op.offset.x, op.offset.y, 0.0, 0.0);
            return op.offset.x != 0.0 || op.offset.y != 0.0;
        };
        t.forward = [](const ResolvedOp& r, glm::dvec2 q) { return q + glm::dvec2(r.a.x, r.a.y); };
        t.bound = [](const ResolvedOp& r, const std::array<glm::dvec2, 4>& corners, std::vector<glm::dvec2>& out) {
            for (const glm::dvec2& c : corners) out.push_back(c + glm::dvec2(r.a.x, r.a.y));
        };
        return t;
    }();
    return type;
}

}  // namespace glint::operations
