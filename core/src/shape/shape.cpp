#include "glint/shape/shape.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <glm/geometric.hpp>

namespace glint {

namespace {

using glm::dvec2;

// Consecutive points closer than this (in u/v) are treated as one point.
constexpr double kDuplicateDistance = 1e-12;
// Subdivision depth limit of the adaptive flattening (2^16 pieces per segment at most).
constexpr int kMaxFlattenDepth = 16;

// Points of the outline without consecutive duplicates (the closing pair included).
std::vector<ControlPoint> withoutDuplicates(const std::vector<ControlPoint>& points) {
    std::vector<ControlPoint> out;
    out.reserve(points.size());
    for (const ControlPoint& p : points) {
        if (!out.empty() && glm::distance(out.back().uv, p.uv) <= kDuplicateDistance) {
            // Keep the first of the run; a run is smooth only if its first point is.
            continue;
        }
        out.push_back(p);
    }
    while (out.size() > 1 && glm::distance(out.back().uv, out.front().uv) <= kDuplicateDistance) {
        out.pop_back();
    }
    return out;
}

// Derivative at p1 of the centripetal Catmull-Rom curve through p0, p1, p2, scaled to
// the parameter of the segment p1 -> p2 running over [0, 1] (outgoing == false: the
// segment p0 -> p1, scaled to its own parameter). Knot spacing |p_{i+1} - p_i|^0.5.
dvec2 catmullRomTangent(const dvec2& p0, const dvec2& p1, const dvec2& p2, bool outgoing) {
    const double d01 = std::sqrt(glm::distance(p0, p1));
    const double d12 = std::sqrt(glm::distance(p1, p2));
    if (!(d01 > 0.0) || !(d12 > 0.0)) return dvec2(0.0);   // coincident neighbours
    const dvec2 velocity = (p1 - p0) / d01 - (p2 - p0) / (d01 + d12) + (p2 - p1) / d12;
    return velocity * (outgoing ? d12 : d01);
}

double distanceToSegment(const dvec2& p, const dvec2& a, const dvec2& b) {
    const dvec2 ab = b - a;
    const double len2 = glm::dot(ab, ab);
    double t = 0.0;
    if (len2 > 0.0) t = std::clamp(glm::dot(p - a, ab) / len2, 0.0, 1.0);
    return glm::distance(p, a + t * ab);
}

// Appends the points of the cubic b0..b3 after b0 (b3 included), subdividing until the
// control polygon is within `tolerance` of the chord. The curve lies in the convex hull
// of its control points, and the distance to a segment is convex, so every curve point
// is then within `tolerance` of the emitted polyline.
void flattenCubic(const dvec2& b0, const dvec2& b1, const dvec2& b2, const dvec2& b3,
                  double tolerance, int depth, Polygon& out) {
    const double err = std::max(distanceToSegment(b1, b0, b3), distanceToSegment(b2, b0, b3));
    if (err <= tolerance || depth >= kMaxFlattenDepth) {
        out.push_back(b3);
        return;
    }
    // de Casteljau split at t = 1/2.
    const dvec2 b01 = 0.5 * (b0 + b1);
    const dvec2 b12 = 0.5 * (b1 + b2);
    const dvec2 b23 = 0.5 * (b2 + b3);
    const dvec2 b012 = 0.5 * (b01 + b12);
    const dvec2 b123 = 0.5 * (b12 + b23);
    const dvec2 mid = 0.5 * (b012 + b123);
    flattenCubic(b0, b01, b012, mid, tolerance, depth + 1, out);
    flattenCubic(mid, b123, b23, b3, tolerance, depth + 1, out);
}

}  // namespace

bool Shape::allWeightsOne() const {
    return std::all_of(outlines.begin(), outlines.end(), [](const Outline& o) {
        return std::all_of(o.points.begin(), o.points.end(),
                           [](const ControlPoint& p) { return p.weight == 1.0; });
    });
}

void assignPointIds(Shape& shape) {
    std::uint32_t next = 0;
    for (const auto& o : shape.outlines)
        for (const auto& p : o.points) next = std::max(next, p.id);
    for (auto& o : shape.outlines)
        for (auto& p : o.points)
            if (p.id == 0) p.id = ++next;
}

bool hasSequentialIds(const Shape& shape) {
    std::uint32_t expect = 0;
    for (const auto& o : shape.outlines)
        for (const auto& p : o.points)
            if (p.id != ++expect) return false;
    return true;
}

bool sameIds(const Shape& a, const Shape& b) {
    if (a.outlines.size() != b.outlines.size()) return false;
    for (std::size_t i = 0; i < a.outlines.size(); ++i) {
        const auto& pa = a.outlines[i].points;
        const auto& pb = b.outlines[i].points;
        if (pa.size() != pb.size()) return false;
        for (std::size_t j = 0; j < pa.size(); ++j)
            if (pa[j].id != pb[j].id) return false;
    }
    return true;
}

std::optional<std::pair<std::size_t, std::size_t>> findPoint(const Shape& shape, std::uint32_t id) {
    if (id == 0) return std::nullopt;
    for (std::size_t i = 0; i < shape.outlines.size(); ++i)
        for (std::size_t j = 0; j < shape.outlines[i].points.size(); ++j)
            if (shape.outlines[i].points[j].id == id) return std::pair{i, j};
    return std::nullopt;
}

Shape displaceShape(const Shape& shape, const glm::dvec2& offset) {
    Shape out = shape;
    for (Outline& o : out.outlines) {
        for (ControlPoint& p : o.points) p.uv += p.weight * offset;
    }
    return out;
}

std::vector<Polygon> flattenShape(const Shape& shape, double tolerance) {
    if (!(tolerance > 0.0) || !std::isfinite(tolerance)) {
        throw std::invalid_argument("flattenShape: tolerance must be finite and > 0");
    }
    std::vector<Polygon> polygons;
    for (const Outline& outline : shape.outlines) {
        const std::vector<ControlPoint> pts = withoutDuplicates(outline.points);
        const std::size_t n = pts.size();
        if (n < 3) continue;
        Polygon poly;
        poly.reserve(n);
        for (std::size_t i = 0; i < n; ++i) {
            const ControlPoint& a = pts[i];
            const ControlPoint& b = pts[(i + 1) % n];
            poly.push_back(a.uv);
            if (!a.smooth && !b.smooth) continue;   // straight segment
            const dvec2& prev = pts[(i + n - 1) % n].uv;
            const dvec2& next = pts[(i + 2) % n].uv;
            const dvec2 h1 = a.smooth ? a.uv + catmullRomTangent(prev, a.uv, b.uv, true) / 3.0 : a.uv;
            const dvec2 h2 = b.smooth ? b.uv - catmullRomTangent(a.uv, b.uv, next, false) / 3.0 : b.uv;
            flattenCubic(a.uv, h1, h2, b.uv, tolerance, 0, poly);
            poly.pop_back();   // b itself starts the next segment
        }
        polygons.push_back(std::move(poly));
    }
    return polygons;
}

double signedArea(const Polygon& polygon) {
    const std::size_t n = polygon.size();
    if (n < 3) return 0.0;
    // Relative to the first point, for precision far from the origin.
    const dvec2 o = polygon[0];
    double twice = 0.0;
    for (std::size_t i = 1; i + 1 < n; ++i) {
        const dvec2 a = polygon[i] - o;
        const dvec2 b = polygon[i + 1] - o;
        twice += a.x * b.y - b.x * a.y;
    }
    return 0.5 * twice;
}

namespace {

// Winding number of the polygon around p (half-open rule on y, so that a point on a
// horizontal line through vertices is counted once).
int windingNumber(const Polygon& poly, const dvec2& p) {
    int w = 0;
    const std::size_t n = poly.size();
    for (std::size_t i = 0; i < n; ++i) {
        const dvec2& a = poly[i];
        const dvec2& b = poly[(i + 1) % n];
        const double side = (b.x - a.x) * (p.y - a.y) - (p.x - a.x) * (b.y - a.y);
        if (a.y <= p.y) {
            if (b.y > p.y && side > 0.0) ++w;
        } else if (b.y <= p.y && side < 0.0) {
            --w;
        }
    }
    return w;
}

}  // namespace

bool coversPoint(const std::vector<Polygon>& polygons, const glm::dvec2& uv) {
    double uMin = kInfinity, uMax = -kInfinity;
    for (const Polygon& poly : polygons) {
        for (const dvec2& p : poly) {
            uMin = std::min(uMin, p.x);
            uMax = std::max(uMax, p.x);
        }
    }
    if (!(uMin <= uMax) || !std::isfinite(uv.x) || !std::isfinite(uv.y)) return false;
    // Copies u + k that can contain the point: uMin <= u + k <= uMax.
    const double kFirst = std::ceil(uMin - uv.x);
    const double kLast = std::floor(uMax - uv.x);
    for (double k = kFirst; k <= kLast; k += 1.0) {
        const dvec2 p(uv.x + k, uv.y);
        int w = 0;
        for (const Polygon& poly : polygons) w += windingNumber(poly, p);
        if (w != 0) return true;
    }
    return false;
}

}  // namespace glint
