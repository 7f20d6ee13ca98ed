// Glint's lookup, written once (docs/operations.md, "One source"): the layers composed
// at a direction from the frame's data block (step II, per pixel or per cube texel) and
// step III (the lookup direction, the toon diffuse, the map put on it). The renderer's
// cube and direct passes, every exported shader and the unit tests' CPU reference
// (core/src/rule/lookup.hpp, this file compiled as C++) run this text.
//
// The subset of highlight_rule.glsl, after it, texture_space.glsl and the data block's
// names (core/src/rule/frame_data.hpp). The host defines, besides texture_space.glsl's:
//   GLINT_DATA(i)      vec4 i of the frame's data block (frame_data.hpp)
//   GLINT_LAYERS       how many layers the block holds
//   GLINT_MAX_OPS      how many operations each layer's part of it has room for
// and may define
//   GLINT_LAYER_SHIFT(i)   layer i's shift this frame: glintShift of its weights and the
//                          frame's angles, computed once by the host. The renderer does
//                          (core/src/render/shaders/lookup_inputs.glsl), and so does the
//                          three.js package's direct material, from its vertex stage
//                          (glintLayerShift there); the other packages and the C++
//                          reference compute it here.
// A package whose layers have no operations is written without the operations loop (the
// lines between the GLINT_OPERATIONS markers, glint export): software rasterizers run a
// loop's body at least once, masked, even when no pixel iterates.

// The first vec4 of layer `layer` in a block with room for `maxOps` operations a layer.
RULE_FN int glintLayerBase(int layer, int maxOps) {
    return GLINT_GLOBAL_VEC4S + layer * (GLINT_LAYER_VEC4S + GLINT_OP_VEC4S * maxOps);
}

// The frame's view and light angles: (azimuth, elevation) of e - O, then of the light
// vector; eye and light in model space (light as glintLightVector takes it). The same for
// every pixel of a frame: a host, a script or a vertex stage computes them once and the
// fragments take them (the ...Angles functions below).
RULE_FN vec4 glintFrameAngles(GLINT_INPUTS_IN vec3 eye, vec4 light) {
    vec4 og = GLINT_DATA(GLINT_ORIGIN_GAMMA);
    vec3 origin = vec3(og.x, og.y, og.z);
    vec2 ve = glintAngles(eye - origin);
    vec2 li = glintAngles(glintLightVector(light, origin));
    return vec4(ve.x, ve.y, li.x, li.y);
}

// Layer i's shift (du, dv) for the frame's angles (glintFrameAngles): glintShift of its
// weights and limits in the block.
RULE_FN vec2 glintLayerShift(GLINT_INPUTS_IN vec4 angles, int i) {
    int base = glintLayerBase(i, GLINT_MAX_OPS);
    vec4 limits = GLINT_DATA(base + GLINT_LAYER_LIMITS);
    return glintShift(GLINT_DATA(base + GLINT_LAYER_MOTION), vec2(limits.x, limits.y), vec2(angles.x, angles.y),
                      vec2(angles.z, angles.w));
}

// Layer i composed onto o (premultiplied RGBA) at canvas point uv for the frame's angles:
// shifted by its (du, dv), taken back through its operations last to first (pivots travel
// with the shift; docs/operations.md), its mask sampled where it lands, shifted, and
// blended in its mode. Outside the layer's reach (where its mask, shifted and through its
// operations, can be non-zero) it adds nothing: its operations and taps are skipped.
// A function that returns rather than a loop body that continues: software rasterizers
// (llvmpipe, SwiftShader) run masked SIMD code, and returns cost them less than continues.
RULE_FN vec4 glintComposeLayer(GLINT_INPUTS_IN vec4 o, vec2 uv, vec4 angles, int i) {
    int base = glintLayerBase(i, GLINT_MAX_OPS);
    vec4 limits = GLINT_DATA(base + GLINT_LAYER_LIMITS);
#ifdef GLINT_LAYER_SHIFT
    // The host's (the same for every pixel of the frame): a software rasterizer computes
    // even an expression of uniforms alone lane by lane, at every pixel.
    vec2 shift = GLINT_LAYER_SHIFT(i);
#else
    vec2 shift = glintLayerShift(GLINT_INPUTS angles, i);
#endif
    vec4 reach = GLINT_DATA(base + GLINT_LAYER_REACH);
    float ru = uv.x - shift.x - reach.x;
    ru = ru - floor(ru + 0.5f);
    float rv = uv.y - shift.y;
    if (rv < reach.z || rv > reach.w || abs(ru) > reach.y) return o;
    vec2 q = uv;
    // GLINT_OPERATIONS_BEGIN
    for (int k = int(limits.w + 0.5f) - 1; k >= 0; --k) {
        int t = base + GLINT_LAYER_OPS + GLINT_OP_VEC4S * k;
        vec4 a = GLINT_DATA(t + GLINT_OP_A);
        int kind = int(GLINT_DATA(t + GLINT_OP_KIND).x + 0.5f);
        if (kind != OP_TRANSLATE) {
            a.x = a.x + shift.x;
            a.y = a.y + shift.y;
        }
        vec3 r = inverseOp(kind, a, GLINT_DATA(t + GLINT_OP_B), q);
        if (!(r.z > 0.0f)) return o;
        q = vec2(r.x, r.y);
    }
    // GLINT_OPERATIONS_END
    float m = glintSampleMask(GLINT_INPUTS i, vec2(q.x - (shift.x - floor(shift.x)), q.y - shift.y));
    if (!(m > 0.0f)) return o;
    vec4 c = GLINT_DATA(base + GLINT_LAYER_COLOR);
    return blendLayer(o, vec3(c.x, c.y, c.z), m, int(limits.z + 0.5f));
}

