#pragma once
// Byte containers the packages need (docs/engines.md): a zlib stream (Godot's baked cube
// faces, read by PoolByteArray.decompress) and a zip archive of stored files (the Blender
// add-on that Blender's Install Add-on takes).
#include <string>
#include <utility>
#include <vector>

namespace glint::export_detail {

// `bytes` as one zlib stream (RFC 1950, deflate at the default level).
std::string zlibCompress(const std::string& bytes);

// A zip archive of the files (name in the archive, contents), stored uncompressed, in
// order; names use '/' between folders. Fixed timestamps, so that an export is the same
// byte for byte each time.
std::string zipArchive(const std::vector<std::pair<std::string, std::string>>& files);

}  // namespace glint::export_detail
