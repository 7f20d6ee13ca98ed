#pragma once
// A ray against one triangle (Möller–Trumbore, in double): the Studio's pick on the
// model (core/src/render/highlight_pick.cpp) and the tests' ray-traced references use
// this one test.

#include <cmath>
#include <optional>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

namespace glint {

// Where the ray o + t d meets the triangle (a, b, c): t > 0 and the barycentric (u, v)
// of b and c (the point is (1 - u - v) a + u b + v c); `front` when the ray meets the
// side a -> b -> c runs counter-clockwise on (d . (b - a) x (c - a) < 0). Edges and
// corners count as inside; a triangle seen edge-on (|det| < 1e-14) is missed.
struct TriangleHit {
    double t = 0.0, u = 0.0, v = 0.0;
    bool front = true;
};

inline std::optional<TriangleHit> intersectTriangle(const glm::dvec3& o, const glm::dvec3& d, const glm::dvec3& a,
                                                   const glm::dvec3& b, const glm::dvec3& c) {
    const glm::dvec3 e1 = b - a, e2 = c - a;
    const glm::dvec3 p = glm::cross(d, e2);
    const double det = glm::dot(e1, p);
    if (std::fabs(det) < 1e-14) return std::nullopt;
    const double inv = 1.0 / det;
    const glm::dvec3 s = o - a;
    const double u = glm::dot(s, p) * inv;
    if (u < 0.0 || u > 1.0) return std::nullopt;
    const glm::dvec3 q = glm::cross(s, e1);
    const double v = glm::dot(d, q) * inv;
    if (v < 0.0 || u + v > 1.0) return std::nullopt;
    const double t = glm::dot(e2, q) * inv;
    if (t <= 0.0) return std::nullopt;
    return TriangleHit{t, u, v, det > 0.0};
}

}  // namespace glint
