#pragma once
// The per-texel rule and Glint's lookup as shader text (docs/operations.md, "One source"):
// core/src/rule/highlight_rule.glsl, texture_space.glsl, lookup.glsl and the data block's
// layout (frame_data.hpp), built in by cmake/EmbedText.cmake (rule/rule_text.hpp). The
// renderer's shaders and every exported shader paste them in after their own inputs: the
// macros texture_space.glsl and lookup.glsl name (GLINT_DATA, GLINT_MASK_TEXEL, ..., and
// `real` as float).

#include <string>

#include "rule/frame_data.hpp"
#include "rule/rule_text.hpp"

namespace glint::rule {

// highlight_rule.glsl as GLSL: RULE_FN defined empty first (C++ defines it inline).
inline std::string highlightRuleGlsl() { return "#define RULE_FN\n" + std::string(text::kHighlightRuleGlsl); }

// Glint's lookup after the rule: the data block's layout, texture_space.glsl, lookup.glsl.
inline std::string lookupGlsl() {
    return frameDataGlsl() + std::string(text::kTextureSpaceGlsl) + std::string(text::kLookupGlsl);
}

}  // namespace glint::rule
