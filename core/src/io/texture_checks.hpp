#pragma once
// The checks every texture passes before OpenImageIO decodes it (docs/security.md,
// docs/meshes.md "Textures"): for each format Glint accepts, what its reader would trust
// is walked first - sizes, offsets, run lengths, colour-map indices - against the file.
// Internal to core (image.cpp).

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace glint::detail {

// What the checks find in `path` for OpenImageIO's reader `reader` ("png", "jpeg",
// "tiff", "openexr", "bmp", "hdr", "targa"); empty: nothing, else why not, for a message.
std::string textureHeaderProblem(const std::filesystem::path& path, const std::string& reader, std::uintmax_t fileBytes);
// The same checks of an image held in memory (one embedded in a mesh file).
std::string textureHeaderProblem(std::string_view bytes, const std::string& reader);

// How many samples (pixels x channels) a file of `fileBytes` may announce
// (asset_limits::kMaxImageSamplesPerFileByte, kMinImageSampleAllowance).
std::uint64_t textureSampleAllowance(std::uintmax_t fileBytes);

}  // namespace glint::detail
