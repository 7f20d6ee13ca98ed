// Rotate (docs/operations.md): the layer turned about a pivot, counter-clockwise on the
// canvas. Inverse map: highlight_rule.glsl inverseOp, OP_ROTATE; a = (Pu, Pv, cos, sin).
#include "glint/bake/operation.hpp"

#include <algorithm>

#include "rule/highlight_rule.hpp"

namespace glint::operations {

using namespace operation_detail;

namespace {
glm::dvec2 forwardMap(const ResolvedOp& r, glm::dvec2 q) {   // R(theta) d
    const glm::dvec2 d = isoFromPivot(r, q);
    const double c = r.a.z, s = r.a.w;
    return fromIso(r, {c * d.x - s * d.y, s * d.x + c * d.y});
}
}  // namespace

const OperationType& rotate() {
    static const OperationType type = [] {
        OperationType t;
        t.kind = LayerOpKind{rule::OP_ROTATE};
        t.name = "rotate";
        t.displayName = "Rotate";
        t.description = "Turns the layer about a pivot (degrees, counter-clockwise on the canvas).";
        t.params = {pivotParam('u'), pivotParam('v'), angleParam("the turn, counter-clockwise on the canvas", 180.0, 0xff7cc0)};
        t.resolve = [](const LayerOp& op, const OperationContext& at, ResolvedOp& r) {
            const glm::dvec2 p = op.pivot + at.shift, d = direction(op.angle);
            r.a = packed(p.x, p.y, d.x, d.y);
            return std::fmod(op.angle, 360.0) != 0.0;
        };
        t.identity.a = packed(0.5, 0.5, 1.0, 0.0);
        t.forward = forwardMap;
        t.bound = [](const ResolvedOp& r, const std::array<glm::dvec2, 4>& corners, std::vector<glm::dvec2>& out) {
            // Linear about the pivot: the piece's image is the parallelogram of its corners'.
            for (const glm::dvec2& c : corners) out.push_back(forwardMap(r, c));
        };
        t.gizmo.shown = true;
        t.gizmo.strokes = [](const LayerOp& op, double arm) {
            // The u direction for reference, and the arc of the turn.
            std::vector<GizmoStroke> s{{GizmoStyle::Reference, {{0.0, 0.0}, {arm, 0.0}}}, {GizmoStyle::Sweep, {}}};
            const double span = std::clamp(op.angle, -360.0, 360.0);
            const int steps = 4 + static_cast<int>(std::abs(span) / 6.0);
            for (int i = 0; i <= steps; ++i) s[1].points.push_back(0.45 * arm * direction(span * i / steps));
            return s;
        };
        return t;
    }();
    return type;
}

}  // namespace glint::operations
