// glint::exr (core/src/io/exr_codec.hpp): files written through the OpenEXR library read
// back by OpenImageIO sample for sample; against the same image written by OpenImageIO
// 2.4 (the writer it replaces): the same header attributes with the same types and
// values, the same pixels (half samples rounded the same way); and decodeFile on good,
// truncated, corrupted, hostile, oddly laid out and non-EXR files. Damaged files are
// made here by walking the file's layout (docs.openexr.com, "OpenEXR File Layout"):
// the header, the offset table, then blocks of scanlines (y, byte count, data).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include <Imath/half.h>
#include <ImfChannelList.h>
#include <ImfEnvmapAttribute.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <ImfStringAttribute.h>
#include <ImfTiledOutputFile.h>
#include <OpenImageIO/imageio.h>

#include "io/exr_codec.hpp"
#include "test_support.hpp"

namespace glint {
namespace {

namespace fs = std::filesystem;

// [SECTION] images and files

// Samples that matter to the half conversion first: zero and minus zero, one, negative,
// over one, beyond half's range (infinity), half's largest, a half subnormal and one
// below half's smallest, the two ties next to 1 (1 + 2^-11 rounds down to even 1, 1 + 3 *
// 2^-11 up to even 1 + 2^-9), and values with no exact half; then noise over many
// magnitudes and both signs.
std::vector<float> testImage(int width, int height) {
    const std::array<float, 20> special{0.0f,      -0.0f,      1.0f,       -0.5f,      3.75f,
                                        70000.0f,  65504.0f,   1.0e-6f,    2.0e-8f,    1.0f + 0x1p-11f,
                                        1.0f + 3 * 0x1p-11f,   0.1f,       1.0f / 3.0f, -2.5e-5f,   1234.567f,
                                        0.999f,    -65519.0f,  65520.0f,   6.1e-5f,    0.5f};
    std::vector<float> px(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4);
    std::uint32_t noise = 2463534242u;
    for (std::size_t i = 0; i < px.size(); ++i) {
        if (i < special.size()) {
            px[i] = special[i];
            continue;
        }
        noise ^= noise << 13;
        noise ^= noise >> 17;
        noise ^= noise << 5;
        const float unit = static_cast<float>(noise & 0xFFFFFFu) / static_cast<float>(0x1000000);   // [0, 1)
        const int exponent = static_cast<int>((noise >> 24) % 40) - 28;                              // 2^-28 .. 2^11
        px[i] = (unit - 0.5f) * std::ldexp(1.0f, exponent);
    }
    return px;
}

// Smooth colour that ZIP shrinks well, so that each block is stored compressed.
std::vector<float> smoothImage(int width, int height) {
    std::vector<float> px(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const std::size_t i =
                static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x);
            float* p = &px[i * 4];
            p[0] = static_cast<float>(x) / static_cast<float>(width);
            p[1] = static_cast<float>(y) / static_cast<float>(height);
            p[2] = 0.25f;
            p[3] = 1.0f;
        }
    return px;
}

std::uint32_t little32(const std::string& b, std::size_t at) {
    std::uint32_t v = 0;
    for (std::size_t i = 4; i-- > 0;) v = (v << 8) | static_cast<unsigned char>(b[at + i]);
    return v;
}

std::uint64_t little64(const std::string& b, std::size_t at) {
    return std::uint64_t{little32(b, at)} | (std::uint64_t{little32(b, at + 4)} << 32);
}

// Where each attribute's declared size field is, by name, and where the header ends
// (a single-part file: magic and version, then name, type name, size, value, until an
// empty name).
struct Layout {
    std::map<std::string, std::size_t> sizeAt;
    std::size_t headerEnd = 0;
};

Layout layoutOf(const std::string& file) {
    Layout l;
    std::size_t at = 8;
    while (at < file.size() && file[at] != '\0') {
        const std::string name(file.c_str() + at);
        at += name.size() + 1;
        at += std::strlen(file.c_str() + at) + 1;   // type name
        l.sizeAt[name] = at;
        at += 4 + little32(file, at);
    }
    l.headerEnd = at + 1;
    return l;
}

struct Block {
    std::size_t at = 0;   // its y field
    std::int32_t y = 0;
    std::uint32_t bytes = 0;
};

// The scanline blocks of a file of `height` rows, `linesPerBlock` rows each, through the
// offset table that follows the header.
std::vector<Block> blocksOf(const std::string& file, int height, int linesPerBlock) {
    std::vector<Block> blocks;
    const std::size_t table = layoutOf(file).headerEnd;
    const int count = (height + linesPerBlock - 1) / linesPerBlock;
    for (int i = 0; i < count; ++i) {
        const std::size_t at = little64(file, table + 8 * static_cast<std::size_t>(i));
        blocks.push_back({at, static_cast<std::int32_t>(little32(file, at)), little32(file, at + 4)});
    }
    return blocks;
}

exr::Attributes glintAttributes(const std::string& textureFormat) {
    exr::Attributes a{{"Software", "Glint"}, {"capDate", ""}, {"glint:frame", "1"}, {"glint:layout", "exr-cube"},
                      {"glint:preset", "angel ring"}};
    if (!textureFormat.empty()) a.emplace_back("textureformat", textureFormat);
    return a;
}

// The same image as OpenImageIO 2.4 wrote it for Glint (writeImage in core/src/io/image.cpp:
// an empty DateTime is what becomes capDate ""; oiio:ColorSpace is not stored in EXR).
void writeWithOpenImageIO(const fs::path& path, int width, int height, const float* rgba, bool halfSamples,
                          const std::string& textureFormat) {
    auto out = OIIO::ImageOutput::create("openexr");
    ASSERT_TRUE(out);
    OIIO::ImageSpec spec(width, height, 4, halfSamples ? OIIO::TypeDesc::HALF : OIIO::TypeDesc::FLOAT);
    spec.channelnames = {"R", "G", "B", "A"};
    spec.alpha_channel = 3;
    spec.attribute("oiio:ColorSpace", "Linear");
    spec.attribute("Software", "Glint");
    spec.attribute("DateTime", "");
    spec.attribute("compression", "zip");
    spec.attribute("glint:frame", "1");
    spec.attribute("glint:layout", "exr-cube");
    spec.attribute("glint:preset", "angel ring");
    if (!textureFormat.empty()) spec.attribute("textureformat", textureFormat);
    ASSERT_TRUE(out->open(path.string(), spec)) << out->geterror();
    ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, rgba)) << out->geterror();
    ASSERT_TRUE(out->close()) << out->geterror();
}

