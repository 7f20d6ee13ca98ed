#pragma once
// GLSL 4.10 sources of the renderer's programs. The mask sampling repeats, operation for
// operation, MaskRaster::sample (glint/shape/mask.hpp) so that the GPU cube map equals the
// CPU bake; the layer operations' inverse maps and the blend are not repeated here but
// pasted in from the per-texel rule the CPU baker runs too (rule::highlightRuleGlsl(), from
// core/src/rule/highlight_rule.glsl; docs/operations.md, "One source"), ahead of
// kHighlightGlsl. The model pass repeats glint/math/shading.hpp.

namespace glint::render::detail {

inline constexpr int kMaxLayers = 16;

// Texels per layer operation in the operations texture (a, b, then the kind in .r).
inline constexpr int kTexelsPerOp = 3;

// Shared by the cube pass and the direct-lookup model pass; needs rule::highlightRuleGlsl()
// (inverseOp, blendLayer) before it.
inline constexpr const char* kHighlightGlsl = R"GLSL(
const int MAX_LAYERS = 16;
const float PI = 3.14159265358979323846;
const int TEXELS_PER_OP = 3;     // kTexelsPerOp

uniform sampler2D uMasks;        // R32F: every layer's stored mask rows, stacked
uniform int uLayerCount;
uniform int uMaskWidth;          // W
uniform int uMaskHeight;         // H
uniform int uRowOffset[MAX_LAYERS];   // first atlas row of the layer
uniform int uRowBegin[MAX_LAYERS];    // MaskRaster::rowBegin
uniform int uRowCount[MAX_LAYERS];    // MaskRaster::rowCount
uniform vec2 uShift[MAX_LAYERS];      // (du mod 1, dv) when sampled shifted, else 0
uniform vec3 uColor[MAX_LAYERS];      // colour * intensity
uniform int uBlend[MAX_LAYERS];       // 0 add, 1 screen, 2 over
uniform sampler2D uOps;               // RGBA32F, one row: per operation its a, b and (kind, 0, 0, 0)
uniform int uOpBegin[MAX_LAYERS];     // index of the layer's first operation
uniform int uOpCount[MAX_LAYERS];     // how many it has (0: the mask sampled as drawn)

// Texture space of a direction (glint/math/texture_space.hpp uvFromDirection): the
// elevation asin(d.y / |d|) computed as atan(d.y, |d.xz|), the same angle, because GPUs'
// float asin is less precise (llvmpipe's by about 1e-4 near the poles); the exported
// shaders (glintUv, docs/engines.md) compute it the same way.
vec2 uvOf(vec3 d) {
    return vec2(0.5 + atan(d.x, d.z) / (2.0 * PI), 0.5 + atan(d.y, length(d.xz)) / PI);
}

float maskRow(int layer, int row, int c0, int c1, float fx) {
    int r = row - uRowBegin[layer];
    if (r < 0 || r >= uRowCount[layer]) return 0.0;
    int y = uRowOffset[layer] + r;
    float a = texelFetch(uMasks, ivec2(c0, y), 0).r;
    float b = texelFetch(uMasks, ivec2(c1, y), 0).r;
    return a + fx * (b - a);
}

// Bilinear, texel centres at ((i + 0.5) / W, (j + 0.5) / H), wrapping in u, 0 beyond the
// stored rows (MaskRaster::sample).
float sampleMask(int layer, vec2 uv) {
    float x = uv.x * float(uMaskWidth) - 0.5;
    float y = uv.y * float(uMaskHeight) - 0.5;
    float xf = floor(x);
    float yf = floor(y);
    float fx = x - xf;
    float fy = y - yf;
    int w = uMaskWidth;
    int c0 = int(xf - float(w) * floor(xf / float(w)));
    if (c0 >= w) c0 -= w;
    if (c0 < 0) c0 += w;
    int c1 = c0 + 1;
    if (c1 == w) c1 = 0;
    int r0 = int(yf);
    float lower = maskRow(layer, r0, c0, c1, fx);
    float upper = maskRow(layer, r0 + 1, c0, c1, fx);
    return lower + fy * (upper - lower);
}

// The layers composed in order onto transparent black (premultiplied RGBA). Each layer's
// lookup goes back through its operations, last to first (docs/operations.md), and the
// mask is sampled where it lands, shifted as without operations.
vec4 composeLayers(vec2 uv) {
    vec4 o = vec4(0.0);
    for (int i = 0; i < uLayerCount; ++i) {
        vec2 q = uv;
        bool keep = true;
        for (int k = uOpCount[i] - 1; k >= 0; --k) {
            int t = TEXELS_PER_OP * (uOpBegin[i] + k);
            vec4 a = texelFetch(uOps, ivec2(t, 0), 0);
            vec4 b = texelFetch(uOps, ivec2(t + 1, 0), 0);
            int kind = int(texelFetch(uOps, ivec2(t + 2, 0), 0).r);
            vec3 r = inverseOp(kind, a, b, q);
            if (!(r.z > 0.0)) {
                keep = false;
                break;
            }
            q = r.xy;
        }
        if (!keep) continue;
        float m = sampleMask(i, q - uShift[i]);
        if (!(m > 0.0)) continue;
        o = blendLayer(o, uColor[i], m, uBlend[i]);
    }
    return o;
}
)GLSL";

inline constexpr const char* kFullscreenVertex = R"GLSL(
void main() {
    // One triangle that covers the viewport.
    vec2 p = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
    gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);
}
)GLSL";

