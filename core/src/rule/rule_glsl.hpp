#pragma once
// The per-texel rule and Glint's lookup as shader text (docs/operations.md, "One source"):
// core/src/rule/highlight_rule.glsl and lookup.glsl, built in by cmake/EmbedText.cmake
// (rule/rule_text.hpp). The renderer's shaders and every exported shader paste them in.

#include <string>

#include "rule/rule_text.hpp"

namespace glint::rule {

// highlight_rule.glsl as GLSL: RULE_FN defined empty first (C++ defines it inline).
inline std::string highlightRuleGlsl() { return "#define RULE_FN\n" + std::string(text::kHighlightRuleGlsl); }

}  // namespace glint::rule
