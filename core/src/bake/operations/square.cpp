// Square (docs/operations.md): the layer pulled towards its bounding rectangle (0: as
// drawn, 1: the rectangle). Inverse map: highlight_rule.glsl inverseOp, OP_SQUARE;
// a = (Cu, Cv, Hu, Hv) (the rectangle's centre and half sizes), b.x = amount.
#include "glint/bake/operation.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "rule/highlight_rule.hpp"

namespace glint::operations {

using namespace operation_detail;

const OperationType& square() {
    static const OperationType type = [] {
        OperationType t;
        t.kind = LayerOpKind{rule::OP_SQUARE};
        t.name = "square";
        t.displayName = "Square";
        t.description = "Pulls the layer towards its bounding rectangle (0: as drawn, 1: the rectangle).";
        t.params = {{"amount", 0.0, 0.0, 1.0, "amount", 0.0, 1.0, "", 0xc0ff7c, "0: the shape as drawn, 1: its bounding rectangle",
                     [](LayerOp& op, double v) { op.amount = v; }}};
        t.resolve = [](const LayerOp& op, const OperationContext& at, ResolvedOp& r) {
            if (op.amount == 0.0 || !at.points || at.points->empty()) return false;
            // The control points as they reach it, unwrapped around the first one, so a
            // shape across the seam has one rectangle.
            const double ref = at.points->front().x;
            double uMin = INFINITY, uMax = -INFINITY, vMin = INFINITY, vMax = -INFINITY;
            for (const glm::dvec2& p : *at.points) {
                const double u = unwrapNear(p.x, ref);
                uMin = std::min(uMin, u);
                uMax = std::max(uMax, u);
                vMin = std::min(vMin, p.y);
                vMax = std::max(vMax, p.y);
            }
            const double hu = 0.5 * (uMax - uMin), hv = 0.5 * (vMax - vMin);
            r.a = packed(0.5 * (uMin + uMax), 0.5 * (vMin + vMax), hu, hv);
            r.b = packed(op.amount, 0.0, 0.0, 0.0);
            return hu > 0.0 && hv > 0.0;
        };
        t.identity.a = packed(0.5, 0.5, 1.0, 1.0);   // amount 0 on any rectangle
        t.forward = [](const ResolvedOp& r, glm::dvec2 q) {
            const glm::dvec4 a(r.a);
            const glm::dvec2 z((q.x - a.x) / a.z, (q.y - a.y) / a.w);
            const double inf = std::max(std::fabs(z.x), std::fabs(z.y));
            const double rho = inf > 0.0 ? std::hypot(z.x, z.y) / inf : 1.0;
            const double f = 1.0 + static_cast<double>(r.b.x) * (rho - 1.0);
            return glm::dvec2(a.x + a.z * z.x * f, a.y + a.w * z.y * f);
        };
        t.bound = [](const ResolvedOp& r, const std::array<glm::dvec2, 4>& corners, std::vector<glm::dvec2>& out) {
            // Points move along their rays from C by a factor in [1, 1 + k (sqrt 2 - 1)].
            const glm::dvec2 c0(r.a.x, r.a.y);
            const double f = 1.0 + std::max(0.0, static_cast<double>(r.b.x)) * (std::numbers::sqrt2 - 1.0);
            for (const glm::dvec2& c : corners) {
                out.push_back(c);
                out.push_back(c0 + f * (c - c0));
            }
        };
        return t;
    }();
    return type;
}

}  // namespace glint::operations
