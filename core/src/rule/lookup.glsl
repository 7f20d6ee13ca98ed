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

// Row `row` (0 at v = 0, H rows across v in [0, 1]) of layer `layer`, between columns c0
// and c1. The atlas holds the layers top to bottom, each upright: a block of
// GLINT_MASK_ROWS rows from GLINT_MASK_ROW0 (below 0 or above H - 1 where a shape reaches
// beyond v in [0, 1]), its first row in the file the highest.
RULE_FN float glintMaskRow(GLINT_MASKS_IN int layer, int row, int c0, int c1, float fx) {
    if (row < GLINT_MASK_ROW0 || row >= GLINT_MASK_ROW0 + GLINT_MASK_ROWS) return 0.0f;
    int y = layer * GLINT_MASK_ROWS + (GLINT_MASK_ROW0 + GLINT_MASK_ROWS - 1 - row);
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
