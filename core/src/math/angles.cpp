#include "glint/math/angles.hpp"

#include "rule/texture_space.hpp"

namespace glint {

// The rule's arithmetic (core/src/rule/texture_space.glsl), in double.

Angles anglesOf(const glm::dvec3& r) {
    const glm::dvec2 a = rule::precise::glintAngles(r);
    return {a.x, a.y};
}

glm::dvec3 lightVector(const Light& light, const glm::dvec3& origin) {
    const bool point = light.kind == Light::Kind::Point;
    return rule::precise::glintLightVector(glm::dvec4(point ? light.position : light.direction, point ? 1.0 : 0.0), origin);
}

Offset computeOffset(const MotionParams& p, const glm::dvec3& eye, const Light& light,
                     const glm::dvec3& origin) {
    const bool point = light.kind == Light::Kind::Point;
    const glm::dvec2 s = rule::precise::glintOffset({p.alphaView, p.alphaLight, p.betaView, p.betaLight}, {p.dvMin, p.dvMax}, eye,
                                                    glm::dvec4(point ? light.position : light.direction, point ? 1.0 : 0.0), origin);
    return {s.x, s.y};
}

}  // namespace glint
