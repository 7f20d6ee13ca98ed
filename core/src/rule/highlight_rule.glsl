// Glint's per-texel highlight rule, written once (docs/operations.md, "One source").
//
// This file is GLSL 4.10 and C++ at the same time: the renderer's and the exported
// shaders paste it in (the build embeds it as text, rule/rule_glsl.hpp), and the CPU
// baker includes it as code (core/src/rule/highlight_rule.hpp), with GLM standing in for
// the GLSL types. So it keeps to what both languages read alike (and so do
// texture_space.glsl and lookup.glsl, after it):
//   - only vec2/vec3/vec4, float, int, bool; constructors, + - * /, dot, length, floor,
//     abs, max, min; components .x .y .z .w (no swizzles, no .rgb);
//   - float literals carry an f suffix (1.0f), so C++ computes in float as GLSL does;
//   - every function starts with RULE_FN (inline in C++, nothing in GLSL);
//   - what a host reads its own way is a macro the host defines (texture_space.glsl);
//   - no in/out/inout parameters, no arrays, no uniforms: the callers loop and fetch.

const int OP_TRANSLATE = 0;
const int OP_ROTATE = 1;
const int OP_SCALE = 2;
const int OP_SPLIT = 3;
const int OP_SQUARE = 4;
const int OP_BEND = 5;

const int BLEND_ADD = 0;
const int BLEND_SCREEN = 1;
const int BLEND_OVER = 2;

// u brought within half a turn of `ref`: ref + ((u - ref + 1/2) mod 1) - 1/2.
RULE_FN float unwrapNear(float u, float ref) {
    float t = u - ref + 0.5f;
    return ref + (t - floor(t)) - 0.5f;
}

// Where the texel q = (u, v) comes from before one operation: the operation's inverse
// map, with its parameters packed as resolveOps() packs them (glint/bake/layer_ops.hpp):
//   translate  a = (tu, tv, 0, 0)
//   rotate     a = (Pu, Pv, cos angle, sin angle)
//   scale      a = (Pu, Pv, cos angle, sin angle), b.x = 1/scale - 1
//   split      a = (Pu, Pv, nx, ny) (unit normal of the cut), b.x = gap / 2
//   square     a = (Cu, Cv, Hu, Hv) (the rectangle's centre, half sizes), b.x = amount
//   bend       a = (Pu, Pv, cos angle, sin angle) (the axis), b.x = the curvature k
// P, C: pivot and centre, already moved by the layer's shift. Rotate, scale, split and bend
// work in the canvas's isotropic frame (x, y) = (2u, v), on the half turn around the
// pivot: q is taken within it first, and a point it would come from outside it (x - Px
// outside [-1, 1)) is not where q's highlight comes from (that point's own turn maps it
// elsewhere; without this a squeeze along u would show the shape a second time, half a
// turn away). The result's z is 0 where no highlight comes from (a split's gap, beyond
// the half turn), else 1.
RULE_FN vec3 inverseOp(int kind, vec4 a, vec4 b, vec2 q) {
    if (kind == OP_TRANSLATE) return vec3(q.x - a.x, q.y - a.y, 1.0f);
    if (kind == OP_SQUARE) {
        vec2 z = vec2((unwrapNear(q.x, a.x) - a.x) / a.z, (q.y - a.y) / a.w);
        float inf = max(abs(z.x), abs(z.y));
        float rho = inf > 0.0f ? length(z) / inf : 1.0f;
        float f = 1.0f + b.x * (rho - 1.0f);
        return vec3(a.x + a.z * z.x / f, a.y + a.w * z.y / f, 1.0f);
    }
    vec2 d = vec2(2.0f * (unwrapNear(q.x, a.x) - a.x), q.y - a.y);
    vec2 axis = vec2(a.z, a.w);
    vec2 s = d;
    if (kind == OP_ROTATE) {
        s = vec2(a.z * d.x + a.w * d.y, a.z * d.y - a.w * d.x);
    } else if (kind == OP_SCALE) {
        s = d + (dot(d, axis) * b.x) * axis;
    } else if (kind == OP_SPLIT) {
        float e = dot(d, axis);
        if (abs(e) < b.x) return vec3(q.x, q.y, 0.0f);
        s = d - (e >= 0.0f ? b.x : -b.x) * axis;
    } else if (kind == OP_BEND) {
        // The forward map moves d across the axis by k (d . axis)^2: taken back here.
        float e = dot(d, axis);
        s = d - (b.x * e * e) * vec2(-a.w, a.z);
    }
    if (s.x < -1.0f || s.x >= 1.0f) return vec3(q.x, q.y, 0.0f);
    return vec3(a.x + 0.5f * s.x, a.y + s.y, 1.0f);
}

// One layer's mask value m and colour c (colour * intensity) composed onto o
// (premultiplied RGBA, starting from transparent black), in the layer's blend mode.
RULE_FN vec4 blendLayer(vec4 o, vec3 c, float m, int mode) {
    vec3 rgb = vec3(o.x, o.y, o.z);
    if (mode == BLEND_ADD) {
        rgb = rgb + c * m;
    } else if (mode == BLEND_SCREEN) {
        rgb = vec3(1.0f) - (vec3(1.0f) - rgb) * (vec3(1.0f) - c * m);
    } else {
        rgb = rgb + (c - rgb) * m;
    }
    return vec4(rgb.x, rgb.y, rgb.z, o.w + m - o.w * m);
}
