#pragma once
// Bake and render manifests (docs/farm.md, "Manifests"): one JSON file per bake or render
// (per farm chunk), written next to the images when every frame is done, naming the preset (SHA-256 of its
// bytes), the Glint version, the options that shape the images, the frames, and every
// file with its size and SHA-256. `glint farm verify` reads them to tell a complete shot
// from a stale or mixed one.

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "glint/graph/bake_job.hpp"

namespace glint::cli {

inline constexpr const char* kManifestFormat = "glint-bake-manifest";

// The options of a bake that decide its bytes (not --threads, --resume, --progress: the
// images do not depend on them), as given; the same object in a plan and its manifests.
nlohmann::json bakeOptionsJson(const BakeArgs& args);

// The same for a render: the options that decide its images, with "command": "render"
// (so that a render's manifest never passes for a bake's), and the mesh's SHA-256.
nlohmann::json renderOptionsJson(const RenderArgs& args);

// A manifest path must end in .json and its folder must be creatable and writable;
// InputError with where = `option` otherwise.
void checkManifestPath(const std::string& path, const std::string& option);

// Writes the manifest of a finished bake atomically (temporary + rename). RuntimeFailure
// when it cannot be written.
void writeBakeManifest(const std::filesystem::path& path, const BakeArgs& args, const PreparedBakeJob& job);

// One written file of a manifest.
struct ManifestEntry {
    int frame = 0;
    std::string path;
};

// The manifest of any finished run: the preset's hash, `options` (bakeOptionsJson or
// renderOptionsJson), the frames and each file's size and SHA-256, read back from disk.
void writeManifest(const std::filesystem::path& path, const std::string& presetPath, const nlohmann::json& options,
                   const std::vector<int>& frames, const std::vector<ManifestEntry>& files);

struct ManifestFile {
    int frame = 0;
    std::uintmax_t bytes = 0;
    std::string sha256;
};

struct BakeManifest {
    std::string glintVersion;
    std::string presetSha256;
    std::string frames;                          // formatFrameRange of the frames baked
    nlohmann::json options;                      // bakeOptionsJson
    std::map<std::string, ManifestFile> files;   // by path as the bake wrote it
};

// InputError naming the file and the JSON path for a manifest that is not one.
BakeManifest readBakeManifest(const std::filesystem::path& path);

// A manifest lists one chunk's files: 64 MiB holds about 300,000 of them.
inline constexpr std::uintmax_t kMaxManifestBytes = std::uintmax_t{64} << 20;

// A JSON object of `format` version 1 (a manifest, a plan): InputError naming the file
// (and "format" / "version") otherwise. `what` names it in messages ("plan"). Read as a
// file from elsewhere (glint/io/text_file.hpp): a regular file of at most `maxBytes`,
// nested at most `maxDepth` deep (checked before it is parsed), and a syntax error
// quotes a short excerpt with its line and column.
nlohmann::json readVersionedJson(const std::filesystem::path& path, const std::string& format, const std::string& what,
                                 std::uintmax_t maxBytes = kMaxManifestBytes, std::size_t maxDepth = 32);

// object[key] as a string, else InputError at `where` + key.
std::string jsonString(const std::filesystem::path& path, const nlohmann::json& object, const char* key,
                       const std::string& where);

}  // namespace glint::cli
