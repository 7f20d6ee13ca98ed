// Step III (docs/rendering.md): the toon diffuse and the highlight map on it, the map from
// the cube map or from Glint's lookup directly (glintComposeLayersAngles), both at the lookup
// direction (glintLookupDirection); the rule's functions after lookup_inputs.glsl. Also the
// baselines the benchmarks measure against (a plain toon, a matcap) and the debug views.
// The renderer compiles it once per shading model and lookup (GLINT_SHADING: 0 Glint,
// 1 plain toon, 2 matcap; GLINT_LOOKUP: 0 cube map, 1 direct; #defined ahead of the text):
// a software GL runs both sides of a branch on a uniform, so one program for all of them
// made every frame pay for every model (docs/PERFORMANCE.md).
in vec3 vPos;
in vec3 vNormal;
in vec2 vUv;
out vec4 fragColor;

uniform bool uFlat;           // outline: a flat colour
uniform vec3 uFlatColor;
uniform vec4 uLight;          // (position, 1) point light, (direction it travels, 0) directional
uniform vec3 uBaseFactor;         // the sub-mesh's material colour, times the block's base colour
uniform bool uHasTexture;
uniform sampler2D uBaseTexture;   // linear RGB
uniform bool uHighlight;          // this sub-mesh gets the highlight
uniform samplerCube uEnvironment;
uniform int uView;                // DebugView
uniform sampler2D uMatcap;
uniform mat3 uViewRotation;
uniform vec3 uMatcapColor;

void main() {
    if (uFlat) {
        fragColor = vec4(uFlatColor, 1.0);
        return;
    }
    vec3 n = normalize(vNormal);
    if (!gl_FrontFacing) n = -n;   // two-sided: hair cards are seen from both sides
    vec4 base = GLINT_DATA(GLINT_BASE_MAP_MODE);
    vec3 baseColor = vec3(base.x, base.y, base.z) * uBaseFactor;
    if (uHasTexture) baseColor *= texture(uBaseTexture, vUv).rgb;
    vec3 toon = glintToonDiffuse(n, glintToLight(vPos, uLight), GLINT_DATA(GLINT_LIT_THRESHOLD),
                                 GLINT_DATA(GLINT_SHADOW_SOFTNESS), baseColor);

    vec4 og = GLINT_DATA(GLINT_ORIGIN_GAMMA);
    vec3 origin = vec3(og.x, og.y, og.z);
    vec3 b = glintLookupDirection(vPos, n, origin, og.w);

    vec3 color = toon;
    vec4 map = vec4(0.0);
#if GLINT_SHADING == 0
    if (uHighlight) {
#if GLINT_LOOKUP == 0
        map = texture(uEnvironment, b);
#else
        map = glintComposeLayersAngles(glintUv(b), uAngles);
#endif
        color = glintApplyMap(toon, map, int(base.w + 0.5));
    }
#elif GLINT_SHADING == 2
    if (uHighlight) {
        vec3 vn = normalize(uViewRotation * n);
        float h = texture(uMatcap, vn.xy * 0.5 + 0.5).r;
        color = toon + uMatcapColor * h;
    }
#endif

    if (uView == 1) color = map.rgb;
    else if (uView == 2) color = toon;
    else if (uView == 3) color = n * 0.5 + 0.5;
    else if (uView == 4) color = glintLookupDirection(vPos, n, origin, 1.0) * 0.5 + 0.5;   // the pseudonormal
    else if (uView == 5) color = b * 0.5 + 0.5;
    fragColor = vec4(color, 1.0);
}
