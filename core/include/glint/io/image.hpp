#pragma once
// Writing and reading images with Glint's conventions (PNG through libpng, OpenEXR through
// OpenEXR, the rest through OpenImageIO in glint-oiio.so: docs/architecture.md):
// in memory, RGBA floats, premultiplied by alpha, linear.
//   PNG / TIFF: 8 or 16 bits, colour channels un-premultiplied (PNG's convention) and
//               encoded with the sRGB transfer function by default;
//   OpenEXR:    half or float, premultiplied, linear (EXR's convention).
// PNG and OpenEXR files are encoded in memory and written through writeFileAtomically
// (glint/io/file.hpp); TIFF goes to a temporary file that is decoded whole before it is
// renamed into place. Either way a reader never sees a truncated image and a failed
// write (a full disk) fails the call.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "glint/io/file.hpp"

namespace glint {

enum class ImageFormat { Png, Exr, Tiff };
enum class ColorEncoding { Linear, Srgb };
// Bits per channel: 8 and 16 are integer, Half and Float are floating point.
enum class SampleDepth { U8, U16, Half, Float };

std::string_view formatName(ImageFormat f);          // "png", "exr", "tif"
std::optional<ImageFormat> formatFromName(std::string_view name);   // png, exr, tif, tiff
std::optional<ImageFormat> formatFromExtension(const std::filesystem::path& p);
std::string_view depthName(SampleDepth d);           // "8", "16", "half", "float"
std::optional<SampleDepth> depthFromName(std::string_view name);
std::string_view encodingName(ColorEncoding e);      // "linear", "srgb"
std::optional<ColorEncoding> encodingFromName(std::string_view name);
// How hard the PNG writer compresses (the pixels are the same; docs/cli.md has the file
// sizes and times): Fast = zlib level 1 without row filters, Default = level 6 with
// libpng's adaptive filters (Glint's files before the choice existed), Small = level 9
// trying every row filter.
enum class PngCompression { Fast, Default, Small };
std::string_view pngCompressionName(PngCompression c);   // "fast", "default", "small"
std::optional<PngCompression> pngCompressionFromName(std::string_view name);

struct ImageWriteOptions {
    ImageFormat format = ImageFormat::Png;
    SampleDepth depth = SampleDepth::U8;
    ColorEncoding encoding = ColorEncoding::Srgb;
    std::vector<std::pair<std::string, std::string>> attributes;   // extra string metadata
    PngCompression pngCompression = PngCompression::Default;       // PNG only

    // The defaults for a format: PNG/TIFF 8-bit sRGB, EXR half linear.
    static ImageWriteOptions defaultsFor(ImageFormat f);
    // Empty when the combination is fine, else what is wrong (e.g. "EXR holds half or float").
    std::string problem() const;
};

// Writes width x height RGBA premultiplied linear floats. Throws RuntimeFailure naming
// the path when the write fails; nothing is left behind under the final name or a
// temporary one.
void writeImage(const std::filesystem::path& path, int width, int height, const float* rgba,
                const ImageWriteOptions& options);

// Loads now, on the calling thread, what writing or reading `format` needs later (for
// TIFF, Glint's OpenImageIO module: io/oiio_module.hpp): a job that writes from worker
// threads calls it first, so a missing module fails before anything is written and the
// module is never first opened on a worker. Throws RuntimeFailure naming `file`.
void prepareImageFormat(ImageFormat format, const std::filesystem::path& file);

// Writes a picture for people: width x height RGBA 8-bit values already sRGB-encoded
// (a rendered frame), rows from the top, to .png or .tif (from the extension), through a
// temporary file like writeImage. Throws RuntimeFailure naming the path.
void writeDisplayImage(const std::filesystem::path& path, int width, int height, const std::uint8_t* rgba,
                       const std::vector<std::pair<std::string, std::string>>& attributes = {});

// sRGB transfer functions (IEC 61966-2-1).
double srgbEncode(double linear);
double srgbDecode(double encoded);

// Reads an image back as RGBA floats exactly as stored in the file: integer samples
// scaled to [0, 1], no colour decoding, no alpha conversion (for tests and tools).
struct StoredImage {
    int width = 0;
    int height = 0;
    int channels = 0;
    std::vector<float> pixels;   // width * height * channels
    std::string colorSpace;      // the file's "oiio:ColorSpace", if any
    float at(int x, int y, int c) const {
        return pixels[(static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) *
                          static_cast<std::size_t>(channels) + static_cast<std::size_t>(c)];
    }
};
StoredImage readStoredImage(const std::filesystem::path& path);

// The same for an image held in memory (an image embedded in a mesh file:
// EmbeddedImage, glint/io/mesh.hpp), behind the same checks as a file: what it is from its
// first bytes (a TGA, which has none, only when `format` says "tga"), the size limits of
// asset_limits and the header checks of every texture (docs/security.md). Throws
// InputError naming `file` and `where` (e.g. "images[2].bufferView").
StoredImage readStoredImage(std::string_view bytes, std::string_view format, const std::string& file, const std::string& where);

// What readStoredImage(bytes, ...) refuses before decoding (empty: nothing): not an image
// Glint reads, too large, or a header the texture checks refuse. Cheap: no pixel is decoded.
std::string imageBytesProblem(std::string_view bytes, std::string_view format = {});

// Whether files of the format keep ImageWriteOptions::attributes (PNG text chunks, EXR
// header attributes); OpenImageIO's TIFF writer drops them.
bool formatStoresAttributes(ImageFormat f);

// Empty when `path` is a complete image: a regular file that decodes whole, of
// width x height when those are positive, whose string attributes equal `attributes`
// (e.g. {"glint:frame", "12"}; checked only in formats that store them); otherwise what is wrong ("missing", "empty file",
// "damaged: ...", "is 64x64, expected 256x256"). For --resume and glint farm verify.
std::string imageFileProblem(const std::filesystem::path& path, int width = 0, int height = 0,
                             const std::vector<std::pair<std::string, std::string>>& attributes = {});

}  // namespace glint
