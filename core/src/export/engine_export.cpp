// glint export, direct mode: the package (docs/engines.md), the GLSL and HLSL targets
// and what the other targets share (package.hpp).
#include "glint/export/engine_export.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include <nlohmann/json.hpp>
#include <unistd.h>

#include "glint/bake/baker.hpp"
#include "glint/bake/layer_masks.hpp"
#include "glint/bake/layer_ops.hpp"
#include "glint/error.hpp"
#include "glint/graph/evaluate.hpp"
#include "glint/io/file.hpp"
#include "glint/io/image.hpp"
#include "glint/math/cube.hpp"
#include "glint/render/renderer.hpp"
#include "package.hpp"
#include "rule/highlight_rule_glsl.hpp"

namespace fs = std::filesystem;

namespace glint {

namespace {

constexpr int kGlobalVec4s = 4;
constexpr int kLayerHeaderVec4s = 4;
constexpr int kVec4sPerOp = 3;

// Between the target's prelude and the rule: the data block and the mask atlas.
constexpr const char* kGlslPrelude = R"GLSL(// GLSL target: include after "#version 410 core" (or later).
uniform sampler2D glintMasks;                 // glint_masks.png, no filtering needed (texelFetch)
uniform vec4 glintData[GLINT_DATA_VEC4S];     // one frame of glint_params.json "data"
#define GLINT_ATAN2(y, x) atan(y, x)
#define GLINT_MASK_TEXEL(col, row) texelFetch(glintMasks, ivec2(col, row), 0).r
)GLSL";

constexpr const char* kHlslPrelude = R"HLSL(// HLSL target (Shader Model 5). The GLSL type and function names the rule is written in
// are defines here, undefined again at the end of this file.
#define vec2 float2
#define vec3 float3
#define vec4 float4
#define ivec2 int2
#define mix lerp
#define fract frac
#ifndef GLINT_INPUTS_DECLARED                 // an engine's wrapper may declare them its own way
Texture2D<float4> glintMasks : register(t0);  // glint_masks.png, read with Load (no sampler)
cbuffer GlintParams : register(b0) {
    float4 glintData[GLINT_DATA_VEC4S];       // one frame of glint_params.json "data"
};
#endif
#define GLINT_ATAN2(y, x) atan2(y, x)
#define GLINT_MASK_TEXEL(col, row) glintMasks.Load(int3(col, row, 0)).r
)HLSL";

}  // namespace

// Glint's lookup, written in the subset both languages read alike (the rule's own,
// plus the two macros above). Repeats glint/math/angles.cpp computeOffset,
// glint/math/texture_space.cpp uvFromDirection, MaskRaster::sample, the renderer's direct
// lookup (core/src/render/shaders.hpp composeLayers) and toon shading
// (glint/math/shading.hpp): tests/engines/test_engines.cpp holds them together.
const char* const export_detail::kLookupBodyGlsl = R"GLSL(
const float GLINT_PI = 3.14159265358979323846f;

// Azimuth atan2(r.x, r.z) and elevation of r (glint/math/angles.hpp anglesOf).
RULE_FN vec2 glintAngles(vec3 r) {
    return vec2(GLINT_ATAN2(r.x, r.z), GLINT_ATAN2(r.y, sqrt(r.x * r.x + r.z * r.z)));
}

// light: (position, 1) for a point light, (direction it travels, 0) for a directional one.
RULE_FN vec3 glintLightVector(vec4 light, vec3 origin) {
    vec3 l = vec3(light.x, light.y, light.z);
    return light.w > 0.5f ? l - origin : -l;
}

// (du, dv) of one layer from the angles of the view (ve) and light (li) vectors:
// w = (alpha_view, alpha_light, beta_view, beta_light), limits = (dv_min, dv_max).
RULE_FN vec2 glintShift(vec4 w, vec2 limits, vec2 ve, vec2 li) {
    float du = (w.x * ve.x + w.y * li.x) / (2.0f * GLINT_PI);
    float dv = (w.z * ve.y + w.w * li.y) / GLINT_PI;
    dv = max(limits.x, min(dv, limits.y));
    return vec2(du, dv);
}

// (du, dv) of one layer; eye, light and origin in model space (computeOffset).
RULE_FN vec2 glintOffset(vec4 w, vec2 limits, vec3 eye, vec4 light, vec3 origin) {
    return glintShift(w, limits, glintAngles(eye - origin), glintAngles(glintLightVector(light, origin)));
}

// The frame's view and light angles: (azimuth, elevation) of e - O, then of the light
// vector; eye and light in model space. The same for every pixel of a frame, so a vertex
// stage (or the host) can compute them once and pass them on, flat, to the ...Angles
// functions below: the fragments then compute no du, dv of their own.
RULE_FN vec4 glintFrameAngles(vec3 eye, vec4 light) {
    vec3 origin = vec3(glintData[0].x, glintData[0].y, glintData[0].z);
    vec2 ve = glintAngles(eye - origin);
    vec2 li = glintAngles(glintLightVector(light, origin));
    return vec4(ve.x, ve.y, li.x, li.y);
}

// Texture space of a direction: u = 0.5 + atan2(d.x, d.z) / 2pi (front +Z at 0.5),
// v = 0.5 + asin(d.y / |d|) / pi (0 at -Y, 1 at +Y), computed as the elevation
// atan2(d.y, |d.xz|): the same angle, and GPUs' float atan2 is closer than their asin.
RULE_FN vec2 glintUv(vec3 d) {
    vec2 a = glintAngles(d);
    return vec2(0.5f + a.x / (2.0f * GLINT_PI), 0.5f + a.y / GLINT_PI);
}

// The lookup direction: the pseudonormal (p - O) / |p - O| blended with the unit normal n.
RULE_FN vec3 glintLookupDirection(vec3 p, vec3 n, vec3 origin, float gamma) {
    vec3 r = p - origin;
    float rl = length(r);
    vec3 pseudo = rl > 0.0f ? r / rl : vec3(0.0f, 0.0f, 1.0f);
    vec3 bsum = gamma * pseudo + (1.0f - gamma) * n;
    float bl = length(bsum);
    return bl > 0.000001f ? bsum / bl : pseudo;
}

// Row `row` (0 at v = 0) of layer `layer`, between columns c0 and c1. The atlas holds
// the layers top to bottom, each upright (its first row in the file is v = 1).
RULE_FN float glintMaskRow(GLINT_MASKS_IN int layer, int row, int c0, int c1, float fx) {
    if (row < 0 || row >= GLINT_MASK_HEIGHT) return 0.0f;
    int y = layer * GLINT_MASK_HEIGHT + (GLINT_MASK_HEIGHT - 1 - row);
    float a = GLINT_MASK_TEXEL(c0, y);
    float b = GLINT_MASK_TEXEL(c1, y);
    return a + fx * (b - a);
}

