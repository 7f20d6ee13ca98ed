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
// GLINT_TEMPLATE_BEGIN_BAKED

GLINT_TEMPLATE_BAKED_LOOKUP
// GLINT_TEMPLATE_END_BAKED
