// GLSL target: include after "#version 410 core" (or later).
uniform sampler2D glintMasks;                 // glint_masks.png, no filtering needed (texelFetch)
uniform vec4 glintData[GLINT_DATA_VEC4S];     // one frame of glint_params.json "data"
#define GLINT_ATAN2(y, x) atan(y, x)
#define GLINT_MASK_TEXEL(col, row) texelFetch(glintMasks, ivec2(col, row), 0).r
