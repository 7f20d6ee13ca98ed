// The package's inputs to Glint's lookup (GLSL 4.10, or GLSL ES 3.00 for three.js): the
// mask atlas and one frame's data block as uniforms, and the names the lookup reads them by.
uniform sampler2D glintMasks;                 // glint_masks.png, no filtering needed (texelFetch); three.js: its own layout (direct_inputs.glsl)
uniform vec4 glintData[GLINT_DATA_VEC4S];     // one frame of glint_params.json "data"
#define real float
#define real2 vec2
#define real3 vec3
#define real4 vec4
#define GLINT_ATAN2(y, x) atan(y, x)
#define GLINT_DATA(i) glintData[i]
// Every layer's block holds GLINT_MASK_ROWS rows from row GLINT_MASK_ROW0 (below 0 or
// above H - 1 where a shape reaches beyond v in [0, 1]; glint export).
#define GLINT_MASK_ROW_BEGIN(layer) GLINT_MASK_ROW0
#define GLINT_MASK_ROW_COUNT(layer) GLINT_MASK_ROWS
// The atlas holds the layers top to bottom, each upright (its first row in the file the highest).
#define GLINT_MASK_TEXEL(layer, col, r) texelFetch(glintMasks, ivec2(col, (layer) * GLINT_MASK_ROWS + GLINT_MASK_ROWS - 1 - (r)), 0).r
