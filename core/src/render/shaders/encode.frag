// Linear half-float colour -> sRGB-encoded output (the exact piecewise curve).
uniform sampler2D uColorBuffer;
out vec4 fragColor;

float encode(float c) {
    c = clamp(c, 0.0, 1.0);
    return c <= 0.0031308 ? 12.92 * c : 1.055 * pow(c, 1.0 / 2.4) - 0.055;
}

void main() {
    vec4 c = texelFetch(uColorBuffer, ivec2(gl_FragCoord.xy), 0);
    fragColor = vec4(encode(c.r), encode(c.g), encode(c.b), 1.0);
}
