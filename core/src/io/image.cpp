#include "glint/io/image.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <cstdint>
#include <fstream>
#include <system_error>

#include "glint/error.hpp"
#include "glint/io/asset_access.hpp"
#include "glint/io/file.hpp"
#include "io/exr_codec.hpp"
#include "io/oiio_module.hpp"
#include "io/png_codec.hpp"
#include "io/texture_checks.hpp"

namespace glint {

// [SECTION] names

std::string_view formatName(ImageFormat f) {
    switch (f) {
        case ImageFormat::Png: return "png";
        case ImageFormat::Exr: return "exr";
        case ImageFormat::Tiff: return "tif";
    }
    return "png";
}

std::optional<ImageFormat> formatFromName(std::string_view n) {
    if (n == "png") return ImageFormat::Png;
    if (n == "exr") return ImageFormat::Exr;
    if (n == "tif" || n == "tiff") return ImageFormat::Tiff;
    return std::nullopt;
}

std::optional<ImageFormat> formatFromExtension(const std::filesystem::path& p) {
    std::string ext = p.extension().string();
    if (ext.empty()) return std::nullopt;
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return formatFromName(std::string_view(ext).substr(1));
}

bool formatStoresAttributes(ImageFormat f) { return f != ImageFormat::Tiff; }

std::string_view depthName(SampleDepth d) {
    switch (d) {
        case SampleDepth::U8: return "8";
        case SampleDepth::U16: return "16";
        case SampleDepth::Half: return "half";
        case SampleDepth::Float: return "float";
    }
    return "8";
}

std::optional<SampleDepth> depthFromName(std::string_view n) {
    if (n == "8") return SampleDepth::U8;
    if (n == "16") return SampleDepth::U16;
    if (n == "half") return SampleDepth::Half;
    if (n == "float" || n == "32") return SampleDepth::Float;
    return std::nullopt;
}

std::string_view encodingName(ColorEncoding e) { return e == ColorEncoding::Srgb ? "srgb" : "linear"; }

std::optional<ColorEncoding> encodingFromName(std::string_view n) {
    if (n == "srgb") return ColorEncoding::Srgb;
    if (n == "linear") return ColorEncoding::Linear;
    return std::nullopt;
}

std::string_view pngCompressionName(PngCompression c) {
    switch (c) {
        case PngCompression::Fast: return "fast";
        case PngCompression::Default: return "default";
        case PngCompression::Small: return "small";
    }
    return "default";
}

std::optional<PngCompression> pngCompressionFromName(std::string_view n) {
    for (const PngCompression c : {PngCompression::Fast, PngCompression::Default, PngCompression::Small})
        if (n == pngCompressionName(c)) return c;
    return std::nullopt;
}

ImageWriteOptions ImageWriteOptions::defaultsFor(ImageFormat f) {
    ImageWriteOptions o;
    o.format = f;
    if (f == ImageFormat::Exr) {
        o.depth = SampleDepth::Half;
        o.encoding = ColorEncoding::Linear;
    }
    return o;
}

std::string ImageWriteOptions::problem() const {
    const bool integer = depth == SampleDepth::U8 || depth == SampleDepth::U16;
    if (format == ImageFormat::Exr && integer) return "OpenEXR holds half or float samples, not " + std::string(depthName(depth)) + "-bit";
    if (format == ImageFormat::Exr && encoding == ColorEncoding::Srgb) return "OpenEXR files are linear; sRGB encoding is for PNG and TIFF";
    if (format == ImageFormat::Png && !integer) return "PNG holds 8 or 16-bit samples, not " + std::string(depthName(depth));
    return {};
}

// [SECTION] colour

double srgbEncode(double x) {
    if (!(x > 0.0)) return 0.0;
    if (x >= 1.0) return 1.0;
    return x <= 0.0031308 ? 12.92 * x : 1.055 * std::pow(x, 1.0 / 2.4) - 0.055;
}

double srgbDecode(double x) {
    if (!(x > 0.0)) return 0.0;
    if (x >= 1.0) return 1.0;
    return x <= 0.04045 ? x / 12.92 : std::pow((x + 0.055) / 1.055, 2.4);
}

// [SECTION] checking

namespace {
// OpenImageIO's error texts may span lines; one line for a diagnostic.
std::string oneLine(std::string text) {
    while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
    for (std::size_t at = text.find('\n'); at != std::string::npos; at = text.find('\n', at)) text.replace(at, 1, "; ");
    return text;
}

std::string imageReaderFor(const std::filesystem::path& path, std::string& shownFormat);

std::string decodedFileProblem(const std::filesystem::path& path, int width, int height,
                               const std::vector<std::pair<std::string, std::string>>& attributes) {
    std::error_code ec;
    const auto status = std::filesystem::status(path, ec);
    if (ec || !std::filesystem::exists(status)) return "missing";
    if (!std::filesystem::is_regular_file(status)) return "not a regular file";
    const std::uintmax_t fileBytes = std::filesystem::file_size(path, ec);
    if (fileBytes == 0 || ec) return "empty file";
    std::string shownFormat;
    const std::string reader = imageReaderFor(path, shownFormat);
    if (const std::string why = detail::textureHeaderProblem(path, reader, fileBytes); !why.empty()) return "damaged: " + why;
    const auto sizeProblem = [&](int w, int h) -> std::string {
        if ((width > 0 && w != width) || (height > 0 && h != height))
            return "is " + std::to_string(w) + "x" + std::to_string(h) + ", expected " + std::to_string(width) + "x" +
                   std::to_string(height);
        return {};
    };
    // `valueOf(key)`: the file's value of an attribute ("" when it has none).
    const auto attributeProblem = [&](const auto& valueOf) -> std::string {
        for (const auto& [key, value] : attributes)
            if (const std::string found = valueOf(key); found != value)
                return key + " is '" + found + "', expected '" + value + "'";
        return {};
    };
    // PNG and OpenEXR, what Glint writes, are decoded through libpng and OpenEXR directly
    // (io/png_codec.hpp, io/exr_codec.hpp: whole, a band of rows at a time), so that
    // --resume and farm verify do not load OpenImageIO (io/oiio_module.hpp).
    if (reader == "png" || reader == "openexr") {
        std::string why;
        int w = 0, h = 0;
        std::vector<std::pair<std::string, std::string>> found;
        if (reader == "png") {
            png::Info info;
            why = png::decodeFile(path, info);
            w = info.width, h = info.height, found = std::move(info.text);
        } else {
            exr::Info info;
            why = exr::decodeFile(path, info);
            w = info.width, h = info.height, found = std::move(info.attributes);
        }
        // A size or attribute mismatch is the more useful answer when the header was read.
        if (w > 0 && h > 0) {
            if (std::string size = sizeProblem(w, h); !size.empty()) return size;
            const auto valueOf = [&](const std::string& key) {
                std::string v;
                for (const auto& [k, got] : found)
                    if (k == key) v = got;
                return v;
            };
            if (std::string attribute = attributeProblem(valueOf); !attribute.empty() && why.empty()) return attribute;
        }
        return oneLine(why);
    }
    std::string error;
    bool noReader = false;
    auto in = oiio::module().open(path.string(), "", false, error, noReader);
    if (!in) return "unreadable: " + oneLine(error);
    const oiio::Header& spec = in->header();
    if (std::string size = sizeProblem(spec.width, spec.height); !size.empty()) return size;
    const std::optional<ImageFormat> format = formatFromName(spec.formatName);
    if (!format || formatStoresAttributes(*format))
        if (std::string attribute = attributeProblem([&](const std::string& key) { return in->stringAttribute(key); });
            !attribute.empty())
            return attribute;
    // Decoding every pixel is what finds a truncated or damaged body behind a good header;
    // in bands of rows, so that checking a 8192 cube costs a band's memory, not the image's.
    if (spec.width < 1 || spec.height < 1 || spec.channels < 1 || spec.depth != 1) return "not a 2D image";
    const std::size_t rowSamples = static_cast<std::size_t>(spec.width) * static_cast<std::size_t>(spec.channels);
    constexpr std::size_t kBandSamples = std::size_t{1} << 22;
    // Tiled files are read a whole row of tiles at a time (OpenImageIO reads tiles whole).
    const int step = std::max(spec.tileHeight > 0 ? spec.tileHeight : 1,
                              static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(spec.height),
                                                                     std::max<std::size_t>(1, kBandSamples / rowSamples))));
    std::vector<float> band(rowSamples * static_cast<std::size_t>(step));
    for (int y = spec.y; y < spec.y + spec.height; y += step) {
        const int end = std::min(y + step, spec.y + spec.height);
        if (!in->readRows(y, end, band.data())) return "damaged: " + oneLine(in->error());
    }
    return {};
}

}  // namespace

