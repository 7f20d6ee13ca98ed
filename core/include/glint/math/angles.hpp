#pragma once
// Step I of the method (DESIGN.md section 1): angles around the guide-sphere centre O
// and the per-layer highlight offsets (du, dv) they drive.
//
// Frame: model-local, +Y up, the character faces +Z, +X is the character's left.

#include <glm/vec3.hpp>

namespace glint {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kTwoPi = 2.0 * kPi;

// Azimuth and elevation of a direction r = x - O, in radians.
struct Angles {
    double theta = 0.0;    // atan2(r.x, r.z), in (-pi, pi]; 0 = in front (+Z)
    double thetaY = 0.0;   // atan2(r.y, sqrt(r.x^2 + r.z^2)), in [-pi/2, pi/2]; +pi/2 = above
};

Angles anglesOf(const glm::dvec3& r);
inline Angles anglesAround(const glm::dvec3& x, const glm::dvec3& origin) { return anglesOf(x - origin); }

// A point light at `position`, or a directional light travelling along `direction`.
struct Light {
    enum class Kind { Point, Directional };
    Kind kind = Kind::Point;
    glm::dvec3 position{0.0, 5.0, 5.0};
    glm::dvec3 direction{0.0, -1.0, -1.0};

    static Light point(const glm::dvec3& p) { return {Kind::Point, p, {0.0, -1.0, -1.0}}; }
    static Light directional(const glm::dvec3& d) { return {Kind::Directional, {0.0, 5.0, 5.0}, d}; }
};

// The vector whose angles drive the light terms: l - O for a point light,
// -direction for a directional light.
glm::dvec3 lightVector(const Light& light, const glm::dvec3& origin);

// The four motion weights of one highlight layer and its vertical threshold.
struct MotionParams {
    double alphaView = 0.0;
    double alphaLight = 0.0;
    double betaView = 0.0;
    double betaLight = 0.0;
    double dvMin = -1.0;
    double dvMax = 1.0;
};

// Offsets in texture space: du in turns of u (periodic), dv in units of v (clamped).
struct Offset {
    double du = 0.0;
    double dv = 0.0;
};

//   du = (alpha_v * theta(e) + alpha_l * theta(l)) / (2 pi)
//   dv = clamp((beta_v * theta_y(e) + beta_l * theta_y(l)) / pi, dv_min, dv_max)
Offset computeOffset(const MotionParams& params, const glm::dvec3& eye, const Light& light,
                     const glm::dvec3& origin);

}  // namespace glint