struct Decoded {
    int width = 0;
    int height = 0;
    std::vector<std::string> channels;
    std::vector<std::uint32_t> bits;   // each sample as float, its bits (minus zero and NaN compare exactly)
};

Decoded readWithOpenImageIO(const fs::path& path) {
    Decoded d;
    auto in = OIIO::ImageInput::open(path.string());
    EXPECT_TRUE(in) << OIIO::geterror();
    if (!in) return d;
    const OIIO::ImageSpec& spec = in->spec();
    d.width = spec.width;
    d.height = spec.height;
    d.channels = spec.channelnames;
    std::vector<float> px(static_cast<std::size_t>(spec.width) * static_cast<std::size_t>(spec.height) *
                          static_cast<std::size_t>(spec.nchannels));
    EXPECT_TRUE(in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, px.data())) << in->geterror();
    in->close();
    d.bits.resize(px.size());
    std::memcpy(d.bits.data(), px.data(), px.size() * sizeof(float));
    return d;
}

std::vector<std::uint32_t> bitsOf(const std::vector<float>& v, bool throughHalf) {
    std::vector<std::uint32_t> out(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) {
        const float f = throughHalf ? static_cast<float>(Imath::half(v[i])) : v[i];
        std::memcpy(&out[i], &f, sizeof f);
    }
    return out;
}