std::string imageFileProblem(const std::filesystem::path& path, int width, int height,
                             const std::vector<std::pair<std::string, std::string>>& attributes) {
    // A damaged file can make an OpenImageIO reader throw (std::length_error from a BMP
    // header, found by fuzz_image): that is a problem of the file, not a crash.
    try {
        return decodedFileProblem(path, width, height, attributes);
    } catch (const std::bad_alloc&) {
        return "damaged: decoding it needs more memory than there is";
    } catch (const std::exception& e) {
        return "damaged: " + oneLine(e.what());
    }
}

// [SECTION] writing

namespace {

// The samples a file stores, in the type it stores them in.
struct Encoded {
    enum class Type { U8, U16, Float } type = Type::Float;
    std::vector<float> floats;
    std::vector<std::uint8_t> u8;
    std::vector<std::uint16_t> u16;
    const void* data() const {
        return type == Type::U8 ? static_cast<const void*>(u8.data())
               : type == Type::U16 ? static_cast<const void*>(u16.data())
                                   : static_cast<const void*>(floats.data());
    }
};

// Integer code of a value in [0, 1] for `levels` - 1 steps: for sRGB, the linear
// thresholds where the encoded value crosses each half step, so that the code is
// round(srgbEncode(v) * max) found by binary search instead of a pow() per sample.
class Quantizer {
public:
    Quantizer(int maxCode, bool srgb) : max_(maxCode), srgb_(srgb) {
        if (!srgb) return;
        thresholds_.resize(static_cast<std::size_t>(maxCode));
        for (int k = 0; k < maxCode; ++k)
            thresholds_[static_cast<std::size_t>(k)] = srgbDecode((k + 0.5) / maxCode);
    }
    unsigned code(float v) const {   // v already in [0, 1]
        if (!srgb_) return static_cast<unsigned>(static_cast<double>(v) * max_ + 0.5);
        const double x = static_cast<double>(v);
        return static_cast<unsigned>(std::upper_bound(thresholds_.begin(), thresholds_.end(), x) - thresholds_.begin());
    }

private:
    int max_;
    bool srgb_;
    std::vector<double> thresholds_;
};

const Quantizer& quantizerFor(SampleDepth d, ColorEncoding e) {
    static const Quantizer q8lin(255, false), q8srgb(255, true), q16lin(65535, false), q16srgb(65535, true);
    const bool srgb = e == ColorEncoding::Srgb;
    if (d == SampleDepth::U8) return srgb ? q8srgb : q8lin;
    return srgb ? q16srgb : q16lin;
}

// Converts premultiplied linear RGBA into what PNG and TIFF store: colour un-premultiplied
// (their convention), clamped, and encoded (OpenEXR keeps the samples as they are).
Encoded encodeForFile(int width, int height, const float* rgba, const ImageWriteOptions& o) {
    const std::size_t n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
    Encoded e;
    const auto straight = [&](std::size_t i, float out[4]) {
        const float* p = rgba + i * 4;
        const float a = std::clamp(p[3], 0.0f, 1.0f);
        for (int c = 0; c < 3; ++c) out[c] = a > 0.0f ? std::clamp(p[c] / a, 0.0f, 1.0f) : 0.0f;
        out[3] = a;
    };
    const bool integer = o.depth == SampleDepth::U8 || o.depth == SampleDepth::U16;
    if (!integer) {
        e.floats.resize(n * 4);
        for (std::size_t i = 0; i < n; ++i) {
            float* q = &e.floats[i * 4];
            straight(i, q);
            if (o.encoding == ColorEncoding::Srgb)
                for (int c = 0; c < 3; ++c) q[c] = static_cast<float>(srgbEncode(static_cast<double>(q[c])));
        }
        return e;
    }
    const Quantizer& colour = quantizerFor(o.depth, o.encoding);
    const Quantizer& alpha = quantizerFor(o.depth, ColorEncoding::Linear);
    const auto fill = [&](auto& buffer) {
        buffer.assign(n * 4, 0);
        using T = typename std::decay_t<decltype(buffer)>::value_type;
        for (std::size_t i = 0; i < n; ++i) {
            if (!(rgba[i * 4 + 3] > 0.0f)) continue;   // transparent: all zero
            float s4[4];
            straight(i, s4);
            for (int c = 0; c < 3; ++c) buffer[i * 4 + static_cast<std::size_t>(c)] = static_cast<T>(colour.code(s4[c]));
            buffer[i * 4 + 3] = static_cast<T>(alpha.code(s4[3]));
        }
    };
    if (o.depth == SampleDepth::U8) {
        e.type = Encoded::Type::U8;
        fill(e.u8);
    } else {
        e.type = Encoded::Type::U16;
        fill(e.u16);
    }
    return e;
}

oiio::Sample sampleType(SampleDepth d) {
    switch (d) {
        case SampleDepth::U8: return oiio::Sample::U8;
        case SampleDepth::U16: return oiio::Sample::U16;
        case SampleDepth::Half: return oiio::Sample::Half;
        case SampleDepth::Float: return oiio::Sample::Float;
    }
    return oiio::Sample::U8;
}

}  // namespace

