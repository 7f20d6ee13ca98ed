// Glint highlight, GLINT_TEMPLATE_WHAT, for Godot 3 (glint export --target godot; docs/engines/godot.md).
// Generated from Glint's one source (the per-texel rule and the lookup): do not edit.
// Model space: the MeshInstance's local frame (+Y up, the character faces +Z, u = 0.5 in front),
// or on a skinned character the head bone's frame M = bone world * F (glint_highlight.gd).
shader_type spatial;
render_mode unshaded, cull_disabled;

// Set by glint_highlight.gd.
// GLINT_TEMPLATE_BEGIN_BAKED
uniform samplerCube glint_cube;   // this frame's cubes/frame_NNNN_*.rgbah: linear half floats, premultiplied, linear filter, no mipmaps
uniform sampler2D glint_masks;     // not set in baked mode (the direct lookup's functions are compiled, not called)
// GLINT_TEMPLATE_END_BAKED
// GLINT_TEMPLATE_BEGIN_DIRECT
uniform sampler2D glint_masks;     // glint_masks.f32 (or glint_masks.png), flags 0, read with texelFetch
// GLINT_TEMPLATE_END_DIRECT
uniform sampler2D glint_data;      // one row of GLINT_TEMPLATE_DATA_VEC4S RGBA float texels: a frame's "data" (glint_params.json)
uniform vec3 glint_eye = vec3(0.0, 1.55, 4.6);     // camera position, model-local
uniform vec4 glint_light = vec4(-0.4, -0.6, -0.7, 0.0);  // (position, 1) point, (direction it travels, 0) directional
uniform bool glint_highlight_only = false;   // true: the highlight term alone (on black); false: toon + highlight
// On a skinned character (glint_from_world): the model frame M = the head bone's world * F,
// as its columns (linear part x, y, z; origin t), every frame. Godot 3's GLES3 skins by
// WORLD_MATRIX (VERTEX and NORMAL are the bind pose, WORLD_MATRIX the instance's transform
// times the blended bone matrices), so the skinned world position is WORLD_MATRIX * VERTEX;
// the lookup's glintHeadPoint / glintHeadNormal take it and the normal into M's frame. Off:
// the mesh's local frame is the model frame (VERTEX and NORMAL as they are).
uniform bool glint_from_world = false;
uniform vec3 glint_head_x = vec3(1.0, 0.0, 0.0);
uniform vec3 glint_head_y = vec3(0.0, 1.0, 0.0);
uniform vec3 glint_head_z = vec3(0.0, 0.0, 1.0);
uniform vec3 glint_head_t = vec3(0.0, 0.0, 0.0);

varying vec3 glint_p;
varying vec3 glint_n;
// GLINT_TEMPLATE_BEGIN_DIRECT
varying flat vec4 glint_angles;   // the frame's view and light angles (glintFrameAngles): the same at every vertex
// GLINT_TEMPLATE_END_DIRECT

const int GLINT_LAYERS = GLINT_TEMPLATE_LAYERS;
const int GLINT_MAX_OPS = GLINT_TEMPLATE_MAX_OPS;
const int GLINT_DATA_VEC4S = GLINT_TEMPLATE_DATA_VEC4S;
const int GLINT_MASK_WIDTH = GLINT_TEMPLATE_MASK_WIDTH;
const int GLINT_MASK_HEIGHT = GLINT_TEMPLATE_MASK_HEIGHT;
const int GLINT_MASK_ROW0 = GLINT_TEMPLATE_MASK_ROW0;   // the rows each layer's block holds: a shape beyond v in [0, 1] included
const int GLINT_MASK_ROWS = GLINT_TEMPLATE_MASK_ROWS;

// The package's inputs to Glint's lookup (the names it reads them by, as functions: Godot 3
// has no preprocessor). The atlas holds the layers top to bottom, each upright.
vec4 glintDataAt(int i) { return texelFetch(glint_data, ivec2(i, 0), 0); }
int glintMaskRowBegin(int layer) { return GLINT_MASK_ROW0; }
int glintMaskRowCount(int layer) { return GLINT_MASK_ROWS; }
float glintMaskTexel(int layer, int col, int r) {
    return texelFetch(glint_masks, ivec2(col, layer * GLINT_MASK_ROWS + GLINT_MASK_ROWS - 1 - r), 0).r;
}
// GLINT_TEMPLATE_BEGIN_BAKED
vec4 glintCubeSample(vec3 d) { return texture(glint_cube, d); }
// GLINT_TEMPLATE_END_BAKED

// ---- the per-texel rule, core/src/rule/highlight_rule.glsl ----
GLINT_TEMPLATE_RULE

// ---- Glint's lookup ----
GLINT_TEMPLATE_LOOKUP

// ---- Godot's entry points ----
void vertex() {
    glint_p = VERTEX;   // model-local (no world_vertex_coords)
    glint_n = NORMAL;
    if (glint_from_world) {   // the skinned world position and normal, into the model frame
        vec3 p = (WORLD_MATRIX * vec4(VERTEX, 1.0)).xyz;
        vec3 n = transpose(inverse(mat3(WORLD_MATRIX))) * NORMAL;   // a scaled node too
        glint_p = glintHeadPoint(p, glint_head_x, glint_head_y, glint_head_z, glint_head_t);
        glint_n = glintHeadNormal(n, glint_head_x, glint_head_y, glint_head_z);
    }
// GLINT_TEMPLATE_BEGIN_DIRECT
    glint_angles = glintFrameAngles(glint_eye, glint_light);   // per vertex, not per fragment
// GLINT_TEMPLATE_END_DIRECT
}

// The highlight once, then the switch picks (glintShadeMap: a software rasterizer runs
// both sides of an if on a uniform, so an if with glintShade in one side computed the
// highlight twice).
void fragment() {
    vec3 n = normalize(glint_n);
    if (!FRONT_FACING) n = -n;   // two-sided: hair cards are seen from both sides
// GLINT_TEMPLATE_BEGIN_BAKED
    vec4 map = glintBakedHighlight(glint_p, n);
// GLINT_TEMPLATE_END_BAKED
// GLINT_TEMPLATE_BEGIN_DIRECT
    vec4 map = glintHighlightAngles(glint_p, n, glint_angles);
// GLINT_TEMPLATE_END_DIRECT
    ALBEDO = glint_highlight_only ? vec3(map.x, map.y, map.z) : glintShadeMap(glint_p, n, glint_light, map);
}