// Every attribute of the file's header: name -> type name, and its value where this
// test compares values (strings, the envmap, the channel types, windows, compression).
std::map<std::string, std::string> headerOf(const fs::path& path) {
    std::map<std::string, std::string> out;
    Imf::InputFile file(path.c_str());
    const Imf::Header& h = file.header();
    for (auto it = h.begin(); it != h.end(); ++it) {
        std::string value = it.attribute().typeName();
        if (const auto* s = dynamic_cast<const Imf::StringAttribute*>(&it.attribute()))
            value += " '" + s->value() + "'";
        if (const auto* e = dynamic_cast<const Imf::EnvmapAttribute*>(&it.attribute()))
            value += " " + std::to_string(static_cast<int>(e->value()));
        out[it.name()] = value;
    }
    for (auto c = h.channels().begin(); c != h.channels().end(); ++c)
        out[std::string("channel ") + c.name()] = std::to_string(static_cast<int>(c.channel().type)) + " " +
                                                   std::to_string(c.channel().xSampling) + " " +
                                                   std::to_string(c.channel().ySampling);
    const auto box = [](const Imath::Box2i& b) {
        return std::to_string(b.min.x) + " " + std::to_string(b.min.y) + " " + std::to_string(b.max.x) + " " +
               std::to_string(b.max.y);
    };
    out["(dataWindow)"] = box(h.dataWindow());
    out["(displayWindow)"] = box(h.displayWindow());
    out["(compression)"] = std::to_string(static_cast<int>(h.compression()));
    out["(lineOrder)"] = std::to_string(static_cast<int>(h.lineOrder()));
    out["(version)"] = std::to_string(file.version());
    return out;
}

// [SECTION] writing

TEST(ExrCodec, FloatFilesHoldEverySampleExactly) {
    const auto dir = test::scratchDir("exr_codec_float");
    for (const auto& [width, height] : {std::pair{7, 5}, std::pair{1, 1}, std::pair{33, 40}}) {
        SCOPED_TRACE(std::to_string(width) + "x" + std::to_string(height));
        const std::vector<float> px = testImage(width, height);
        const auto file = dir / ("float_" + std::to_string(width) + ".exr");
        test::writeFileBytes(file, exr::encode(width, height, px.data(), false, glintAttributes("")));
        const Decoded d = readWithOpenImageIO(file);
        EXPECT_EQ(d.width, width);
        EXPECT_EQ(d.height, height);
        EXPECT_EQ(d.channels, (std::vector<std::string>{"R", "G", "B", "A"}));
        EXPECT_TRUE(d.bits == bitsOf(px, false));
    }
}

// Half samples: OpenEXR's conversion of the float frame buffer is Imath's half(float),
// round to nearest even; OpenImageIO's file of the same floats holds the same halves.
TEST(ExrCodec, HalfFilesHoldOpenImageIOsHalves) {
    const auto dir = test::scratchDir("exr_codec_half");
    for (const auto& [width, height] : {std::pair{7, 5}, std::pair{33, 40}}) {
        SCOPED_TRACE(std::to_string(width) + "x" + std::to_string(height));
        const std::vector<float> px = testImage(width, height);
        const auto ours = dir / ("ours_" + std::to_string(width) + ".exr");
        const auto theirs = dir / ("oiio_" + std::to_string(width) + ".exr");
        test::writeFileBytes(ours, exr::encode(width, height, px.data(), true, glintAttributes("CubeFace Environment")));
        writeWithOpenImageIO(theirs, width, height, px.data(), true, "CubeFace Environment");
        const Decoded a = readWithOpenImageIO(ours);
        const Decoded b = readWithOpenImageIO(theirs);
        EXPECT_EQ(a.channels, (std::vector<std::string>{"R", "G", "B", "A"}));
        EXPECT_TRUE(a.bits == b.bits);
        EXPECT_TRUE(a.bits == bitsOf(px, true));
        EXPECT_TRUE(test::readFileBytes(ours) == test::readFileBytes(theirs));   // the same library under both
        // The ties and range ends came out as round-to-nearest-even gives them.
        ASSERT_GE(a.bits.size(), 20u);
        const auto at = [&](std::size_t i) {
            float f = 0;
            std::memcpy(&f, &a.bits[i], sizeof f);
            return f;
        };
        EXPECT_EQ(at(9), 1.0f);
        EXPECT_EQ(at(10), 1.0f + 0x1p-9f);
        EXPECT_EQ(at(6), 65504.0f);
        EXPECT_TRUE(std::isinf(at(5)));
        EXPECT_EQ(at(16), -65504.0f);
        EXPECT_TRUE(std::isinf(at(17)));
        EXPECT_TRUE(std::signbit(at(1)));
    }
}