// The layers composed onto transparent black at canvas point uv (premultiplied RGBA), first
// to last. The renderer's programs and the packages, whose layer count is a constant, call
// glintComposeLayer once a layer with constant indices instead of this loop (the
// GLINT_LAYER_LOOP line, rule::lookupGlsl): software rasterizers read the data block at a
// loop's index lane by lane, and SwiftShader runs a loop over it, even of one trip, at
// about twice the cost.
RULE_FN vec4 glintComposeLayersAngles(GLINT_INPUTS_IN vec2 uv, vec4 angles) {
    vec4 o = vec4(0.0f, 0.0f, 0.0f, 0.0f);
    for (int i = 0; i < GLINT_LAYERS; ++i) o = glintComposeLayer(GLINT_INPUTS o, uv, angles, i);   // GLINT_LAYER_LOOP
    return o;
}

// The same from the camera position and the light, in model space.
RULE_FN vec4 glintComposeLayers(GLINT_INPUTS_IN vec2 uv, vec3 eye, vec4 light) {
    return glintComposeLayersAngles(GLINT_INPUTS uv, glintFrameAngles(GLINT_INPUTS eye, light));
}

// Step III's lookup direction: the pseudonormal (p - O) / |p - O| (+Z where p = O)
// blended with the unit normal n by gamma and normalized; where the blend is (nearly)
// zero (gamma 1/2 on a normal opposite the pseudonormal) the pseudonormal.
RULE_FN vec3 glintLookupDirection(vec3 p, vec3 n, vec3 origin, float gamma) {
    vec3 r = p - origin;
    float rl = length(r);
    vec3 pseudo = rl > 0.0f ? r / rl : vec3(0.0f, 0.0f, 1.0f);
    vec3 bsum = gamma * pseudo + (1.0f - gamma) * n;
    float bl = length(bsum);
    return bl > 0.000001f ? bsum / bl : pseudo;
}

// Hermite smoothstep, 0 below e0 and 1 above e1; a step at e0 when e0 == e1.
RULE_FN float glintSmoothstep(float e0, float e1, float x) {
    if (e1 == e0) return x < e0 ? 0.0f : 1.0f;
    float t = clamp((x - e0) / (e1 - e0), 0.0f, 1.0f);
    return t * t * (3.0f - 2.0f * t);
}

// The unit vector from p towards the light (as glintLightVector takes it).
RULE_FN vec3 glintToLight(vec3 p, vec4 light) {
    vec3 lv = vec3(light.x, light.y, light.z);
    return light.w > 0.5f ? normalize(lv - p) : normalize(-lv);
}

// Toon diffuse: base * mix(shadow, lit, smoothstep(t - s, t + s, dot(n, l))), n and l
// (towards the light) unit vectors, lit = (colour, threshold t), shadow = (colour, softness s).
RULE_FN vec3 glintToonDiffuse(vec3 n, vec3 l, vec4 lit, vec4 shadow, vec3 base) {
    float k = glintSmoothstep(lit.w - shadow.w, lit.w + shadow.w, dot(n, l));
    vec3 sc = vec3(shadow.x, shadow.y, shadow.z);
    return base * (sc + (vec3(lit.x, lit.y, lit.z) - sc) * k);
}

// A composed highlight map (premultiplied RGBA) put on the surface colour in the sphere's
// map mode: add below + map.rgb, screen 1 - (1 - below)(1 - map.rgb), over
// below (1 - map.a) + map.rgb.
RULE_FN vec3 glintApplyMap(vec3 below, vec4 map, int mode) {
    vec3 m = vec3(map.x, map.y, map.z);
    if (mode == BLEND_ADD) return below + m;
    if (mode == BLEND_SCREEN) return vec3(1.0f, 1.0f, 1.0f) - (vec3(1.0f, 1.0f, 1.0f) - below) * (vec3(1.0f, 1.0f, 1.0f) - m);
    return below * (1.0f - map.w) + m;
}

// ---- The packages' entry points: step III with the frame's data block ----

// The highlight term at surface point p (model space) with unit normal n, for the frame's
// angles (glintFrameAngles).
RULE_FN vec4 glintHighlightAngles(GLINT_INPUTS_IN vec3 p, vec3 n, vec4 angles) {
    vec4 og = GLINT_DATA(GLINT_ORIGIN_GAMMA);
    vec3 d = glintLookupDirection(p, n, vec3(og.x, og.y, og.z), og.w);
    return glintComposeLayersAngles(GLINT_INPUTS glintUv(d), angles);
}