// Bilinear, texel centres at ((i + 0.5) / W, (j + 0.5) / H), wrapping in u, 0 beyond v.
RULE_FN float glintSampleMask(GLINT_MASKS_IN int layer, vec2 uv) {
    float x = uv.x * float(GLINT_MASK_WIDTH) - 0.5f;
    float y = uv.y * float(GLINT_MASK_HEIGHT) - 0.5f;
    float xf = floor(x);
    float yf = floor(y);
    float fx = x - xf;
    float fy = y - yf;
    float w = float(GLINT_MASK_WIDTH);
    int c0 = int(xf - w * floor(xf / w));
    if (c0 >= GLINT_MASK_WIDTH) c0 -= GLINT_MASK_WIDTH;
    if (c0 < 0) c0 += GLINT_MASK_WIDTH;
    int c1 = c0 + 1;
    if (c1 == GLINT_MASK_WIDTH) c1 = 0;
    int r0 = int(yf);
    float lower = glintMaskRow(GLINT_MASKS layer, r0, c0, c1, fx);
    float upper = glintMaskRow(GLINT_MASKS layer, r0 + 1, c0, c1, fx);
    return lower + fy * (upper - lower);
}

// The layers composed onto transparent black at (u, v) (premultiplied RGBA), each shifted
// by its (du, dv) for the frame's angles (glintFrameAngles) and taken back through its
// operations. A package
// whose layers have no operations (GLINT_MAX_OPS 0) is written without the operations
// loop (the lines between the GLINT_OPERATIONS markers): software rasterizers run a
// loop's body at least once, masked, even when no pixel iterates.
RULE_FN vec4 glintComposeLayersAngles(GLINT_MASKS_IN vec2 uv, vec4 angles) {
    vec2 ve = vec2(angles.x, angles.y);
    vec2 li = vec2(angles.z, angles.w);
    vec4 o = vec4(0.0f, 0.0f, 0.0f, 0.0f);
    for (int i = 0; i < GLINT_LAYERS; ++i) {
        int base = 4 + i * (4 + 3 * GLINT_MAX_OPS);
        vec4 head = glintData[base + 1];
        vec2 shift = glintShift(glintData[base], vec2(head.x, head.y), ve, li);
        // Outside the layer's reach (where its mask, shifted and through its operations,
        // can be non-zero: u centre, u half-width, v min, v max at zero shift) it adds
        // nothing: skip the operations and the mask taps.
        vec4 reach = glintData[base + 3];
        float ru = uv.x - shift.x - reach.x;
        ru = ru - floor(ru + 0.5f);
        float rv = uv.y - shift.y;
        if (rv < reach.z || rv > reach.w || abs(ru) > reach.y) continue;
        vec2 q = uv;
        // GLINT_OPERATIONS_BEGIN
        bool keep = true;
        for (int k = int(head.w + 0.5f) - 1; k >= 0; --k) {
            int t = base + 4 + 3 * k;
            vec4 a = glintData[t];
            int kind = int(glintData[t + 2].x + 0.5f);
            if (kind != OP_TRANSLATE) {
                // Pivots (and the square's centre) travel with the shift.
                a.x = a.x + shift.x;
                a.y = a.y + shift.y;
            }
            vec3 r = inverseOp(kind, a, glintData[t + 1], q);
            if (!(r.z > 0.0f)) {
                keep = false;
                break;
            }
            q = vec2(r.x, r.y);
        }
        if (!keep) continue;
        // GLINT_OPERATIONS_END
        float m = glintSampleMask(GLINT_MASKS i, vec2(q.x - (shift.x - floor(shift.x)), q.y - shift.y));
        if (!(m > 0.0f)) continue;
        vec4 c = glintData[base + 2];
        o = blendLayer(o, vec3(c.x, c.y, c.z), m, int(head.z + 0.5f));
    }
    return o;
}

RULE_FN vec4 glintComposeLayers(GLINT_MASKS_IN vec2 uv, vec3 eye, vec4 light) {
    return glintComposeLayersAngles(GLINT_MASKS uv, glintFrameAngles(eye, light));
}

// The highlight term at surface point p (model space) with unit normal n.
RULE_FN vec4 glintHighlightAngles(GLINT_MASKS_IN vec3 p, vec3 n, vec4 angles) {
    vec3 origin = vec3(glintData[0].x, glintData[0].y, glintData[0].z);
    vec3 d = glintLookupDirection(p, n, origin, glintData[0].w);
    return glintComposeLayersAngles(GLINT_MASKS glintUv(d), angles);
}

RULE_FN vec4 glintHighlight(GLINT_MASKS_IN vec3 p, vec3 n, vec3 eye, vec4 light) {
    return glintHighlightAngles(GLINT_MASKS p, n, glintFrameAngles(eye, light));
}

RULE_FN float glintSmoothstep(float e0, float e1, float x) {
    if (e1 == e0) return x < e0 ? 0.0f : 1.0f;
    float t = clamp((x - e0) / (e1 - e0), 0.0f, 1.0f);
    return t * t * (3.0f - 2.0f * t);
}

// Toon diffuse: base * mix(shadow, lit, smoothstep(t - s, t + s, dot(n, l))), l towards
// the light.
RULE_FN vec3 glintToon(vec3 p, vec3 n, vec4 light, vec3 baseColor) {
    vec3 lv = vec3(light.x, light.y, light.z);
    vec3 l = light.w > 0.5f ? normalize(lv - p) : normalize(-lv);
    vec4 lit = glintData[1];
    vec4 shadow = glintData[2];
    float k = glintSmoothstep(lit.w - shadow.w, lit.w + shadow.w, dot(n, l));
    vec3 sc = vec3(shadow.x, shadow.y, shadow.z);
    return baseColor * (sc + (vec3(lit.x, lit.y, lit.z) - sc) * k);
}

// The highlight map (premultiplied RGBA) put onto the toon diffuse in the sphere's map
// mode (glintData[3].w: 0 add, 1 screen, 2 over).
RULE_FN vec3 glintApplyMap(vec3 toon, vec4 map) {
    vec3 m = vec3(map.x, map.y, map.z);
    int mode = int(glintData[3].w + 0.5f);
    if (mode == BLEND_ADD) return toon + m;
    if (mode == BLEND_SCREEN) return vec3(1.0f, 1.0f, 1.0f) - (vec3(1.0f, 1.0f, 1.0f) - toon) * (vec3(1.0f, 1.0f, 1.0f) - m);
    return toon * (1.0f - map.w) + m;
}

// The final colour from the highlight map at p (premultiplied RGBA: glintHighlight's,
// or a baked one): the map on the toon diffuse. A shader with a highlight-only switch
// computes the map once and picks between it and this: a software rasterizer runs both
// sides of an if on a uniform, so glintShade on one side would compute the map twice.
RULE_FN vec3 glintShadeMap(vec3 p, vec3 n, vec4 light, vec4 map) {
    vec3 baseColor = vec3(glintData[3].x, glintData[3].y, glintData[3].z);
    return glintApplyMap(glintToon(p, n, light, baseColor), map);
}