namespace {

using Attributes = std::vector<std::pair<std::string, std::string>>;

// What every file Glint writes says about itself, before the caller's attributes. No
// timestamp: the same bake gives the same bytes, so farm chunks can be compared with
// whole runs. (These are the attributes Glint's files had when OpenImageIO wrote them:
// the PNG text chunks oiio:ColorSpace and Software; the OpenEXR string attributes
// Software and an empty capDate; tests/unit/test_png_codec.cpp and test_exr_codec.cpp
// compare the files.)
Attributes pngText(bool srgb, const Attributes& extra) {
    Attributes text{{"oiio:ColorSpace", srgb ? "sRGB" : "Linear"}, {"Software", "Glint"}};
    text.insert(text.end(), extra.begin(), extra.end());
    return text;
}

// PNG through libpng (io/png_codec.hpp), in memory, then writeFileAtomically
// (glint/io/file.hpp), which checks every write.
void writePng(const std::filesystem::path& path, int width, int height, int bits, const void* samples, bool srgb,
              PngCompression compression, const Attributes& extra) {
    png::EncodeOptions options;
    // zlib level and libpng row filters (PNG_FILTER_* bits: 0x08 none, 0xF8 all five; 0
    // leaves libpng's own choice).
    options.zlibLevel = compression == PngCompression::Fast ? 1 : compression == PngCompression::Small ? 9 : 6;
    options.filters = compression == PngCompression::Fast ? 0x08 : compression == PngCompression::Small ? 0xF8 : 0;
    options.srgb = srgb;
    std::string bytes;
    try {
        bytes = png::encode(width, height, bits, samples, options, pngText(srgb, extra));
    } catch (const std::exception& e) {
        throw RuntimeFailure("cannot write " + path.string() + ": " + e.what());
    }
    writeFileAtomically(path, bytes);
}

// Why a file writer that reports only its own words ("TIFFWriteScanline failed ...
// (Write error at scanline 160)") failed on `partial`, the file it was writing: libtiff's
// message does not carry the system's error, so the same kind of write is tried again at
// the end of that file (1 MiB, then truncated back). A full disk, a quota or an I/O error
// fails it the same way and is named first, as PNG and OpenEXR writes name it.
std::string writeFailureCause(const std::filesystem::path& partial, const std::string& writerSays) {
    int err = 0;
    const int fd = ::open(partial.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
    if (fd < 0) {
        err = errno;
    } else {
        struct stat st {};
        const bool sized = ::fstat(fd, &st) == 0;
        const std::vector<char> zeros(std::size_t{1} << 20, '\0');
        err = writeAll(fd, zeros.data(), zeros.size());
        if (sized) (void)::ftruncate(fd, st.st_size);
        ::close(fd);
    }
    if (err == 0) return writerSays;
    return std::string(std::strerror(err)) + " (" + writerSays + ")";
}

// TIFF through OpenImageIO (io/oiio_module.hpp), to a temporary file that is decoded
// whole before it is renamed into place (OpenImageIO 2.4's TIFF writer claims IOProxy
// support but writes a file without its image directory that way; its file writers do
// not report every failed write).
void writeTiff(const std::filesystem::path& path, int width, int height, oiio::Sample sample, const void* samples,
               bool srgb, const Attributes& extra) {
    oiio::WriteSpec spec;
    spec.format = "tiff";
    spec.width = width;
    spec.height = height;
    spec.sample = sample;
    spec.strings = {{"oiio:ColorSpace", srgb ? "sRGB" : "Linear"}, {"Software", "Glint"}, {"DateTime", ""}, {"compression", "zip"}};
    spec.strings.insert(spec.strings.end(), extra.begin(), extra.end());
    spec.ints = {{"oiio:UnassociatedAlpha", 1}};   // already un-premultiplied
    const std::filesystem::path tmp = temporarySibling(path);
    const auto failTmp = [&](const std::string& why) {
        std::error_code ec;
        std::filesystem::remove(tmp, ec);
        throw RuntimeFailure("cannot write " + path.string() + ": " + why);
    };
    std::string why;
    try {
        why = oiio::module().write(tmp.string(), spec, samples);
    } catch (const RuntimeFailure& e) {
        failTmp(e.what());
    }
    if (!why.empty()) failTmp(writeFailureCause(tmp, oneLine(why)));
    if (const std::string problem = imageFileProblem(tmp, width, height); !problem.empty()) failTmp(problem);
    commitTemporary(tmp, path);
}

}  // namespace

void prepareImageFormat(ImageFormat format, const std::filesystem::path& file) {
    if (format != ImageFormat::Tiff) return;   // PNG and OpenEXR: linked in
    try {
        (void)oiio::module();
    } catch (const RuntimeFailure& e) {
        throw RuntimeFailure(file.string() + ": " + e.what());
    }
}

void writeImage(const std::filesystem::path& path, int width, int height, const float* rgba,
                const ImageWriteOptions& o) {
    if (const std::string p = o.problem(); !p.empty()) throw RuntimeFailure(path.string() + ": " + p);
    // OpenEXR stores the samples as they are: no converted copy.
    const Encoded data = o.format == ImageFormat::Exr ? Encoded{} : encodeForFile(width, height, rgba, o);
    const bool srgb = o.encoding == ColorEncoding::Srgb;
    switch (o.format) {
        case ImageFormat::Png:
            writePng(path, width, height, o.depth == SampleDepth::U8 ? 8 : 16, data.data(), srgb, o.pngCompression,
                     o.attributes);
            return;
        case ImageFormat::Exr: {
            // OpenEXR through the OpenEXR library (io/exr_codec.hpp), in memory.
            Attributes attributes{{"Software", "Glint"}, {"capDate", ""}};
            attributes.insert(attributes.end(), o.attributes.begin(), o.attributes.end());
            std::string bytes;
            try {
                bytes = exr::encode(width, height, rgba, o.depth == SampleDepth::Half, attributes);
            } catch (const std::exception& e) {
                throw RuntimeFailure("cannot write " + path.string() + ": " + e.what());
            }
            writeFileAtomically(path, bytes);
            return;
        }
        case ImageFormat::Tiff:
            writeTiff(path, width, height, sampleType(o.depth), data.data(), srgb, o.attributes);
            return;
    }
}

void writeDisplayImage(const std::filesystem::path& path, int width, int height, const std::uint8_t* rgba,
                       const std::vector<std::pair<std::string, std::string>>& attributes) {
    const std::optional<ImageFormat> format = formatFromExtension(path);
    if (!format || *format == ImageFormat::Exr)
        throw RuntimeFailure("cannot write " + path.string() + ": pictures are written as .png or .tif");
    if (*format == ImageFormat::Png)
        writePng(path, width, height, 8, rgba, true, PngCompression::Default, attributes);
    else
        writeTiff(path, width, height, oiio::Sample::U8, rgba, true, attributes);
}

// [SECTION] reading

namespace {

// The OpenImageIO reader for what an image's first bytes are (`n` of them at `h`): textures
// and images come from artists' folders, so only these formats' readers ever see them,
// whatever the name says. Empty when none: TGA has no magic (accepted by name when nothing
// else matches).
std::string imageReaderForBytes(const unsigned char* h, std::size_t n, std::string& shownFormat) {
    const auto found = [&](const char* shown, const char* reader) {
        shownFormat = shown;
        return std::string(reader);
    };
    const auto is = [&](std::initializer_list<unsigned> magic) {
        if (magic.size() > n) return false;
        std::size_t i = 0;
        for (const unsigned b : magic)
            if (h[i++] != b) return false;
        return true;
    };
    if (is({0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A})) return found("PNG", "png");
    if (is({0xFF, 0xD8, 0xFF})) return found("JPEG", "jpeg");
    if (is({'I', 'I', 42, 0}) || is({'M', 'M', 0, 42})) return found("TIFF", "tiff");
    if (is({0x76, 0x2F, 0x31, 0x01})) return found("OpenEXR", "openexr");
    if (is({'B', 'M'})) return found("BMP", "bmp");
    if (is({'#', '?'})) return found("Radiance HDR", "hdr");
    return {};
}

std::string imageReaderFor(const std::filesystem::path& path, std::string& shownFormat) {
    std::ifstream in(path, std::ios::binary);
    std::array<unsigned char, 16> h{};
    in.read(reinterpret_cast<char*>(h.data()), static_cast<std::streamsize>(h.size()));
    const auto n = static_cast<std::size_t>(std::max<std::streamsize>(in.gcount(), 0));
    if (std::string reader = imageReaderForBytes(h.data(), n, shownFormat); !reader.empty()) return reader;
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (ext == ".tga") {
        shownFormat = "TGA";
        return "targa";
    }
    return {};
}

// The reader of an image held in memory, by its bytes; a TGA (no magic) by the format the
// mesh file names ("tga"). Empty: not an image Glint reads.
std::string imageReaderForMemory(std::string_view bytes, std::string_view format, std::string& shownFormat) {
    std::string reader =
        imageReaderForBytes(reinterpret_cast<const unsigned char*>(bytes.data()), std::min<std::size_t>(bytes.size(), 16), shownFormat);
    if (reader.empty() && (format == "tga" || format == "image/x-tga")) {
        shownFormat = "TGA";
        reader = "targa";
    }
    return reader;
}

// An image through OpenImageIO, opened by `open(error, noReader)`, behind the size checks
// (`fileBytes`: how many bytes it was decoded from); `fail` throws naming where it is.
template <class Open, class Fail>
StoredImage readWithOpenImageIO(const Open& open, const Fail& fail, const std::string& shownFormat, std::uintmax_t fileBytes) {
    std::string error;
    bool noReader = false;
    auto in = open(error, noReader);   // alpha left as stored
    if (!in && noReader) fail("cannot read image: no " + shownFormat + " reader: " + oneLine(error));
    if (!in) fail("cannot read image as " + shownFormat + ": " + (error.empty() ? std::string("unknown error") : oneLine(error)));
    const oiio::Header& spec = in->header();
    // The size the header announces, before anything is allocated for it.
    if (spec.width < 1 || spec.height < 1 || spec.channels < 1 || spec.depth != 1 ||
        spec.width > asset_limits::kMaxImageSide || spec.height > asset_limits::kMaxImageSide ||
        static_cast<std::uint64_t>(spec.width) * static_cast<std::uint64_t>(spec.height) *
                static_cast<std::uint64_t>(spec.channels) > asset_limits::kMaxImageSamples)
        fail("the image announces " + std::to_string(spec.width) + " x " + std::to_string(spec.height) + " pixels of " +
             std::to_string(spec.channels) + " channels" + (spec.depth != 1 ? " in a volume" : std::string()) +
             "; Glint reads images of at most " + std::to_string(asset_limits::kMaxImageSide) + " pixels a side and " +
             std::to_string(asset_limits::kMaxImageSamples) + " samples");
    const std::uint64_t samples = static_cast<std::uint64_t>(spec.width) * static_cast<std::uint64_t>(spec.height) *
                                  static_cast<std::uint64_t>(spec.channels);
    if (samples > detail::textureSampleAllowance(fileBytes))
        fail("the image announces " + std::to_string(spec.width) + " x " + std::to_string(spec.height) + " pixels of " +
             std::to_string(spec.channels) + " channels, more than a file of " + std::to_string(fileBytes) +
             " bytes can hold (at most " + std::to_string(asset_limits::kMaxImageSamplesPerFileByte) +
             " samples per byte): a damaged or hostile header");
    StoredImage img;
    img.width = spec.width;
    img.height = spec.height;
    img.channels = spec.channels;
    img.colorSpace = in->stringAttribute("oiio:ColorSpace");
    img.pixels.resize(static_cast<std::size_t>(img.width) * static_cast<std::size_t>(img.height) *
                      static_cast<std::size_t>(img.channels));
    if (!in->readAll(img.pixels.data())) {
        const std::string why = oneLine(in->error());
        fail("cannot read image: " + (why.empty() ? std::string("the pixel data is damaged") : why));
    }
    return img;
}

// OpenImageIO's readers may throw (std::length_error, std::bad_alloc) on damaged files the
// checks do not foresee: reported as this image's error, not a crash.
template <class Read, class Fail>
StoredImage guardedRead(const Read& read, const Fail& fail, const std::string& shownFormat) {
    try {
        return read();
    } catch (const InputError&) {
        throw;
    } catch (const std::bad_alloc&) {
        fail("cannot read image as " + shownFormat + ": it needs more memory than there is (a damaged file?)");
    } catch (const std::exception& e) {
        fail("cannot read image as " + shownFormat + ": " + e.what());
    }
    return {};
}

}  // namespace

StoredImage readStoredImage(const std::filesystem::path& path) {
    const auto fail = [&](const std::string& why) { throw InputError(Diagnostic{path.string(), "", why}); };
    const std::uintmax_t fileBytes = checkedAssetFileSize(path);   // a regular file (no device, FIFO), within the size limit
    std::string shownFormat;
    const std::string reader = imageReaderFor(path, shownFormat);
    if (reader.empty()) fail("cannot read image: not a PNG, JPEG, TIFF, OpenEXR, BMP, HDR or TGA file");
    if (const std::string why = detail::textureHeaderProblem(path, reader, fileBytes); !why.empty()) fail("cannot read image: " + why);
    const auto open = [&](std::string& error, bool& noReader) {
        return oiio::module().open(path.string(), reader, true, error, noReader);
    };
    return guardedRead([&] { return readWithOpenImageIO(open, fail, shownFormat, fileBytes); }, fail, shownFormat);
}

std::string imageBytesProblem(std::string_view bytes, std::string_view format) {
    if (bytes.empty()) return "the image is empty";
    if (bytes.size() > asset_limits::kMaxFileBytes)
        return "the image has " + std::to_string(bytes.size()) + " bytes; Glint reads images of at most " +
               std::to_string(asset_limits::kMaxFileBytes) + " bytes";
    std::string shownFormat;
    const std::string reader = imageReaderForMemory(bytes, format, shownFormat);
    if (reader.empty())
        return "not a PNG, JPEG, TIFF, OpenEXR, BMP, HDR or TGA image" +
               (format.empty() ? std::string() : " (the file says " + std::string(format) + ")");
    return detail::textureHeaderProblem(bytes, reader);
}

StoredImage readStoredImage(std::string_view bytes, std::string_view format, const std::string& file, const std::string& where) {
    const auto fail = [&](const std::string& why) { throw InputError(Diagnostic{file, where, why}); };
    if (const std::string why = imageBytesProblem(bytes, format); !why.empty()) fail("cannot read image: " + why);
    std::string shownFormat;
    const std::string reader = imageReaderForMemory(bytes, format, shownFormat);
    const std::string name = file + (where.empty() ? std::string() : ": " + where);
    const auto open = [&](std::string& error, bool& noReader) {
        return oiio::module().openMemory(bytes.data(), bytes.size(), reader, name, true, error, noReader);
    };
    return guardedRead([&] { return readWithOpenImageIO(open, fail, shownFormat, bytes.size()); }, fail, shownFormat);
}

}  // namespace glint