// The same from the camera position and the light, in model space.
RULE_FN vec4 glintHighlight(GLINT_INPUTS_IN vec3 p, vec3 n, vec3 eye, vec4 light) {
    return glintHighlightAngles(GLINT_INPUTS p, n, glintFrameAngles(GLINT_INPUTS eye, light));
}

// The toon diffuse at p of the block's lit and shadow colours on `baseColor`.
RULE_FN vec3 glintToon(GLINT_INPUTS_IN vec3 p, vec3 n, vec4 light, vec3 baseColor) {
    return glintToonDiffuse(n, glintToLight(p, light), GLINT_DATA(GLINT_LIT_THRESHOLD), GLINT_DATA(GLINT_SHADOW_SOFTNESS),
                            baseColor);
}

// The final colour from a highlight map at p (premultiplied RGBA: glintHighlight's, or a
// baked one): the map on the toon diffuse. A shader with a highlight-only switch computes
// the map once and picks between it and this: a software rasterizer runs both sides of an
// if on a uniform, so glintShade on one side would compute the map twice.
RULE_FN vec3 glintShadeMap(GLINT_INPUTS_IN vec3 p, vec3 n, vec4 light, vec4 map) {
    vec4 base = GLINT_DATA(GLINT_BASE_MAP_MODE);
    return glintApplyMap(glintToon(GLINT_INPUTS p, n, light, vec3(base.x, base.y, base.z)), map, int(base.w + 0.5f));
}

// The final colour: the highlight on the toon diffuse.
RULE_FN vec3 glintShadeAngles(GLINT_INPUTS_IN vec3 p, vec3 n, vec4 angles, vec4 light) {
    return glintShadeMap(GLINT_INPUTS p, n, light, glintHighlightAngles(GLINT_INPUTS p, n, angles));
}

RULE_FN vec3 glintShade(GLINT_INPUTS_IN vec3 p, vec3 n, vec3 eye, vec4 light) {
    return glintShadeAngles(GLINT_INPUTS p, n, glintFrameAngles(GLINT_INPUTS eye, light), light);
}

// ---- On a skinned character: the head bone's frame (docs/engines.md, "On a skinned character") ----
// The model frame M is the head joint's world transform, which the engine's skeleton gives
// at run time, times the package's head.front (glint_params.json): M's columns x, y, z
// (its linear part) and t (its origin) here. A host with world-space points, normals, eye
// and light takes them into the model frame with these and calls the functions above.

// M^-1 p: a world-space point in the model frame (the rows of the inverse of [x y z] are
// (y cross z, z cross x, x cross y) / det).
RULE_FN vec3 glintHeadPoint(vec3 p, vec3 mx, vec3 my, vec3 mz, vec3 mt) {
    vec3 q = p - mt;
    vec3 a = cross(my, mz);
    vec3 b = cross(mz, mx);
    vec3 c = cross(mx, my);
    return vec3(dot(a, q), dot(b, q), dot(c, q)) / dot(mx, a);
}

// M^T n: a world-space normal in the model frame, up to its length (normals go by the
// inverse transpose; the lookup normalizes).
RULE_FN vec3 glintHeadNormal(vec3 n, vec3 mx, vec3 my, vec3 mz) {
    return vec3(dot(mx, n), dot(my, n), dot(mz, n));
}

// The light (as glintLightVector takes it, world space) in the model frame: a point light's
// position by M^-1, a directional light's direction by the inverse of the linear part.
RULE_FN vec4 glintHeadLight(vec4 light, vec3 mx, vec3 my, vec3 mz, vec3 mt) {
    vec3 l = vec3(light.x, light.y, light.z);
    vec3 o = vec3(0.0f, 0.0f, 0.0f);
    vec3 m = light.w > 0.5f ? glintHeadPoint(l, mx, my, mz, mt) : glintHeadPoint(l, mx, my, mz, o);
    return vec4(m.x, m.y, m.z, light.w);
}

// The final colour from world-space inputs on a character whose model frame is M.
RULE_FN vec3 glintShadeHeadFrame(GLINT_INPUTS_IN vec3 p, vec3 n, vec3 eye, vec4 light, vec3 mx, vec3 my, vec3 mz, vec3 mt) {
    vec3 nm = normalize(glintHeadNormal(n, mx, my, mz));
    return glintShade(GLINT_INPUTS glintHeadPoint(p, mx, my, mz, mt), nm, glintHeadPoint(eye, mx, my, mz, mt),
                      glintHeadLight(light, mx, my, mz, mt));
}

// The highlight term alone (premultiplied RGBA), the same way.
RULE_FN vec4 glintHighlightHeadFrame(GLINT_INPUTS_IN vec3 p, vec3 n, vec3 eye, vec4 light, vec3 mx, vec3 my, vec3 mz, vec3 mt) {
    vec3 nm = normalize(glintHeadNormal(n, mx, my, mz));
    return glintHighlight(GLINT_INPUTS glintHeadPoint(p, mx, my, mz, mt), nm, glintHeadPoint(eye, mx, my, mz, mt),
                          glintHeadLight(light, mx, my, mz, mt));
}