// The cube pass draws only the tiles of a face that some layer can reach: quads in
// normalized device coordinates.
inline constexpr const char* kTileVertex = R"GLSL(
layout(location = 0) in vec2 aPos;
void main() { gl_Position = vec4(aPos, 0.0, 1.0); }
)GLSL";

// Step II: one cube face per draw. Texel (column, row) of face uFace has its centre at
// s = (column + 0.5) / N, t = (row + 0.5) / N; row 0 is the first row in memory (the top
// of the face image, DESIGN.md section 2).
inline constexpr const char* kCubeFragment = R"GLSL(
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
    fragColor = composeLayers(uvOf(normalize(r)));
}
)GLSL";

inline constexpr const char* kModelVertex = R"GLSL(
layout(location = 0) in vec3 aPos;
layout(location = 1) in vec3 aNormal;
layout(location = 2) in vec2 aUv;
uniform mat4 uMvp;
uniform float uInflate;   // > 0 for the outline hull
out vec3 vPos;
out vec3 vNormal;
out vec2 vUv;

void main() {
    vPos = aPos;
    vNormal = aNormal;
    vUv = aUv;
    gl_Position = uMvp * vec4(aPos + aNormal * uInflate, 1.0);
}
)GLSL";

inline constexpr const char* kModelFragment = R"GLSL(
in vec3 vPos;
in vec3 vNormal;
in vec2 vUv;
out vec4 fragColor;

uniform bool uFlat;           // outline: a flat colour
uniform vec3 uFlatColor;
uniform vec3 uOrigin;         // O
uniform float uGamma;
uniform int uLightType;       // 0 directional (uLight = direction towards the light), 1 point (position)
uniform vec3 uLight;
uniform vec3 uLit;
uniform vec3 uShadow;
uniform float uThreshold;
uniform float uSoftness;
uniform vec3 uBase;
uniform bool uHasTexture;
uniform sampler2D uBaseTexture;   // linear RGB
uniform bool uHighlight;          // this sub-mesh gets the highlight
uniform int uLookup;              // 0 cube map, 1 direct
uniform samplerCube uEnvironment;
uniform int uMapMode;             // 0 add, 1 screen, 2 over
uniform int uView;                // DebugView
uniform int uShading;             // 0 Glint, 1 plain toon, 2 matcap
uniform sampler2D uMatcap;
uniform mat3 uViewRotation;
uniform vec3 uMatcapColor;

float smoothstepRef(float e0, float e1, float x) {
    if (e1 == e0) return x < e0 ? 0.0 : 1.0;
    float t = clamp((x - e0) / (e1 - e0), 0.0, 1.0);
    return t * t * (3.0 - 2.0 * t);
}

vec3 applyMap(vec3 below, vec4 map) {
    if (uMapMode == 0) return below + map.rgb;
    if (uMapMode == 1) return vec3(1.0) - (vec3(1.0) - below) * (vec3(1.0) - map.rgb);
    return below * (1.0 - map.a) + map.rgb;
}

void main() {
    if (uFlat) {
        fragColor = vec4(uFlatColor, 1.0);
        return;
    }
    vec3 n = normalize(vNormal);
    if (!gl_FrontFacing) n = -n;   // two-sided: hair cards are seen from both sides
    vec3 l = uLightType == 0 ? uLight : normalize(uLight - vPos);
    float k = smoothstepRef(uThreshold - uSoftness, uThreshold + uSoftness, dot(n, l));
    vec3 base = uBase;
    if (uHasTexture) base *= texture(uBaseTexture, vUv).rgb;
    vec3 toon = base * (uShadow + (uLit - uShadow) * k);

    vec3 r = vPos - uOrigin;
    float rl = length(r);
    vec3 pseudo = rl > 0.0 ? r / rl : vec3(0.0, 0.0, 1.0);
    vec3 bsum = uGamma * pseudo + (1.0 - uGamma) * n;
    float bl = length(bsum);
    vec3 b = bl > 1e-6 ? bsum / bl : pseudo;

    vec3 color = toon;
    vec4 map = vec4(0.0);
    if (uShading == 0 && uHighlight) {
        map = uLookup == 0 ? texture(uEnvironment, b) : composeLayers(uvOf(b));
        color = applyMap(toon, map);
    } else if (uShading == 2 && uHighlight) {
        vec3 vn = normalize(uViewRotation * n);
        float h = texture(uMatcap, vn.xy * 0.5 + 0.5).r;
        color = toon + uMatcapColor * h;
    }

    if (uView == 1) color = map.rgb;
    else if (uView == 2) color = toon;
    else if (uView == 3) color = n * 0.5 + 0.5;
    else if (uView == 4) color = pseudo * 0.5 + 0.5;
    else if (uView == 5) color = b * 0.5 + 0.5;
    fragColor = vec4(color, 1.0);
}
)GLSL";

inline constexpr const char* kLineVertex = R"GLSL(
layout(location = 0) in vec3 aPos;
uniform mat4 uMvp;
void main() { gl_Position = uMvp * vec4(aPos, 1.0); }
)GLSL";

inline constexpr const char* kLineFragment = R"GLSL(
uniform vec4 uColor;
out vec4 fragColor;
void main() { fragColor = uColor; }
)GLSL";

// Linear half-float colour -> sRGB-encoded output (the exact piecewise curve).
inline constexpr const char* kEncodeFragment = R"GLSL(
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
)GLSL";

}  // namespace glint::render::detail
