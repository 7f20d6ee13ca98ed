// Poses of a highlight layer (glint/graph/pose.hpp).
#include "glint/graph/pose.hpp"

#include <cmath>

#include "glint/error.hpp"
#include "glint/graph/node_type.hpp"

namespace glint {

namespace {

bool finite(const glm::dvec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
bool finite(const glm::dvec2& v) { return std::isfinite(v.x) && std::isfinite(v.y); }

}  // namespace

bool Pose::operator==(const Pose& o) const {
    const bool sameLight = light.kind == o.light.kind && (light.kind == Light::Kind::Point ? light.position == o.light.position
                                                                                           : light.direction == o.light.direction);
    return sameLight && frame == o.frame && eye == o.eye && anchor == o.anchor && target == o.target && weight == o.weight &&
           surface == o.surface;
}

std::optional<std::string> checkPose(const Pose& p) {
    if (!std::isfinite(p.frame) || std::fabs(p.frame) > 1e9) return "frame must be a finite number within ±1e9";
    if (!finite(p.eye)) return "eye must be finite";
    if (p.light.kind == Light::Kind::Point && !finite(p.light.position)) return "light position must be finite";
    if (p.light.kind == Light::Kind::Directional) {
        if (!finite(p.light.direction)) return "light direction must be finite";
        if (p.light.direction == glm::dvec3(0.0)) return "light direction must not be [0, 0, 0]";
    }
    const double box = limits::kMaxShapeCoordinate;
    if (!finite(p.anchor) || std::fabs(p.anchor.x) > box || std::fabs(p.anchor.y) > box)
        return "anchor must be a finite [u, v] within ±" + formatNumber(box);
    if (!finite(p.target) || std::fabs(p.target.x) > box || p.target.y < 0.0 || p.target.y > 1.0)
        return "target must be a finite [u, v] with v in [0, 1] (and |u| within " + formatNumber(box) + ")";
    if (!(p.weight > 0.0) || p.weight > limits::kMaxPoseWeight)
        return "weight must be > 0 and at most " + formatNumber(limits::kMaxPoseWeight);
    if (p.surface && !finite(*p.surface)) return "surface must be finite";
    return std::nullopt;
}

}  // namespace glint
