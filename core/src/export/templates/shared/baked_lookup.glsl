// ---- Baked mode: Glint's cube map of the frame ----
// The highlight term at p: this frame's cube map (cubes/frame_NNNN_*: linear, premultiplied) at the
// gamma-blended pseudonormal (glintLookupDirection). The eye is baked in (the exported
// frame's camera).
RULE_FN vec4 glintBakedHighlight(GLINT_INPUTS_IN vec3 p, vec3 n) {
    vec4 og = GLINT_DATA(GLINT_ORIGIN_GAMMA);
    return GLINT_CUBE_SAMPLE(glintLookupDirection(p, n, vec3(og.x, og.y, og.z), og.w));
}

RULE_FN vec3 glintBakedShade(GLINT_INPUTS_IN vec3 p, vec3 n, vec4 light) {
    return glintShadeMap(GLINT_INPUTS p, n, light, glintBakedHighlight(GLINT_INPUTS p, n));
}
