#pragma once
// The per-texel highlight rule as C++ code: core/src/rule/highlight_rule.glsl, included
// here with GLM's types in place of GLSL's. The renderer pastes the same file into its
// shaders (rule/rule_glsl.hpp, the text built in by CMake), so the CPU bake and the GPU
// passes run one text (docs/operations.md, "One source").

#include <glm/geometric.hpp>
#include <glm/common.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

namespace glint::rule {

using glm::abs;
using glm::dot;
using glm::floor;
using glm::length;
using glm::max;
using glm::min;
using glm::vec2;
using glm::vec3;
using glm::vec4;

#define RULE_FN inline
#include "rule/highlight_rule.glsl"
#undef RULE_FN

}  // namespace glint::rule
