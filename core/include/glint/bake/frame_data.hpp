#pragma once
// A frame's data block (the layout: core/src/rule/frame_data.hpp), packed for the lookup:
// the renderer's cube and direct passes read it from a uniform block, glint export writes
// it per frame into glint_params.json ("data"), and the CPU reference reads it through
// the same lookup text compiled as C++ (rule/lookup.hpp).

#include <vector>

#include "glint/bake/layer_masks.hpp"
#include "glint/bake/layer_ops.hpp"
#include "glint/bake/spec.hpp"
#include "rule/lookup.hpp"

namespace glint {

// One layer of the block.
struct FrameDataLayer {
    const LayerSpec* layer = nullptr;   // its motion, colour, blend and operations
    UvBox extent;                       // where its mask, as sampled, can be non-zero (unshifted)
    // false: its mask is drawn displaced (points moving with weights other than 1) and is
    // sampled where it is: the block holds no shift for it (weights and dv limits 0) and its
    // operations resolved at `offset`, its shift now. true: the lookup shifts it and its
    // operations' pivots by the (du, dv) it computes; the operations are resolved at 0.
    bool shifted = true;
    Offset offset;
};

// The float4s of a block of `layers` layers with room for `maxOps` operations each.
inline int frameDataVec4s(int layers, int maxOps) { return rule::glintLayerBase(layers, maxOps); }

// The block: O, gamma, the toon and base colours and the sphere's map mode, then each
// layer's weights, dv limits, blend, operation count, colour * intensity, reach (its
// extent through its operations) and operations. std::invalid_argument when a layer has
// more operations than `maxOps`.
std::vector<float> packFrameData(const SphereSpec& sphere, const ShadingSpec& shading,
                                 const std::vector<FrameDataLayer>& layers, int maxOps);

// The layers a LayerMaskCache prepared, as the block takes them: each mask's extent with
// two texels of margin (bilinear sampling reaches one texel past it).
std::vector<FrameDataLayer> frameDataLayers(const SphereSpec& sphere, const std::vector<PreparedLayer>& prepared);

// The most operations any of `layers` has in the block.
int frameDataMaxOps(const std::vector<FrameDataLayer>& layers);

// What the lookup reads for prepared layers (their masks, the block) as the CPU
// reference takes it. The masks must outlive the result.
rule::LookupInputs lookupInputs(const SphereSpec& sphere, const ShadingSpec& shading,
                                const std::vector<PreparedLayer>& prepared, int maskHeight);

// The frame's view and light angles (glintFrameAngles: azimuth and elevation of e - O and of
// the light vector), as a host computes them once a frame.
glm::vec4 frameAngles(const SphereSpec& sphere, const SceneSpec& scene);

}  // namespace glint
