#pragma once
// What the targets of glint export share (docs/engines.md): the package being written and
// the lookup functions in GLSL. Each target's own files come from its writer
// (glsl/hlsl in engine_export.cpp, godot_target.cpp, blender_target.cpp, three_target.cpp).

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "glint/export/engine_export.hpp"

namespace glint::export_detail {

// Glint's lookup (the data block's layout, texture_space.glsl and lookup.glsl of
// core/src/rule/: du/dv, mask sampling, lat-long mapping, the layers composed, step III;
// in the subset the rule is written in, reading the macros the target's prelude defines)
// for a package whose layers hold at most `maxOps` operations: with 0,
// without the operations loop (the lines between its GLINT_OPERATIONS markers).
// `masksAsParameter` (HLSL for Unreal, whose material functions cannot see a global
// texture): the functions that reach the masks take `Texture2D<float4> glintMasks` first.
// With `layers` >= 0 (the package's GLINT_LAYERS), the layer loop (its GLINT_LAYER_LOOP
// line) becomes one glintComposeLayer call a layer with constant indices. `hooks`: the
// rule's hooks whose branches stay in the text (rule::LookupHooks; the three.js package
// keeps both, defined in its direct material's fragment stage).
std::string lookupBody(int maxOps, bool masksAsParameter = false, int layers = -1, unsigned hooks = 0);

// Baked mode's lookup (templates/shared/baked_lookup.glsl: glintBakedHighlight,
// glintBakedShade), after lookupBody: the frame's cube map read through
// GLINT_CUBE_SAMPLE(direction), which the target defines.
std::string bakedLookup();

// The sizes the lookup is compiled with, as #define lines (GLINT_LAYERS, GLINT_MAX_OPS,
// GLINT_DATA_VEC4S, GLINT_MASK_WIDTH, _HEIGHT, _ROW0, _ROWS), each ending in a newline.
std::string shaderDefines(int layerCount, int maxOps, int maskWidth, int maskHeight, int maskRow0, int maskRows);

// The preset's name as a package or folder name: lower-case letters and digits, other
// runs of characters as one `separator`, "highlight" when nothing is left.
std::string packageSlug(const std::string& presetName, char separator);

// One package while it is written: everything a target's writer needs.
struct Package {
    const EngineExportOptions& options;
    const std::vector<ExportFrame>& frames;
    std::vector<std::size_t> layers;  // the exported layers: indices in frames[i].sphere.layers
    int maxOps = 1;
    int maskWidth = 0, maskHeight = 0;
    // The mask rows every layer's block of the atlas holds (rows counted from v = 0 in
    // units of 1 / maskHeight, exportMaskRows): [maskRow0, maskRow0 + maskRows), at least
    // [0, maskHeight) and more where a shape drawn beyond v in [0, 1] can be looked up.
    int maskRow0 = 0, maskRows = 0;
    std::vector<MaskRaster> masks;            // per exported layer: its static mask
    nlohmann::json params;                    // glint_params.json, as it is written
    std::filesystem::path dir;                // the (temporary) folder being written
    std::vector<std::filesystem::path> files;  // written so far, relative to dir
    std::string readme;                       // the target's part of README.txt
    std::vector<UvBox> extents;               // per exported layer: exportMaskExtent of its mask

    int layerCount() const { return static_cast<int>(layers.size()); }
    // Writes dir / relative (parent folders created) and lists it; throws RuntimeFailure.
    void writeText(const std::filesystem::path& relative, const std::string& text);
};

// The masks as Glint samples them, the atlas's layout (glint_masks.png): raw
// little-endian float32, row 0 = the top row; what the Godot and three.js packages read
// (glint_masks.f32).
std::string floatMaskAtlas(const Package& package);

// Baked mode: every frame's cube map (Baker::bakeCube with the frame's camera eye and
// light, options.cubeSize) as cubes/frame_NNNN_{px,nx,py,ny,pz,nz}.png, listed in
// params "frames"[i]["cube"] and described in params "cube". OpenGL: the faces as
// glTexImage2D takes them (docs/layouts.md); ThreeJs: as three.js's built-in cube lookups
// show them unmirrored (px holds Glint's -X, every face mirrored left to right).
// The files: OpenEXR half float RGBA (GLSL, HLSL, three.js), or Godot's raw RGBA half
// floats compressed as one zlib stream (`.rgbah`, read by PoolByteArray.decompress and
// Image.create_from_data: Godot 3 reads OpenEXR only in its editor builds).
enum class CubeOrientation { OpenGl, ThreeJs };
enum class CubeFiles { Exr, GodotHalf };
// `prefix`: the folder (relative to the package, ending in '/') the files go to.
void writeBakedCubes(Package& package, CubeOrientation orientation, CubeFiles files, const std::string& prefix = {});

// The target writers: each adds its files and its README part.
void writeGodotFiles(Package& package);
void writeBlenderFiles(Package& package);
void writeThreeFiles(Package& package);

}  // namespace glint::export_detail
