#pragma once
// Glint's texture space as C++ (core/src/rule/texture_space.glsl compiled with double
// coordinates): the view and light angles, the layers' shift, the direction -> (u, v)
// mapping and the mask sampling that the CPU baker and glint/math run. The shaders paste
// the same file in (rule/rule_glsl.hpp); the unit tests compile it with float as their
// reference for the shaders (rule/lookup.hpp).

#include <cmath>
#include <cstddef>

#include <glm/common.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

namespace glint::rule::precise {

using real = double;
using real2 = glm::dvec2;
using real3 = glm::dvec3;
using real4 = glm::dvec4;
using glm::floor;
using glm::max;
using glm::min;
using std::isinf;
using std::isnan;
using std::sqrt;

// One stored mask (glint/shape/mask.hpp MaskRaster) as the sampling reads it.
struct MaskView {
    const float* values = nullptr;   // rowCount rows of width texels, row rowBegin first
    int width = 0;
    int height = 0;
    int rowBegin = 0;
    int rowCount = 0;
};

#define RULE_FN inline
#define GLINT_ATAN2(y, x) std::atan2(y, x)
#define GLINT_INPUTS_IN const MaskView &glint,
#define GLINT_INPUTS glint,
#define GLINT_MASK_WIDTH glint.width
#define GLINT_MASK_HEIGHT glint.height
#define GLINT_MASK_ROW_BEGIN(layer) (static_cast<void>(layer), glint.rowBegin)
#define GLINT_MASK_ROW_COUNT(layer) (static_cast<void>(layer), glint.rowCount)
#define GLINT_MASK_TEXEL(layer, column, r) \
    (static_cast<void>(layer), glint.values[static_cast<std::size_t>(r) * static_cast<std::size_t>(glint.width) + static_cast<std::size_t>(column)])
#include "rule/texture_space.glsl"
#undef GLINT_MASK_TEXEL
#undef GLINT_MASK_ROW_COUNT
#undef GLINT_MASK_ROW_BEGIN
#undef GLINT_MASK_HEIGHT
#undef GLINT_MASK_WIDTH
#undef GLINT_INPUTS
#undef GLINT_INPUTS_IN
#undef GLINT_ATAN2
#undef RULE_FN

}  // namespace glint::rule::precise
