#include "glint/math/angles.hpp"

#include <algorithm>
#include <cmath>

namespace glint {

Angles anglesOf(const glm::dvec3& r) {
    Angles a;
    a.theta = std::atan2(r.x, r.z);
    a.thetaY = std::atan2(r.y, std::sqrt(r.x * r.x + r.z * r.z));
    return a;
}

glm::dvec3 lightVector(const Light& light, const glm::dvec3& origin) {
    return light.kind == Light::Kind::Point ? light.position - origin : -light.direction;
}

Offset computeOffset(const MotionParams& p, const glm::dvec3& eye, const Light& light,
                     const glm::dvec3& origin) {
    const Angles view = anglesOf(eye - origin);
    const Angles lit = anglesOf(lightVector(light, origin));
    Offset o;
    o.du = (p.alphaView * view.theta + p.alphaLight * lit.theta) / kTwoPi;
    const double dv = (p.betaView * view.thetaY + p.betaLight * lit.thetaY) / kPi;
    // std::clamp requires lo <= hi; a preset with dv_min > dv_max is rejected on load,
    // here the lower limit wins so the result stays defined.
    o.dv = std::max(p.dvMin, std::min(dv, p.dvMax));
    return o;
}

}  // namespace glint