// The header OpenImageIO wrote, attribute for attribute (names, types, values), for each
// texture format Glint writes and for none, in half and float; and the same file format
// version (2, no flags).
TEST(ExrCodec, HeadersEqualOpenImageIOs) {
    const auto dir = test::scratchDir("exr_codec_header");
    const std::vector<float> px = testImage(16, 96);
    for (const std::string format : {"CubeFace Environment", "LatLong Environment", "", "Plain Texture"})
        for (const bool halfSamples : {true, false}) {
            SCOPED_TRACE("'" + format + "' " + (halfSamples ? "half" : "float"));
            const auto ours = dir / "ours.exr";
            const auto theirs = dir / "oiio.exr";
            const std::string bytes = exr::encode(16, 96, px.data(), halfSamples, glintAttributes(format));
            test::writeFileBytes(ours, bytes);
            writeWithOpenImageIO(theirs, 16, 96, px.data(), halfSamples, format);
            const auto a = headerOf(ours);
            const auto b = headerOf(theirs);
            EXPECT_EQ(a, b);
            EXPECT_EQ(bytes.substr(0, 8), test::readFileBytes(theirs).substr(0, 8));
            EXPECT_EQ(bytes.substr(4, 4), std::string("\2\0\0\0", 4));
            const std::string envmap = a.count("envmap") != 0 ? a.at("envmap") : "";
            EXPECT_EQ(envmap, format == "CubeFace Environment" ? "envmap 1"
                              : format == "LatLong Environment" ? "envmap 0"
                                                                : "");
            // No part type (exrheader shows type "scanlineimage" for every single-part
            // file, read or not: OpenEXR's reader adds it in memory).
            EXPECT_EQ(a.count("type"), 0u);
            EXPECT_TRUE(bytes == test::readFileBytes(theirs));
            EXPECT_EQ(a.at("capDate"), "string ''");
            EXPECT_EQ(a.at("(compression)"), std::to_string(static_cast<int>(Imf::ZIP_COMPRESSION)));
            EXPECT_EQ(a.count("oiio:ColorSpace"), 0u);
            EXPECT_EQ(readWithOpenImageIO(ours).bits, readWithOpenImageIO(theirs).bits);
        }
}

TEST(ExrCodec, RefusesWhatNoFileHolds) {
    const std::vector<float> px = testImage(2, 2);
    EXPECT_THROW(exr::encode(0, 2, px.data(), true, {}), std::runtime_error);
    EXPECT_THROW(exr::encode(2, -1, px.data(), true, {}), std::runtime_error);
    EXPECT_THROW(exr::encode(2, 2, nullptr, true, {}), std::runtime_error);
    // A name the header holds with another type, and an empty name: OpenEXR's refusal.
    try {
        exr::encode(2, 2, px.data(), true, {{"compression", "zip"}});
        ADD_FAILURE() << "a string compression attribute was written";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("compression"), std::string::npos) << e.what();
    }
    EXPECT_THROW(exr::encode(2, 2, px.data(), true, {{"", "x"}}), std::runtime_error);
    // A part type from the caller: OpenEXR's OutputFile writes the part type it makes.
    const auto dir = test::scratchDir("exr_codec_refuses");
    test::writeFileBytes(dir / "type.exr", exr::encode(2, 2, px.data(), true, {{"type", "tiledimage"}}));
    EXPECT_EQ(headerOf(dir / "type.exr").at("type"), "string 'scanlineimage'");
}

