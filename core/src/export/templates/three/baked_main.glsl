
uniform samplerCube glintCube;  // this frame's cubes/frame_NNNN_*.png (RGB: the highlight on black, sRGB; A: coverage)
uniform vec3 glintEye;          // unused by the lookup (baked for the exported camera); the vertex stage's
uniform vec4 glintLight;        // the light in model space, for the toon diffuse
uniform bool glintHighlightOnly;
in vec3 glintPosition;
in vec3 glintNormal;
out highp vec4 glintFragColor;

void main() {
    vec3 n = normalize(glintNormal);
    if (!gl_FrontFacing) n = -n;
    vec4 og = GLINT_DATA(GLINT_ORIGIN_GAMMA);
    vec3 b = glintLookupDirection(glintPosition, n, vec3(og.x, og.y, og.z), og.w);
    vec4 map = texture(glintCube, vec3(-b.x, b.y, b.z));
    vec3 c = glintHighlightOnly ? map.xyz : glintShadeMap(glintPosition, n, glintLight, map);
    glintFragColor = linearToOutputTexel(vec4(clamp(c, 0.0, 1.0), 1.0));
}