// The final colour: the highlight on the toon diffuse.
RULE_FN vec3 glintShadeAngles(GLINT_MASKS_IN vec3 p, vec3 n, vec4 angles, vec4 light) {
    return glintShadeMap(p, n, light, glintHighlightAngles(GLINT_MASKS p, n, angles));
}

RULE_FN vec3 glintShade(GLINT_MASKS_IN vec3 p, vec3 n, vec3 eye, vec4 light) {
    return glintShadeAngles(GLINT_MASKS p, n, glintFrameAngles(eye, light), light);
}
)GLSL";

namespace {
void replaceAll(std::string& text, const std::string& from, const std::string& to) {
    for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
        text.replace(at, from.size(), to);
}
}  // namespace

std::string export_detail::lookupBody(int maxOps, bool masksAsParameter) {
    std::string body = kLookupBodyGlsl;
    // The mask atlas: a global (GLINT_MASK_TEXEL reads it), or the first parameter of the
    // functions that reach it.
    replaceAll(body, "GLINT_MASKS_IN ", masksAsParameter ? "Texture2D<float4> glintMasks, " : "");
    replaceAll(body, "GLINT_MASKS ", masksAsParameter ? "glintMasks, " : "");
    if (body.find("GLINT_MASKS") != std::string::npos) throw std::logic_error("lookup body: a GLINT_MASKS token is left");
    if (maxOps > 0) return body;
    const std::string begin = "        // GLINT_OPERATIONS_BEGIN\n", end = "        // GLINT_OPERATIONS_END\n";
    const std::size_t a = body.find(begin), b = body.find(end);
    if (a == std::string::npos || b == std::string::npos || b < a) throw std::logic_error("lookup body: no operations markers");
    return body.erase(a, b + end.size() - a);
}

// Baked mode (GLSL and HLSL): the frame's cube map (GLINT_CUBE_SAMPLE) looked up with the
// gamma-blended pseudonormal, and put onto the toon diffuse.
const char* const export_detail::kBakedBodyGlsl = R"GLSL(
// ---- Baked mode: Glint's cube map of the frame ----
// The highlight term at p: this frame's cube map (cubes/frame_NNNN_*.png) at the
// gamma-blended pseudonormal. The eye is baked in (the exported frame's camera).
RULE_FN vec4 glintBakedHighlight(vec3 p, vec3 n) {
    vec3 origin = vec3(glintData[0].x, glintData[0].y, glintData[0].z);
    return GLINT_CUBE_SAMPLE(glintLookupDirection(p, n, origin, glintData[0].w));
}

RULE_FN vec3 glintBakedShade(vec3 p, vec3 n, vec4 light) {
    return glintShadeMap(p, n, light, glintBakedHighlight(p, n));
}
)GLSL";

constexpr const char* kGlslBakedPrelude = R"GLSL(uniform samplerCube glintCube;                // this frame's six faces: sRGB texture (GL_SRGB8_ALPHA8), linear filtering
#define GLINT_CUBE_SAMPLE(d) texture(glintCube, d)
)GLSL";

constexpr const char* kHlslBakedPrelude = R"HLSL(#ifndef GLINT_INPUTS_DECLARED
TextureCube<float4> glintCube : register(t1);    // this frame's six faces: an _SRGB format, linear filtering
SamplerState glintCubeSampler : register(s1);
#endif
#define GLINT_CUBE_SAMPLE(d) glintCube.Sample(glintCubeSampler, d)
)HLSL";

namespace {

constexpr const char* kHlslEpilogue = "#undef vec2\n#undef vec3\n#undef vec4\n#undef ivec2\n#undef mix\n#undef fract\n";

// HLSL reads `const` at global scope as a uniform: the rule's constants become static
// const there (a text substitution of the lines that start with "const ").
std::string hlslConstants(std::string text) {
    std::string out;
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line)) {
        if (line.rfind("const ", 0) == 0) line = "static " + line;
        out += line;
        out += '\n';
    }
    return out;
}

Diagnostic problem(const std::string& where, const std::string& message) { return {"", where, message}; }

std::string layerName(const LayerSpec& l, std::size_t index) {
    return l.name.empty() ? "layer " + std::to_string(index) : "highlight '" + l.name + "'";
}

const char* blendName(BlendMode m) {
    switch (m) {
        case BlendMode::Add: return "add";
        case BlendMode::Screen: return "screen";
        case BlendMode::Over: return "over";
    }
    return "add";
}

void put(std::vector<float>& d, std::size_t at, double x, double y, double z, double w) {
    d[4 * at] = static_cast<float>(x);
    d[4 * at + 1] = static_cast<float>(y);
    d[4 * at + 2] = static_cast<float>(z);
    d[4 * at + 3] = static_cast<float>(w);
}

void writeText(const fs::path& path, const std::string& text) {
    std::ofstream f(path, std::ios::binary);
    f << text;
    f.close();
    if (!f) throw RuntimeFailure("cannot write " + path.string());
}

// Mask row j (0 at v = 0) as an 8-bit grey value per texel, written RGBA (linear, alpha 1).
void maskPixels(const MaskRaster& mask, int width, int height, std::vector<float>& rgba, int topRow) {
    for (int j = 0; j < height; ++j) {
        const int y = topRow + (height - 1 - j);
        for (int i = 0; i < width; ++i) {
            const float m = std::clamp(mask.at(i, j), 0.0f, 1.0f);
            float* p = &rgba[(static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(i)) * 4];
            p[0] = p[1] = p[2] = m;
            p[3] = 1.0f;
        }
    }
}


nlohmann::json vec3Json(const glm::dvec3& v) { return {v.x, v.y, v.z}; }

