#pragma once
// The guide sphere's texture space (the UV canvas), DESIGN.md section 1:
// an equirectangular image of the sphere seen from outside.
//   u(d) = 0.5 + atan2(d.x, d.z) / (2 pi)   front (+Z) at 0.5, +X at 0.75, back at 0 == 1
//   v(d) = 0.5 + asin(d.y) / pi             0 at the bottom pole (-Y), 1 at the top (+Y)

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace glint {

// (u, v) of a direction; `d` need not be unit length (it must not be zero).
// u is returned in [0, 1] (0 for the back seam), v in [0, 1].
glm::dvec2 uvFromDirection(const glm::dvec3& d);

// Unit direction of a canvas point; u is periodic, v is clamped to [0, 1].
glm::dvec3 directionFromUv(const glm::dvec2& uv);

// u reduced to [0, 1).
double wrapU(double u);

}  // namespace glint
