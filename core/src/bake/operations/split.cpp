// Split (docs/operations.md): the layer cut along a line through a pivot and the halves
// pushed apart. Inverse map: highlight_rule.glsl inverseOp, OP_SPLIT;
// a = (Pu, Pv, nx, ny) (the cut's unit normal), b.x = gap / 2.
#include "glint/bake/operation.hpp"

#include <cmath>

#include "rule/highlight_rule.hpp"

namespace glint::operations {

using namespace operation_detail;

namespace {
glm::dvec2 cutNormal(double angle) {
    const glm::dvec2 d = direction(angle);
    return {-d.y, d.x};
}
}  // namespace

const OperationType& split() {
    static const OperationType type = [] {
        OperationType t;
        t.kind = LayerOpKind{rule::OP_SPLIT};
        t.name = "split";
        t.displayName = "Split";
        t.description = "Cuts the layer along a line through a pivot and pushes the halves apart by a gap.";
        OperationParam gap{"gap", 0.0, 0.0, 0.5, "gap", 0.0, 0.15, "v units", 0xffe07c, "how far the halves move apart, in v units",
                           [](LayerOp& op, double v) { op.gap = v; }};
        t.params = {pivotParam('u'), pivotParam('v'), angleParam("the cut line, from the u direction", 90.0, 0x7cffc0), gap};
        t.resolve = [](const LayerOp& op, const OperationContext& at, ResolvedOp& r) {
            const glm::dvec2 p = op.pivot + at.shift, n = cutNormal(op.angle);
            r.a = packed(p.x, p.y, n.x, n.y);
            r.b = packed(0.5 * op.gap, 0.0, 0.0, 0.0);
            return op.gap != 0.0;
        };
        t.identity.a = packed(0.5, 0.5, 1.0, 0.0);
        t.forward = [](const ResolvedOp& r, glm::dvec2 q) {   // a point on the cut goes with the half n points to
            const glm::dvec2 d = isoFromPivot(r, q), axis(r.a.z, r.a.w);
            const double h = r.b.x;
            return fromIso(r, d + (glm::dot(d, axis) >= 0.0 ? h : -h) * axis);
        };
        t.bound = [](const ResolvedOp& r, const std::array<glm::dvec2, 4>& corners, std::vector<glm::dvec2>& out) {
            // Each half moves by +-(g/2) n: the piece moved both ways holds both.
            const glm::dvec4 a(r.a), b(r.b);
            const glm::dvec2 shift(0.5 * b.x * a.z, b.x * a.w);
            for (const glm::dvec2& c : corners) {
                out.push_back(c + shift);
                out.push_back(c - shift);
            }
        };
        OperationGizmo& g = t.gizmo;
        g.shown = true;
        g.amountParam = "gap";
        g.amountHint = "Drag across the cut to set the gap of %1";
        g.amountSnap = 0.005;
        // On the gap's edge at +gap/2 along the normal, on the far side from the knob.
        g.amountAt = [](const LayerOp& op, double arm) { return -1.2 * arm * direction(op.angle) + 0.5 * op.gap * cutNormal(op.angle); };
        g.amountFrom = [](const LayerOp& op, glm::dvec2 at, double) { return 2.0 * std::abs(glm::dot(at, cutNormal(op.angle))); };
        g.strokes = [](const LayerOp& op, double arm) {
            // The cut line across the pivot and the two gap edges at +-gap/2 along its normal.
            const glm::dvec2 across = 2.5 * arm * direction(op.angle), off = 0.5 * op.gap * cutNormal(op.angle);
            std::vector<GizmoStroke> s{{GizmoStyle::Cut, {-across, across}}};
            if (op.gap > 0.0)
                for (const double sgn : {1.0, -1.0}) s.push_back({GizmoStyle::Edge, {-across + sgn * off, across + sgn * off}});
            return s;
        };
        g.readout = [](const LayerOp& op) { return readoutText("  gap %.3f", op.gap); };
        return t;
    }();
    return type;
}

}  // namespace glint::operations
