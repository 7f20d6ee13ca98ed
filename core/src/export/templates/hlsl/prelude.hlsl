// HLSL target (Shader Model 5). The GLSL type and function names the rule is written in
// are defines here, undefined again at the end of this file.
#define vec2 float2
#define vec3 float3
#define vec4 float4
#define ivec2 int2
#define mix lerp
#define fract frac
#ifndef GLINT_INPUTS_DECLARED                 // an engine's wrapper may declare them its own way
Texture2D<float4> glintMasks : register(t0);  // glint_masks.png, read with Load (no sampler)
cbuffer GlintParams : register(b0) {
    float4 glintData[GLINT_DATA_VEC4S];       // one frame of glint_params.json "data"
};
#endif
#define GLINT_ATAN2(y, x) atan2(y, x)
#define GLINT_MASK_TEXEL(col, row) glintMasks.Load(int3(col, row, 0)).r