// [SECTION] decodeFile

TEST(ExrCodec, DecodeFileReadsAGoodFileWhole) {
    const auto dir = test::scratchDir("exr_codec_decode");
    for (const bool halfSamples : {true, false}) {
        const std::vector<float> px = testImage(7, 5);
        const auto file = dir / (halfSamples ? "half.exr" : "float.exr");
        test::writeFileBytes(file, exr::encode(7, 5, px.data(), halfSamples, glintAttributes("CubeFace Environment")));
        exr::Info info;
        EXPECT_EQ(exr::decodeFile(file, info), "");
        EXPECT_EQ(info.width, 7);
        EXPECT_EQ(info.height, 5);
        EXPECT_EQ(info.attributes, (exr::Attributes{{"Software", "Glint"},
                                                    {"capDate", ""},
                                                    {"glint:frame", "1"},
                                                    {"glint:layout", "exr-cube"},
                                                    {"glint:preset", "angel ring"},
                                                    {"textureformat", "CubeFace Environment"}}));
        // OpenImageIO's file of the same image reads the same.
        writeWithOpenImageIO(dir / "oiio.exr", 7, 5, px.data(), halfSamples, "CubeFace Environment");
        exr::Info theirs;
        EXPECT_EQ(exr::decodeFile(dir / "oiio.exr", theirs), "");
        EXPECT_EQ(theirs.attributes, info.attributes);
    }
}

