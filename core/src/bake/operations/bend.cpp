// Bend (docs/operations.md): the layer curved along an axis through a pivot, as a
// highlight band bends into an arc: a point at distance s along the axis (in the canvas's
// isotropic frame, (2u, v)) moves k s^2 across it, so the axis itself becomes a parabola
// through the pivot and every line across the axis keeps its length. Inverse map:
// highlight_rule.glsl inverseOp, OP_BEND; a = (Pu, Pv, cos, sin) of the axis, b.x = k.
#include "glint/bake/operation.hpp"

#include <algorithm>

#include "rule/highlight_rule.hpp"

namespace glint::operations {

using namespace operation_detail;

namespace {

// The unit normal of the axis, (-sin, cos): the way a positive amount bends.
glm::dvec2 across(glm::dvec2 axis) { return {-axis.y, axis.x}; }

glm::dvec2 forwardMap(const ResolvedOp& r, glm::dvec2 q) {
    const glm::dvec2 d = isoFromPivot(r, q), axis(r.a.z, r.a.w);
    const double e = glm::dot(d, axis);
    return fromIso(r, d + (static_cast<double>(r.b.x) * e * e) * across(axis));
}

// The amount handle sits on the bent axis this far behind the pivot (in arms), clear of
// the angle knob in front of it.
constexpr double kHandleReach = 1.2;

}  // namespace

const OperationType& bend() {
    static const OperationType type = [] {
        OperationType t;
        t.kind = LayerOpKind{rule::OP_BEND};
        t.name = "bend";
        t.displayName = "Bend";
        t.description =
            "Curves the layer along an axis through a pivot: a point at distance s along the axis moves amount x s^2 across "
            "it (s in canvas units of 2u), so a band along the axis bends into an arc.";
        OperationParam amount{"amount", 0.0, -20.0, 20.0, "bend", -4.0, 4.0, "", 0xd0a0ff,
                              "the curvature: a point a quarter turn from the pivot along the axis (0.25 in u) moves 0.25 x "
                              "amount across it, in v units; negative bends the other way",
                              [](LayerOp& op, double v) { op.amount = v; }};
        t.params = {pivotParam('u'), pivotParam('v'), angleParam("the axis the layer bends along, from the u direction", 90.0, 0xa0d0ff),
                    amount};
        t.resolve = [](const LayerOp& op, const OperationContext& at, ResolvedOp& r) {
            const glm::dvec2 p = op.pivot + at.shift, d = direction(op.angle);
            r.a = packed(p.x, p.y, d.x, d.y);
            r.b = packed(op.amount, 0.0, 0.0, 0.0);
            return op.amount != 0.0;
        };
        t.identity.a = packed(0.5, 0.5, 1.0, 0.0);
        t.forward = forwardMap;
        t.bound = [](const ResolvedOp& r, const std::array<glm::dvec2, 4>& corners, std::vector<glm::dvec2>& out) {
            // In the axis's frame (s along, t across) the piece spans [s0, s1] x [t0, t1]
            // (its corners' extremes); each point moves by k s^2 across, between k times the
            // least and the most s^2 on [s0, s1]. The rectangle of that, back on the canvas.
            const glm::dvec2 axis(r.a.z, r.a.w), n = across(axis);
            double s0 = INFINITY, s1 = -INFINITY, t0 = INFINITY, t1 = -INFINITY;
            for (const glm::dvec2& c : corners) {
                const glm::dvec2 d = isoFromPivot(r, c);
                s0 = std::min(s0, glm::dot(d, axis));
                s1 = std::max(s1, glm::dot(d, axis));
                t0 = std::min(t0, glm::dot(d, n));
                t1 = std::max(t1, glm::dot(d, n));
            }
            const double least = s0 <= 0.0 && s1 >= 0.0 ? 0.0 : std::min(s0 * s0, s1 * s1);
            const double most = std::max(s0 * s0, s1 * s1);
            const double k = r.b.x;
            const double m0 = std::min(k * least, k * most), m1 = std::max(k * least, k * most);
            for (const double s : {s0, s1})
                for (const double across0 : {t0 + m0, t1 + m1}) out.push_back(fromIso(r, s * axis + across0 * n));
        };
        OperationGizmo& g = t.gizmo;
        g.shown = true;
        g.amountParam = "amount";
        g.amountHint = "Drag across the axis to bend %1";
        g.amountSnap = 0.1;
        g.amountAt = [](const LayerOp& op, double arm) {
            const glm::dvec2 dir = direction(op.angle);
            const double s = -kHandleReach * arm;
            return s * dir + op.amount * s * s * across(dir);
        };
        g.amountFrom = [](const LayerOp& op, glm::dvec2 at, double arm) {
            const double s = kHandleReach * arm;
            return glm::dot(at, across(direction(op.angle))) / (s * s);
        };
        g.strokes = [](const LayerOp& op, double arm) {
            // The straight axis, and the axis as the amount bends it.
            const glm::dvec2 dir = direction(op.angle), n = across(dir);
            std::vector<GizmoStroke> s{{GizmoStyle::Axis, {-1.5 * arm * dir, 1.5 * arm * dir}}, {GizmoStyle::Edge, {}}};
            for (int i = -24; i <= 24; ++i) {
                const double at = 1.5 * arm * i / 24.0;
                s[1].points.push_back(at * dir + op.amount * at * at * n);
            }
            return s;
        };
        g.readout = [](const LayerOp& op) { return readoutText("  bend %.2f", op.amount); };
        return t;
    }();
    return type;
}

}  // namespace glint::operations
