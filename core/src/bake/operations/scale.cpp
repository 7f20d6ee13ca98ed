// Directional scale (docs/operations.md): the layer stretched or squeezed along an axis
// through a pivot. Inverse map: highlight_rule.glsl inverseOp, OP_SCALE;
// a = (Pu, Pv, cos, sin) of the axis, b.x = 1/scale - 1.
#include "glint/bake/operation.hpp"

#include <algorithm>

#include "rule/highlight_rule.hpp"

namespace glint::operations {

using namespace operation_detail;

namespace {
glm::dvec2 forwardMap(const ResolvedOp& r, glm::dvec2 q) {   // b.x = 1/s - 1, so s - 1 = -b.x / (1 + b.x)
    const glm::dvec2 d = isoFromPivot(r, q), axis(r.a.z, r.a.w);
    const double sMinus1 = 1.0 / (1.0 + static_cast<double>(r.b.x)) - 1.0;
    return fromIso(r, d + (glm::dot(d, axis) * sMinus1) * axis);
}
}  // namespace

const OperationType& scale() {
    static const OperationType type = [] {
        OperationType t;
        t.kind = LayerOpKind{rule::OP_SCALE};
        t.name = "scale";
        t.displayName = "Directional Scale";
        t.description = "Stretches or squeezes the layer along an axis through a pivot; across the axis nothing changes.";
        OperationParam factor{"scale", 1.0, 0.05, 20.0, "scale", 0.25, 4.0, "", 0xffc07c, "the factor along the axis",
                              [](LayerOp& op, double v) { op.scale = v; }};
        t.params = {pivotParam('u'), pivotParam('v'), angleParam("the axis of the scale, from the u direction", 90.0, 0x7cc0ff),
                    factor};
        t.resolve = [](const LayerOp& op, const OperationContext& at, ResolvedOp& r) {
            const glm::dvec2 p = op.pivot + at.shift, d = direction(op.angle);
            r.a = packed(p.x, p.y, d.x, d.y);
            r.b = packed(1.0 / op.scale - 1.0, 0.0, 0.0, 0.0);
            return op.scale != 1.0;
        };
        t.identity.a = packed(0.5, 0.5, 1.0, 0.0);
        t.forward = forwardMap;
        t.bound = [](const ResolvedOp& r, const std::array<glm::dvec2, 4>& corners, std::vector<glm::dvec2>& out) {
            for (const glm::dvec2& c : corners) out.push_back(forwardMap(r, c));
        };
        OperationGizmo& g = t.gizmo;
        g.shown = true;
        g.amountParam = "scale";
        g.amountHint = "Drag along the axis to set the scale of %1";
        g.amountSnap = 0.1;
        // The handle sits where the axis's back end goes at this scale (half an arm at 1).
        g.amountAt = [](const LayerOp& op, double arm) { return -0.5 * arm * std::clamp(op.scale, 0.0, 3.0) * direction(op.angle); };
        g.amountFrom = [](const LayerOp& op, glm::dvec2 at, double arm) {
            return -glm::dot(at, direction(op.angle)) / (0.5 * arm);
        };
        g.strokes = [](const LayerOp& op, double arm) {
            // The axis across the pivot; ticks where its ends go at this scale.
            const glm::dvec2 dir = direction(op.angle), normal(-dir.y, dir.x);
            std::vector<GizmoStroke> s{{GizmoStyle::Axis, {-1.5 * arm * dir, 1.5 * arm * dir}}};
            for (const double sgn : {1.0, -1.0}) {
                const glm::dvec2 end = sgn * 0.5 * arm * std::clamp(op.scale, 0.0, 3.0) * dir;
                s.push_back({GizmoStyle::Edge, {end - 0.07 * arm * normal, end + 0.07 * arm * normal}});
            }
            return s;
        };
        g.readout = [](const LayerOp& op) { return readoutText("  \u00d7%.2f", op.scale); };
        return t;
    }();
    return type;
}

}  // namespace glint::operations