// glint_params.json (docs/engines.md, "glint_params.json").
nlohmann::json paramsJson(const export_detail::Package& pkg) {
    const std::vector<ExportFrame>& frames = pkg.frames;
    nlohmann::json j;
    j["format"] = "glint-engine-export";
    j["version"] = 1;
    j["preset"] = pkg.options.presetName;
    j["mode"] = pkg.options.mode == ExportMode::Direct ? "direct" : "baked";
    j["target"] = exportTargetName(pkg.options.target);
    j["mask"] = {{"width", pkg.maskWidth}, {"height", pkg.maskHeight}, {"atlas", "glint_masks.png"}};
    j["data_vec4s"] = exportDataVec4Count(pkg.layerCount(), pkg.maxOps);
    j["max_ops"] = pkg.maxOps;
    nlohmann::json jl = nlohmann::json::array();
    for (int i = 0; i < pkg.layerCount(); ++i) {
        const LayerSpec& l = frames.front().sphere.layers[pkg.layers[static_cast<std::size_t>(i)]];
        char name[32];
        std::snprintf(name, sizeof name, "masks/layer_%02d.png", i);
        jl.push_back({{"index", i}, {"name", l.name}, {"mask", name},
                      {"atlas_rows", {i * pkg.maskHeight, (i + 1) * pkg.maskHeight}}});
    }
    j["layers"] = jl;
    nlohmann::json jf = nlohmann::json::array();
    for (const ExportFrame& f : frames) {
        nlohmann::json fr;
        fr["frame"] = f.frame;
        const ShadingSpec& sh = f.shading;
        fr["origin"] = vec3Json(f.sphere.origin);
        fr["gamma"] = sh.gamma;
        fr["toon"] = {{"lit", vec3Json(sh.toon.litColor)}, {"shadow", vec3Json(sh.toon.shadowColor)},
                      {"threshold", sh.toon.threshold}, {"softness", sh.toon.softness},
                      {"base", vec3Json(sh.baseColor)}};
        fr["map_blend"] = blendName(mapBlendMode(f.sphere));
        nlohmann::json fl = nlohmann::json::array();
        for (const std::size_t index : pkg.layers) {
            const LayerSpec& l = f.sphere.layers[index];
            const glm::dvec3 c = l.color * l.intensity;
            nlohmann::json ops = nlohmann::json::array();
            for (const ResolvedOp& op : resolveOps(l, Offset{}))
                ops.push_back({{"kind", op.kind}, {"a", {op.a.x, op.a.y, op.a.z, op.a.w}}, {"b", {op.b.x, op.b.y, op.b.z, op.b.w}}});
            fl.push_back({{"alpha_view", l.motion.alphaView}, {"alpha_light", l.motion.alphaLight},
                          {"beta_view", l.motion.betaView}, {"beta_light", l.motion.betaLight},
                          {"dv_min", l.motion.dvMin}, {"dv_max", l.motion.dvMax},
                          {"color", vec3Json(c)}, {"blend", blendName(l.blend)}, {"ops", ops}});
        }
        fr["layers"] = fl;
        // The shot: what glint render would draw this frame with.
        fr["camera"] = {{"eye", vec3Json(f.camera.eye)}, {"target", vec3Json(f.camera.target)},
                        {"up", vec3Json(f.camera.up)}, {"fov_y_deg", f.camera.fovYDegrees}};
        if (f.light.kind == Light::Kind::Point)
            fr["light"] = {{"type", "point"}, {"position", vec3Json(f.light.position)}};
        else
            fr["light"] = {{"type", "directional"}, {"direction", vec3Json(f.light.direction)}};
        nlohmann::json m = nlohmann::json::array();
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r) m.push_back(f.model[c][r]);
        fr["model_matrix"] = m;
        fr["data"] = exportFrameData(f.sphere, f.shading, pkg.layers, pkg.maxOps, pkg.extents);
        jf.push_back(fr);
    }
    j["frames"] = jf;
    return j;
}

// The Unity wrapper of the HLSL target (untested in Unity: it does not run here): a
// ShaderLab shader for the built-in pipeline's forward base pass that includes
// glint_highlight.hlsl, and a script that feeds one frame's data block. Unity is
// left-handed and its importers negate x of right-handed files (OBJ, FBX, glTF), so the
// object-space vectors are mirrored back in x before Glint's functions see them.
std::string unityShader(int dataVec4s) {
    std::ostringstream s;
    s << "// Glint highlight for Unity's built-in render pipeline (glint export --target hlsl;\n"
      << "// docs/engines.md, \"Unity and Unreal\"). Generated: do not edit. UNTESTED in Unity.\n"
      << "// Put this file next to glint_highlight.hlsl in the project's Assets; import\n"
      << "// glint_masks.png with sRGB off, no mipmaps, Point filtering, no compression.\n"
      << "Shader \"Glint/Highlight\" {\n"
      << "    Properties {\n"
      << "        glintMasks (\"Glint masks (glint_masks.png)\", 2D) = \"black\" {}\n"
      << "        _GlintHighlightOnly (\"Highlight term only\", Float) = 0\n"
      << "    }\n"
      << "    SubShader {\n"
      << "        Tags { \"RenderType\" = \"Opaque\" }\n"
      << "        Pass {\n"
      << "            Tags { \"LightMode\" = \"ForwardBase\" }\n"
      << "            Cull Off\n"
      << "            HLSLPROGRAM\n"
      << "            #pragma vertex vert\n"
      << "            #pragma fragment frag\n"
      << "            #include \"UnityCG.cginc\"\n"
      << "            #define GLINT_INPUTS_DECLARED\n"
      << "            Texture2D<float4> glintMasks;\n"
      << "            float4 glintData[" << dataVec4s << "];   // set by GlintHighlight.cs (Material.SetVectorArray)\n"
      << "            float _GlintHighlightOnly;\n"
      << "            #include \"glint_highlight.hlsl\"\n"
      << "            // Unity's object space is Glint's model space mirrored in x (see above).\n"
      << "            float3 glintFromUnity(float3 v) { return float3(-v.x, v.y, v.z); }\n"
      << "            struct GlintVaryings {\n"
      << "                float4 position : SV_POSITION;\n"
      << "                float3 p : TEXCOORD0;   // object space\n"
      << "                float3 n : TEXCOORD1;\n"
      << "            };\n"
      << "            GlintVaryings vert(appdata_base v) {\n"
      << "                GlintVaryings o;\n"
      << "                o.position = UnityObjectToClipPos(v.vertex);\n"
      << "                o.p = v.vertex.xyz;\n"
      << "                o.n = v.normal;\n"
      << "                return o;\n"
      << "            }\n"
      << "            float4 frag(GlintVaryings i, bool front : SV_IsFrontFace) : SV_Target {\n"
      << "                float3 n = normalize(i.n);\n"
      << "                if (!front) n = -n;   // two-sided, as Glint draws hair cards\n"
      << "                float3 p = glintFromUnity(i.p);\n"
      << "                n = glintFromUnity(n);\n"
      << "                float3 eye = glintFromUnity(mul(unity_WorldToObject, float4(_WorldSpaceCameraPos, 1.0)).xyz);\n"
      << "                // _WorldSpaceLightPos0: (direction towards the light, 0) or (position, 1).\n"
      << "                float4 light;\n"
      << "                if (_WorldSpaceLightPos0.w > 0.5)\n"
      << "                    light = float4(glintFromUnity(mul(unity_WorldToObject, float4(_WorldSpaceLightPos0.xyz, 1.0)).xyz), 1.0);\n"
      << "                else\n"
      << "                    light = float4(-glintFromUnity(normalize(mul((float3x3)unity_WorldToObject, _WorldSpaceLightPos0.xyz))), 0.0);\n"
      << "                float4 map = glintHighlight(p, n, eye, light);   // once (glintShadeMap)\n"
      << "                return float4(_GlintHighlightOnly > 0.5 ? map.xyz : glintShadeMap(p, n, light, map), 1.0);\n"
      << "            }\n"
      << "            ENDHLSL\n"
      << "        }\n"
      << "    }\n"
      << "}\n";
    return s.str();
}