// More rows than one band holds (16 MiB of floats: 512 rows of 2048 RGBA pixels), so
// that the second band's damage is found too; and layouts Glint does not write: a data
// window away from (0, 0), subsampled and UINT channels, tiles. Under valgrind these
// show each band's samples land inside the band (OpenEXR's library, which writes them,
// is not built with AddressSanitizer; valgrind found a band origin off by two rows).
TEST(ExrCodec, DecodeFileReadsEveryBandAndLayout) {
    const auto dir = test::scratchDir("exr_codec_bands");
    const std::vector<float> px = smoothImage(2048, 600);
    const std::string bytes = exr::encode(2048, 600, px.data(), true, glintAttributes(""));
    test::writeFileBytes(dir / "big.exr", bytes);
    exr::Info info;
    EXPECT_EQ(exr::decodeFile(dir / "big.exr", info), "");
    EXPECT_EQ(info.height, 600);
    const std::vector<Block> blocks = blocksOf(bytes, 600, 16);
    ASSERT_EQ(blocks.size(), 38u);
    const Block last = blocks.back();
    EXPECT_EQ(last.y, 592);
    ASSERT_LT(last.bytes, 8u * 2048u * 4u * 2u);   // stored compressed
    std::string damaged = bytes;
    damaged[last.at + 8 + last.bytes / 2] = static_cast<char>(damaged[last.at + 8 + last.bytes / 2] ^ 0x55);
    test::writeFileBytes(dir / "big_damaged.exr", damaged);
    EXPECT_EQ(exr::decodeFile(dir / "big_damaged.exr", info).rfind("damaged: ", 0), 0u);

    // A data window from (-4, -6) inside a larger display window (its corner a multiple
    // of the sampling, as OpenEXR asks), luminance subsampled 2 x 2, UINT and FLOAT
    // channels: in PIZ blocks of 32 rows, one band; and 16384 pixels wide, uncompressed,
    // in bands of 85 rows (4 Mi samples / (16384 x 3)), so that bands start on odd rows.
    for (const auto& [w, h, compression] : {std::tuple{28, 26, Imf::PIZ_COMPRESSION},
                                            std::tuple{16384, 200, Imf::NO_COMPRESSION}}) {
        SCOPED_TRACE(std::to_string(w) + "x" + std::to_string(h));
        Imf::Header header(Imath::Box2i({-4, -6}, {w + 20, h + 10}), Imath::Box2i({-4, -6}, {w - 5, h - 7}));
        header.compression() = compression;
        header.channels().insert("Y", Imf::Channel(Imf::HALF, 2, 2));
        header.channels().insert("id", Imf::Channel(Imf::UINT));
        header.channels().insert("Z", Imf::Channel(Imf::FLOAT));
        std::vector<Imath::half> y(static_cast<std::size_t>(w / 2 * h / 2), Imath::half(0.5f));
        std::vector<std::uint32_t> id(static_cast<std::size_t>(w * h), 7u);
        std::vector<float> z(static_cast<std::size_t>(w * h), 2.0f);
        Imf::FrameBuffer frame;
        frame.insert("Y", Imf::Slice::Make(Imf::HALF, y.data(), Imath::V2i(-4, -6), w / 2, h / 2, sizeof(Imath::half),
                                           sizeof(Imath::half) * static_cast<std::size_t>(w / 2), 2, 2));
        frame.insert("id", Imf::Slice::Make(Imf::UINT, id.data(), Imath::V2i(-4, -6), w, h));
        frame.insert("Z", Imf::Slice::Make(Imf::FLOAT, z.data(), Imath::V2i(-4, -6), w, h));
        {
            Imf::OutputFile out((dir / "layout.exr").c_str(), header);
            out.setFrameBuffer(frame);
            out.writePixels(h);
        }
        exr::Info layout;
        EXPECT_EQ(exr::decodeFile(dir / "layout.exr", layout), "");
        EXPECT_EQ(layout.width, w);
        EXPECT_EQ(layout.height, h);
    }
    // Tiles of 16 x 8 over 37 x 21 pixels (partial tiles at the right and bottom).
    {
        Imf::Header header(37, 21);
        header.setTileDescription(Imf::TileDescription(16, 8, Imf::ONE_LEVEL));
        for (const char* name : {"R", "G", "B", "A"}) header.channels().insert(name, Imf::Channel(Imf::HALF));
        const std::vector<float> tiled = testImage(37, 21);
        const std::vector<Imath::half> halves(tiled.begin(), tiled.end());
        Imf::FrameBuffer frame;
        for (std::size_t c = 0; c < 4; ++c)
            frame.insert(c == 0 ? "R" : c == 1 ? "G" : c == 2 ? "B" : "A",
                         Imf::Slice::Make(Imf::HALF, halves.data() + c, Imath::V2i(0, 0), 37, 21,
                                          4 * sizeof(Imath::half), 37 * 4 * sizeof(Imath::half)));
        {
            Imf::TiledOutputFile out((dir / "tiled.exr").c_str(), header);
            out.setFrameBuffer(frame);
            out.writeTiles(0, out.numXTiles() - 1, 0, out.numYTiles() - 1);
        }
        exr::Info t;
        EXPECT_EQ(exr::decodeFile(dir / "tiled.exr", t), "");
        EXPECT_EQ(t.width, 37);
        EXPECT_EQ(t.height, 21);
    }
}

