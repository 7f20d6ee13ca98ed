#pragma once
// Step III's parameters (DESIGN.md section 1): the toon diffuse's colours and the blend
// modes that put the highlight on top. Step III itself (the pseudonormal blend, the toon
// diffuse, the blends) is Glint's lookup, written once in core/src/rule/.

#include <string_view>
#include <optional>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

namespace glint {

struct ToonParams {
    glm::dvec3 litColor{1.0, 1.0, 1.0};
    glm::dvec3 shadowColor{0.45, 0.4, 0.55};
    double threshold = 0.0;   // t: where dot(n, l) switches from shadow to lit
    double softness = 0.02;   // s: half width of the transition
};

enum class BlendMode { Add, Screen, Over };
std::string_view blendModeName(BlendMode mode);
std::optional<BlendMode> blendModeFromName(std::string_view name);

// A layer's mask value m in colour c composed onto the map so far, and the composed map
// (premultiplied RGBA) put on the surface colour in its mode: the rule's blendLayer
// (core/src/rule/highlight_rule.glsl) and glintApplyMap (lookup.glsl), which the baker,
// the renderer and the packages run:
//   add:    o.rgb + c m                      map: below + map.rgb
//   screen: 1 - (1 - o.rgb)(1 - c m)              1 - (1 - below)(1 - map.rgb)
//   over:   mix(o.rgb, c, m)                      below (1 - map.a) + map.rgb
//   alpha:  o.a + m - o.a m
// For a stack whose layers all use one mode, applying the map in that mode equals applying
// the layers one by one. Mixed stacks use Over (see mapBlendMode).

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