constexpr const char* kUnityScript = R"CS(// Glint highlight for Unity (glint export --target hlsl; docs/engines.md). Generated:
// do not edit. UNTESTED in Unity. Attach to the character's renderer whose material uses
// the shader "Glint/Highlight"; assign glint_params.json (a TextAsset) to Parameters.
// Every frame it puts the data block of the shot's frame (the timeline's time x fps, held
// at the first and last exported frames) into the material's glintData.
using UnityEngine;

[ExecuteAlways]
[RequireComponent(typeof(Renderer))]
public class GlintHighlight : MonoBehaviour {
    public TextAsset parameters;     // glint_params.json
    public float framesPerSecond = 24f;
    public int firstFrameAtTimeZero = 1;

    [System.Serializable] class Frame { public int frame; public float[] data; }
    [System.Serializable] class Package { public int data_vec4s; public Frame[] frames; }

    Package package;
    Vector4[] block;

    void OnEnable() {
        package = parameters != null ? JsonUtility.FromJson<Package>(parameters.text) : null;
        block = package != null ? new Vector4[package.data_vec4s] : null;
    }

    void Update() {
        if (package == null || package.frames == null || package.frames.Length == 0) return;
        int want = firstFrameAtTimeZero + Mathf.FloorToInt(Time.time * framesPerSecond + 0.5f);
        Frame f = package.frames[0];
        foreach (Frame c in package.frames) if (c.frame <= want) f = c;
        for (int i = 0; i < block.Length; ++i)
            block[i] = new Vector4(f.data[4 * i], f.data[4 * i + 1], f.data[4 * i + 2], f.data[4 * i + 3]);
        GetComponent<Renderer>().sharedMaterial.SetVectorArray("glintData", block);
    }
}
)CS";

// Unreal (docs/engines.md, "Unreal"): a material Custom node can neither take an array
// nor see a global texture, so its include reads the masks from a parameter and the data
// block from a texture that holds every exported frame, one row each.
constexpr const char* kUnrealNodeCode = R"HLSL(// Glint highlight: the Code of an Unreal material Custom node (glint export --target hlsl;
// docs/engines.md, "Unreal"). UNTESTED IN UNREAL: only compiled and run as HLSL elsewhere.
//   Output Type: CMOT Float 3.  Include File Paths: the virtual path of GlintHighlight.ush
//   (e.g. /Project/Glint/GlintHighlight.ush after mapping a shader folder).
//   Inputs, all in the mesh's Glint model frame (+Y up, the character faces +Z):
//     Position (float3), Normal (float3), Eye (float3: the camera position),
//     Light (float4: (position, 1) point or (direction it travels, 0) directional),
//     Frame (float: the row of glint_data.exr, 0 = the first exported frame),
//     HighlightOnly (float: > 0.5 gives the highlight term alone),
//     Masks (Texture Object: glint_masks.png), Data (Texture Object: glint_data.exr).
glintLoadFrame(Data, Frame);
float3 n = normalize(Normal);
float4 map = glintHighlight(Masks, Position, n, Eye, Light);   // once: see glintShadeMap
return HighlightOnly > 0.5 ? map.rgb : glintShadeMap(Position, n, Light, map);
)HLSL";

std::string unrealInclude(const export_detail::Package& pkg) {
    const int vec4s = exportDataVec4Count(pkg.layerCount(), pkg.maxOps);
    std::ostringstream s;
    s << "// Glint highlight for Unreal material Custom nodes (glint export --target hlsl; docs/engines.md,\n"
      << "// \"Unreal\"). Generated: do not edit. UNTESTED IN UNREAL: compiled and run only as HLSL elsewhere.\n"
      << "// Model space: +Y up, the character faces +Z, u = 0.5 in front.\n"
      << "#pragma once\n"
      << "#define GLINT_LAYERS " << pkg.layerCount() << "\n"
      << "#define GLINT_MAX_OPS " << pkg.maxOps << "\n"
      << "#define GLINT_DATA_VEC4S " << vec4s << "\n"
      << "#define GLINT_FRAMES " << pkg.frames.size() << "\n"
      << "#define GLINT_MASK_WIDTH " << pkg.maskWidth << "\n"
      << "#define GLINT_MASK_HEIGHT " << pkg.maskHeight << "\n"
      << "#define GLINT_INPUTS_DECLARED\n"
      << "// The current frame's data block, copied from the data texture by glintLoadFrame.\n"
      << "static float4 glintData[GLINT_DATA_VEC4S];\n"
      << kHlslPrelude << "\n// ---- the per-texel rule, core/src/rule/highlight_rule.glsl (const -> static const) ----\n"
      << hlslConstants(render::detail::kHighlightRuleGlsl) << "\n// ---- Glint's lookup (the masks a parameter) ----"
      << hlslConstants(export_detail::lookupBody(pkg.maxOps, true))
      << "\n// Row `frame` of glint_data.exr (GLINT_DATA_VEC4S RGBA float texels per row, one row per exported\n"
      << "// frame) into glintData.\n"
      << "void glintLoadFrame(Texture2D<float4> data, float frame) {\n"
      << "    int row = clamp(int(frame + 0.5f), 0, GLINT_FRAMES - 1);\n"
      << "    for (int i = 0; i < GLINT_DATA_VEC4S; ++i) glintData[i] = data.Load(int3(i, row, 0));\n"
      << "}\n"
      << kHlslEpilogue;
    return s.str();
}

// Every frame's data block, one row per frame: float32 RGBA, linear.
void writeUnrealData(export_detail::Package& pkg, const nlohmann::json& frames) {
    const int vec4s = exportDataVec4Count(pkg.layerCount(), pkg.maxOps);
    const int rows = static_cast<int>(frames.size());
    std::vector<float> texels;
    texels.reserve(static_cast<std::size_t>(vec4s) * static_cast<std::size_t>(rows) * 4);
    for (const nlohmann::json& f : frames)
        for (const nlohmann::json& x : f.at("data")) texels.push_back(x.get<float>());
    ImageWriteOptions exr;
    exr.format = ImageFormat::Exr;
    exr.depth = SampleDepth::Float;
    exr.encoding = ColorEncoding::Linear;
    std::error_code ec;
    fs::create_directories(pkg.dir / "unreal", ec);
    writeImage(pkg.dir / "unreal" / "glint_data.exr", vec4s, rows, texels.data(), exr);
    pkg.files.emplace_back("unreal/glint_data.exr");
}

