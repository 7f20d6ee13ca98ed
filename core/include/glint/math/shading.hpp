#pragma once
// Step III of the method (DESIGN.md section 1): the pseudonormal blend, cel-shaded
// diffuse and the blend modes that put the highlight on top. These are the reference
// functions the GPU path is tested against.

#include <string_view>
#include <optional>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

namespace glint {

// b = normalize(gamma * normalize(p - O) + (1 - gamma) * n); n is normalized first.
// Falls back to the pseudonormal when the blend is (nearly) zero, and to +Z when p == O.
glm::dvec3 blendedNormal(const glm::dvec3& p, const glm::dvec3& n, const glm::dvec3& origin,
                         double gamma);

// Hermite smoothstep as in GLSL: 0 below e0, 1 above e1.
double smoothstep(double e0, double e1, double x);

struct ToonParams {
    glm::dvec3 litColor{1.0, 1.0, 1.0};
    glm::dvec3 shadowColor{0.45, 0.4, 0.55};
    double threshold = 0.0;   // t: where dot(n, l) switches from shadow to lit
    double softness = 0.02;   // s: half width of the transition
};

// toon = base * mix(shadow, lit, smoothstep(t - s, t + s, dot(n, lightDir)))
// `n` and `lightDir` (towards the light) are unit vectors.
glm::dvec3 toonDiffuse(const glm::dvec3& base, const glm::dvec3& n, const glm::dvec3& lightDir,
                       const ToonParams& params);

enum class BlendMode { Add, Screen, Over };
std::string_view blendModeName(BlendMode mode);
std::optional<BlendMode> blendModeFromName(std::string_view name);

// Puts a highlight of colour `color`, scaled by `intensity`, with coverage `h` in [0, 1]
// on top of `below`:
//   add:    below + color * intensity * h
//   screen: 1 - (1 - below) * (1 - color * intensity * h)
//   over:   mix(below, color * intensity, h)
glm::dvec3 blendHighlight(BlendMode mode, const glm::dvec3& below, const glm::dvec3& color,
                          double intensity, double h);

// The same operation on premultiplied RGBA (rgb, coverage), used to compose several
// layers into one baked map: the result's alpha is a + h - a*h for every mode.
glm::dvec4 composeLayer(BlendMode mode, const glm::dvec4& below, const glm::dvec3& color,
                        double intensity, double h);

// Puts a composed highlight map value `map` (premultiplied RGBA: composeLayer applied
// from transparent black, as the baker writes it) on top of the surface colour:
//   add:    below + map.rgb
//   screen: 1 - (1 - below) * (1 - map.rgb)
//   over:   below * (1 - map.a) + map.rgb
// For a stack whose layers all use `mode` this equals applying the layers one by one
// with blendHighlight. Mixed stacks use Over (see mapBlendMode).
glm::dvec3 applyHighlightMap(BlendMode mode, const glm::dvec3& below, const glm::dvec4& map);

// The mode a composed map of layers with these modes is applied with: their common mode,
// or Over when they differ (or there are none).
template <class Range>
BlendMode mapBlendMode(const Range& modes) {
    bool first = true;
    BlendMode common = BlendMode::Over;
    for (const BlendMode m : modes) {
        if (first) {
            common = m;
            first = false;
        } else if (m != common) {
            return BlendMode::Over;
        }
    }
    return common;
}

}  // namespace glint
