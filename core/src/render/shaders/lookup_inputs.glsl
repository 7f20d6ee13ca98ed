// The renderer's inputs to Glint's lookup (core/src/rule/texture_space.glsl, lookup.glsl),
// ahead of the rule in the cube pass and the model pass: every layer's stored mask rows in
// one R32F atlas (layer i's at row uRowOffset[i]), the frame's data block
// (core/src/rule/frame_data.hpp) in a uniform block, and the frame's view and light angles
// from the host. Defined before this: GLINT_DATA_CAPACITY (the block's float4s for the most
// layers and operations the renderer takes), and the frame's GLINT_LAYERS and GLINT_MAX_OPS
// as constants (the renderer compiles a program for each; core/src/render/shaders.hpp).
const int MAX_LAYERS = 16;
uniform sampler2D uMasks;             // R32F: every layer's stored mask rows, stacked
uniform int uMaskWidth;               // W
uniform int uMaskHeight;              // H
uniform int uRowOffset[MAX_LAYERS];   // first atlas row of the layer
uniform int uRowBegin[MAX_LAYERS];    // MaskRaster::rowBegin
uniform int uRowCount[MAX_LAYERS];    // MaskRaster::rowCount
uniform float uAtlasRowScale;         // 1 / the atlas's rows
uniform vec4 uAngles;                 // glintFrameAngles: (view azimuth, elevation, light azimuth, elevation)
uniform vec2 uShift[MAX_LAYERS];      // each layer's glintShift for uAngles, computed by the host
layout(std140) uniform GlintFrame {
    vec4 uData[GLINT_DATA_CAPACITY];
};

#define real float
#define real2 vec2
#define real3 vec3
#define real4 vec4
#define GLINT_ATAN2(y, x) atan(y, x)
#define GLINT_INPUTS_IN
#define GLINT_INPUTS
#define GLINT_DATA(i) uData[i]
#define GLINT_MASK_WIDTH uMaskWidth
#define GLINT_MASK_HEIGHT uMaskHeight
#define GLINT_MASK_ROW_BEGIN(layer) uRowBegin[layer]
#define GLINT_MASK_ROW_COUNT(layer) uRowCount[layer]
#define GLINT_MASK_TEXEL(layer, column, r) texelFetch(uMasks, ivec2(column, uRowOffset[layer] + (r)), 0).r

// A layer's mask in one linearly filtered tap of the atlas (texture_space.glsl's
// GLINT_MASK_FILTERED, which clamps the stored row y to [-1, rowCount] and takes it to 1/256
// of a texel): repeating in u; a layer's rows have a zero row on either side in the atlas
// (core/src/render/renderer.cpp, "mask atlas"), so the tap reads 0 beyond the stored rows, as
// the rule's four taps do. The atlas's height is a power of two, so the coordinate is exact
// and the tap the same wherever the layer's rows lie in the atlas (an edit that moves them
// changes no pixel). textureLod: no derivatives in the lookup's non-uniform control flow.
float glintMaskFiltered(int layer, float u, float y) {
    return textureLod(uMasks, vec2(u, (float(uRowOffset[layer]) + y + 0.5) * uAtlasRowScale), 0.0).r;
}
#define GLINT_MASK_FILTERED(layer, u, y) glintMaskFiltered(layer, u, y)

// Each layer's shift (lookup.glsl's GLINT_LAYER_SHIFT): the rule's glintShift of the layer's
// weights and the frame's angles, computed once a frame on the host by the same text
// compiled as C++ (core/src/render/renderer.cpp, frameBlock), not at every pixel.
#define GLINT_LAYER_SHIFT(layer) uShift[layer]
