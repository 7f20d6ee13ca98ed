#pragma once
// The preset: a document as hand-writable JSON (docs/presets.md, docs/preset.schema.json).
//
//   { "format": "glint-preset", "version": 1, "name": ..., "mesh": ..., "scene": {...},
//     "frame": 1, "output": "shade", "nodes": [ { "id", "type", "params", "inputs",
//     "position" }, ... ] }
//
// Loading is strict and collects every problem it finds, each a Diagnostic naming the
// file and the JSON path (`nodes[0].params.shape[0].points[3]`), and throws them
// together as one InputError. Writing is pretty (2-space indent, short arrays and points
// on one line), round-trips doubles exactly, and replaces the file atomically.

#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "glint/error.hpp"
#include "glint/graph/document.hpp"
#include "glint/io/asset_access.hpp"
#include "glint/graph/evaluate.hpp"

namespace glint {

inline constexpr std::string_view kPresetFormat = "glint-preset";
// Version 2 adds animation: "fps", "frame_range", per node and scene "animation", the
// scene's "model" transform and orbit cameras (docs/presets.md, docs/animation.md).
// Version 3 adds point ids: a point's "id" and channels named by id ("shape#7.u").
// Version 4 adds the character: the scene's "head", "front" and "hair" (docs/characters.md).
inline constexpr int kPresetVersion = 4;             // the newest version
inline constexpr int kSupportedPresetVersions[] = {1, 2, 3, 4};

// The version presetToJson writes for `doc`, the lowest that holds it, so that presets
// stay readable by older Glint: 4 when the scene names a head, front or hair; 3 when some
// shape's point ids are not 1, 2, 3, ... in
// order (points were inserted or deleted); else 2 when it uses anything of version 2;
// else 1 (no curves, fps 24, no explicit frame range, identity model transform, no orbit
// camera).
int presetVersionFor(const Document& doc);

// Field names the loader accepts (the schema test holds docs/preset.schema.json to them).
std::span<const std::string_view> presetTopLevelFields();
std::span<const std::string_view> presetNodeFields();
std::span<const std::string_view> presetPoseFields();   // one pose of a node's "poses" list

// Reads and validates a preset file; diagnostics name the path as given. Throws
// InputError with every problem found. The mesh is not read.
Document loadPreset(const std::filesystem::path& path,
                    const NodeTypeRegistry& registry = builtinNodeTypes());

// The same from text in memory; `fileLabel` is named in diagnostics.
Document presetFromJson(std::string_view text, const std::string& fileLabel = {},
                        const NodeTypeRegistry& registry = builtinNodeTypes());

// Everything wrong with a preset file, for `glint validate`: the loading problems, or,
// if it loads, the evaluation problems (checkEvaluable). A guide_sphere without a
// centre counts as fine when the preset names a mesh (its bbox centre is the default;
// the mesh itself isn't read here). An animated preset is evaluated at every frame of its
// frame range (the first problem at each place is reported). Empty = valid. Never throws
// InputError.
std::vector<Diagnostic> validatePreset(const std::filesystem::path& path,
                                       const NodeTypeRegistry& registry = builtinNodeTypes());

// The same for preset text in memory (the fuzz harness tests/fuzz/fuzz_preset.cpp uses
// it); `fileLabel` is named in diagnostics.
std::vector<Diagnostic> validatePresetText(std::string_view text, const std::string& fileLabel = {},
                                           const NodeTypeRegistry& registry = builtinNodeTypes());

// The document as preset JSON text (ends with a newline).
std::string presetToJson(const Document& doc);

// Writes presetToJson(doc) to `path` atomically: a temporary file in the same folder,
// flushed, then renamed over `path`. On failure the temporary file is removed and
// RuntimeFailure (naming `path`) is thrown; an existing file at `path` is left as it was.
void savePreset(const Document& doc, const std::filesystem::path& path);

// The document's mesh path resolved against the folder of the preset file; empty when
// the document names no mesh. Absolute mesh paths come back unchanged.
std::filesystem::path resolveMeshPath(const Document& doc,
                                      const std::filesystem::path& presetPath);

// The document's mesh as the command-line tools read it: confined like the files an asset
// refers to (glint/io/asset_access.hpp, docs/security.md), because presets travel between
// studios and pipelines: a regular file inside the preset's own folder or inside one of
// `access.extraFolders` (--asset-path DIR); `..`, symbolic links or absolute paths that
// lead elsewhere, URLs, devices and FIFOs are refused with an InputError naming the preset
// and its "mesh" field. Empty when the document names no mesh.
std::filesystem::path confinedMeshPath(const Document& doc, const std::filesystem::path& presetPath,
                                       const AssetAccess& access);

// The folder to name with --asset-path so that the command-line tools read the
// document's mesh when it is saved as `presetPath`: the mesh's own folder when the mesh
// exists and lies outside the preset's folder, else empty (no mesh, a mesh beside the
// preset, or one that is not there). For the commands the Studio shows and the warning
// `glint import-scene` gives.
std::filesystem::path meshFolderToAllow(const Document& doc, const std::filesystem::path& presetPath);

}  // namespace glint
