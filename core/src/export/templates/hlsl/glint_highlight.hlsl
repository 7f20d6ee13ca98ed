// Glint highlight, direct lookup (glint export; docs/engines.md). Generated: do not edit.
// Model space: +Y up, the character faces +Z, u = 0.5 in front.
GLINT_TEMPLATE_DEFINES
GLINT_TEMPLATE_HLSL_PRELUDE
// GLINT_TEMPLATE_BEGIN_BAKED
GLINT_TEMPLATE_HLSL_BAKED_PRELUDE
// GLINT_TEMPLATE_END_BAKED

// ---- the per-texel rule, core/src/rule/highlight_rule.glsl (const -> static const) ----
GLINT_TEMPLATE_RULE

// ---- Glint's lookup ----
GLINT_TEMPLATE_LOOKUP

// ---- On a skinned character (docs/engines.md, "On a skinned character") ----
// glintHeadToWorld: the model frame, model -> world, for column vectors
// (mul(glintHeadToWorld, float4(p, 1)) is p's world position, as Unity's and Unreal's
// matrices are used): the head joint's world transform from the engine's skeleton this
// frame times glint_params.json "head.front". p and n the skinned position and normal, eye
// and light (as glintShade takes it), all in world space: the engine skins the mesh, the
// lookup runs in the head's frame.
float3 glintHeadColumn(float4x4 m, int i) { return float3(m[0][i], m[1][i], m[2][i]); }
float3 glintShadeOnHead(float4x4 glintHeadToWorld, float3 p, float3 n, float3 eye, float4 light) {
    return glintShadeHeadFrame(p, n, eye, light, glintHeadColumn(glintHeadToWorld, 0), glintHeadColumn(glintHeadToWorld, 1),
                               glintHeadColumn(glintHeadToWorld, 2), glintHeadColumn(glintHeadToWorld, 3));
}
float4 glintHighlightOnHead(float4x4 glintHeadToWorld, float3 p, float3 n, float3 eye, float4 light) {
    return glintHighlightHeadFrame(p, n, eye, light, glintHeadColumn(glintHeadToWorld, 0), glintHeadColumn(glintHeadToWorld, 1),
                                   glintHeadColumn(glintHeadToWorld, 2), glintHeadColumn(glintHeadToWorld, 3));
}
// GLINT_TEMPLATE_BEGIN_BAKED

GLINT_TEMPLATE_BAKED_LOOKUP
// GLINT_TEMPLATE_END_BAKED
GLINT_TEMPLATE_HLSL_EPILOGUE
