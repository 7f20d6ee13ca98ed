// Step II: one cube face per draw, each texel Glint's lookup of the layers at its
// direction (glintComposeLayersAngles). Texel (column, row) of face uFace has its centre at
// s = (column + 0.5) / N, t = (row + 0.5) / N; row 0 is the first row in memory (the top
// of the face image, docs/conventions.md).
uniform int uFace;
uniform int uFaceSize;
out vec4 fragColor;

void main() {
    vec2 st = gl_FragCoord.xy / float(uFaceSize);
    float sc = 2.0 * st.x - 1.0;
    float tc = 2.0 * st.y - 1.0;
    vec3 r;
    if (uFace == 0) r = vec3(1.0, -tc, -sc);
    else if (uFace == 1) r = vec3(-1.0, -tc, sc);
    else if (uFace == 2) r = vec3(sc, 1.0, tc);
    else if (uFace == 3) r = vec3(sc, -1.0, -tc);
    else if (uFace == 4) r = vec3(sc, -tc, 1.0);
    else r = vec3(-sc, -tc, -1.0);
    fragColor = glintComposeLayersAngles(glintUv(r), uAngles);
}
