
uniform samplerCube glintCube;  // this frame's cubes/frame_NNNN_*.png (RGB: the highlight on black, sRGB; A: coverage)
uniform vec3 glintEye;          // unused by the lookup (baked for the exported camera); kept for symmetry
uniform vec4 glintLight;        // the light in model space, for the toon diffuse
uniform bool glintHighlightOnly;
in vec3 glintPosition;
in vec3 glintNormal;
out highp vec4 glintFragColor;

void main() {
    vec3 n = normalize(glintNormal);
    if (!gl_FrontFacing) n = -n;
    vec3 origin = vec3(glintData[0].x, glintData[0].y, glintData[0].z);
    vec3 b = glintLookupDirection(glintPosition, n, origin, glintData[0].w);
    vec4 map = texture(glintCube, vec3(-b.x, b.y, b.z));
    vec3 c = glintHighlightOnly ? map.xyz : glintShadeMap(glintPosition, n, glintLight, map);
    glintFragColor = linearToOutputTexel(vec4(clamp(c, 0.0, 1.0), 1.0));
}
