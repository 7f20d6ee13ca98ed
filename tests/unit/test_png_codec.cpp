// glint::png (core/src/io/png_codec.hpp): files written through libpng read back by
// OpenImageIO sample for sample with their text; against the same image written by
// OpenImageIO 2.4 (the writer it replaces): the same chunks in the same order, the same
// pixels, the same bytes; and decodeFile on good, truncated, corrupted, hostile,
// interlaced and non-PNG files. Damaged and interlaced files are built here chunk by
// chunk (PNG specification, sections 5 and 8), their image data as stored deflate blocks
// (RFC 1950 and 1951), so that no encoder decides what they hold.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include <OpenImageIO/imageio.h>

#include "io/png_codec.hpp"
#include "test_support.hpp"

namespace glint {
namespace {

namespace fs = std::filesystem;

// [SECTION] images and files

// RGBA rows from the top: a gradient, fully transparent pixels (stored as zeros, as Glint
// writes them) in a diagonal band, half-transparent ones elsewhere, and in images wider
// than 32 pixels a noisy right part that deflate cannot shrink (several IDAT chunks).
template <typename T>
std::vector<T> testImage(int width, int height) {
    constexpr std::uint32_t max = sizeof(T) == 1 ? 0xFFu : 0xFFFFu;
    std::vector<T> px(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4);
    std::uint32_t noise = 12345;
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            T* p = &px[(static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) * 4];
            const auto ramp = [&](int i, int n) {
                return static_cast<T>(static_cast<std::uint32_t>(i) * max / static_cast<std::uint32_t>(std::max(n - 1, 1)));
            };
            if ((x + y) % 5 == 2) continue;   // transparent: all zero
            p[0] = ramp(x, width);
            p[1] = ramp(y, height);
            p[2] = static_cast<T>(sizeof(T) == 1 ? 0x5A : 0x12AB);   // high and low bytes differ
            p[3] = static_cast<T>((x + y) % 3 == 0 ? max / 2 : max);
            if (x >= 32)
                for (int c = 0; c < 4; ++c) {
                    noise = noise * 1664525u + 1013904223u;
                    p[c] = static_cast<T>((noise >> 8) & max);
                }
        }
    return px;
}

std::uint32_t bigEndian32(const std::string& b, std::size_t at) {
    std::uint32_t v = 0;
    for (std::size_t i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(b[at + i]);
    return v;
}

struct Chunk {
    std::string type;
    std::size_t at = 0;   // where its length field starts
    std::uint32_t length = 0;
};

// The chunks of a PNG file in order (each: 4-byte big-endian length, 4-byte type, data,
// 4-byte CRC), after the 8-byte signature.
std::vector<Chunk> chunksOf(const std::string& file) {
    std::vector<Chunk> chunks;
    for (std::size_t at = 8; at + 12 <= file.size();) {
        const std::uint32_t length = bigEndian32(file, at);
        chunks.push_back({file.substr(at + 4, 4), at, length});
        at += 12 + std::size_t{length};
    }
    return chunks;
}

std::vector<std::string> chunkTypes(const std::string& file) {
    std::vector<std::string> types;
    for (const Chunk& c : chunksOf(file)) types.push_back(c.type);
    return types;
}

std::string chunkData(const std::string& file, const std::string& type) {
    for (const Chunk& c : chunksOf(file))
        if (c.type == type) return file.substr(c.at + 8, c.length);
    return {};
}

// [SECTION] OpenImageIO, the reference

struct Decoded {
    int width = 0, height = 0, channels = 0;
    std::vector<std::uint32_t> samples;
    std::string colorSpace, software, frame;
};

// Samples as stored: alpha left unassociated (OpenImageIO premultiplies otherwise).
Decoded readWithOpenImageIO(const fs::path& file, int bits) {
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);
    auto in = OIIO::ImageInput::open(file.string(), &config);
    Decoded d;
    if (!in) {
        ADD_FAILURE() << "OpenImageIO cannot open " << file << ": " << OIIO::geterror();
        return d;
    }
    const OIIO::ImageSpec& spec = in->spec();
    d.width = spec.width;
    d.height = spec.height;
    d.channels = spec.nchannels;
    d.colorSpace = spec.get_string_attribute("oiio:ColorSpace");
    d.software = spec.get_string_attribute("Software");
    d.frame = spec.get_string_attribute("glint:frame");
    const std::size_t n = static_cast<std::size_t>(spec.width) * static_cast<std::size_t>(spec.height) *
                          static_cast<std::size_t>(spec.nchannels);
    const auto read = [&](auto& buffer, OIIO::TypeDesc type) {
        buffer.resize(n);
        EXPECT_TRUE(in->read_image(0, 0, 0, spec.nchannels, type, buffer.data())) << in->geterror();
        d.samples.assign(buffer.begin(), buffer.end());
    };
    if (bits == 8) {
        std::vector<std::uint8_t> b;
        read(b, OIIO::TypeDesc::UINT8);
    } else {
        std::vector<std::uint16_t> b;
        read(b, OIIO::TypeDesc::UINT16);
    }
    in->close();
    return d;
}

// What Glint's writer gave OpenImageIO (core/src/io/image.cpp, writeImage).
std::string writtenByOpenImageIO(const fs::path& file, int width, int height, int bits, const void* samples,
                                 const png::EncodeOptions& o, const png::Text& extra) {
    const OIIO::TypeDesc type = bits == 8 ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::UINT16;
    OIIO::ImageSpec spec(width, height, 4, type);
    spec.channelnames = {"R", "G", "B", "A"};
    spec.alpha_channel = 3;
    spec.attribute("oiio:ColorSpace", o.srgb ? "sRGB" : "Linear");
    spec.attribute("Software", "Glint");
    spec.attribute("DateTime", "");
    spec.attribute("oiio:UnassociatedAlpha", 1);
    spec.attribute("png:compressionLevel", o.zlibLevel);
    if (o.filters != 0) spec.attribute("png:filter", o.filters);
    for (const auto& [k, v] : extra) spec.attribute(k, v);
    auto out = OIIO::ImageOutput::create("png");
    EXPECT_TRUE(out);
    if (!out) return {};
    EXPECT_TRUE(out->open(file.string(), spec)) << out->geterror();
    EXPECT_TRUE(out->write_image(type, samples)) << out->geterror();
    EXPECT_TRUE(out->close()) << out->geterror();
    return test::readFileBytes(file);
}

// The text list Glint's writer passes: colour space and software first, then its own.
png::Text glintText(bool srgb, const std::string& frame) {
    return {{"oiio:ColorSpace", srgb ? "sRGB" : "Linear"}, {"Software", "Glint"}, {"glint:frame", frame}};
}

struct Setting {
    int level, filters;
};
constexpr std::array<Setting, 3> kSettings{{{1, 0x08}, {6, 0}, {9, 0xF8}}};

struct Size {
    int width, height;
};
constexpr std::array<Size, 3> kSizes{{{7, 5}, {1, 1}, {61, 43}}};

// Every bit depth, size and setting, named in the failure messages.
template <class F>
void forEachCase(F&& f) {
    for (const int bits : {8, 16})
        for (const Size size : kSizes)
            for (const Setting s : kSettings) {
                const std::string name = std::to_string(bits) + "_" + std::to_string(size.width) + "x" +
                                         std::to_string(size.height) + "_" + std::to_string(s.level);
                SCOPED_TRACE(name);
                f(bits, size, name, png::EncodeOptions{s.level, s.filters, bits == 8});
            }
}

// [SECTION] encoding

TEST(PngCodec, OpenImageIOReadsEverySampleAndTextBack) {
    const auto dir = test::scratchDir("png_codec_read_back");
    forEachCase([&](int bits, Size size, const std::string& name, const png::EncodeOptions& o) {
        const bool srgb = o.srgb;
        std::vector<std::uint32_t> expected;
        std::string bytes;
        if (bits == 8) {
            const auto px = testImage<std::uint8_t>(size.width, size.height);
            expected.assign(px.begin(), px.end());
            bytes = png::encode(size.width, size.height, 8, px.data(), o, glintText(srgb, "17"));
        } else {
            const auto px = testImage<std::uint16_t>(size.width, size.height);
            expected.assign(px.begin(), px.end());
            bytes = png::encode(size.width, size.height, 16, px.data(), o, glintText(srgb, "17"));
        }
        const auto file = dir / (name + ".png");
        test::writeFileBytes(file, bytes);
        const Decoded d = readWithOpenImageIO(file, bits);
        EXPECT_EQ(d.width, size.width);
        EXPECT_EQ(d.height, size.height);
        EXPECT_EQ(d.channels, 4);
        EXPECT_TRUE(d.samples == expected);
        EXPECT_EQ(d.colorSpace, srgb ? "sRGB" : "Linear");
        EXPECT_EQ(d.software, "Glint");
        EXPECT_EQ(d.frame, "17");
        png::Info info;
        EXPECT_EQ(png::decodeFile(file, info), "");
    });
}

TEST(PngCodec, ChunksAreOpenImageIOsInTheSameOrder) {
    const auto dir = test::scratchDir("png_codec_chunks");
    const auto px8 = testImage<std::uint8_t>(7, 5);
    const auto px16 = testImage<std::uint16_t>(7, 5);
    const std::string srgb = png::encode(7, 5, 8, px8.data(), {}, glintText(true, "3"));
    EXPECT_EQ(chunkTypes(srgb), (std::vector<std::string>{"IHDR", "gAMA", "sRGB", "cHRM", "oFFs", "tEXt", "tEXt", "tEXt",
                                                          "IDAT", "IEND"}));
    EXPECT_EQ(chunkData(srgb, "IHDR"), std::string("\0\0\0\7\0\0\0\5\x08\x06\0\0\0", 13));   // RGBA, 8 bits
    EXPECT_EQ(chunkData(srgb, "gAMA"), std::string("\0\0\xB1\x8F", 4));                    // 45455
    EXPECT_EQ(chunkData(srgb, "sRGB"), std::string("\3", 1));                               // absolute colorimetric
    EXPECT_EQ(chunkData(srgb, "cHRM"),
              std::string("\0\0\x7A\x26\0\0\x80\x84\0\0\xFA\0\0\0\x80\xE8\0\0\x75\x30\0\0\xEA\x60\0\0\x3A\x98\0\0\x17\x70", 32));
    EXPECT_EQ(chunkData(srgb, "oFFs"), std::string(9, '\0'));
    EXPECT_EQ(chunkData(srgb, "tEXt"), std::string("oiio:ColorSpace\0sRGB", 20));

    const std::string linear = png::encode(7, 5, 16, px16.data(), {6, 0, false}, glintText(false, "3"));
    EXPECT_EQ(chunkTypes(linear), (std::vector<std::string>{"IHDR", "gAMA", "oFFs", "tEXt", "tEXt", "tEXt", "IDAT", "IEND"}));
    EXPECT_EQ(chunkData(linear, "IHDR"), std::string("\0\0\0\7\0\0\0\5\x10\x06\0\0\0", 13));   // RGBA, 16 bits
    EXPECT_EQ(chunkData(linear, "gAMA"), std::string("\0\x01\x86\xA0", 4));                   // 100000

    const png::Text frame{{"glint:frame", "3"}};
    EXPECT_EQ(chunkTypes(srgb), chunkTypes(writtenByOpenImageIO(dir / "oiio8.png", 7, 5, 8, px8.data(), {}, frame)));
    EXPECT_EQ(chunkTypes(linear),
              chunkTypes(writtenByOpenImageIO(dir / "oiio16.png", 7, 5, 16, px16.data(), {6, 0, false}, frame)));
}

// At every setting and size, OpenImageIO's own file and ours: the same chunk list, the
// same pixels, and (the same libpng and zlib under both) the same bytes.
TEST(PngCodec, FilesEqualOpenImageIOsOwn) {
    const auto dir = test::scratchDir("png_codec_equal");
    forEachCase([&](int bits, Size size, const std::string& name, const png::EncodeOptions& o) {
        const bool srgb = o.srgb;
        const png::Text extra{{"glint:frame", "42"}, {"glint:note", "caf\xC3\xA9 = caf\xE9"}};
        png::Text text = glintText(srgb, "42");
        text.back() = extra[0];
        text.push_back(extra[1]);
        const auto px8 = testImage<std::uint8_t>(size.width, size.height);
        const auto px16 = testImage<std::uint16_t>(size.width, size.height);
        const void* px = bits == 8 ? static_cast<const void*>(px8.data()) : static_cast<const void*>(px16.data());
        const std::string ours = png::encode(size.width, size.height, bits, px, o, text);
        const std::string theirs =
            writtenByOpenImageIO(dir / (name + "_oiio.png"), size.width, size.height, bits, px, o, extra);
        test::writeFileBytes(dir / (name + "_glint.png"), ours);
        EXPECT_EQ(chunkTypes(ours), chunkTypes(theirs));
        const Decoded a = readWithOpenImageIO(dir / (name + "_glint.png"), bits);
        const Decoded b = readWithOpenImageIO(dir / (name + "_oiio.png"), bits);
        EXPECT_TRUE(a.samples == b.samples);
        EXPECT_EQ(a.colorSpace, b.colorSpace);
        EXPECT_EQ(a.software, b.software);
        EXPECT_EQ(a.frame, b.frame);
        EXPECT_TRUE(ours == theirs) << ours.size() << " bytes against " << theirs.size();
    });
}

TEST(PngCodec, RefusesWhatNoPngHolds) {
    const std::vector<std::uint8_t> px(4 * 4, 0);
    EXPECT_THROW(png::encode(0, 1, 8, px.data(), {}, {}), std::runtime_error);
    EXPECT_THROW(png::encode(2, 2, 12, px.data(), {}, {}), std::runtime_error);
    EXPECT_THROW(png::encode(2, 2, 8, nullptr, {}, {}), std::runtime_error);
    // An empty keyword: libpng's own error, reported and not printed.
    EXPECT_THROW(png::encode(2, 2, 8, px.data(), {}, {{"", "x"}}), std::runtime_error);
    EXPECT_FALSE(png::encode(2, 2, 8, px.data(), {}, {}).empty());
    EXPECT_EQ(chunkTypes(png::encode(2, 2, 8, px.data(), {}, {})),
              (std::vector<std::string>{"IHDR", "gAMA", "sRGB", "cHRM", "oFFs", "IDAT", "IEND"}));
}

// [SECTION] files built by hand

std::uint32_t crc32(const std::string& bytes) {   // PNG specification, annex D
    std::uint32_t c = 0xFFFFFFFFu;
    for (const char ch : bytes) {
        c ^= static_cast<unsigned char>(ch);
        for (int k = 0; k < 8; ++k) c = (c & 1u) != 0 ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    }
    return c ^ 0xFFFFFFFFu;
}

std::string bigEndian(std::uint32_t v) {
    return {static_cast<char>(v >> 24), static_cast<char>((v >> 16) & 0xFF), static_cast<char>((v >> 8) & 0xFF),
            static_cast<char>(v & 0xFF)};
}

std::string chunk(const std::string& type, const std::string& data) {
    return bigEndian(static_cast<std::uint32_t>(data.size())) + type + data + bigEndian(crc32(type + data));
}

// A zlib stream of stored (uncompressed) deflate blocks, with its Adler-32.
std::string storedZlib(const std::string& raw) {
    std::string z("\x78\x01", 2);
    std::size_t at = 0;
    do {
        const std::size_t n = std::min<std::size_t>(raw.size() - at, 65535);
        const bool last = at + n == raw.size();
        z += static_cast<char>(last ? 1 : 0);
        z += static_cast<char>(n & 0xFF);
        z += static_cast<char>(n >> 8);
        z += static_cast<char>(~n & 0xFF);
        z += static_cast<char>((~n >> 8) & 0xFF);
        z += raw.substr(at, n);
        at += n;
    } while (at < raw.size());
    std::uint32_t a = 1, b = 0;
    for (const char ch : raw) {
        a = (a + static_cast<unsigned char>(ch)) % 65521u;
        b = (b + a) % 65521u;
    }
    return z + bigEndian((b << 16) | a);
}

std::string ihdr(std::uint32_t width, std::uint32_t height, int bits, int colourType, int interlace) {
    return chunk("IHDR", bigEndian(width) + bigEndian(height) + static_cast<char>(bits) + static_cast<char>(colourType) +
                             std::string(2, '\0') + static_cast<char>(interlace));
}

const std::string kSignature("\x89PNG\r\n\x1A\n", 8);

// 8-bit grey, Adam7-interlaced: each pass's rows (filter byte 0, then the pass's pixels:
// 40 x the pass's index + 3 x column + row, columns and rows counted within the pass).
std::string interlacedGrey(int width, int height) {
    constexpr std::array<std::array<int, 4>, 7> passes{{{0, 0, 8, 8}, {4, 0, 8, 8}, {0, 4, 4, 8}, {2, 0, 4, 4},
                                                         {0, 2, 2, 4}, {1, 0, 2, 2}, {0, 1, 1, 2}}};
    std::string raw;
    int pass = 0;
    for (const auto& [x0, y0, dx, dy] : passes) {
        ++pass;
        const int w = width > x0 ? (width - x0 + dx - 1) / dx : 0;
        const int h = height > y0 ? (height - y0 + dy - 1) / dy : 0;
        if (w == 0) continue;
        for (int y = 0; y < h; ++y) {
            raw += '\0';
            for (int x = 0; x < w; ++x) raw += static_cast<char>((pass - 1) * 40 + x * 3 + y);
        }
    }
    return kSignature + ihdr(static_cast<std::uint32_t>(width), static_cast<std::uint32_t>(height), 8, 0, 1) +
           chunk("IDAT", storedZlib(raw)) + chunk("IEND", "");
}

// [SECTION] decodeFile

TEST(PngCodec, DecodeFileReadsAGoodFileWhole) {
    const auto dir = test::scratchDir("png_codec_decode");
    const auto px = testImage<std::uint16_t>(7, 5);
    const std::string bytes = png::encode(7, 5, 16, px.data(), {6, 0, false}, glintText(false, "9"));
    test::writeFileBytes(dir / "good.png", bytes);
    png::Info info;
    EXPECT_EQ(png::decodeFile(dir / "good.png", info), "");
    EXPECT_EQ(info.width, 7);
    EXPECT_EQ(info.height, 5);
    EXPECT_EQ(info.bits, 16);
    EXPECT_EQ(info.channels, 4);
    EXPECT_EQ(info.text, glintText(false, "9"));

    // Text after the image data counts too (a tEXt put between the last IDAT and IEND).
    const std::size_t iend = bytes.size() - 12;
    ASSERT_EQ(bytes.substr(iend + 4, 4), "IEND");
    test::writeFileBytes(dir / "late_text.png", bytes.substr(0, iend) + chunk("tEXt", std::string("glint:late\0yes", 14)) + bytes.substr(iend));
    EXPECT_EQ(png::decodeFile(dir / "late_text.png", info), "");
    png::Text expected = glintText(false, "9");
    expected.emplace_back("glint:late", "yes");
    EXPECT_EQ(info.text, expected);

    // Text bytes come back as they were written.
    const std::string raw = "caf\xC3\xA9 caf\xE9";
    const std::vector<std::uint8_t> small(3 * 2 * 4, 0x80);
    test::writeFileBytes(dir / "raw.png", png::encode(3, 2, 8, small.data(), {}, {{"glint:note", raw}}));
    EXPECT_EQ(png::decodeFile(dir / "raw.png", info), "");
    EXPECT_EQ(info.text, (png::Text{{"glint:note", raw}}));
    EXPECT_EQ(info.bits, 8);

    // Interlaced: seven passes, every one of them read.
    test::writeFileBytes(dir / "interlaced.png", interlacedGrey(13, 11));
    EXPECT_EQ(png::decodeFile(dir / "interlaced.png", info), "");
    EXPECT_EQ(info.width, 13);
    EXPECT_EQ(info.height, 11);
    EXPECT_EQ(info.channels, 1);
    // ... and OpenImageIO agrees that the hand-made file is good.
    auto in = OIIO::ImageInput::open((dir / "interlaced.png").string());
    ASSERT_TRUE(in);
    std::vector<std::uint8_t> grey(13 * 11);
    EXPECT_TRUE(in->read_image(0, 0, 0, 1, OIIO::TypeDesc::UINT8, grey.data()));
    EXPECT_EQ(grey[0], 0);             // (0, 0): pass 1, row 0, pixel 0
    EXPECT_EQ(grey[4], 40);            // (4, 0): pass 2, row 0, pixel 0
    EXPECT_EQ(grey[12], 43);           // (12, 0): pass 2, row 0, pixel 1
    EXPECT_EQ(grey[1], 200);           // (1, 0): pass 6, row 0, pixel 0
    EXPECT_EQ(grey[13 * 3 + 2], 247);  // (2, 3): pass 7, row 1, pixel 2
}

TEST(PngCodec, DecodeFileFindsDamage) {
    const auto dir = test::scratchDir("png_codec_damage");
    const auto px = testImage<std::uint8_t>(61, 43);
    const std::string bytes = png::encode(61, 43, 8, px.data(), {}, glintText(true, "1"));
    png::Info info;
    const std::vector<Chunk> chunks = chunksOf(bytes);
    const auto idat = std::find_if(chunks.begin(), chunks.end(), [](const Chunk& c) { return c.type == "IDAT"; });
    ASSERT_NE(idat, chunks.end());
    ASSERT_GT(idat->length, 100u);

    // Cut inside the image data.
    test::writeFileBytes(dir / "cut.png", bytes.substr(0, idat->at + 8 + idat->length / 2));
    EXPECT_EQ(png::decodeFile(dir / "cut.png", info), "damaged: the file is truncated");
    EXPECT_EQ(info.width, 61);   // the header was read
    EXPECT_EQ(info.text.size(), 3u);
    // Cut just before IEND: every row decodes, the end is missing.
    test::writeFileBytes(dir / "no_iend.png", bytes.substr(0, bytes.size() - 12));
    EXPECT_EQ(png::decodeFile(dir / "no_iend.png", info), "damaged: the file is truncated");

    // A byte of the image data flipped: libpng inflates a chunk's data before it reaches
    // the chunk's CRC, so zlib may be the first to notice ("IDAT: incorrect data check",
    // "bad adaptive filter value"); either way it is damage.
    std::string flipped = bytes;
    flipped[idat->at + 8 + idat->length / 2] = static_cast<char>(flipped[idat->at + 8 + idat->length / 2] ^ 0x10);
    test::writeFileBytes(dir / "flipped.png", flipped);
    std::string why = png::decodeFile(dir / "flipped.png", info);
    EXPECT_EQ(why.rfind("damaged: ", 0), 0u) << why;
    // Stored (uncompressed) data in two IDAT chunks, a sample in the first flipped: it
    // still inflates, and the first chunk's CRC is checked before the stream's Adler-32
    // (in the second) is reached.
    const std::string plain = storedZlib(std::string(1, '\0') + std::string(4 * 4, '\x40'));
    std::string good = kSignature + ihdr(4, 1, 8, 6, 0) + chunk("IDAT", plain.substr(0, 14)) +
                       chunk("IDAT", plain.substr(14)) + chunk("IEND", "");
    test::writeFileBytes(dir / "plain.png", good);
    EXPECT_EQ(png::decodeFile(dir / "plain.png", info), "");
    const std::size_t sample = 8 + 25 + 8 + 2 + 5 + 3;   // signature, IHDR, IDAT's header, zlib's and the block's
    good[sample] = static_cast<char>(good[sample] ^ 0x01);
    test::writeFileBytes(dir / "plain_flipped.png", good);
    EXPECT_EQ(png::decodeFile(dir / "plain_flipped.png", info), "damaged: IDAT: CRC error");

    // A flipped byte in a text chunk is damage as well (libpng would drop the chunk).
    std::string text = bytes;
    const std::size_t firstText = std::find_if(chunks.begin(), chunks.end(), [](const Chunk& c) { return c.type == "tEXt"; })->at;
    text[firstText + 9] = 'X';
    test::writeFileBytes(dir / "text_crc.png", text);
    EXPECT_EQ(png::decodeFile(dir / "text_crc.png", info), "damaged: tEXt: CRC error");

    // Image data that ends before the last row (a correct CRC, too few bytes).
    const std::string rows = std::string(1 + 4 * 4, '\0') + std::string(1 + 4 * 4, '\x01');
    test::writeFileBytes(dir / "short.png", kSignature + ihdr(4, 3, 8, 6, 0) + chunk("IDAT", storedZlib(rows)) + chunk("IEND", ""));
    EXPECT_EQ(png::decodeFile(dir / "short.png", info), "damaged: Not enough image data");

    // A header announcing more than Glint reads is refused before anything is allocated.
    test::writeFileBytes(dir / "huge.png", kSignature + ihdr(1u << 20, 100, 16, 6, 0) + chunk("IEND", ""));
    EXPECT_EQ(png::decodeFile(dir / "huge.png", info), "damaged: Invalid IHDR data (Image width exceeds user limit in IHDR)");
    // So is a chunk announcing far more bytes than the file has.
    test::writeFileBytes(dir / "long_chunk.png", kSignature + ihdr(4, 3, 8, 6, 0) + bigEndian(0x7FFFFFF0u) + "zTXt" + "k");
    EXPECT_EQ(png::decodeFile(dir / "long_chunk.png", info), "damaged: zTXt: chunk data is too large");
}

TEST(PngCodec, DecodeFileTellsUnreadableFiles) {
    const auto dir = test::scratchDir("png_codec_unreadable");
    png::Info info;
    test::writeFileBytes(dir / "text.png", "this is not a PNG file at all\n");
    EXPECT_EQ(png::decodeFile(dir / "text.png", info), "unreadable: not a PNG file");
    test::writeFileBytes(dir / "empty.png", "");
    EXPECT_EQ(png::decodeFile(dir / "empty.png", info), "unreadable: not a PNG file");
    test::writeFileBytes(dir / "signature_only.png", kSignature.substr(0, 5));
    EXPECT_EQ(png::decodeFile(dir / "signature_only.png", info), "unreadable: not a PNG file");
    const std::string missing = png::decodeFile(dir / "missing.png", info);
    EXPECT_EQ(missing.rfind("unreadable: ", 0), 0u) << missing;
    EXPECT_EQ(png::decodeFile(dir, info).rfind("unreadable: ", 0), 0u);
    EXPECT_EQ(info.width, 0);
}

}  // namespace
}  // namespace glint
