// The direct material's own inputs to Glint's lookup (the fragment stage only, before the
// rule; the two hooks core/src/rule/texture_space.glsl and lookup.glsl name):
// - each layer's shift this frame, from the vertex stage (glintLayerShift there), not
//   computed at every pixel: a software rasterizer computes even an expression of uniforms
//   alone lane by lane;
// - each layer's mask in one linearly filtered tap of the texture loadGlintPackage builds
//   from glint_masks.f32 (module.mjs, loadMasks): half floats, the layers' stored rows from
//   the bottom up, a zero row on either side of each layer's, repeating in u. The rule has
//   clamped the row y to the zero rows' centres and taken it to 1/256 of a texel.
#if GLINT_LAYERS > 0
flat in vec2 glintLayerShifts[GLINT_LAYERS];
#define GLINT_LAYER_SHIFT(layer) glintLayerShifts[layer]
#endif
const float GLINT_MASK_TEXTURE_ROWS = float(GLINT_LAYERS * (GLINT_MASK_ROWS + 2));
#define GLINT_MASK_FILTERED(layer, u, y) textureLod(glintMasks, vec2(u, (float((layer) * (GLINT_MASK_ROWS + 2) + 1) + (y) + 0.5) / GLINT_MASK_TEXTURE_ROWS), 0.0).r
