#pragma once
// The per-frame data block, written once: the float4s a frame's lookup reads (the layers'
// motion weights, limits, colours, reaches and operations, O, gamma and the toon colours),
// in this order. The C++ packer (glint/bake/frame_data.hpp) writes it for the renderer and
// for glint export (glint_params.json "data"); the lookup (lookup.glsl) reads it under
// these names, which frameDataGlsl() puts into every shader's text and Blender's script
// gets from the package (its node builder reads the same slots).
//
//   GLINT_GLOBAL_VEC4S float4s, then per layer GLINT_LAYER_VEC4S float4s and GLINT_OP_VEC4S
//   per operation it has room for (lookup.glsl glintLayerBase)

#include <string>

namespace glint::rule {

// X(name, value, what): every name of the block's layout, once.
#define GLINT_FRAME_DATA_LAYOUT(X)                                                                          \
    X(GLINT_GLOBAL_VEC4S, 4, "float4s before the first layer's")                                           \
    X(GLINT_LAYER_VEC4S, 4, "float4s of a layer before its operations")                                    \
    X(GLINT_OP_VEC4S, 3, "float4s of one operation")                                                       \
    X(GLINT_ORIGIN_GAMMA, 0, "global: (O, gamma)")                                                         \
    X(GLINT_LIT_THRESHOLD, 1, "global: (lit colour, threshold)")                                           \
    X(GLINT_SHADOW_SOFTNESS, 2, "global: (shadow colour, softness)")                                       \
    X(GLINT_BASE_MAP_MODE, 3, "global: (base colour, map mode: 0 add, 1 screen, 2 over)")                  \
    X(GLINT_LAYER_MOTION, 0, "layer: (alpha_view, alpha_light, beta_view, beta_light)")                    \
    X(GLINT_LAYER_LIMITS, 1, "layer: (dv_min, dv_max, blend mode, operation count)")                       \
    X(GLINT_LAYER_COLOR, 2, "layer: (colour * intensity, 0)")                                              \
    X(GLINT_LAYER_REACH, 3, "layer: (u centre, u half width or 1 for all of u, v min, v max) at zero shift") \
    X(GLINT_LAYER_OPS, 4, "layer: its first operation's float4")                                           \
    X(GLINT_OP_A, 0, "operation: a, as resolveOps packs it at zero shift")                                 \
    X(GLINT_OP_B, 1, "operation: b")                                                                       \
    X(GLINT_OP_KIND, 2, "operation: (kind, 0, 0, 0)")

#define GLINT_FRAME_DATA_CONSTANT(name, value, what) inline constexpr int name = value;
GLINT_FRAME_DATA_LAYOUT(GLINT_FRAME_DATA_CONSTANT)
#undef GLINT_FRAME_DATA_CONSTANT

// The layout as GLSL (and HLSL, Godot) declarations: "const int NAME = value;" a line.
inline std::string frameDataGlsl() {
    std::string s = "// The frame data block's layout (core/src/rule/frame_data.hpp).\n";
#define GLINT_FRAME_DATA_LINE(name, value, what) s += "const int " #name " = " + std::to_string(value) + ";   // " what "\n";
    GLINT_FRAME_DATA_LAYOUT(GLINT_FRAME_DATA_LINE)
#undef GLINT_FRAME_DATA_LINE
    return s;
}

}  // namespace glint::rule
