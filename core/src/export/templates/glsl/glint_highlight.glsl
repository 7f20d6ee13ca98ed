// Glint highlight, direct lookup (glint export; docs/engines.md). Generated: do not edit.
// Model space: +Y up, the character faces +Z, u = 0.5 in front.
GLINT_TEMPLATE_DEFINES
GLINT_TEMPLATE_GLSL_PRELUDE
// GLINT_TEMPLATE_BEGIN_BAKED
GLINT_TEMPLATE_GLSL_BAKED_PRELUDE
// GLINT_TEMPLATE_END_BAKED

// ---- the per-texel rule, core/src/rule/highlight_rule.glsl ----
GLINT_TEMPLATE_RULE

// ---- Glint's lookup ----
GLINT_TEMPLATE_LOOKUP

// ---- On a skinned character (docs/engines.md, "On a skinned character") ----
// glintHeadToWorld: the model frame, model -> world: the head joint's world transform from
// the engine's skeleton this frame times glint_params.json "head.front" (column-major, as
// GLSL's mat4). p and n the skinned position and normal, eye and light (as glintShade takes
// it), all in world space: the engine skins the mesh, the lookup runs in the head's frame.
vec3 glintShadeOnHead(mat4 glintHeadToWorld, vec3 p, vec3 n, vec3 eye, vec4 light) {
    return glintShadeHeadFrame(p, n, eye, light, glintHeadToWorld[0].xyz, glintHeadToWorld[1].xyz, glintHeadToWorld[2].xyz,
                               glintHeadToWorld[3].xyz);
}
vec4 glintHighlightOnHead(mat4 glintHeadToWorld, vec3 p, vec3 n, vec3 eye, vec4 light) {
    return glintHighlightHeadFrame(p, n, eye, light, glintHeadToWorld[0].xyz, glintHeadToWorld[1].xyz,
                                   glintHeadToWorld[2].xyz, glintHeadToWorld[3].xyz);
}
// GLINT_TEMPLATE_BEGIN_BAKED

GLINT_TEMPLATE_BAKED_LOOKUP
// GLINT_TEMPLATE_END_BAKED