// The GLSL and HLSL targets: one include file (and for HLSL the Unity and Unreal wrappers).
void writeShaderFiles(export_detail::Package& pkg) {
    const bool glsl = pkg.options.target == ExportTarget::Glsl;
    const std::string shaderName = glsl ? "glint_highlight.glsl" : "glint_highlight.hlsl";
    const bool baked = pkg.options.mode == ExportMode::Baked;
    pkg.writeText(shaderName, exportShaderSource(glsl ? ShaderTarget::Glsl : ShaderTarget::Hlsl, pkg.layerCount(),
                                                 pkg.maxOps, pkg.maskWidth, pkg.maskHeight, baked));
    if (baked) export_detail::writeBakedCubes(pkg, export_detail::CubeOrientation::OpenGl);
    std::ostringstream r;
    r << shaderName << "\n    The shader functions: glintOffset (du, dv from camera, light and O), the layer\n"
      << "    operations (inverseOp) and blend (blendLayer) of Glint's per-texel rule, glintSampleMask\n"
      << "    (wrap in u, 0 beyond v), glintUv (lat-long), glintLookupDirection (pseudonormal and gamma),\n"
      << "    glintHighlight (the composed highlight, premultiplied RGBA), glintToon and glintShade.\n"
      << "    Inputs: glintMasks (glint_masks.png) and glintData (" << exportDataVec4Count(pkg.layerCount(), pkg.maxOps)
      << " float4s: one frame's \"data\" from glint_params.json).\n";
    if (baked)
        r << "    Baked: glintBakedHighlight(p, n) and glintBakedShade(p, n, light) look up glintCube, the frame's\n"
          << "    cube map (cubes/frame_NNNN_{px,nx,py,ny,pz,nz}.png: RGB the highlight on black, sRGB-encoded,\n"
          << "    A its coverage; faces as glTexImage2D(GL_TEXTURE_CUBE_MAP_POSITIVE_X + i) takes them, row 0 the\n"
          << "    file's top row), baked for the exported frame's camera; the shift is in the cube.\n";
    if (!glsl && !baked) {   // the Unity wrapper does the direct lookup
        pkg.writeText("unity/GlintHighlight.shader", unityShader(exportDataVec4Count(pkg.layerCount(), pkg.maxOps)));
        pkg.writeText("unity/GlintHighlight.cs", kUnityScript);
        r << "unity/GlintHighlight.shader, unity/GlintHighlight.cs\n"
          << "    A ShaderLab wrapper for Unity's built-in pipeline (forward base pass: the camera and the main light\n"
          << "    from Unity) and a script that sets glintData per frame. UNTESTED in Unity (it does not run where\n"
          << "    Glint is built); the HLSL of the shader compiles with glslangValidator's HLSL front end.\n";
        pkg.writeText("unreal/GlintHighlight.ush", unrealInclude(pkg));
        pkg.writeText("unreal/GlintCustomNode.hlsl", kUnrealNodeCode);
        writeUnrealData(pkg, pkg.params.at("frames"));
        r << "unreal/GlintHighlight.ush, unreal/GlintCustomNode.hlsl, unreal/glint_data.exr\n"
          << "    For an Unreal material Custom node: the include (the masks a parameter, the data block read from\n"
          << "    a texture), the node's Code and inputs, and every exported frame's data block as one float32\n"
          << "    RGBA row each (import without sRGB, compression HDR High Precision (RGBA32F), no mipmaps).\n"
          << "    UNTESTED in Unreal; the include and the Code, in a stand-in for the function Unreal writes,\n"
          << "    compile with glslangValidator and draw what Glint draws in Glint's tests.\n";
    }
    pkg.readme = r.str();
}

std::string readmeText(const export_detail::Package& pkg) {
    std::ostringstream r;
    r << "Glint engine export (" << (pkg.options.mode == ExportMode::Direct ? "direct" : "baked") << " mode), preset '" << pkg.options.presetName << "', target "
      << exportTargetName(pkg.options.target) << ".\n\n"
      << pkg.readme
      << "glint_masks.png\n    Every layer's static mask (as drawn, unshifted), " << pkg.maskWidth << "x" << pkg.maskHeight
      << " each, stacked top to bottom in layer order; 8-bit\n    RGBA, the mask in R, G and B, alpha 1, linear values (no sRGB decoding). Each block is upright:\n"
      << "    its top row is v = 1 (+Y), its left column u = 0 (behind, -Z), the middle u = 0.5 (front, +Z).\n"
      << "    Load it so that texel row 0 is the file's top row.\n"
      << "masks/layer_NN.png\n    The same masks one file per layer (for people and tools).\n"
      << "glint_params.json\n    Per frame: the values the shader needs (named, and packed as \"data\" for glintData),\n"
      << "    sampled per frame so that keyed parameters play, and the shot (camera, light, model matrix).\n\n"
      << "Coordinates: model-local, +Y up, the character faces +Z, +X is its left; u = 0.5 is the front.\n"
      << "Pass p, n, the camera position and the light in model space: light = (position, 1) for a point\n"
      << "light, (the direction it travels, 0) for a directional one.\n"
      << "See docs/engines.md in Glint's documentation.\n";
    return r.str();
}

}  // namespace

const char* exportTargetName(ExportTarget target) {
    switch (target) {
        case ExportTarget::Glsl: return "glsl";
        case ExportTarget::Hlsl: return "hlsl";
        case ExportTarget::Godot: return "godot";
        case ExportTarget::Blender: return "blender";
        case ExportTarget::Three: return "three";
    }
    return "glsl";
}

std::optional<ExportTarget> parseExportTarget(const std::string& name) {
    for (const ExportTarget t : {ExportTarget::Glsl, ExportTarget::Hlsl, ExportTarget::Godot, ExportTarget::Blender, ExportTarget::Three})
        if (name == exportTargetName(t)) return t;
    return std::nullopt;
}

