// Glint's texture space, written once (docs/operations.md, "One source"): the angles of
// the view and the light around O, the layers' shift (du, dv) they drive (step I), the
// direction -> canvas (u, v) mapping and the sampling of a layer's mask.
//
// The same subset of GLSL and C++ as highlight_rule.glsl, and one more type: `real`
// (real2, real3, real4) for the coordinates. The shaders define it as float; C++ compiles
// this file twice (core/src/rule/lookup.hpp): with float, as the reference for the
// shaders, and with double, as the CPU baker's and glint/math's own arithmetic (so the
// bakes keep every bit). Literals in real arithmetic are written real(0.5), and
// dyadic (exact in float) when they are not.
//
// The host defines what the functions read (before this file):
//   GLINT_ATAN2(y, x)                      atan(y, x) in GLSL, atan2 in HLSL and C++
//   GLINT_INPUTS_IN, GLINT_INPUTS          a parameter (and its argument) carrying the
//                                          inputs, with a trailing comma; empty in shaders
//                                          whose inputs are globals
//   GLINT_MASK_WIDTH, GLINT_MASK_HEIGHT    W and H of every layer's mask (W = 2H)
//   GLINT_MASK_ROW_BEGIN(layer)            the first stored row of a layer's mask (row 0 is
//   GLINT_MASK_ROW_COUNT(layer)            v = 0; rows may start below 0) and how many
//   GLINT_MASK_TEXEL(layer, column, r)     the texel of stored row r (0 <= r < count)
// and may define
//   GLINT_MASK_FILTERED(layer, u, y)       the mask bilinear at u (texel centres at
//                                          (i + 0.5) / W, repeating) and stored row y
//                                          (0 at row 0's centre, within [-1, count], a
//                                          multiple of 1/256), by one filtered tap of a
//                                          texture with a zero row on either side of the
//                                          layer's rows: the renderer's shaders do
//                                          (core/src/render/shaders/lookup_inputs.glsl),
//                                          and so does the three.js package's direct
//                                          material (core/src/export/templates/three/)

const real GLINT_PI = real(3.14159265358979323846);

// Azimuth atan2(r.x, r.z) and elevation atan2(r.y, |r.xz|) of r, in radians
// (docs/conventions.md): azimuth 0 in front (+Z), elevation pi/2 above.
RULE_FN real2 glintAngles(real3 r) {
    return real2(GLINT_ATAN2(r.x, r.z), GLINT_ATAN2(r.y, sqrt(r.x * r.x + r.z * r.z)));
}

// The vector whose angles drive the light terms, from light = (position, 1) for a point
// light or (the direction it travels, 0) for a directional one: l - O, or -direction.
RULE_FN real3 glintLightVector(real4 light, real3 origin) {
    real3 l = real3(light.x, light.y, light.z);
    return light.w > real(0.5) ? l - origin : -l;
}

// A layer's shift (du, dv) from the angles of the view (ve) and of the light (li):
//   du = (alpha_view theta(e) + alpha_light theta(l)) / 2pi    (turns of u, not wrapped)
//   dv = clamp((beta_view theta_y(e) + beta_light theta_y(l)) / pi, dv_min, dv_max)
// w = (alpha_view, alpha_light, beta_view, beta_light), limits = (dv_min, dv_max); with
// dv_min > dv_max (a preset refuses it) the lower limit wins.
RULE_FN real2 glintShift(real4 w, real2 limits, real2 ve, real2 li) {
    real du = (w.x * ve.x + w.y * li.x) / (real(2.0) * GLINT_PI);
    real dv = (w.z * ve.y + w.w * li.y) / GLINT_PI;
    return real2(du, max(limits.x, min(dv, limits.y)));
}

// A layer's shift from the camera position, the light and O, all in model space.
RULE_FN real2 glintOffset(real4 w, real2 limits, real3 eye, real4 light, real3 origin) {
    return glintShift(w, limits, glintAngles(eye - origin), glintAngles(glintLightVector(light, origin)));
}

