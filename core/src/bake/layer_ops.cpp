// Layer operations packed for the per-texel rule, and their forward maps
// (docs/operations.md).
#include "glint/bake/layer_ops.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "rule/highlight_rule.hpp"

namespace glint {

namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

glm::vec4 packed(double x, double y, double z, double w) {
    return {static_cast<float>(x), static_cast<float>(y), static_cast<float>(z), static_cast<float>(w)};
}

// u brought within half a turn of `ref` (the rule's unwrapNear, in double).
double unwrapNear(double u, double ref) {
    const double t = u - ref + 0.5;
    return ref + (t - std::floor(t)) - 0.5;
}

// The forward map of one resolved operation (docs/operations.md, "The operations") for a
// point already within half a turn of the operation's pivot (or C).
glm::dvec2 forwardInTurn(const ResolvedOp& op, glm::dvec2 q) {
    const glm::dvec4 a(op.a), b(op.b);
    switch (static_cast<LayerOpKind>(op.kind)) {
        case LayerOpKind::Translate:
            return {q.x + a.x, q.y + a.y};
        case LayerOpKind::Square: {
            const glm::dvec2 z((q.x - a.x) / a.z, (q.y - a.y) / a.w);
            const double inf = std::max(std::fabs(z.x), std::fabs(z.y));
            const double rho = inf > 0.0 ? std::hypot(z.x, z.y) / inf : 1.0;
            const double f = 1.0 + b.x * (rho - 1.0);
            return {a.x + a.z * z.x * f, a.y + a.w * z.y * f};
        }
        default:
            break;
    }
    const glm::dvec2 d(2.0 * (q.x - a.x), q.y - a.y);
    const glm::dvec2 axis(a.z, a.w);
    glm::dvec2 s = d;
    switch (static_cast<LayerOpKind>(op.kind)) {
        case LayerOpKind::Rotate:   // R(theta) d
            s = {a.z * d.x - a.w * d.y, a.w * d.x + a.z * d.y};
            break;
        case LayerOpKind::Scale: {   // b.x = 1/s - 1, so s - 1 = -b.x / (1 + b.x)
            const double sMinus1 = 1.0 / (1.0 + b.x) - 1.0;
            s = d + (glm::dot(d, axis) * sMinus1) * axis;
            break;
        }
        case LayerOpKind::Split:
            s = d + (glm::dot(d, axis) >= 0.0 ? b.x : -b.x) * axis;
            break;
        default:
            break;
    }
    return {a.x + 0.5 * s.x, a.y + s.y};
}

// The forward map of one operation: the point is taken within half a turn of the pivot
// (or C) first, as the inverse map takes the texel.
glm::dvec2 forwardOne(const ResolvedOp& op, glm::dvec2 q) {
    if (static_cast<LayerOpKind>(op.kind) != LayerOpKind::Translate) q.x = unwrapNear(q.x, static_cast<double>(op.a.x));
    return forwardInTurn(op, q);
}

}  // namespace

std::vector<ResolvedOp> resolveOps(const LayerSpec& layer, const Offset& shift) {
    std::vector<ResolvedOp> out;
    if (layer.ops.empty()) return out;
    // The control points as the layer draws them at this shift; the square's rectangle is
    // theirs as they reach it, so they are carried through the operations as they go.
    std::vector<glm::dvec2> points;
    for (const Outline& o : layer.shape.outlines)
        for (const ControlPoint& p : o.points) points.emplace_back(p.uv + p.weight * glm::dvec2(shift.du, shift.dv));
    for (const LayerOp& op : layer.ops) {
        ResolvedOp r;
        r.kind = static_cast<int>(op.kind);
        const glm::dvec2 pivot = op.pivot + glm::dvec2(shift.du, shift.dv);
        const double c = std::cos(op.angle * kDegree), s = std::sin(op.angle * kDegree);
        bool rest = false;
        switch (op.kind) {
            case LayerOpKind::Translate:
                r.a = packed(op.offset.x, op.offset.y, 0.0, 0.0);
                rest = op.offset.x == 0.0 && op.offset.y == 0.0;
                break;
            case LayerOpKind::Rotate:
                r.a = packed(pivot.x, pivot.y, c, s);
                rest = std::fmod(op.angle, 360.0) == 0.0;
                break;
            case LayerOpKind::Scale:
                r.a = packed(pivot.x, pivot.y, c, s);
                r.b = packed(1.0 / op.scale - 1.0, 0.0, 0.0, 0.0);
                rest = op.scale == 1.0;
                break;
            case LayerOpKind::Split:
                r.a = packed(pivot.x, pivot.y, -s, c);
                r.b = packed(0.5 * op.gap, 0.0, 0.0, 0.0);
                rest = op.gap == 0.0;
                break;
            case LayerOpKind::Square: {
                rest = op.amount == 0.0 || points.empty();
                if (rest) break;
                // Points unwrapped around the first one, so a shape across the seam has one
                // rectangle.
                const double ref = points.front().x;
                double uMin = INFINITY, uMax = -INFINITY, vMin = INFINITY, vMax = -INFINITY;
                for (const glm::dvec2& p : points) {
                    const double u = unwrapNear(p.x, ref);
                    uMin = std::min(uMin, u);
                    uMax = std::max(uMax, u);
                    vMin = std::min(vMin, p.y);
                    vMax = std::max(vMax, p.y);
                }
                const double hu = 0.5 * (uMax - uMin), hv = 0.5 * (vMax - vMin);
                rest = !(hu > 0.0) || !(hv > 0.0);
                r.a = packed(0.5 * (uMin + uMax), 0.5 * (vMin + vMax), hu, hv);
                r.b = packed(op.amount, 0.0, 0.0, 0.0);
                break;
            }
        }
        if (rest) continue;
        out.push_back(r);
        for (glm::dvec2& p : points) p = forwardOne(r, p);
    }
    return out;
}