namespace export_detail {

namespace {

// Three.js's face k (px nx py ny pz nz) is Glint's face for -x mirrored left to right:
// three.js's built-in cube lookups (scene.background, envMap) read direction d at
// (-d.x, d.y, d.z), so face +X holds Glint's -X and every face is mirrored in its image
// x (for +-Y and +-Z that is x itself; for +-X it is z, which a mirror in x keeps).
// docs/engines/three.md shows it.
CubeFace glintFaceFor(CubeFace threeFace) {
    if (threeFace == CubeFace::PX) return CubeFace::NX;
    if (threeFace == CubeFace::NX) return CubeFace::PX;
    return threeFace;
}

std::uint8_t byte(double x) { return static_cast<std::uint8_t>(std::lround(std::clamp(x, 0.0, 1.0) * 255.0)); }

}  // namespace

// Baked mode: Glint's cube map of every frame (the frame's camera eye and light) as six
// PNGs per frame, in OpenGL's orientation or three.js's. RGB: the premultiplied highlight
// (how it looks on black), sRGB-encoded; A: its coverage (for the "over" map blend).
void writeBakedCubes(Package& pkg, CubeOrientation orientation) {
    const bool three = orientation == CubeOrientation::ThreeJs;
    const int n = pkg.options.cubeSize;
    if (n < 1 || n > 8192) throw InputError(Diagnostic{"", "--cube-size", "must be between 1 and 8192"});
    Baker baker;
    for (std::size_t i = 0; i < pkg.frames.size(); ++i) {
        const ExportFrame& f = pkg.frames[i];
        SceneSpec scene;
        scene.eye = f.camera.eye;
        scene.light = f.light;
        const CubeMapImage cube = baker.bakeCube(f.sphere, scene, n);
        nlohmann::json names = nlohmann::json::array();
        for (const CubeFace face : kCubeFaces) {
            const RgbaImage src = cube.face(three ? glintFaceFor(face) : face);
            std::vector<std::uint8_t> px(static_cast<std::size_t>(n) * static_cast<std::size_t>(n) * 4);
            for (int y = 0; y < n; ++y)
                for (int x = 0; x < n; ++x) {
                    const glm::vec4 v = src.pixel(three ? n - 1 - x : x, y);
                    std::uint8_t* q = &px[(static_cast<std::size_t>(y) * static_cast<std::size_t>(n) + static_cast<std::size_t>(x)) * 4];
                    for (int c = 0; c < 3; ++c) q[c] = byte(srgbEncode(static_cast<double>(v[c])));
                    q[3] = byte(static_cast<double>(v[3]));
                }
            char name[64];
            std::snprintf(name, sizeof name, "cubes/frame_%04d_%s.png", f.frame, std::string(faceToken(face)).c_str());
            std::error_code ec;
            std::filesystem::create_directories(pkg.dir / "cubes", ec);
            writeDisplayImage(pkg.dir / name, n, n, px.data());
            pkg.files.emplace_back(name);
            names.push_back(name);
        }
        pkg.params["frames"][i]["cube"] = names;
    }
    pkg.params["cube"] = {{"size", n},
                          {"faces", {"px", "nx", "py", "ny", "pz", "nz"}},
                          {"orientation", three ? "three.js: px is Glint's -X face, nx Glint's +X face, py ny pz nz Glint's own, each "
                                                  "mirrored left to right (three.js's CubeTexture lookups negate x)"
                                                : "OpenGL: the faces as glTexImage2D(GL_TEXTURE_CUBE_MAP_POSITIVE_X + i) takes them, "
                                                  "row 0 the file's top row (docs/layouts.md, faces)"},
                          {"rgb", "premultiplied highlight, sRGB-encoded"},
                          {"alpha", "coverage"}};
}


}  // namespace export_detail

ExportFrame exportFrame(const Evaluated& evaluated, int frame, double fovYDegrees) {
    const render::FrameInputs in = render::frameInputs(evaluated, fovYDegrees);
    ExportFrame f;
    f.frame = frame;
    f.sphere = evaluated.sphere;
    f.shading = evaluated.shading;
    f.camera = {in.camera.eye, in.camera.target, in.camera.up, in.camera.fovYDegrees};
    f.light = evaluated.sceneState.light;
    f.model = evaluated.sceneState.model;
    return f;
}

std::vector<ExportFrame> exportFrames(const Document& doc, const EvalContext& base, const std::vector<int>& frames,
                                      double fovYDegrees) {
    std::vector<ExportFrame> out;
    out.reserve(frames.size());
    for (const int f : frames) {
        EvalContext ctx = base;
        ctx.frame = f;
        out.push_back(exportFrame(evaluate(doc, ctx), f, fovYDegrees));
    }
    return out;
}

void export_detail::Package::writeText(const fs::path& relative, const std::string& text) {
    const fs::path path = dir / relative;
    std::error_code ec;
    if (relative.has_parent_path()) fs::create_directories(path.parent_path(), ec);
    glint::writeText(path, text);
    files.push_back(relative);
}

UvBox exportMaskExtent(const MaskRaster& mask, int width, int height) {
    const double mu = 2.0 / width, mv = 2.0 / height;   // bilinear reach, and then some
    return {mask.uMin - mu, mask.uMax + mu, mask.vMin - mv, mask.vMax + mv};
}

int exportDataVec4Count(int layerCount, int maxOps) {
    return kGlobalVec4s + layerCount * (kLayerHeaderVec4s + kVec4sPerOp * maxOps);
}

std::vector<float> exportFrameData(const SphereSpec& sphere, const ShadingSpec& shading,
                                   const std::vector<std::size_t>& layers, int maxOps, const std::vector<UvBox>& extents) {
    if (extents.size() != layers.size()) throw std::logic_error("exportFrameData: one mask extent per layer");
    const int count = exportDataVec4Count(static_cast<int>(layers.size()), maxOps);
    std::vector<float> d(static_cast<std::size_t>(count) * 4, 0.0f);
    const ToonParams& t = shading.toon;
    put(d, 0, sphere.origin.x, sphere.origin.y, sphere.origin.z, shading.gamma);
    put(d, 1, t.litColor.x, t.litColor.y, t.litColor.z, t.threshold);
    put(d, 2, t.shadowColor.x, t.shadowColor.y, t.shadowColor.z, t.softness);
    put(d, 3, shading.baseColor.x, shading.baseColor.y, shading.baseColor.z,
        static_cast<double>(static_cast<int>(mapBlendMode(sphere))));
    for (std::size_t i = 0; i < layers.size(); ++i) {
        const LayerSpec& l = sphere.layers.at(layers[i]);
        const std::vector<ResolvedOp> ops = resolveOps(l, Offset{});
        if (static_cast<int>(ops.size()) > maxOps)
            throw InputError(problem(layerName(l, layers[i]), "has more operations than the package holds"));
        const std::size_t base = static_cast<std::size_t>(kGlobalVec4s) +
                                 i * static_cast<std::size_t>(kLayerHeaderVec4s + kVec4sPerOp * maxOps);
        const MotionParams& m = l.motion;
        put(d, base, m.alphaView, m.alphaLight, m.betaView, m.betaLight);
        put(d, base + 1, m.dvMin, m.dvMax, static_cast<double>(static_cast<int>(l.blend)), static_cast<double>(ops.size()));
        const glm::dvec3 c = l.color * l.intensity;
        put(d, base + 2, c.x, c.y, c.z, 0.0);
        // The layer's reach at zero shift (at shift s it is this plus s: the pivots travel
        // with the shift), as the renderer's layerReaches bounds it.
        const UvBox reach = ops.empty() ? extents[i] : forwardBox(ops, extents[i]);
        const double half = 0.5 * (reach.uMax - reach.uMin);
        put(d, base + 3, 0.5 * (reach.uMin + reach.uMax), half < 0.5 ? half : 1.0, reach.vMin, reach.vMax);
        for (std::size_t k = 0; k < ops.size(); ++k) {
            const std::size_t at = base + kLayerHeaderVec4s + kVec4sPerOp * k;
            const ResolvedOp& op = ops[k];
            put(d, at, op.a.x, op.a.y, op.a.z, op.a.w);
            put(d, at + 1, op.b.x, op.b.y, op.b.z, op.b.w);
            put(d, at + 2, op.kind, 0.0, 0.0, 0.0);
        }
    }
    return d;
}