// Texture space of a direction d (not zero, any length): u = 0.5 + atan2(d.x, d.z) / 2pi
// (front +Z at 0.5, +X at 0.75, the back seam at 0 == 1), v = 0.5 + elevation / pi (0 at
// -Y, 1 at +Y). The elevation is atan2(d.y, |d.xz|), the same angle as asin(d.y / |d|)
// and the precise one in float (GPUs' asin is about 1e-4 off near the poles).
RULE_FN real2 glintUv(real3 d) {
    real2 a = glintAngles(d);
    return real2(real(0.5) + a.x / (real(2.0) * GLINT_PI), real(0.5) + a.y / GLINT_PI);
}

// Stored row `row` of a layer's mask (0 at v = 0) between columns c0 and c1: 0 where the
// mask stores nothing.
RULE_FN float glintMaskRow(GLINT_INPUTS_IN int layer, int row, int c0, int c1, float fx) {
    int r = row - GLINT_MASK_ROW_BEGIN(layer);
    if (r < 0 || r >= GLINT_MASK_ROW_COUNT(layer)) return 0.0f;
    float a = GLINT_MASK_TEXEL(layer, c0, r);
    float b = GLINT_MASK_TEXEL(layer, c1, r);
    return a + fx * (b - a);
}

// A layer's mask at (u, v): bilinear between texel centres ((i + 0.5) / W, (j + 0.5) / H),
// wrapping in u, 0 beyond the stored rows (far off, or not a number: 0).
RULE_FN float glintSampleMask(GLINT_INPUTS_IN int layer, real2 uv) {
    real w = real(GLINT_MASK_WIDTH);
    real x = uv.x * w - real(0.5);
    real y = uv.y * real(GLINT_MASK_HEIGHT) - real(0.5);
    if (!(y > real(-1.0e9) && y < real(1.0e9))) return 0.0f;
#ifdef GLINT_MASK_FILTERED
    // The host's one filtered tap (a GPU's bilinear filter between the same texel centres,
    // repeating in u, its rows fenced by zero rows): y in stored rows, 0 at the first one's
    // centre. Its weights are the GPU's (8 bits of a texel on most), so it is within the
    // parity tests' tolerances of the taps below, not bit-equal to them. The row is clamped
    // to the zero rows' centres and taken to 1/256 of a texel (what GPUs' filters resolve),
    // so the tap is the same wherever the host stores the layer's rows.
    real r = clamp(y - real(GLINT_MASK_ROW_BEGIN(layer)), real(-1.0), real(GLINT_MASK_ROW_COUNT(layer)));
    return GLINT_MASK_FILTERED(layer, uv.x, floor(r * real(256.0) + real(0.5)) * real(0.00390625));
#else
    if (!(x > real(-1.0e15) && x < real(1.0e15))) {
        // Far round the sphere: u reduced to [0, 1) first (rare, and only in double).
        if (isnan(uv.x) || isinf(uv.x)) return 0.0f;
        x = (uv.x - floor(uv.x)) * w - real(0.5);
    }
    real xf = floor(x);
    real yf = floor(y);
    float fx = float(x - xf);
    float fy = float(y - yf);
    int c0 = 0;
    if (xf >= real(0.0) && xf < w) {
        c0 = int(xf);
    } else {
        c0 = int(xf - w * floor(xf / w));
        if (c0 >= GLINT_MASK_WIDTH) c0 -= GLINT_MASK_WIDTH;
        if (c0 < 0) c0 += GLINT_MASK_WIDTH;
    }
    int c1 = c0 + 1;
    if (c1 == GLINT_MASK_WIDTH) c1 = 0;
    int r0 = int(yf);
    float lower = glintMaskRow(GLINT_INPUTS layer, r0, c0, c1, fx);
    float upper = glintMaskRow(GLINT_INPUTS layer, r0 + 1, c0, c1, fx);
    return lower + fy * (upper - lower);
#endif
}
