// ---- Baked mode: Glint's cube map of the frame ----
// The highlight term at p: this frame's cube map (cubes/frame_NNNN_*: linear, premultiplied) at the
// gamma-blended pseudonormal. The eye is baked in (the exported frame's camera).
RULE_FN vec4 glintBakedHighlight(vec3 p, vec3 n) {
    vec3 origin = vec3(glintData[0].x, glintData[0].y, glintData[0].z);
    return GLINT_CUBE_SAMPLE(glintLookupDirection(p, n, origin, glintData[0].w));
}

RULE_FN vec3 glintBakedShade(vec3 p, vec3 n, vec4 light) {
    return glintShadeMap(p, n, light, glintBakedHighlight(p, n));
}
