#pragma once
// Highlight shapes in the guide sphere's texture space (DESIGN.md section 1,
// "Shapes and the highlight mask").
//
// A shape is one or more closed outlines of control points (u, v). Each point is a
// corner or smooth; a segment leaving or entering a smooth point is a cubic curve whose
// tangent at that point is the centripetal Catmull-Rom tangent through its neighbours
// (a segment between two corners is straight). The outlines of a layer are filled
// together with the non-zero winding rule, and the fill is periodic in u (wrap).

#include <cstddef>
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include <glm/vec2.hpp>

namespace glint {

// The largest |u| and |v| a control point (or an operation's pivot) may have; the graph's
// limits::kMaxShapeCoordinate is this.
inline constexpr double kMaxCanvasCoordinate = 10.0;

struct ControlPoint {
    glm::dvec2 uv{0.0, 0.0};
    double weight = 1.0;   // motion weight w_i: drawn at c_i + w_i * (du, dv)
    bool smooth = false;   // false = corner
    // The point's stable identity within its shape (docs/animation.md, "Point ids"): the
    // curves of a point refer to it, so inserting or deleting other points never moves an
    // animation. 0 = none yet (the document gives it the next free id when the shape is set).
    std::uint32_t id = 0;

    // Geometry only: two points in the same place are equal whatever their ids
    // (sameIds() compares identity).
    bool operator==(const ControlPoint& o) const { return uv == o.uv && weight == o.weight && smooth == o.smooth; }
};

struct Outline {
    std::vector<ControlPoint> points;   // closed: the last point connects to the first

    bool operator==(const Outline&) const = default;
};

// The outlines of one highlight layer.
struct Shape {
    std::vector<Outline> outlines;

    bool operator==(const Shape&) const = default;
    bool allWeightsOne() const;
};

// --- point ids (docs/animation.md, "Point ids") ---------------------------------------
// Gives every point whose id is 0 the next free id (one more than the highest in the
// shape), in outline and point order: a shape without ids gets 1, 2, 3, ...
void assignPointIds(Shape& shape);
// True when the ids are 1, 2, 3, ... in outline and point order (what assignPointIds gives
// a shape without ids; a preset then needs to store none).
bool hasSequentialIds(const Shape& shape);
// The same ids at the same places.
bool sameIds(const Shape& a, const Shape& b);
// (outline, point) of the point with this id.
std::optional<std::pair<std::size_t, std::size_t>> findPoint(const Shape& shape, std::uint32_t id);

// A flattened closed polygon in (u, v).
using Polygon = std::vector<glm::dvec2>;

// The shape drawn at offset (du, dv): every control point moves by weight * offset.
Shape displaceShape(const Shape& shape, const glm::dvec2& offset);

// Flattens smooth segments to line segments whose distance from the true curve is at
// most `tolerance` (in u/v units). Corner-only outlines come back unchanged.
std::vector<Polygon> flattenShape(const Shape& shape, double tolerance);

// Exact signed area (shoelace) of a polygon; positive when counter-clockwise in (u, v).
double signedArea(const Polygon& polygon);

// Non-zero winding test of a point against polygons, periodic in u:
// true if (u + k, v) is covered for some integer k.
bool coversPoint(const std::vector<Polygon>& polygons, const glm::dvec2& uv);

}  // namespace glint
