#pragma once
// Checks that run on a mesh or shot file before an importer is trusted with it
// (docs/security.md): the format by content against the extension, and the glTF / GLB
// pre-scan. Internal to core (mesh.cpp, mesh_assimp.cpp, scene_import.cpp, the fuzz
// harnesses through loadMesh and importScene).

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "glint/io/asset_access.hpp"

namespace glint::detail {

// `text` for an error message: in quotes, at most `maxLength` characters (then "..."),
// unprintable bytes shown as '?'.
std::string quotedForMessage(std::string_view text, std::size_t maxLength);

// What the first bytes of a file look like ("glTF binary (GLB)", "PLY", "JSON", ...),
// empty when none of the formats Glint knows.
std::string sniffFormat(std::string_view head);

// Throws InputError naming the file when its content is not the format its extension
// (lower case, with the dot) names: PLY bytes under a .glb name never reach Assimp.
void checkContentMatchesExtension(const std::filesystem::path& file, const std::string& ext);

// The glTF 2.0 / GLB pre-scan: the GLB header and chunk lengths against the file size,
// the JSON's nesting depth and size, every index into every array, accessor and sparse
// accessor ranges against their buffer views and buffers, buffer lengths against the
// real data (GLB BIN chunk, data URI, or a confined external file), index values
// against the vertex counts, attribute types, animation sampler sizes, and the node
// hierarchy (one parent per node, no cycle, depth at most kMaxNodeDepth). Throws
// InputError with the JSON path of the first problem.
void prescanGltf(const std::filesystem::path& file, const AssetAccess& access);
// The same, giving the file's JSON (the GLB's JSON chunk) for what Assimp does not pass
// on (VRM's humanoid, glTF camera lenses). Also checks the values skinned and morphing
// meshes are drawn from: joints in the scene, inverse bind matrices finite and invertible,
// joint indices inside their skin, weights finite, not negative and not all 0, morph
// target counts that agree (docs/characters.md).
//
// `images`, when given, receives every image stored in the file (a bufferView or a data:
// URI) with its JSON path and what identifies its bytes: Assimp passes embedded images on
// by an index of its own, so Glint's process names each one it gets back by its bytes.
struct GltfStoredImage {
    std::string where;            // "images[2].bufferView", "images[0].uri"
    std::uint64_t size = 0;       // bytes
    std::uint64_t fingerprint = 0;   // imageFingerprint of them
};
nlohmann::json prescanGltfJson(const std::filesystem::path& file, const AssetAccess& access,
                               std::vector<GltfStoredImage>* images = nullptr);

// A 64-bit FNV-1a hash of `bytes`: which of a file's stored images some bytes are (not a
// check of anything).
std::uint64_t imageFingerprint(std::string_view bytes);

// The PMX pre-scan (pmx_scan.cpp): every count and text length against the bytes left,
// every face, parent-bone and texture index against what it indexes, the materials' face
// counts against the faces, bone parents forming a tree. Throws InputError with the byte
// offset of the first problem.
void prescanPmx(const std::filesystem::path& file);

// The FBX pre-scan (fbx_scan.cpp), binary and ASCII: the records' and properties' bounds,
// array sizes, nesting at most 64, and the object connections forming no loop and no chain
// deeper than 1000 (Assimp's converter follows them recursively). Throws InputError with
// the byte offset of the first problem.
void prescanFbx(const std::filesystem::path& file);

}  // namespace glint::detail
