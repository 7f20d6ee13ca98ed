#pragma once
// Highlight shapes in the guide sphere's texture space (DESIGN.md section 1,
// "Shapes and the highlight mask").
//
// A shape is one or more closed outlines of control points (u, v). Each point is a
// corner or smooth; a segment leaving or entering a smooth point is a cubic curve whose
// tangent at that point is the centripetal Catmull-Rom tangent through its neighbours
// (a segment between two corners is straight). The outlines of a layer are filled
// together with the non-zero winding rule, and the fill is periodic in u (wrap).

#include <vector>

#include <glm/vec2.hpp>

namespace glint {

struct ControlPoint {
    glm::dvec2 uv{0.0, 0.0};
    double weight = 1.0;   // motion weight w_i: drawn at c_i + w_i * (du, dv)
    bool smooth = false;   // false = corner

    bool operator==(const ControlPoint&) const = default;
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
