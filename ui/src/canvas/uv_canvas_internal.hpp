#pragma once
// What the UV canvas's files share (ui/src/canvas/): picking distances, the handles' sizes,
// the canvas's vertical limits, the gizmo's widget directions and the LayerView.

#include <algorithm>
#include <cmath>
#include <optional>
#include <set>

#include <QColor>
#include <QPointF>
#include <QString>

#include <glm/vec2.hpp>

#include "glint/graph/evaluate.hpp"
#include "glint/math/angles.hpp"
#include "glint/shape/shape.hpp"
#include "glint/ui/canvas/uv_canvas.hpp"

namespace glint::ui {

namespace canvas_detail {

inline double pointDistance(const QPointF& a, const QPointF& b) {
    const QPointF d = a - b;
    return std::sqrt(d.x() * d.x() + d.y() * d.y());
}

inline double segmentDistance(const QPointF& p, const QPointF& a, const QPointF& b) {
    const QPointF ab = b - a;
    const double len2 = ab.x() * ab.x() + ab.y() * ab.y();
    double t = len2 > 0.0 ? ((p.x() - a.x()) * ab.x() + (p.y() - a.y()) * ab.y()) / len2 : 0.0;
    t = std::clamp(t, 0.0, 1.0);
    return pointDistance(p, a + t * ab);
}

constexpr double kPointRadius = 5.0;
constexpr double kPickRadius = 8.0;
constexpr double kHandleRadius = 7.0;   // a press this near a gizmo handle takes it

// Points stay on the canvas vertically, v in [0, 1]; u may cross the seam (it wraps).
inline glm::dvec2 keepOnCanvas(const glm::dvec2& uv) { return {uv.x, std::clamp(uv.y, 0.0, 1.0)}; }

// A vertical move of the selected points of `s`, limited so none leaves [0, 1] (a point
// already outside can't go further out); the selection keeps its shape.
inline double clampDeltaV(const Shape& s, const std::set<UvCanvas::PointRef>& sel, double dv) {
    double lo = -1e300, hi = 1e300;
    for (const auto& [o, i] : sel) {
        const auto oi = static_cast<std::size_t>(o), ii = static_cast<std::size_t>(i);
        if (oi >= s.outlines.size() || ii >= s.outlines[oi].points.size()) continue;
        const double v = s.outlines[oi].points[ii].uv.y;
        lo = std::max(lo, std::min(0.0, -v));
        hi = std::min(hi, std::max(0.0, 1.0 - v));
    }
    return std::clamp(dv, lo, hi);
}

// The unit direction of `degrees` on the widget (the isotropic frame (2u, v) is square
// on the canvas; widget y runs down).
inline QPointF widgetDirection(double degrees) {
    const double a = degrees * kPi / 180.0;
    return {std::cos(a), -std::sin(a)};
}

// The angle (degrees, counter-clockwise) of a widget vector.
inline double widgetAngle(const QPointF& d) { return std::atan2(-d.y(), d.x()) * 180.0 / kPi; }

}  // namespace canvas_detail

struct UvCanvas::LayerView {
    QString id;
    QColor colour;
    std::optional<LayerSpec> spec;   // evaluated at the current frame (when it evaluates)
    std::optional<Offset> offset;    // its current (du, dv)
    Shape drawn;                     // the static shape
};

}  // namespace glint::ui
