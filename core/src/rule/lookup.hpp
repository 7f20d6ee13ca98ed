#pragma once
// Glint's lookup as C++: core/src/rule/texture_space.glsl and lookup.glsl compiled with
// float, GLM's types in place of GLSL's, after the per-texel rule (highlight_rule.hpp).
// It reads what a shader reads, a frame's data block (glint/bake/frame_data.hpp) and the
// layers' masks, and computes what the shaders compute: the unit and engine tests hold
// the renderer's passes and the exported shaders to it (the CPU reference), and the
// data block's packer takes its layout function (glintLayerBase) from it.

#include <cstddef>
#include <vector>

#include <glm/geometric.hpp>

#include "rule/frame_data.hpp"
#include "rule/highlight_rule.hpp"
#include "rule/texture_space.hpp"

namespace glint::rule {

// What the lookup reads: a frame's data block and every layer's mask, the way a shader
// gets them (the masks maskWidth x maskHeight, rows as stored).
struct LookupInputs {
    std::vector<glm::vec4> data;             // the frame's data block
    std::vector<precise::MaskView> masks;    // per layer of the block
    int layers = 0;                          // the layers the block holds
    int maxOps = 0;                          // operations each layer has room for
    int maskWidth = 0, maskHeight = 0;
};

using real = float;
using real2 = glm::vec2;
using real3 = glm::vec3;
using real4 = glm::vec4;
using glm::clamp;
using glm::normalize;
using std::isinf;
using std::isnan;
using std::sqrt;

#define RULE_FN inline
#define GLINT_ATAN2(y, x) std::atan2(y, x)
#define GLINT_INPUTS_IN const LookupInputs &glint,
#define GLINT_INPUTS glint,
#define GLINT_DATA(i) glint.data[static_cast<std::size_t>(i)]
#define GLINT_LAYERS glint.layers
#define GLINT_MAX_OPS glint.maxOps
#define GLINT_MASK_WIDTH glint.maskWidth
#define GLINT_MASK_HEIGHT glint.maskHeight
#define GLINT_MASK_ROW_BEGIN(layer) glint.masks[static_cast<std::size_t>(layer)].rowBegin
#define GLINT_MASK_ROW_COUNT(layer) glint.masks[static_cast<std::size_t>(layer)].rowCount
#define GLINT_MASK_TEXEL(layer, column, r)                                                                    \
    glint.masks[static_cast<std::size_t>(layer)].values[static_cast<std::size_t>(r) * static_cast<std::size_t>(glint.maskWidth) + \
                                                        static_cast<std::size_t>(column)]
#include "rule/texture_space.glsl"
#include "rule/lookup.glsl"
#undef GLINT_MASK_TEXEL
#undef GLINT_MASK_ROW_COUNT
#undef GLINT_MASK_ROW_BEGIN
#undef GLINT_MASK_HEIGHT
#undef GLINT_MASK_WIDTH
#undef GLINT_MAX_OPS
#undef GLINT_LAYERS
#undef GLINT_DATA
#undef GLINT_INPUTS
#undef GLINT_INPUTS_IN
#undef GLINT_ATAN2
#undef RULE_FN

}  // namespace glint::rule
