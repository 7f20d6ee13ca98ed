#pragma once
// OpenEXR files through the OpenEXR library directly (internal to glint_core): the writer
// of Glint's EXR output and the check that reads such a file back whole. OpenImageIO
// wrote them before; going to OpenEXR keeps OpenImageIO and the libraries it pulls in out
// of the bake's hot path. The files are the ones OpenImageIO 2.4 wrote, byte for byte
// (the same OpenEXR library writes both): the same header attributes and the same
// pixels, half samples rounded the same way (tests/unit/test_exr_codec.cpp writes both).
// The OpenEXR headers stay out of this one: their types and macros are the .cpp's
// business.

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace glint::exr {

using Attributes = std::vector<std::pair<std::string, std::string>>;

// width x height RGBA floats, 4 interleaved channels, rows from the top, stored as half
// (halfSamples true; rounded to nearest even) or 32-bit float channels R, G, B, A, ZIP
// compressed, scanlines in increasing y. Every attribute is written as a string
// attribute, and "textureformat" "CubeFace Environment" or "LatLong Environment" adds
// the standard envmap attribute (cube-face or latitude-longitude map), as OpenImageIO
// did. No part type is stored, as in OpenImageIO's files (exrheader shows type
// "scanlineimage" for any single-part file: OpenEXR's reader adds it).
// The whole file's bytes, encoded in memory (an Imf::OStream over a std::string). Throws
// std::runtime_error with OpenEXR's message on failure: a size below 1 pixel, no
// samples, a name the header holds with another type ("compression", say) or an empty
// one; std::bad_alloc as it is.
std::string encode(int width, int height, const float* rgba, bool halfSamples, const Attributes& attributes);

struct Info {
    int width = 0;
    int height = 0;
    Attributes attributes;   // every string attribute of the header, ordered by name
};

// Decodes every pixel of the file (of its first part), every channel, in bands of rows
// (the memory of a band of whole blocks, some 16 MiB, not of the image), into float:
// empty when it all decodes; else why, one line, starting "damaged: " (the header or a
// block does not decode: OpenEXR's message flattened to one line) or "unreadable: " (no
// such file, cannot be opened, not an OpenEXR file, deep data, or over
// asset_limits::kMaxImageSide pixels a side: glint/io/asset_access.hpp). The header's
// declared sizes are checked against the file before OpenEXR reads it: a hostile header
// cannot make it allocate gigabytes. Fills info once the header is read. Catches
// whatever decoding throws.
std::string decodeFile(const std::filesystem::path& path, Info& info);

}  // namespace glint::exr