TEST(ExrCodec, DecodeFileFindsDamage) {
    const auto dir = test::scratchDir("exr_codec_damage");
    const std::vector<float> px = smoothImage(64, 40);
    const std::string bytes = exr::encode(64, 40, px.data(), true, glintAttributes("CubeFace Environment"));
    const Layout layout = layoutOf(bytes);
    const std::vector<Block> blocks = blocksOf(bytes, 40, 16);
    ASSERT_EQ(blocks.size(), 3u);
    const auto damagedAs = [&](const std::string& name, const std::string& file) {
        test::writeFileBytes(dir / name, file);
        exr::Info info;
        const std::string why = exr::decodeFile(dir / name, info);
        EXPECT_EQ(why.rfind("damaged: ", 0), 0u) << name << ": " << why;
        EXPECT_EQ(why.find('\n'), std::string::npos) << why;
        return why;
    };
    // Truncated: inside the header, inside the offset table, inside the first block,
    // at the start of the last block, one byte short.
    for (const std::size_t keep : {std::size_t{8}, std::size_t{40}, layout.headerEnd - 1, layout.headerEnd + 4,
                                   blocks[0].at + 20, blocks[2].at, bytes.size() - 1}) {
        SCOPED_TRACE("truncated to " + std::to_string(keep));
        damagedAs("truncated.exr", bytes.substr(0, keep));
    }
    // One byte inside each compressed block: zlib's check fails and OpenEXR says so.
    for (const Block& b : blocks) {
        SCOPED_TRACE("block at row " + std::to_string(b.y));
        ASSERT_LT(b.bytes, 16u * 64u * 4u * 2u);   // stored compressed
        std::string damaged = bytes;
        const std::size_t at = b.at + 8 + b.bytes / 2;
        damaged[at] = static_cast<char>(damaged[at] ^ 0x10);
        damagedAs("zip.exr", damaged);
    }
    // An offset table entry pointing at another block, or past the end of the file: no
    // damage to the pixels. OpenEXR finds the table wrong and rebuilds it by walking the
    // blocks, which are all there, so every pixel decodes as any OpenEXR reader reads it.
    for (const bool far : {false, true}) {
        std::string damaged = bytes;
        if (far)
            damaged[layout.headerEnd + 8 + 5] = '\x7f';
        else
            damaged.replace(layout.headerEnd + 8, 8, bytes.substr(layout.headerEnd, 8));
        test::writeFileBytes(dir / "offsets.exr", damaged);
        exr::Info info;
        EXPECT_EQ(exr::decodeFile(dir / "offsets.exr", info), "") << far;
    }
    // A header attribute declaring more bytes than the file holds: refused before OpenEXR
    // sizes anything by it.
    {
        std::string damaged = bytes;
        const std::size_t at = layout.sizeAt.at("glint:frame");
        damaged.replace(at, 4, std::string("\0\0\0\x40", 4));   // 1 GiB
        const std::string why = damagedAs("hostile.exr", damaged);
        EXPECT_NE(why.find("glint:frame"), std::string::npos) << why;
    }
}

TEST(ExrCodec, DecodeFileTellsUnreadableFiles) {
    const auto dir = test::scratchDir("exr_codec_unreadable");
    exr::Info info;
    const auto unreadable = [&](const fs::path& p) {
        const std::string why = exr::decodeFile(p, info);
        EXPECT_EQ(why.rfind("unreadable: ", 0), 0u) << p << ": " << why;
    };
    unreadable(dir / "missing.exr");
    unreadable(dir);
    test::writeFileBytes(dir / "empty.exr", "");
    unreadable(dir / "empty.exr");
    test::writeFileBytes(dir / "text.exr", "not an image at all, just some text\n");
    unreadable(dir / "text.exr");
    test::writeFileBytes(dir / "png.exr", "\x89PNG\r\n\x1a\n" + std::string(64, '\0'));
    unreadable(dir / "png.exr");
    // Larger than Glint reads: refused from the header, before any pixel.
    const std::vector<float> wide = smoothImage(16385, 1);
    test::writeFileBytes(dir / "wide.exr", exr::encode(16385, 1, wide.data(), true, {}));
    unreadable(dir / "wide.exr");
    EXPECT_EQ(info.width, 0);
}

}  // namespace
}  // namespace glint
