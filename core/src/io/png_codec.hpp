#pragma once
// PNG files through libpng directly (internal to glint_core): the writer of Glint's PNG
// output and the check that reads such a file back whole. OpenImageIO wrote them before;
// going to libpng keeps OpenImageIO and the libraries it pulls in out of the bake's hot
// path. The files are the ones OpenImageIO 2.4 wrote: the same pixels and the same chunks
// in the same order (IHDR, gAMA, sRGB and cHRM or gAMA alone, oFFs, one tEXt per entry,
// IDAT, IEND), so files written before and after the change compare equal
// (tests/unit/test_png_codec.cpp writes both). png.h stays out of this header: libpng's
// macros and types are the .cpp's business.

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace glint::png {

struct EncodeOptions {
    int zlibLevel = 6;   // 0..9 (clamped)
    int filters = 0;     // libpng PNG_FILTER_* mask: 0x08 none only, 0xF8 all five; 0 leaves libpng's default choice
    bool srgb = true;    // gAMA 45455 + sRGB(intent 3) + cHRM; false: gAMA 100000 only
};

// Keyword and text of each tEXt chunk, in the order they are written.
using Text = std::vector<std::pair<std::string, std::string>>;

// A whole PNG file, its bytes: width x height RGBA, 4 interleaved channels (alpha not
// premultiplied, as PNG stores it), rows from the top; `bits` 8 (std::uint8_t samples) or
// 16 (std::uint16_t samples in host order). `text` is every tEXt entry, written as given
// (uncompressed, bytes unchanged; libpng tidies keywords as the PNG specification asks:
// at most 79 bytes, no leading, trailing or double spaces),
// after oFFs and before the image data. Throws std::runtime_error with libpng's message
// when libpng refuses (an empty keyword, a size libpng does not write), and
// for arguments no PNG can hold (a size below 1 pixel, bits other than 8 or 16, no samples).
std::string encode(int width, int height, int bits, const void* samples, const EncodeOptions& options, const Text& text);

struct Info {
    int width = 0;
    int height = 0;
    int bits = 0;       // bits per sample (1, 2, 4, 8 or 16)
    int channels = 0;   // samples per pixel as stored (a palette image has 1)
    Text text;          // every tEXt, zTXt and iTXt entry, those after the image data too, in file order
};

// Decodes the file at `path` whole, one row at a time (the memory of a row, not of the
// image): empty when every row decodes and the file goes on to its IEND with every CRC
// correct, else why not, one line: "unreadable: ..." when the file cannot be opened or is
// not a PNG, "damaged: ..." and libpng's message (such as "damaged: IDAT: CRC error") when
// it does not decode. Fills `info` with what was read before any problem. Images over
// asset_limits::kMaxImageSide pixels a side (glint/io/asset_access.hpp) and chunks over
// 64 MiB are refused as damaged: a hostile header cannot make it allocate gigabytes.
std::string decodeFile(const std::filesystem::path& path, Info& info);

}  // namespace glint::png
