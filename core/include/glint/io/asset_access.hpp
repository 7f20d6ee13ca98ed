#pragma once
// What an asset file (a mesh, a glTF shot, a material library) may make Glint read, and
// the limits that files from the internet are checked against before any importer
// (OpenMesh, Assimp, OpenImageIO) sees them (docs/security.md, docs/meshes.md).
//
// A reference inside an asset (a glTF buffer or image URI, an OBJ `mtllib`, an FBX or
// Collada texture path, a file Assimp opens beside the asset) resolves only to a REGULAR
// file inside the asset's own folder, or inside one of the folders the user names
// (`--asset-path DIR`). Refused: URLs (`http:`, `file:`, ...), absolute paths (unless
// inside a named folder), `..` or symbolic links that lead out of those folders, device
// files, FIFOs, sockets and folders.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace glint {

struct AssetAccess {
    // Folders besides the asset's own whose files its references may name.
    std::vector<std::filesystem::path> extraFolders;
};

namespace asset_limits {
// Mesh, shot and texture files larger than this are refused before they are read.
inline constexpr std::uintmax_t kMaxFileBytes = std::uintmax_t{1} << 30;   // 1 GiB
// glTF: JSON nesting depth, node hierarchy depth, and entries of any top-level array.
inline constexpr std::size_t kMaxJsonDepth = 64;
inline constexpr std::size_t kMaxNodeDepth = 256;
inline constexpr std::size_t kMaxGltfArrayEntries = 100'000;
// glTF accessors without a buffer view (Assimp fills them with zeros): their bytes in all.
inline constexpr std::uint64_t kMaxUnbackedAccessorBytes = std::uint64_t{64} << 20;   // 64 MiB
// Textures: the largest side, and pixels x channels (4-byte floats in memory).
inline constexpr int kMaxImageSide = 16384;
inline constexpr std::uint64_t kMaxImageSamples = std::uint64_t{1} << 28;   // 1 GiB of floats
// ... and no more samples than the file's bytes can hold: no codec of the readers allowed
// (deflate at most ~1032:1, LZW ~2730:1, RLE and JPEG less) decodes more than this many
// samples per byte, so a header of a few hundred bytes cannot make Glint allocate a
// gigabyte. Images of up to kMinImageSampleAllowance samples are never refused for it.
inline constexpr std::uint64_t kMaxImageSamplesPerFileByte = 4096;
inline constexpr std::uint64_t kMinImageSampleAllowance = std::uint64_t{1} << 24;
}  // namespace asset_limits

// Why `reference` (as written in `assetFile`, already URI-decoded) may not be read, or
// nullopt with `resolved` set to the file to read. The text names the reference and the rule.
std::optional<std::string> checkAssetReference(const std::filesystem::path& assetFile, std::string_view reference,
                                               const AssetAccess& access, std::filesystem::path& resolved);

// The same for a path that Assimp or OpenMesh is about to open on the asset's behalf
// (absolute or relative to the working folder): nullopt when it lies in the asset's
// folder or an extra folder and is a regular file.
std::optional<std::string> checkAssetOpen(const std::filesystem::path& assetFile, const std::filesystem::path& path,
                                          const AssetAccess& access);

// The folders of `--asset-path DIR` options: each must be an existing folder, else
// InputError with `option` as its place.
AssetAccess assetAccessFromFolders(const std::vector<std::string>& folders, const std::string& option);

// Throws InputError (file, where, message) when the reference is refused; else the file.
std::filesystem::path resolveAssetReference(const std::filesystem::path& assetFile, std::string_view reference,
                                            const AssetAccess& access, const std::string& where);

// The size of a file that is about to be read as an asset: throws InputError naming it
// when it is missing, not a regular file (a device, a FIFO, a folder), empty, or larger
// than asset_limits::kMaxFileBytes.
std::uintmax_t checkedAssetFileSize(const std::filesystem::path& file);

}  // namespace glint
