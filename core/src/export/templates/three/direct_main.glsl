uniform vec3 glintEye;          // the camera position, model space
uniform vec4 glintLight;        // (position, 1) point light, (direction it travels, 0) directional; model space
uniform bool glintHighlightOnly;
in vec3 glintPosition;
in vec3 glintNormal;
flat in vec4 glintViewLight;    // the frame's view and light angles, from the vertex stage
out highp vec4 glintFragColor;

void main() {
    vec3 n = normalize(glintNormal);
    if (!gl_FrontFacing) n = -n;   // two-sided, as Glint draws hair cards
    // The highlight once, then the switch picks (glintShadeMap: llvmpipe runs both sides).
    vec4 map = glintHighlightAngles(glintPosition, n, glintViewLight);
    vec3 c = glintHighlightOnly ? map.xyz : glintShadeMap(glintPosition, n, glintLight, map);
    // ShaderMaterial output is not converted by three.js: encode for the renderer's output
    // colour space here (sRGB by default), as Glint writes its 8-bit PNGs.
    glintFragColor = linearToOutputTexel(vec4(clamp(c, 0.0, 1.0), 1.0));
}
