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
// Every layer's block holds GLINT_MASK_ROWS rows from row GLINT_MASK_ROW0 (below 0 or
// above H - 1 where a shape reaches beyond v in [0, 1]; glint export).
#define GLINT_MASK_ROW_BEGIN(layer) GLINT_MASK_ROW0
#define GLINT_MASK_ROW_COUNT(layer) GLINT_MASK_ROWS
// The atlas holds the layers top to bottom, each upright (its first row in the file the highest).
#define GLINT_MASK_TEXEL(layer, col, r) glintMasks.Load(int3(col, (layer) * GLINT_MASK_ROWS + GLINT_MASK_ROWS - 1 - (r), 0)).r
