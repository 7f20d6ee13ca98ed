#include "glint/math/texture_space.hpp"

#include <algorithm>
#include <cmath>

#include "glint/math/angles.hpp"
#include "rule/texture_space.hpp"

namespace glint {

// The rule's mapping (core/src/rule/texture_space.glsl glintUv), in double.
glm::dvec2 uvFromDirection(const glm::dvec3& d) { return rule::precise::glintUv(d); }

glm::dvec3 directionFromUv(const glm::dvec2& uv) {
    const double lon = (uv.x - 0.5) * kTwoPi;
    const double lat = (std::clamp(uv.y, 0.0, 1.0) - 0.5) * kPi;
    const double c = std::cos(lat);
    return {c * std::sin(lon), std::sin(lat), c * std::cos(lon)};
}

double wrapU(double u) {
    double w = u - std::floor(u);
    if (w >= 1.0) w = 0.0;   // u just below an integer can round up to 1
    return w;
}

}  // namespace glint
