// Layer operations packed for the per-texel rule, and their forward maps
// (docs/operations.md). Each operation's own maps are in its file
// (core/src/bake/operations/, glint/bake/operation.hpp); this file runs them in order.
#include "glint/bake/layer_ops.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "glint/bake/operation.hpp"
#include "rule/highlight_rule.hpp"

namespace glint {

namespace {

using operation_detail::unwrapNear;

// The forward map of one operation: the point is taken within half a turn of the pivot
// (or C) first, as the inverse map takes the texel.
glm::dvec2 forwardOne(const OperationType& type, const ResolvedOp& op, glm::dvec2 q) {
    if (type.aroundPivot) q.x = unwrapNear(q.x, static_cast<double>(op.a.x));
    return type.forward(op, q);
}

const OperationType& typeOf(const ResolvedOp& op) { return operationType(LayerOpKind{op.kind}); }

}  // namespace

std::vector<ResolvedOp> resolveOps(const LayerSpec& layer, const Offset& shift) {
    std::vector<ResolvedOp> out;
    if (layer.ops.empty()) return out;
    // The control points as the layer draws them at this shift, carried through the
    // operations as they go (the square takes its rectangle from them as they reach it).
    std::vector<glm::dvec2> points;
    for (const Outline& o : layer.shape.outlines)
        for (const ControlPoint& p : o.points) points.emplace_back(p.uv + p.weight * glm::dvec2(shift.du, shift.dv));
    const OperationContext context{glm::dvec2(shift.du, shift.dv), &points};
    for (const LayerOp& op : layer.ops) {
        const OperationType& type = operationType(op.kind);
        ResolvedOp r;
        r.kind = static_cast<int>(op.kind);
        if (!type.resolve(op, context, r)) continue;   // at rest: changes nothing
        out.push_back(r);
        for (glm::dvec2& p : points) p = forwardOne(type, r, p);
    }
    return out;
}

glm::dvec2 forwardPoint(const std::vector<ResolvedOp>& ops, glm::dvec2 uv) {
    for (const ResolvedOp& op : ops) uv = forwardOne(typeOf(op), op, uv);
    return uv;
}

UvBox forwardBox(const std::vector<ResolvedOp>& ops, UvBox box) {
    std::vector<glm::dvec2> images;
    for (const ResolvedOp& op : ops) {
        if (box.uMax - box.uMin >= 1.0) {
            // Already all the way round: only v can change; take it through as a band.
            box.uMin = 0.0;
            box.uMax = 1.0;
        }
        const OperationType& type = typeOf(op);
        images.clear();
        if (!type.aroundPivot) {
            type.bound(op, {glm::dvec2(box.uMin, box.vMin), glm::dvec2(box.uMax, box.vMin), glm::dvec2(box.uMin, box.vMax),
                            glm::dvec2(box.uMax, box.vMax)},
                       images);
        } else {
            // The box as the operation sees it: within the half turn [ref - 1/2, ref + 1/2]
            // around its pivot (or C), where each point is taken before the map. A box that
            // crosses that turn's edge is two pieces there, one from each side.
            const double ref = op.a.x;
            const double lo = unwrapNear(box.uMin, ref), hi = lo + (box.uMax - box.uMin);
            const std::array<glm::dvec2, 2> parts{glm::dvec2(lo, std::min(hi, ref + 0.5)), glm::dvec2(ref - 0.5, hi - 1.0)};
            const std::size_t partCount = hi > ref + 0.5 ? 2 : 1;
            for (std::size_t part = 0; part < partCount; ++part) {
                const double u0 = parts[part].x, u1 = parts[part].y;
                type.bound(op, {glm::dvec2(u0, box.vMin), glm::dvec2(u1, box.vMin), glm::dvec2(u0, box.vMax), glm::dvec2(u1, box.vMax)},
                           images);
            }
        }
        UvBox out{INFINITY, -INFINITY, INFINITY, -INFINITY};
        for (const glm::dvec2& p : images) {
            out.uMin = std::min(out.uMin, p.x);
            out.uMax = std::max(out.uMax, p.x);
            out.vMin = std::min(out.vMin, p.y);
            out.vMax = std::max(out.vMax, p.y);
        }
        box = out;
    }
    return box;
}

bool inverseLookup(const std::vector<ResolvedOp>& ops, glm::vec2& uv) {
    for (auto it = ops.rbegin(); it != ops.rend(); ++it) {
        const glm::vec3 r = rule::inverseOp(it->kind, it->a, it->b, uv);
        if (!(r.z > 0.0f)) return false;
        uv = {r.x, r.y};
    }
    return true;
}

}  // namespace glint
