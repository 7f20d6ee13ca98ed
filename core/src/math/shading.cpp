#include "glint/math/shading.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <glm/geometric.hpp>

namespace glint {

glm::dvec3 blendedNormal(const glm::dvec3& p, const glm::dvec3& n, const glm::dvec3& origin,
                         double gamma) {
    const glm::dvec3 r = p - origin;
    const double rl = glm::length(r);
    const glm::dvec3 pseudo = rl > 0.0 ? r / rl : glm::dvec3{0.0, 0.0, 1.0};
    const double nl = glm::length(n);
    const glm::dvec3 nn = nl > 0.0 ? n / nl : pseudo;
    const glm::dvec3 b = gamma * pseudo + (1.0 - gamma) * nn;
    const double bl = glm::length(b);
    return bl > 1e-9 ? b / bl : pseudo;
}

double smoothstep(double e0, double e1, double x) {
    if (e1 == e0) return x < e0 ? 0.0 : 1.0;
    const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
    return t * t * (3.0 - 2.0 * t);
}

glm::dvec3 toonDiffuse(const glm::dvec3& base, const glm::dvec3& n, const glm::dvec3& lightDir,
                       const ToonParams& p) {
    const double k = smoothstep(p.threshold - p.softness, p.threshold + p.softness,
                                glm::dot(n, lightDir));
    return base * (p.shadowColor + (p.litColor - p.shadowColor) * k);
}

namespace {
constexpr std::array<std::string_view, 3> kBlendNames{"add", "screen", "over"};
}

std::string_view blendModeName(BlendMode mode) {
    return kBlendNames[static_cast<std::size_t>(mode)];
}

std::optional<BlendMode> blendModeFromName(std::string_view name) {
    for (std::size_t i = 0; i < kBlendNames.size(); ++i)
        if (kBlendNames[i] == name) return static_cast<BlendMode>(i);
    return std::nullopt;
}

glm::dvec3 blendHighlight(BlendMode mode, const glm::dvec3& below, const glm::dvec3& color,
                          double intensity, double h) {
    const glm::dvec3 c = color * intensity;
    switch (mode) {
        case BlendMode::Add: return below + c * h;
        case BlendMode::Screen: return glm::dvec3(1.0) - (glm::dvec3(1.0) - below) * (glm::dvec3(1.0) - c * h);
        case BlendMode::Over: return below + (c - below) * h;
    }
    return below;
}

glm::dvec4 composeLayer(BlendMode mode, const glm::dvec4& below, const glm::dvec3& color,
                        double intensity, double h) {
    const glm::dvec3 rgb = blendHighlight(mode, glm::dvec3(below), color, intensity, h);
    return {rgb, below.w + h - below.w * h};
}

glm::dvec3 applyHighlightMap(BlendMode mode, const glm::dvec3& below, const glm::dvec4& map) {
    const glm::dvec3 rgb(map);
    switch (mode) {
        case BlendMode::Add: return below + rgb;
        case BlendMode::Screen: return glm::dvec3(1.0) - (glm::dvec3(1.0) - below) * (glm::dvec3(1.0) - rgb);
        case BlendMode::Over: break;
    }
    return below * (1.0 - map.w) + rgb;
}

}  // namespace glint