glm::dvec2 forwardPoint(const std::vector<ResolvedOp>& ops, glm::dvec2 uv) {
    for (const ResolvedOp& op : ops) uv = forwardOne(op, uv);
    return uv;
}

UvBox forwardBox(const std::vector<ResolvedOp>& ops, UvBox box) {
    for (const ResolvedOp& op : ops) {
        if (box.uMax - box.uMin >= 1.0) {
            // Already all the way round: only v can change; take it through as a band.
            box.uMin = 0.0;
            box.uMax = 1.0;
        }
        const glm::dvec4 a(op.a), b(op.b);
        const auto kind = static_cast<LayerOpKind>(op.kind);
        if (kind == LayerOpKind::Translate) {
            box = {box.uMin + a.x, box.uMax + a.x, box.vMin + a.y, box.vMax + a.y};
            continue;
        }
        // The box as the operation sees it: within the half turn [ref - 1/2, ref + 1/2]
        // around its pivot (or C), where each point is taken before the map. A box that
        // crosses that turn's edge is two pieces there, one from each side.
        const double ref = a.x;
        const double lo = unwrapNear(box.uMin, ref), hi = lo + (box.uMax - box.uMin);
        const std::array<glm::dvec2, 2> parts{glm::dvec2(lo, std::min(hi, ref + 0.5)), glm::dvec2(ref - 0.5, hi - 1.0)};
        const std::size_t partCount = hi > ref + 0.5 ? 2 : 1;
        UvBox out{INFINITY, -INFINITY, INFINITY, -INFINITY};
        const auto add = [&](glm::dvec2 p) {
            out.uMin = std::min(out.uMin, p.x);
            out.uMax = std::max(out.uMax, p.x);
            out.vMin = std::min(out.vMin, p.y);
            out.vMax = std::max(out.vMax, p.y);
        };
        for (std::size_t part = 0; part < partCount; ++part) {
            const double u0 = parts[part].x, u1 = parts[part].y;
            const std::array<glm::dvec2, 4> corners{glm::dvec2(u0, box.vMin), glm::dvec2(u1, box.vMin),
                                                    glm::dvec2(u0, box.vMax), glm::dvec2(u1, box.vMax)};
            if (kind == LayerOpKind::Rotate || kind == LayerOpKind::Scale) {
                // Linear about the pivot: the image of the piece is the parallelogram of its
                // corners' images.
                for (const glm::dvec2& c : corners) add(forwardInTurn(op, c));
            } else if (kind == LayerOpKind::Split) {
                // Each half moves by +-(g/2) n: the piece moved both ways holds both.
                const glm::dvec2 shift(0.5 * b.x * a.z, b.x * a.w);
                for (const glm::dvec2& c : corners) {
                    add(c + shift);
                    add(c - shift);
                }
            } else {
                // Square: points move along their rays from C by a factor in [1, 1 + k (sqrt 2 - 1)].
                const double f = 1.0 + std::max(0.0, b.x) * (std::numbers::sqrt2 - 1.0);
                for (const glm::dvec2& c : corners) {
                    add(c);
                    add(glm::dvec2(a.x, a.y) + f * (c - glm::dvec2(a.x, a.y)));
                }
            }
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
