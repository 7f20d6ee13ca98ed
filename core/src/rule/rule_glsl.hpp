#pragma once
// The per-texel rule and Glint's lookup as shader text (docs/operations.md, "One source"):
// core/src/rule/highlight_rule.glsl, texture_space.glsl, lookup.glsl and the data block's
// layout (frame_data.hpp), built in by cmake/EmbedText.cmake (rule/rule_text.hpp). The
// renderer's shaders and every exported shader paste them in after their own inputs: the
// macros texture_space.glsl and lookup.glsl name (GLINT_DATA, GLINT_MASK_TEXEL, ..., and
// `real` as float).

#include <stdexcept>
#include <string>
#include <utility>

#include "rule/frame_data.hpp"
#include "rule/rule_text.hpp"

namespace glint::rule {

// highlight_rule.glsl as GLSL: RULE_FN defined empty first (C++ defines it inline).
inline std::string highlightRuleGlsl() { return "#define RULE_FN\n" + std::string(text::kHighlightRuleGlsl); }

// The hooks a host of the lookup's text may define (texture_space.glsl, lookup.glsl): the
// branches on the others are cut out of its text (lookupGlsl's `hooks`).
enum LookupHooks : unsigned {
    kNoHooks = 0,
    kHookMaskFiltered = 1,   // texture_space.glsl's GLINT_MASK_FILTERED: one filtered tap, zero rows around each layer's
    kHookLayerShift = 2,     // lookup.glsl's GLINT_LAYER_SHIFT: the shift computed once, not per pixel
    kAllHooks = 3,
};

// Glint's lookup after the rule: the data block's layout, texture_space.glsl, lookup.glsl,
// cut for its host:
// - without `operations`, the lines between lookup.glsl's GLINT_OPERATIONS markers are left
//   out, for a program whose layers have none: software rasterizers run a loop's body at
//   least once, masked, even when no pixel iterates (the renderer's no-operations programs
//   and every package without operations);
// - the branches on the hooks not in `hooks` are left out, their #else branch kept: the
//   renderer and the three.js package keep both (each defines them where it has them,
//   core/src/render/shaders/lookup_inputs.glsl, core/src/export/templates/three/), the other
//   packages neither: their masks have no zero rows between layers and their shaders compute
//   the shift from the engine's camera; Godot 3 has no preprocessor;
// - with `layers` >= 0 (the program's GLINT_LAYERS, a constant), the layer loop (lookup.glsl's
//   GLINT_LAYER_LOOP line) becomes one glintComposeLayer call a layer with constant indices:
//   software rasterizers read the data block and the per-layer arrays at an index that
//   varies per pixel as a gather, lane by lane, and at a constant index once
//   (docs/PERFORMANCE.md); SwiftShader runs a loop over the block, even of one trip, at
//   about twice the cost.
inline std::string lookupGlsl(bool operations = true, unsigned hooks = kAllHooks, int layers = -1) {
    std::string body = frameDataGlsl() + std::string(text::kTextureSpaceGlsl) + std::string(text::kLookupGlsl);
    if (!operations) {
        const std::string begin = "    // GLINT_OPERATIONS_BEGIN\n", end = "    // GLINT_OPERATIONS_END\n";
        const std::size_t a = body.find(begin), b = body.find(end);
        if (a == std::string::npos || b == std::string::npos || b < a) throw std::logic_error("lookup.glsl: no operations markers");
        body.erase(a, b + end.size() - a);
    }
    for (const auto& [flag, hook] : {std::pair{kHookMaskFiltered, "GLINT_MASK_FILTERED"}, std::pair{kHookLayerShift, "GLINT_LAYER_SHIFT"}}) {
        if (hooks & flag) continue;
        // "#ifdef HOOK\n ... #else\n" and "#endif\n" out, the #else branch kept.
        const std::string ifdef = "#ifdef " + std::string(hook) + "\n", other = "#else\n", endif = "#endif\n";
        const std::size_t a = body.find(ifdef);
        const std::size_t e = a == std::string::npos ? a : body.find(other, a);
        const std::size_t z = e == std::string::npos ? e : body.find(endif, e);
        if (z == std::string::npos) throw std::logic_error(std::string("the lookup's text: no ") + hook + " branch");
        body.erase(z, endif.size());
        body.erase(a, e + other.size() - a);
    }
    if (layers >= 0) {
        const std::string marker = "   // GLINT_LAYER_LOOP\n";
        const std::size_t m = body.find(marker);
        const std::size_t line = m == std::string::npos ? m : body.rfind('\n', m);
        if (line == std::string::npos) throw std::logic_error("lookup.glsl: no layer loop marker");
        std::string calls;
        for (int i = 0; i < layers; ++i) calls += "    o = glintComposeLayer(GLINT_INPUTS o, uv, angles, " + std::to_string(i) + ");\n";
        body.replace(line + 1, m + marker.size() - line - 1, calls);
    }
    return body;
}

}  // namespace glint::rule
