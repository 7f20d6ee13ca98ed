#include "io/exr_codec.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdint>
#include <fstream>
#include <new>
#include <stdexcept>
#include <string>
#include <system_error>
#include <thread>

#include <ImathBox.h>
#include <ImathVec.h>
#include <half.h>
#include <ImfChannelList.h>
#include <ImfCompression.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfIO.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <ImfStandardAttributes.h>
#include <ImfStringAttribute.h>
#include <ImfThreading.h>
#include <ImfTileDescription.h>

#include "glint/io/asset_access.hpp"

namespace glint::exr {

namespace {

// [SECTION] writing

// The file's bytes in memory. OpenEXR writes the header, a placeholder offset table and
// the pixel blocks in order, then seeks back to fill in the offset table (when the
// OutputFile is destroyed), so a write may land inside what is already there.
class StringOStream final : public Imf::OStream {
public:
    StringOStream() : Imf::OStream("EXR image in memory") {}

    void write(const char c[], int n) override {
        if (n < 0) throw std::runtime_error("a write of a negative number of bytes");
        const std::size_t count = static_cast<std::size_t>(n);
        if (position_ > bytes_.size()) bytes_.resize(position_, '\0');   // a seek past the end
        // Overwrites what is under the write and appends the rest.
        bytes_.replace(position_, std::min(count, bytes_.size() - position_), c, count);
        position_ += count;
    }
    std::uint64_t tellp() override { return position_; }
    void seekp(std::uint64_t pos) override { position_ = pos; }