std::string exportShaderSource(ShaderTarget target, int layerCount, int maxOps, int maskWidth, int maskHeight, bool baked) {
    std::ostringstream s;
    s << "// Glint highlight, direct lookup (glint export; docs/engines.md). Generated: do not edit.\n"
      << "// Model space: +Y up, the character faces +Z, u = 0.5 in front.\n"
      << "#define GLINT_LAYERS " << layerCount << "\n"
      << "#define GLINT_MAX_OPS " << maxOps << "\n"
      << "#define GLINT_DATA_VEC4S " << exportDataVec4Count(layerCount, maxOps) << "\n"
      << "#define GLINT_MASK_WIDTH " << maskWidth << "\n"
      << "#define GLINT_MASK_HEIGHT " << maskHeight << "\n";
    const std::string rule = render::detail::kHighlightRuleGlsl;
    if (target == ShaderTarget::Glsl) {
        s << kGlslPrelude << (baked ? kGlslBakedPrelude : "")
          << "\n// ---- the per-texel rule, core/src/rule/highlight_rule.glsl ----\n" << rule
          << "\n// ---- Glint's lookup ----" << export_detail::lookupBody(maxOps) << (baked ? export_detail::kBakedBodyGlsl : "");
    } else {
        s << kHlslPrelude << (baked ? kHlslBakedPrelude : "")
          << "\n// ---- the per-texel rule, core/src/rule/highlight_rule.glsl (const -> static const) ----\n"
          << hlslConstants(rule) << "\n// ---- Glint's lookup ----" << hlslConstants(export_detail::lookupBody(maxOps))
          << (baked ? export_detail::kBakedBodyGlsl : "") << kHlslEpilogue;
    }
    return s.str();
}

std::vector<fs::path> exportEnginePackage(const std::vector<ExportFrame>& frames, const EngineExportOptions& options,
                                          const fs::path& dir) {
    if (frames.empty()) throw InputError(problem("--frames", "no frames to export"));
    const int height = options.maskHeight, width = 2 * options.maskHeight;
    std::error_code ec;
    if (fs::exists(dir, ec)) {
        if (!fs::is_directory(dir, ec)) throw InputError({dir.string(), "--out", "exists and is not a folder"});
        if (!fs::is_empty(dir, ec) && !options.force)
            throw InputError({dir.string(), "--out", "the folder exists and is not empty (pass --force to replace it)"});
    }

    // The layers and their masks from the first frame; every frame must draw the same.
    SceneSpec scene;
    LayerMaskCache cache;
    const std::vector<PreparedLayer> prepared = cache.prepare(frames.front().sphere, scene, height);
    std::vector<std::size_t> layers;
    std::vector<MaskRaster> masks;
    int maxOps = 0;   // 0: no layer has operations in any frame (the shaders have no operations loop)
    for (const PreparedLayer& p : prepared) {
        const LayerSpec& l = frames.front().sphere.layers[p.layer];
        if (!p.shifted && options.mode == ExportMode::Direct)
            throw InputError(problem(layerName(l, p.layer),
                                     "its points move with weights other than 1, so its shape changes with (du, dv): "
                                     "direct mode moves the drawn mask as a whole (--mode baked is not built yet)"));
        layers.push_back(p.layer);
        masks.push_back(*p.mask);
    }
    if (layers.empty()) throw InputError(problem("", "the guide sphere has no non-empty highlight layer to export"));
    for (const ExportFrame& f : frames) {
        const SphereSpec& s = f.sphere;
        const std::string at = "frame " + std::to_string(f.frame);
        if (s.layers.size() != frames.front().sphere.layers.size())
            throw InputError(problem(at, "the number of highlight layers changes over the frames"));
        for (std::size_t i = 0; i < layers.size(); ++i) {
            const LayerSpec& l = s.layers[layers[i]];
            const LayerSpec& first = frames.front().sphere.layers[layers[i]];
            if ((!(l.shape == first.shape) || l.softness != first.softness) && options.mode == ExportMode::Direct)
                throw InputError(problem(at + ", " + layerName(l, layers[i]),
                                         "the shape or its softness is animated: direct mode exports one static mask "
                                         "per layer (animated shapes are not exported yet)"));
            maxOps = std::max(maxOps, static_cast<int>(resolveOps(l, Offset{}).size()));
        }
    }

    // Everything goes into a temporary folder next to `dir`, renamed at the end.
    const fs::path parent = dir.parent_path().empty() ? fs::path(".") : dir.parent_path();
    fs::create_directories(parent, ec);
    const fs::path tmp = parent / ("." + dir.filename().string() + ".tmp-" + std::to_string(::getpid()));
    fs::remove_all(tmp, ec);
    if (!fs::create_directories(tmp / "masks", ec))
        throw RuntimeFailure("cannot create " + (tmp / "masks").string() + ": " + ec.message());
    export_detail::Package pkg{options, frames, layers, maxOps, width, height, {}, tmp, {}, {}, {}};
    for (const MaskRaster& m : masks) pkg.extents.push_back(exportMaskExtent(m, width, height));
    try {
        ImageWriteOptions png;
        png.format = ImageFormat::Png;
        png.depth = SampleDepth::U8;
        png.encoding = ColorEncoding::Linear;
        const int count = pkg.layerCount();
        std::vector<float> atlas(static_cast<std::size_t>(width) * static_cast<std::size_t>(height * count) * 4, 0.0f);
        for (int i = 0; i < count; ++i) {
            std::vector<float> one(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4, 0.0f);
            maskPixels(masks[static_cast<std::size_t>(i)], width, height, one, 0);
            maskPixels(masks[static_cast<std::size_t>(i)], width, height, atlas, i * height);
            char name[32];
            std::snprintf(name, sizeof name, "layer_%02d.png", i);
            writeImage(tmp / "masks" / name, width, height, one.data(), png);
            pkg.files.push_back(fs::path("masks") / name);
        }
        writeImage(tmp / "glint_masks.png", width, height * count, atlas.data(), png);
        pkg.files.emplace_back("glint_masks.png");

        pkg.params = paramsJson(pkg);
        switch (options.target) {
            case ExportTarget::Glsl:
            case ExportTarget::Hlsl: writeShaderFiles(pkg); break;
            case ExportTarget::Godot: export_detail::writeGodotFiles(pkg); break;
            case ExportTarget::Blender: export_detail::writeBlenderFiles(pkg); break;
            case ExportTarget::Three: export_detail::writeThreeFiles(pkg); break;
        }
        pkg.writeText("glint_params.json", pkg.params.dump(1) + "\n");
        pkg.writeText("README.txt", readmeText(pkg));

        if (fs::exists(dir)) fs::remove_all(dir);
        fs::rename(tmp, dir);
    } catch (...) {
        fs::remove_all(tmp, ec);
        throw;
    }
    return pkg.files;
}

}  // namespace glint
