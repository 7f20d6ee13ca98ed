#pragma once
// How far a highlight's shape as drawn can reach (internal): the check that keeps a mask
// rasterizable (docs/security.md), used by the highlight node's evaluation
// (builtin_nodes.cpp) and by checkFrames' per-frame pass (evaluate.cpp).

#include <cmath>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

#include "glint/graph/node_type.hpp"
#include "glint/math/angles.hpp"
#include "glint/shape/shape.hpp"

namespace glint::detail {

// The extent of a shape's control points and of their motion weights.
struct PointExtent {
    double uMin = kInfinity, uMax = -kInfinity, vMin = kInfinity, vMax = -kInfinity;
    double wMin = kInfinity, wMax = -kInfinity;

    void add(const ControlPoint& p) {
        uMin = std::min(uMin, p.uv.x);
        uMax = std::max(uMax, p.uv.x);
        vMin = std::min(vMin, p.uv.y);
        vMax = std::max(vMax, p.uv.y);
        wMin = std::min(wMin, p.weight);
        wMax = std::max(wMax, p.weight);
    }
    void add(const Shape& s) {
        for (const auto& o : s.outlines)
            for (const auto& p : o.points) add(p);
    }
};

// A shape too large as drawn: the parameter that drives it and why, without the node.
struct SpanProblem {
    std::string param;
    std::string message;
};

// How far the shape as drawn (each point at c + w (du, dv)) can reach, for any camera and
// light: |du| <= (|alpha_v| + |alpha_l|) / 2 (azimuths are within +-pi) and |dv| <= the
// smaller of (|beta_v| + |beta_l|) / 2 and the dv limits. Points with equal weights move
// together, so only the spread of the weights stretches the shape. A span over
// limits::kMaxLayerSpan names the larger weight of the axis; `atFrame` (" at frame 3")
// is added when `animated` says that weight has a curve.
inline std::optional<SpanProblem> spanProblem(const PointExtent& e, const MotionParams& m,
                                              const std::function<bool(std::string_view)>& animated,
                                              const std::string& atFrame) {
    if (!(e.uMin <= e.uMax)) return std::nullopt;   // no points
    const double spread = e.wMax - e.wMin;
    const double du = 0.5 * (std::fabs(m.alphaView) + std::fabs(m.alphaLight));
    const double dv = std::min(0.5 * (std::fabs(m.betaView) + std::fabs(m.betaLight)),
                               std::max(std::fabs(m.dvMin), std::fabs(m.dvMax)));
    const double su = e.uMax - e.uMin + (spread > 0.0 ? du * spread : 0.0);
    const double sv = e.vMax - e.vMin + (spread > 0.0 ? dv * spread : 0.0);
    if (su <= limits::kMaxLayerSpan && sv <= limits::kMaxLayerSpan) return std::nullopt;
    const bool inU = !(su <= limits::kMaxLayerSpan);
    const std::string a = inU ? "alpha_view" : "beta_view";
    const std::string b = inU ? "alpha_light" : "beta_light";
    const double va = inU ? m.alphaView : m.betaView;
    const double vb = inU ? m.alphaLight : m.betaLight;
    const std::string pick = std::fabs(va) >= std::fabs(vb) ? a : b;
    const std::string axis = inU ? "u" : "v";
    return SpanProblem{pick, "the shape as drawn could span " + formatNumber(inU ? su : sv) + " canvas units in " +
                                 axis + (animated(pick) ? atFrame : std::string()) + " (its points' weights differ by " +
                                 formatNumber(spread) + " and |d" + axis + "| reaches " + formatNumber(inU ? du : dv) +
                                 " with " + a + " " + formatNumber(va) + ", " + b + " " + formatNumber(vb) +
                                 "); at most " + formatNumber(limits::kMaxLayerSpan) + ": lower " + a + " and " + b +
                                 " or bring the weights closer together"};
}

}  // namespace glint::detail