    std::string take() && { return std::move(bytes_); }

private:
    std::string bytes_;
    std::uint64_t position_ = 0;
};

Imf::Header headerFor(int width, int height, bool halfSamples, const Attributes& attributes) {
    // Header(width, height) is what OpenImageIO wrote: display window = data window =
    // (0, 0) - (width - 1, height - 1), pixel aspect 1, screen window (0, 0) and 1,
    // increasing y.
    Imf::Header header(width, height);
    header.compression() = Imf::ZIP_COMPRESSION;
    const Imf::PixelType type = halfSamples ? Imf::HALF : Imf::FLOAT;
    for (const char* name : {"R", "G", "B", "A"}) header.channels().insert(name, Imf::Channel(type));
    for (const auto& [name, value] : attributes) header.insert(name, Imf::StringAttribute(value));
    // OpenImageIO turns these two texture formats into the standard envmap attribute as
    // well (ImfStandardAttributes.h, ImfEnvmap.h); the textureformat string stays.
    if (const auto* format = header.findTypedAttribute<Imf::StringAttribute>("textureformat")) {
        if (format->value() == "CubeFace Environment") Imf::addEnvmap(header, Imf::ENVMAP_CUBE);
        if (format->value() == "LatLong Environment") Imf::addEnvmap(header, Imf::ENVMAP_LATLONG);
    }
    return header;
}

// [SECTION] reading

// Error texts may span lines; one line for a diagnostic.
std::string oneLine(std::string text) {
    while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
    for (std::size_t at = text.find('\n'); at != std::string::npos; at = text.find('\n', at)) text.replace(at, 1, "; ");
    return text;
}

constexpr std::size_t kBandSamples = std::size_t{1} << 22;   // 16 MiB of floats a band

// Scanlines in one stored block (openexr.com "OpenEXR File Layout", lines per chunk for
// each compression; a tile's height for tiled files): a band of whole blocks decodes
// each block once.
std::int64_t linesPerBlock(const Imf::Header& header) {
    if (header.hasTileDescription()) return std::max<std::int64_t>(1, header.tileDescription().ySize);
    switch (header.compression()) {
        case Imf::ZIP_COMPRESSION:
        case Imf::PXR24_COMPRESSION: return 16;
        case Imf::PIZ_COMPRESSION:
        case Imf::B44_COMPRESSION:
        case Imf::B44A_COMPRESSION:
        case Imf::DWAA_COMPRESSION: return 32;
        case Imf::DWAB_COMPRESSION: return 256;
        default: return 1;
    }
}

std::int64_t floorDiv(std::int64_t a, std::int64_t b) {
    const std::int64_t q = a / b;
    return (a % b != 0 && a < 0) ? q - 1 : q;
}

struct Channel {
    std::string name;
    int xSampling = 1;
    int ySampling = 1;
};

// The headers' declared sizes against the file, before OpenEXR allocates by them (it
// sizes an attribute by its declared size and its offset table by the data window, and
// image.cpp's OpenImageIO check met a 93-byte file that made it allocate 330 MB).
// Layout (openexr.com "OpenEXR File Layout"): after magic and version, per part a
// list of attributes - name and type name (NUL-terminated, at most 255 bytes each), an
// int32 little-endian size, the value - ended by an empty name; a multi-part file ends
// its list of headers with an empty one. `in` is just past the version. Empty: fine.
std::string headerProblem(std::ifstream& in, std::uintmax_t fileBytes, bool multipart) {
    const auto text = [&](std::string& out) {   // false: no NUL within 256 bytes
        out.clear();
        for (int c = in.get(); c != std::char_traits<char>::eof(); c = in.get()) {
            if (c == 0) return true;
            if (out.size() == 255) return false;
            out.push_back(static_cast<char>(c));
        }
        return false;
    };
    const auto int32 = [&](std::int64_t& out) {
        std::array<unsigned char, 4> b{};
        if (!in.read(reinterpret_cast<char*>(b.data()), 4)) return false;
        const std::uint32_t u = std::uint32_t{b[0]} | (std::uint32_t{b[1]} << 8) | (std::uint32_t{b[2]} << 16) |
                                (std::uint32_t{b[3]} << 24);
        out = static_cast<std::int32_t>(u);
        return true;
    };
    std::string name, type;
    for (int part = 0; part <= 10000; ++part) {
        int attributes = 0;
        std::int64_t width = 0, height = 0, tileWidth = 0, tileHeight = 0;
        for (;; ++attributes) {
            if (!text(name)) return "damaged: the header is truncated or has a name over 255 bytes";
            if (name.empty()) break;
            if (!text(type) || type.empty()) return "damaged: the attribute '" + name + "' has no type name";
            std::int64_t size = 0;
            if (!int32(size)) return "damaged: the header is truncated";
            const auto at = static_cast<std::uintmax_t>(std::max<std::streamoff>(in.tellg(), 0));
            if (size < 0 || static_cast<std::uintmax_t>(size) > fileBytes - std::min(at, fileBytes))
                return "damaged: the attribute '" + name + "' declares " + std::to_string(size) +
                       " bytes, more than the file holds";
            if (name == "dataWindow" && type == "box2i" && size == 16) {
                std::array<std::int64_t, 4> box{};   // xMin, yMin, xMax, yMax
                for (std::int64_t& v : box)
                    if (!int32(v)) return "damaged: the header is truncated";
                width = box[2] - box[0] + 1;
                height = box[3] - box[1] + 1;
                if (width > asset_limits::kMaxImageSide || height > asset_limits::kMaxImageSide)
                    return "unreadable: " + std::to_string(width) + "x" + std::to_string(height) +
                           " pixels; Glint reads at most " + std::to_string(asset_limits::kMaxImageSide) + " a side";
            } else if (name == "tiles" && type == "tiledesc" && size == 9) {
                // xSize, ySize (uint32), level mode: one offset per tile, 8 bytes each.
                if (!int32(tileWidth) || !int32(tileHeight)) return "damaged: the header is truncated";
                tileWidth &= 0xffffffff;
                tileHeight &= 0xffffffff;
                in.seekg(1, std::ios::cur);
            } else {
                in.seekg(size, std::ios::cur);
            }
        }
        // At most 2^20 tiles at the top level (16 x 16 tiles of a 16384 square): an
        // offset table of 8 MiB (mipmap levels add a third, ripmap levels three times).
        if (width > 0 && height > 0 && tileWidth > 0 && tileHeight > 0 &&
            ((width + tileWidth - 1) / tileWidth) * ((height + tileHeight - 1) / tileHeight) > (std::int64_t{1} << 20))
            return "unreadable: tiles of " + std::to_string(tileWidth) + "x" + std::to_string(tileHeight) + " for " +
                   std::to_string(width) + "x" + std::to_string(height) + " pixels are too many";
        if (!multipart || attributes == 0) return {};
    }
    return "damaged: more than 10000 parts";
}

std::string decodeChecked(const std::filesystem::path& path, Info& info) {
    std::error_code ec;
    const auto status = std::filesystem::status(path, ec);
    if (ec || !std::filesystem::exists(status)) return "unreadable: no such file";
    if (!std::filesystem::is_regular_file(status)) return "unreadable: not a regular file";
    const std::uintmax_t fileBytes = std::filesystem::file_size(path, ec);
    if (ec) return "unreadable: " + ec.message();
    {
        // The magic number first: anything else is not an OpenEXR file at all, rather
        // than a damaged one (magic 76 2f 31 01, then the version field, whose bit 11
        // marks deep data and bit 12 several parts).
        errno = 0;
        std::ifstream in(path, std::ios::binary);
        if (!in)
            return "unreadable: cannot open it" + (errno != 0 ? ": " + std::generic_category().message(errno) : "");
        std::array<unsigned char, 8> start{};
        in.read(reinterpret_cast<char*>(start.data()), static_cast<std::streamsize>(start.size()));
        if (in.gcount() < 4 || start[0] != 0x76 || start[1] != 0x2f || start[2] != 0x31 || start[3] != 0x01)
            return "unreadable: not an OpenEXR file";
        if (in.gcount() < 8) return "damaged: the header is truncated";
        if ((start[5] & 0x08) != 0) return "unreadable: deep data, not an image";
        if (const std::string why = headerProblem(in, fileBytes, (start[5] & 0x10) != 0); !why.empty()) return why;
    }

    // A header that does not parse throws here: a damaged file, since the magic is right.
    Imf::InputFile file(path.c_str());
    const Imf::Header& header = file.header();
    const Imath::Box2i& window = header.dataWindow();
    const std::int64_t width = std::int64_t{window.max.x} - window.min.x + 1;
    const std::int64_t height = std::int64_t{window.max.y} - window.min.y + 1;
    if (width < 1 || height < 1) return "damaged: an empty data window";
    if (width > asset_limits::kMaxImageSide || height > asset_limits::kMaxImageSide)   // checked above too
        return "unreadable: " + std::to_string(width) + "x" + std::to_string(height) + " pixels";
    info.width = static_cast<int>(width);
    info.height = static_cast<int>(height);
    for (auto it = header.begin(); it != header.end(); ++it)
        if (const auto* text = dynamic_cast<const Imf::StringAttribute*>(&it.attribute()))
            info.attributes.emplace_back(it.name(), text->value());

    std::vector<Channel> channels;
    for (auto it = header.channels().begin(); it != header.channels().end(); ++it)
        channels.push_back({it.name(), it.channel().xSampling, it.channel().ySampling});
    if (channels.empty()) return {};

    // Every channel decoded as float into one band of interleaved samples, a whole row
    // of the data window for each line (subsampled channels use the start of it).
    const std::size_t pixelBytes = channels.size() * sizeof(float);
    const std::size_t rowSamples = static_cast<std::size_t>(width) * channels.size();
    const std::int64_t block = linesPerBlock(header);
    const std::int64_t budgetRows = static_cast<std::int64_t>(std::max<std::size_t>(1, kBandSamples / rowSamples));
    const std::int64_t rows = std::min(height, std::max(block, budgetRows / block * block));
    std::vector<float> band(rowSamples * static_cast<std::size_t>(rows));

    for (std::int64_t y0 = window.min.y; y0 <= window.max.y; y0 += rows) {
        const std::int64_t y1 = std::min(y0 + rows - 1, std::int64_t{window.max.y});
        Imf::FrameBuffer frame;
        for (std::size_t c = 0; c < channels.size(); ++c) {
            const Channel& ch = channels[c];
            // OpenEXR addresses a sample at base + (x / xSampling) * xStride +
            // (y / ySampling) * yStride in the file's own coordinates (ImfFrameBuffer.h),
            // so the slice's base lies before the band's memory. Slice::Make computes it
            // from the sample at an origin, inside OpenEXR (the API's only way to say
            // where a band starts); this code forms no pointer outside the band. The
            // origin is the data window's left edge and the band's first row rounded
            // down to a sampled row (OpenEXR's header check makes the window's corner a
            // multiple of every channel's sampling, so the divisions are exact): the
            // band's last sampled row y1 lands floor(y1 / s) - floor(y0 / s) <= y1 - y0
            // rows below the origin row, inside the band.
            const std::int64_t yOrigin = floorDiv(y0, ch.ySampling) * ch.ySampling;
            frame.insert(ch.name, Imf::Slice::Make(Imf::FLOAT, band.data() + c,
                                                   Imath::V2i(window.min.x, static_cast<int>(yOrigin)), width,
                                                   rows, pixelBytes, rowSamples * sizeof(float), ch.xSampling,
                                                   ch.ySampling));
        }
        file.setFrameBuffer(frame);
        file.readPixels(static_cast<int>(y0), static_cast<int>(y1));
    }
    return {};
}

// OpenImageIO, which wrote and read these files before, runs OpenEXR's thread pool with
// a thread per core (its exr_threads default): blocks are compressed and decompressed in
// parallel. The same here, set once, unless the application has set a count itself.
void startThreadPool() {
    static const bool started = [] {
        if (Imf::globalThreadCount() == 0)
            Imf::setGlobalThreadCount(static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
        return true;
    }();
    (void)started;
}

}  // namespace

std::string encode(int width, int height, const float* rgba, bool halfSamples, const Attributes& attributes) {
    startThreadPool();
    if (width < 1 || height < 1 || rgba == nullptr)
        throw std::runtime_error("cannot encode an OpenEXR image of " + std::to_string(width) + "x" +
                                 std::to_string(height) + " pixels" + (rgba == nullptr ? " without pixels" : ""));
    try {
        const Imf::Header header = headerFor(width, height, halfSamples, attributes);
        StringOStream stream;
        {
            // The blocks are compressed on OpenEXR's thread pool (startThreadPool).
            Imf::OutputFile out(stream, header);
            const std::array<const char*, 4> names{"R", "G", "B", "A"};
            const std::size_t rowSamples = static_cast<std::size_t>(width) * 4;
            if (!halfSamples) {
                // The frame buffer is the caller's pixels themselves: slices whose origin
                // (0, 0) is the first sample, so no base lies outside the buffer.
                Imf::FrameBuffer frame;
                for (std::size_t c = 0; c < names.size(); ++c)
                    frame.insert(names[c], Imf::Slice::Make(Imf::FLOAT, rgba + c, Imath::V2i(0, 0), width, height,
                                                            4 * sizeof(float), rowSamples * sizeof(float)));
                out.setFrameBuffer(frame);
                out.writePixels(height);
            } else {
                // OpenEXR converts between pixel types when reading only: a FLOAT slice
                // for a HALF channel is refused ("not compatible with the frame buffer's
                // pixel type"). So the samples become half here, a band of rows at a time
                // (whole ZIP blocks of 16 rows), with Imath's half(float): round to
                // nearest even, as OpenImageIO's conversion (tests/unit/test_exr_codec.cpp
                // compares the two files' pixels). Each band's slices have the band's
                // first row as their origin; Slice::Make computes the base below it.
                constexpr int kBandRows = 64;
                std::vector<half> band(rowSamples * static_cast<std::size_t>(std::min(height, kBandRows)));
                for (int y0 = 0; y0 < height; y0 += kBandRows) {
                    const int rows = std::min(kBandRows, height - y0);
                    const float* from = rgba + static_cast<std::size_t>(y0) * rowSamples;
                    std::transform(from, from + static_cast<std::size_t>(rows) * rowSamples, band.begin(),
                                   [](float v) { return half(v); });
                    Imf::FrameBuffer frame;
                    for (std::size_t c = 0; c < names.size(); ++c)
                        frame.insert(names[c], Imf::Slice::Make(Imf::HALF, band.data() + c, Imath::V2i(0, y0), width,
                                                                rows, 4 * sizeof(half), rowSamples * sizeof(half)));
                    out.setFrameBuffer(frame);
                    out.writePixels(rows);
                }
            }
        }   // the OutputFile's destructor writes the offset table
        return std::move(stream).take();
    } catch (const std::bad_alloc&) {
        throw;
    } catch (const std::exception& e) {   // Iex::BaseExc is a std::exception
        throw std::runtime_error("cannot encode an OpenEXR image: " + oneLine(e.what()));
    }
}

std::string decodeFile(const std::filesystem::path& path, Info& info) {
    startThreadPool();
    info = Info{};
    // Whatever a damaged file makes OpenEXR throw (Iex::BaseExc, a std::exception;
    // std::bad_alloc for a size it believes) is a problem of the file, not a crash.
    try {
        return decodeChecked(path, info);
    } catch (const std::bad_alloc&) {
        return "damaged: decoding it needs more memory than there is";
    } catch (const std::exception& e) {
        return "damaged: " + oneLine(e.what());
    } catch (...) {
        return "damaged: decoding it failed";
    }
}

}  // namespace glint::exr
