#pragma once
// The renderer's GLSL 4.10 programs: core/src/render/shaders/ (built in as
// render/shader_files.hpp). The cube pass and the model pass run Glint's lookup, the
// per-texel rule and the lookup of core/src/rule/ pasted in after the renderer's inputs
// (shaders/lookup_inputs.glsl): the same text the CPU reference and the exported shaders
// run (docs/operations.md, "One source").

#include <string>

#include "render/shader_files.hpp"
#include "rule/lookup.hpp"
#include "rule/rule_glsl.hpp"

namespace glint::render::detail {

inline constexpr int kMaxLayers = 16;         // highlight layers on one guide sphere
inline constexpr int kMaxOpsPerLayer = 16;    // operations on one layer (graph limits::kMaxLayerOps)

// The data block's float4s for the most layers and operations the renderer takes.
inline int dataCapacity() { return rule::glintLayerBase(kMaxLayers, kMaxOpsPerLayer); }

// What the cube and model fragments need before their own text: the inputs, the rule and
// the lookup, for a frame of `layers` layers with room for `maxOps` operations each in
// the data block, both constants of the program: the layers unrolled, and without the
// operations loop when maxOps is 0 (rule::lookupGlsl).
inline std::string lookupSource(int layers, int maxOps) {
    return "#define GLINT_LAYERS " + std::to_string(layers) + "\n#define GLINT_MAX_OPS " + std::to_string(maxOps) +
           "\nconst int GLINT_DATA_CAPACITY = " + std::to_string(dataCapacity()) + ";\n" + std::string(shaders::kLookupInputsGlsl) +
           rule::highlightRuleGlsl() + rule::lookupGlsl(maxOps > 0, rule::kAllHooks, layers);
}

}  // namespace glint::render::detail
