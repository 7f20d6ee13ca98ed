#include "glint/io/image.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <system_error>

#include <OpenImageIO/imageio.h>

#include "glint/error.hpp"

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

// [SECTION] temporary files

std::filesystem::path temporarySibling(const std::filesystem::path& finalPath) {
    static std::atomic<unsigned> counter{0};
    const std::string name = "." + finalPath.stem().string() + ".tmp-" + std::to_string(::getpid()) + "-" +
                             std::to_string(counter.fetch_add(1)) + finalPath.extension().string();
    return finalPath.parent_path() / name;
}

void commitTemporary(const std::filesystem::path& tmp, const std::filesystem::path& finalPath) {
    std::error_code ec;
    std::filesystem::rename(tmp, finalPath, ec);
    if (ec) {
        std::filesystem::remove(tmp, ec);
        throw RuntimeFailure("cannot move " + tmp.string() + " to " + finalPath.string() + ": " + ec.message());
    }
}

// [SECTION] writing

namespace {

// Converts premultiplied linear RGBA into what the file stores.
std::vector<float> encodeForFile(int width, int height, const float* rgba, const ImageWriteOptions& o) {
    const std::size_t n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
    std::vector<float> out(rgba, rgba + n * 4);
    if (o.format == ImageFormat::Exr) return out;   // premultiplied linear, as EXR expects
    for (std::size_t i = 0; i < n; ++i) {
        float* p = &out[i * 4];
        const float a = std::clamp(p[3], 0.0f, 1.0f);
        for (int c = 0; c < 3; ++c) {
            double v = a > 0.0f ? static_cast<double>(p[c]) / static_cast<double>(a) : 0.0;   // un-premultiply
            v = std::clamp(v, 0.0, 1.0);
            if (o.encoding == ColorEncoding::Srgb) v = srgbEncode(v);
            p[c] = static_cast<float>(v);
        }
        p[3] = a;
    }
    return out;
}

OIIO::TypeDesc sampleType(SampleDepth d) {
    switch (d) {
        case SampleDepth::U8: return OIIO::TypeDesc::UINT8;
        case SampleDepth::U16: return OIIO::TypeDesc::UINT16;
        case SampleDepth::Half: return OIIO::TypeDesc::HALF;
        case SampleDepth::Float: return OIIO::TypeDesc::FLOAT;
    }
    return OIIO::TypeDesc::UINT8;
}

}  // namespace

void writeImage(const std::filesystem::path& path, int width, int height, const float* rgba,
                const ImageWriteOptions& o) {
    if (const std::string p = o.problem(); !p.empty()) throw RuntimeFailure(path.string() + ": " + p);
    const std::vector<float> data = encodeForFile(width, height, rgba, o);

    OIIO::ImageSpec spec(width, height, 4, sampleType(o.depth));
    spec.channelnames = {"R", "G", "B", "A"};
    spec.alpha_channel = 3;
    spec.attribute("oiio:ColorSpace", o.encoding == ColorEncoding::Srgb ? "sRGB" : "Linear");
    spec.attribute("Software", "Glint");
    // No timestamp (OpenImageIO stamps EXR and TIFF otherwise): the same bake gives the
    // same bytes, so farm chunks can be compared with whole runs.
    spec.attribute("DateTime", "");
    if (o.format != ImageFormat::Exr) spec.attribute("oiio:UnassociatedAlpha", 1);   // already un-premultiplied
    if (o.format == ImageFormat::Exr) spec.attribute("compression", "zip");
    if (o.format == ImageFormat::Tiff) spec.attribute("compression", "zip");
    if (o.format == ImageFormat::Png) spec.attribute("png:compressionLevel", 6);
    for (const auto& [k, v] : o.attributes) spec.attribute(k, v);

    const std::filesystem::path tmp = temporarySibling(path);
    const auto fail = [&](const std::string& why) {
        std::error_code ec;
        std::filesystem::remove(tmp, ec);
        throw RuntimeFailure("cannot write " + path.string() + ": " + why);
    };
    auto out = OIIO::ImageOutput::create(std::string(formatName(o.format)));
    if (!out) fail("no " + std::string(formatName(o.format)) + " writer: " + OIIO::geterror());
    if (!out->open(tmp.string(), spec)) fail(out->geterror());
    if (!out->write_image(OIIO::TypeDesc::FLOAT, data.data())) {
        const std::string why = out->geterror();
        out->close();
        fail(why);
    }
    if (!out->close()) fail(out->geterror());
    out.reset();
    commitTemporary(tmp, path);
}

// [SECTION] reading

StoredImage readStoredImage(const std::filesystem::path& path) {
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);   // leave alpha as stored
    auto in = OIIO::ImageInput::open(path.string(), &config);
    if (!in) throw InputError(Diagnostic{path.string(), "", "cannot read image: " + OIIO::geterror()});
    const OIIO::ImageSpec& spec = in->spec();
    StoredImage img;
    img.width = spec.width;
    img.height = spec.height;
    img.channels = spec.nchannels;
    img.colorSpace = spec.get_string_attribute("oiio:ColorSpace");
    img.pixels.resize(static_cast<std::size_t>(img.width) * static_cast<std::size_t>(img.height) *
                      static_cast<std::size_t>(img.channels));
    if (!in->read_image(0, 0, 0, img.channels, OIIO::TypeDesc::FLOAT, img.pixels.data()))
        throw InputError(Diagnostic{path.string(), "", "cannot read image: " + in->geterror()});
    in->close();
    return img;
}

}  // namespace glint
