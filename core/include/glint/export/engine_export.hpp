#pragma once
// glint export, direct mode (docs/engines.md): a self-contained package that lets an
// engine's shader (GLSL, HLSL, Godot, three.js) or a DCC's material (Blender) compute
// Glint's highlight itself, per frame, from the camera and light: the layers' static
// masks, the shader functions or material and the preset's parameters per frame.
//
// The per-texel rule in the shader is core/src/rule/highlight_rule.glsl, pasted in (one
// source, docs/operations.md). The du/dv formula and the lat-long mapping are written a
// second time in the shader (glint/math/angles.hpp computeOffset,
// glint/math/texture_space.hpp uvFromDirection): tests/engines checks that they agree.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <glm/mat4x4.hpp>

#include "glint/bake/layer_ops.hpp"
#include "glint/bake/spec.hpp"
#include "glint/shape/mask.hpp"

namespace glint {

// The language of exportShaderSource.
enum class ShaderTarget { Glsl, Hlsl };

// What glint export --target writes for.
enum class ExportTarget { Glsl, Hlsl, Godot, Blender, Three };
// "glsl", "hlsl", "godot", "blender", "three".
const char* exportTargetName(ExportTarget target);
std::optional<ExportTarget> parseExportTarget(const std::string& name);

// The camera Glint renders a frame with (glint render), model-local.
struct ExportCamera {
    glm::dvec3 eye{0.0, 0.0, 5.0};
    glm::dvec3 target{0.0};
    glm::dvec3 up{0.0, 1.0, 0.0};
    double fovYDegrees = 30.0;  // vertical
};

// One frame of the exported range, as the document evaluates at that frame.
struct ExportFrame {
    int frame = 1;
    SphereSpec sphere;
    ShadingSpec shading;
    // The shot at this frame, for the example scenes the targets write (and their tests):
    // the camera and the light model-local, and the model (head bone) transform.
    ExportCamera camera;
    Light light = Light::directional({0.0, -1.0, -1.0});
    glm::dmat4 model{1.0};  // model-local -> world
};

struct Evaluated;
struct EvalContext;
class Document;
// The frame as the document evaluated it, with the camera glint render would use
// (render::frameInputs, the vertical field of view given).
ExportFrame exportFrame(const Evaluated& evaluated, int frame, double fovYDegrees = 30.0);
// The frames of `doc` evaluated in `base` (its file and default centre; frame set per
// frame): what glint export and the Studio's File ▸ Export to Engine write.
std::vector<ExportFrame> exportFrames(const Document& doc, const EvalContext& base, const std::vector<int>& frames,
                                      double fovYDegrees = 30.0);

// The head bone a character's package follows (docs/engines.md, "On a skinned character"):
// the engine takes the joint's world transform from its own skeleton at run time and
// makes it the model frame: model(f) = joint(f) * front. bindWorld is the joint's world
// transform at the bind pose in the file's (glTF's) world, for engines whose importer
// turns bones (Blender): the script measures that turn at the rest pose.
struct ExportHead {
    std::string joint;            // the node's name in the file
    glm::dmat4 front{1.0};        // F: Glint's model frame (front +Z, up +Y) in the joint's frame
    glm::dmat4 bindWorld{1.0};    // the joint's world transform at the bind pose
};
// The head of `base`'s character (its model frame a CharacterRig with a head); absent
// for a rigid mesh or a character drawn without a head.
std::optional<ExportHead> exportHead(const EvalContext& base);

// direct: the engine shifts the static masks itself; baked: Glint's cube maps per frame
// and a shader that only looks them up (for shots whose camera is fixed).
enum class ExportMode { Direct, Baked };

struct EngineExportOptions {
    ExportTarget target = ExportTarget::Glsl;
    ExportMode mode = ExportMode::Direct;
    int cubeSize = 256;      // baked: the face size
    int maskHeight = 256;    // H of each layer's mask (W = 2H)
    bool force = false;      // replace an existing non-empty output folder
    std::string presetName;  // for the README and the parameters file
    std::filesystem::path mesh;  // the preset's mesh file (for the targets' example scenes); empty: none
    std::optional<ExportHead> head;   // a character's head bone (exportHead): glint_params.json "head"
};

// The mask atlas's height limit (layers x rows per layer): what GPUs (and WebGL2 on
// llvmpipe) take as a 2D texture's height.
inline constexpr int kMaxAtlasRows = 16384;

// The data block the shader reads (glintData, float4s): 4 global vec4s, then per layer
// 4 + 3 * maxOps (maxOps may be 0; see glint_highlight.* and docs/engines.md, "The data block").
int exportDataVec4Count(int layerCount, int maxOps);

// Where a layer's exported mask (width x height texels) can be non-zero when sampled
// bilinearly: its extent (MaskRaster::uMin ... vMax) widened by two texels.
UvBox exportMaskExtent(const MaskRaster& mask, int width, int height);

// The data block of one frame, flattened (exportDataVec4Count * 4 floats). `layers` are
// the indices in sphere.layers that the package exports, in order; `extents` their masks'
// exportMaskExtent, from which each layer's reach through its operations is written.
std::vector<float> exportFrameData(const SphereSpec& sphere, const ShadingSpec& shading,
                                   const std::vector<std::size_t>& layers, int maxOps,
                                   const std::vector<UvBox>& extents);

// The shader include for a package with these sizes: the rule (core/src/rule/) after
// the target's prelude, then Glint's lookup functions. GLSL needs a #version 410 core (or
// later) line before it.
// `baked`: also glintCube and glintBakedHighlight / glintBakedShade (--mode baked).
// Each layer's block of the mask atlas holds the mask rows [maskRow0, maskRow0 + maskRows)
// (rows counted from v = 0 in units of 1 / maskHeight; maskRows 0: [0, maskHeight)).
std::string exportShaderSource(ShaderTarget target, int layerCount, int maxOps, int maskWidth, int maskHeight,
                               bool baked = false, int maskRow0 = 0, int maskRows = 0);

// The mask rows a package stores per layer, [row0, row0 + rows): [0, maskHeight) and every
// stored row of a layer's mask (where it is not 0: the shape with its feathering, which may
// lie beyond v in [0, 1]) that a lookup can reach, that is rows within reach of
// v - dv for v in [0, 1] and dv in [dvMin, dvMax] (the union over the frames); a layer
// with operations (which can bring any row of its mask onto the sphere) keeps all of its
// stored rows. docs/engines.md, "The package".
struct MaskRows {
    int row0 = 0, rows = 0;
};
MaskRows exportMaskRows(const std::vector<MaskRaster>& masks, const std::vector<glm::dvec2>& dvRanges,
                        const std::vector<bool>& hasOps, int maskHeight);

// Writes the package into `dir` (docs/engines.md): masks/layer_NN.png, glint_masks.png,
// glint_params.json, README.txt and the target's own files (glint_highlight.glsl or
// .hlsl; the Godot, Blender and three.js files: docs/engines/*.md). Everything is written into
// a temporary folder next to `dir` that is renamed at the end: on an error nothing is left.
// Throws InputError for what direct mode cannot export (a layer whose points move with
// weights other than 1, a shape that changes over the frames: both are baked per frame by
// --mode baked), for masks whose atlas would be taller than kMaxAtlasRows, for an existing
// non-empty `dir` without `force`; RuntimeFailure when writing fails.
std::vector<std::filesystem::path> exportEnginePackage(const std::vector<ExportFrame>& frames,
                                                       const EngineExportOptions& options,
                                                       const std::filesystem::path& dir);

}  // namespace glint
