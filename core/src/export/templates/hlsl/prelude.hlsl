// HLSL target (Shader Model 5). The GLSL type and function names the rule is written in
// are defines here, undefined again at the end of this file.
#define vec2 float2
#define vec3 float3
#define vec4 float4
#define ivec2 int2
#define mix lerp
#define fract frac
#define real float
#define real2 float2
#define real3 float3
#define real4 float4
#ifndef GLINT_INPUTS_DECLARED                 // an engine's wrapper may declare them its own way
Texture2D<float4> glintMasks : register(t0);  // glint_masks.png, read with Load (no sampler)
cbuffer GlintParams : register(b0) {
    float4 glintData[GLINT_DATA_VEC4S];       // one frame of glint_params.json "data"
};
#endif
#define GLINT_ATAN2(y, x) atan2(y, x)
#define GLINT_DATA(i) glintData[i]
#define GLINT_MASK_ROW_BEGIN(layer) 0
#define GLINT_MASK_ROW_COUNT(layer) GLINT_MASK_HEIGHT
// The atlas holds the layers top to bottom, each upright (its first row in the file is v = 1).
#define GLINT_MASK_TEXEL(layer, col, r) glintMasks.Load(int3(col, (layer) * GLINT_MASK_HEIGHT + GLINT_MASK_HEIGHT - 1 - (r), 0)).r
