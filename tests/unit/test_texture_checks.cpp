// Textures are checked before OpenImageIO decodes them (core/src/io/texture_checks.cpp,
// docs/security.md): TGA colour maps, indices and run lengths, Radiance run lengths,
// TIFF directories, strips and tiles, JPEG EXIF blocks. Every format's good files still
// read to the right pixels; the damaged ones give an InputError naming the file. The
// inputs that crashed `glint render` are the fuzz corpus's regression seeds
// (tests/fuzz/corpus/image/regress-tga-*).
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "glint/error.hpp"
#include "glint/io/image.hpp"
#include "test_support.hpp"

using namespace glint;
namespace fs = std::filesystem;

namespace {

std::string le(std::uint32_t v, int bytes) {
    std::string s;
    for (int i = 0; i < bytes; ++i) s += static_cast<char>((v >> (8 * i)) & 0xFFu);
    return s;
}
std::string be(std::uint32_t v, int bytes) {
    std::string s;
    for (int i = bytes - 1; i >= 0; --i) s += static_cast<char>((v >> (8 * i)) & 0xFFu);
    return s;
}
std::string bytes(std::initializer_list<int> b) {
    std::string s;
    for (const int x : b) s += static_cast<char>(x);
    return s;
}

fs::path corpus(const std::string& name) {
    return fs::path(GLINT_TEST_DATA_DIR).parent_path() / "fuzz" / "corpus" / "image" / name;
}

// The message of readStoredImage's InputError for `p` (which it must name).
std::string refusal(const fs::path& p) {
    try {
        (void)readStoredImage(p);
    } catch (const InputError& e) {
        EXPECT_EQ(e.diagnostics().front().file, p.string());
        return e.diagnostics().front().message;
    }
    ADD_FAILURE() << p << " was read";
    return {};
}

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

struct Tga {
    int type = 2, bits = 24, width = 2, height = 1, descriptor = 0;
    int mapFirst = 0, mapBits = 24;
    std::string id, map, data, tail;
    bool mapped = false;
    std::string bytes() const {
        const int entryBytes = (mapBits + 7) / 8;
        const int mapLength = mapped ? static_cast<int>(map.size()) / entryBytes : 0;
        return le(static_cast<std::uint32_t>(id.size()), 1) + le(mapped ? 1 : 0, 1) + le(static_cast<std::uint32_t>(type), 1) +
               le(static_cast<std::uint32_t>(mapFirst), 2) + le(static_cast<std::uint32_t>(mapLength), 2) +
               le(mapped ? static_cast<std::uint32_t>(mapBits) : 0u, 1) + le(0, 2) + le(0, 2) +
               le(static_cast<std::uint32_t>(width), 2) + le(static_cast<std::uint32_t>(height), 2) +
               le(static_cast<std::uint32_t>(bits), 1) + le(static_cast<std::uint32_t>(descriptor), 1) + id + map + data + tail;
    }
};

class TextureChecks : public testing::Test {
protected:
    void SetUp() override {
        dir = test::scratchDir(std::string("texture_checks_") + testing::UnitTest::GetInstance()->current_test_info()->name());
    }
    fs::path write(const std::string& name, const std::string& content) {
        const fs::path p = dir / name;
        test::writeFileBytes(p, content);
        return p;
    }
    fs::path dir;
};

}  // namespace

TEST_F(TextureChecks, TheTgasThatCrashedGlintRenderAreRefused) {
    // A colour map whose first-entry field is 40000: OpenImageIO read the map at entry
    // 40000 + index (SIGSEGV in TGAInput::decode_pixel under `glint render`).
    const fs::path first = corpus("regress-tga-colour-map-first-entry.tga");
    ASSERT_TRUE(fs::exists(first));
    EXPECT_TRUE(has(refusal(first), "colour map starts at entry 40000")) << refusal(first);
    EXPECT_TRUE(has(imageFileProblem(first, 0, 0), "starts at entry 40000"));
    // Run-length encoded 24-bit indices into a 2-entry map (SIGSEGV too).
    const fs::path rle = corpus("regress-tga-rle-24bit-index.tga");
    ASSERT_TRUE(fs::exists(rle));
    EXPECT_TRUE(has(refusal(rle), "colour-mapped TGA with 24-bit indices")) << refusal(rle);
}

TEST_F(TextureChecks, ColourMappedTgasReadWithinTheirMap) {
    Tga t;
    t.type = 1, t.bits = 8, t.width = 4, t.mapped = true;
    t.map = bytes({0, 0, 255, 0, 255, 0});   // BGR: red, green
    t.data = bytes({0, 1, 1, 0});
    StoredImage img = readStoredImage(write("ok.tga", t.bytes()));
    ASSERT_EQ(img.width, 4);
    ASSERT_EQ(img.channels, 3);
    EXPECT_FLOAT_EQ(img.at(0, 0, 0), 1.0f);
    EXPECT_FLOAT_EQ(img.at(1, 0, 1), 1.0f);
    EXPECT_FLOAT_EQ(img.at(1, 0, 0), 0.0f);
    // Any first entry other than 0 (OpenImageIO adds it to every index: valgrind shows the
    // reads past the map from a first entry of 1 on).
    t.mapFirst = 1;
    EXPECT_TRUE(has(refusal(write("first.tga", t.bytes())), "starts at entry 1:"));
    t.mapFirst = 0;
    // An index past the map, raw and run-length encoded.
    t.data = bytes({0, 1, 2, 0});
    EXPECT_TRUE(has(refusal(write("index.tga", t.bytes())), "pixel 2 (byte 26) uses colour-map entry 2 of a map of 2 entries"));
    t.type = 9;
    t.data = bytes({0x81, 1, 0x01, 0, 7});   // a run of 2, then 2 raw values: the last is 7
    EXPECT_TRUE(has(refusal(write("rle_index.tga", t.bytes())), "uses colour-map entry 7"));
    t.data = bytes({0x83, 1});   // a run of 4 of index 1
    img = readStoredImage(write("rle_ok.tga", t.bytes()));
    EXPECT_FLOAT_EQ(img.at(3, 0, 1), 1.0f);
    // 16-bit indices and 32-bit (BGRA) entries read; a map without entries, a map type
    // of 2 and a colour-mapped image without a map do not.
    Tga w;
    w.type = 1, w.bits = 16, w.width = 2, w.mapped = true, w.mapBits = 32;
    w.map = bytes({0, 0, 255, 255, 255, 0, 0, 128});
    w.data = le(1, 2) + le(0, 2);
    img = readStoredImage(write("wide.tga", w.bytes()));
    EXPECT_EQ(img.width, 2);
    w.map.clear();
    EXPECT_TRUE(has(refusal(write("nomap.tga", w.bytes())), "without a colour map"));
    std::string twoType = t.bytes();
    twoType[1] = 2;
    EXPECT_TRUE(has(refusal(write("maptype.tga", twoType)), "colour-map type is 2"));
}

TEST_F(TextureChecks, TrueColourAndGreyTgasReadAndTheirDataMustBeThere) {
    Tga t;
    t.width = 3, t.height = 2;
    t.data = std::string(18, '\x40');
    StoredImage img = readStoredImage(write("rgb.tga", t.bytes()));
    EXPECT_EQ(img.width, 3);
    EXPECT_EQ(img.height, 2);
    EXPECT_NEAR(img.at(2, 1, 0), 64.0 / 255.0, 1e-6);
    // Right-to-left (descriptor bit 4) and top-to-bottom (bit 5) read as mirrored.
    Tga m;
    m.width = 2;
    m.descriptor = 0x10;
    m.data = bytes({0, 0, 255, 0, 255, 0});   // red, green in file order
    img = readStoredImage(write("mirror.tga", m.bytes()));
    EXPECT_FLOAT_EQ(img.at(0, 0, 1), 1.0f);   // green first
    // 32-bit with alpha, 16-bit, grey 8 and 16, run-length encoded true colour.
    for (const auto& [bits, type, size] : {std::tuple{32, 2, 4}, std::tuple{16, 2, 2}, std::tuple{15, 2, 2},
                                           std::tuple{8, 3, 1}, std::tuple{16, 3, 2}}) {
        Tga v;
        v.bits = bits, v.type = type, v.width = 2;
        v.data = std::string(static_cast<std::size_t>(2 * size), '\x10');
        EXPECT_EQ(readStoredImage(write("v.tga", v.bytes())).width, 2) << bits << " bits, type " << type;
    }
    Tga r;
    r.type = 10, r.width = 5, r.height = 2;
    r.data = bytes({0x84, 1, 2, 3, 0x04, 9, 9, 9, 8, 8, 8, 7, 7, 7, 6, 6, 6, 5, 5, 5});
    EXPECT_EQ(readStoredImage(write("rle.tga", r.bytes())).height, 2);
    // A packet that covers more pixels than are left, and run-length data that stops early.
    r.data = bytes({0x84, 1, 2, 3, 0x85, 9, 9, 9});
    EXPECT_TRUE(has(refusal(write("over.tga", r.bytes())), "covers 6 pixels; only 5 are left"));
    r.data = bytes({0x84, 1, 2, 3});
    EXPECT_TRUE(has(refusal(write("short.tga", r.bytes())), "ends after 5 of 10 pixels"));
    // Raw pixel data shorter than the image.
    t.data.resize(10);
    EXPECT_TRUE(has(refusal(write("cut.tga", t.bytes())), "pixel data is truncated"));
    // What OpenImageIO's reader does not handle: 8-bit true colour, 24-bit grey, a grey
    // image with a colour map, interleaving, image type 32, a 1 GiB-pixel header.
    Tga bad;
    bad.bits = 8;
    bad.data = "xx";
    EXPECT_TRUE(has(refusal(write("b1.tga", bad.bytes())), "true-colour TGA of 8 bits"));
    bad.type = 3, bad.bits = 24;
    EXPECT_TRUE(has(refusal(write("b2.tga", bad.bytes())), "grey TGA of 24 bits"));
    bad.bits = 8, bad.mapped = true, bad.map = "abc";
    EXPECT_TRUE(has(refusal(write("b3.tga", bad.bytes())), "grey TGA with a colour map"));
    Tga il;
    il.descriptor = 0x40;
    il.data = std::string(6, 'x');
    EXPECT_TRUE(has(refusal(write("b4.tga", il.bytes())), "interleaved"));
    il.descriptor = 0, il.type = 32;
    EXPECT_TRUE(has(refusal(write("b5.tga", il.bytes())), "image type is 32"));
    il.type = 2, il.width = 65535, il.height = 65535;
    EXPECT_TRUE(has(refusal(write("b6.tga", il.bytes())), "65535 x 65535"));
}

TEST_F(TextureChecks, TgaTwoThumbnailsAreCheckedToo) {
    // TGA 2.0: an extension area (its size 495 first; byte 486: the thumbnail's offset)
    // and the footer naming it. OpenImageIO decodes the thumbnail at open.
    Tga t;
    t.type = 1, t.bits = 8, t.width = 2, t.mapped = true;
    t.map = bytes({0, 0, 255, 0, 255, 0});
    t.data = bytes({0, 1});
    const auto withThumbnail = [&](const std::string& thumb) {
        const std::size_t extension = t.bytes().size();
        std::string ext = le(495, 2) + std::string(493, '\0');
        const std::string offset = le(static_cast<std::uint32_t>(extension + 495), 4);
        ext.replace(486, 4, offset);
        Tga u = t;
        u.tail = ext + thumb + le(static_cast<std::uint32_t>(extension), 4) + le(0, 4) + std::string("TRUEVISION-XFILE.\0", 18);
        return u.bytes();
    };
    EXPECT_EQ(readStoredImage(write("thumb.tga", withThumbnail(bytes({2, 1, 1, 0})))).width, 2);
    EXPECT_TRUE(has(refusal(write("thumb_index.tga", withThumbnail(bytes({2, 1, 1, 9})))),
                    "thumbnail's pixel 1"));
    EXPECT_TRUE(has(refusal(write("thumb_cut.tga", withThumbnail(bytes({16, 16, 1})))), "thumbnail at byte"));
}

TEST_F(TextureChecks, RadianceRunLengthsAreChecked) {
    const std::string header = "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 2 +X 8\n";
    // Two rows of 8, run-length encoded: each component one run of 8.
    const std::string row = bytes({2, 2, 0, 8, 128 + 8, 128, 128 + 8, 64, 128 + 8, 32, 128 + 8, 129});
    StoredImage img = readStoredImage(write("ok.hdr", header + row + row));
    ASSERT_EQ(img.width, 8);
    ASSERT_EQ(img.height, 2);
    EXPECT_NEAR(img.at(7, 1, 0), 1.0, 0.01);   // 128 * 2^(129 - 136) = 1
    EXPECT_NEAR(img.at(7, 1, 1), 0.5, 0.01);
    // Flat rows (4 bytes a pixel) read too.
    EXPECT_EQ(readStoredImage(write("flat.hdr", header + std::string(64, '\x80'))).height, 2);
    // A run longer than what is left of its row, a count of 0, a row of another width,
    // a literal past the row, data that stops early.
    std::string bad = row;
    bad[4] = static_cast<char>(128 + 9);
    EXPECT_TRUE(has(refusal(write("run.hdr", header + bad + row)), "run of 9 at byte"));
    bad = row;
    bad[4] = 0;
    EXPECT_TRUE(has(refusal(write("zero.hdr", header + bad + row)), "literal of 0"));
    bad = row;
    bad[3] = 9;
    EXPECT_TRUE(has(refusal(write("width.hdr", header + bad + row)), "announces 9 pixels in an image 8 wide"));
    bad = row;
    bad[4] = 100;
    EXPECT_TRUE(has(refusal(write("literal.hdr", header + bad + row)), "literal of 100"));
    EXPECT_TRUE(has(refusal(write("cut.hdr", header + row + row.substr(0, 6))), "ends in row 1 of 2"));
    // Headers: no end, a format Glint does not read, a resolution line by columns.
    EXPECT_TRUE(has(refusal(write("h1.hdr", "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n")), "has no end"));
    EXPECT_TRUE(has(refusal(write("h2.hdr", "#?RADIANCE\nFORMAT=bogus\n\n-Y 2 +X 8\n" + row + row)), "FORMAT=bogus"));
    EXPECT_TRUE(has(refusal(write("h3.hdr", "#?RADIANCE\n\n+X 8 -Y 2\n" + row + row)), "row by row"));
    EXPECT_TRUE(has(refusal(write("h4.hdr", "#?RADIANCE\n\n-Y 99999 +X 8\n" + row)), "99999"));
}

namespace {

// A classic little-endian TIFF of `w` x `h` RGB 8-bit pixels: the header, the pixels at
// byte 8, then one directory with `entries` (tag, type, count, value or offset) in
// ascending tag order as given. Values of more than 4 bytes go in `extra`, placed after
// the directory (offsets into it are computed with extraAt).
struct TiffFile {
    std::vector<std::tuple<int, int, std::uint32_t, std::uint32_t>> entries;
    std::string pixels, extra;   // extra starts with BitsPerSample's three values
    bool bigEndian = false;
    bool bitsInExtra = true;     // tag 258 points at the start of extra
    std::uint32_t directoryAt() const { return static_cast<std::uint32_t>(8 + pixels.size()); }
    std::uint32_t extraAt() const { return directoryAt() + 2 + 12 * static_cast<std::uint32_t>(entries.size()) + 4; }
    std::string bytes() const {
        const auto n = [&](std::uint32_t v, int k) { return bigEndian ? be(v, k) : le(v, k); };
        std::string s = bigEndian ? std::string("MM\0*", 4) : std::string("II*\0", 4);
        s += n(directoryAt(), 4) + pixels + n(static_cast<std::uint32_t>(entries.size()), 2);
        for (auto [tag, type, count, value] : entries) {
            if (tag == 258 && bitsInExtra) value = extraAt();
            s += n(static_cast<std::uint32_t>(tag), 2) + n(static_cast<std::uint32_t>(type), 2) + n(count, 4);
            s += type == 3 && count == 1 ? n(value, 2) + n(0, 2) : n(value, 4);
        }
        return s + n(0, 4) + extra;
    }
};

TiffFile rgbTiff(int w, int h) {
    TiffFile t;
    t.pixels = std::string(static_cast<std::size_t>(w * h * 3), '\x80');
    t.extra = le(8, 2) + le(8, 2) + le(8, 2);   // BitsPerSample 8, 8, 8
    t.entries = {{256, 3, 1, static_cast<std::uint32_t>(w)},
                 {257, 3, 1, static_cast<std::uint32_t>(h)},
                 {258, 3, 3, 0},
                 {259, 3, 1, 1},
                 {262, 3, 1, 2},
                 {273, 4, 1, 8},
                 {277, 3, 1, 3},
                 {278, 3, 1, static_cast<std::uint32_t>(h)},
                 {279, 4, 1, static_cast<std::uint32_t>(w * h * 3)},
                 {284, 3, 1, 1},
                 {339, 3, 1, 1}};
    return t;
}

void setEntry(TiffFile& t, int tag, int type, std::uint32_t count, std::uint32_t value) {
    for (auto& e : t.entries)
        if (std::get<0>(e) == tag) {
            e = {tag, type, count, value};
            return;
        }
    t.entries.emplace_back(tag, type, count, value);
    std::sort(t.entries.begin(), t.entries.end());
}

}  // namespace

TEST_F(TextureChecks, TiffStripsTilesAndDirectoriesAreChecked) {
    TiffFile t = rgbTiff(4, 2);
    StoredImage img = readStoredImage(write("ok.tif", t.bytes()));
    ASSERT_EQ(img.width, 4);
    ASSERT_EQ(img.height, 2);
    EXPECT_NEAR(img.at(3, 1, 2), 128.0 / 255.0, 1e-6);
    // Glint's own TIFF output reads too.
    const std::vector<float> rgba(16 * 8 * 4, 0.5f);
    writeImage(dir / "glint.tif", 16, 8, rgba.data(), ImageWriteOptions::defaultsFor(ImageFormat::Tiff));
    EXPECT_EQ(readStoredImage(dir / "glint.tif").width, 16);
    // A strip past the end of the file, a strip count below the image's, a missing byte count.
    TiffFile bad = rgbTiff(4, 2);
    setEntry(bad, 279, 4, 1, 1u << 30);
    EXPECT_TRUE(has(refusal(write("strip.tif", bad.bytes())), "strip 0 of 1073741824 bytes at byte 8 runs past the end"));
    bad = rgbTiff(4, 2);
    setEntry(bad, 278, 3, 1, 1);   // one row per strip: 2 strips needed, 1 listed
    EXPECT_TRUE(has(refusal(write("strips.tif", bad.bytes())), "lists 1 strips; its image needs 2"));
    bad = rgbTiff(4, 2);
    bad.entries.erase(std::remove_if(bad.entries.begin(), bad.entries.end(), [](const auto& e) { return std::get<0>(e) == 279; }),
                      bad.entries.end());
    EXPECT_TRUE(has(refusal(write("nocounts.tif", bad.bytes())), "no strip offsets or byte counts"));
    // Tiles far larger than the image (a 4 x 2 image announcing 16384-pixel tiles).
    bad = rgbTiff(4, 2);
    setEntry(bad, 322, 3, 1, 16384);
    setEntry(bad, 323, 3, 1, 16384);
    EXPECT_TRUE(has(refusal(write("tiles.tif", bad.bytes())), "tiles of 16384 x 16384 pixels for an image of 4 x 2"));
    // A directory whose values lie past the file, one with more entries than fit, a
    // directory loop, a compression and a photometric Glint does not read.
    bad = rgbTiff(4, 2);
    bad.bitsInExtra = false;
    setEntry(bad, 258, 3, 3, 1u << 20);
    EXPECT_TRUE(has(refusal(write("values.tif", bad.bytes())), "tag 258 announces 6 bytes at byte 1048576, past its end"));
    std::string many = rgbTiff(4, 2).bytes();
    many.replace(8 + 24, 2, le(5000, 2));
    EXPECT_TRUE(has(refusal(write("entries.tif", many)), "has 5000 entries, more than fit"));
    TiffFile loop = rgbTiff(4, 2);
    std::string looped = loop.bytes();
    looped.replace(loop.directoryAt() + 2 + 12 * loop.entries.size(), 4, le(loop.directoryAt(), 4));
    EXPECT_TRUE(has(refusal(write("loop.tif", looped)), "directories form a loop"));
    bad = rgbTiff(4, 2);
    setEntry(bad, 259, 3, 1, 34887);   // LERC
    EXPECT_TRUE(has(refusal(write("lerc.tif", bad.bytes())), "uses compression 34887"));
    bad = rgbTiff(4, 2);
    setEntry(bad, 262, 3, 1, 32844);   // LogL
    EXPECT_TRUE(has(refusal(write("logl.tif", bad.bytes())), "photometric interpretation 32844"));
    bad = rgbTiff(4, 2);
    setEntry(bad, 256, 3, 1, 40000);
    EXPECT_TRUE(has(refusal(write("wide.tif", bad.bytes())), "40000 x 2"));
    // An IPTC block (tag 33723) whose dataset runs past it: OpenImageIO's decode_iptc_iim
    // reads it as it did in a JPEG (docs/security.md).
    bad = rgbTiff(4, 2);
    const std::string iptc = bytes({0x1C, 0x02, 0x78, 0x00, 0x40}) + "short";
    bad.extra += iptc;
    setEntry(bad, 33723, 7, static_cast<std::uint32_t>(iptc.size()), 0);
    for (auto& e : bad.entries)
        if (std::get<0>(e) == 33723) std::get<3>(e) = bad.extraAt() + 6;
    EXPECT_TRUE(has(refusal(write("iptc.tif", bad.bytes())), "IPTC metadata (tag 33723)"));
    // Big-endian files are walked in their byte order.
    TiffFile m = rgbTiff(4, 2);
    m.bigEndian = true;
    m.extra = be(8, 2) + be(8, 2) + be(8, 2);
    EXPECT_EQ(readStoredImage(write("be.tif", m.bytes())).width, 4);
}

TEST_F(TextureChecks, JpegExifDirectoriesStayInsideTheirSegment) {
    const std::string jpeg = test::readFileBytes(corpus("checker.jpg"));
    ASSERT_GT(jpeg.size(), 2u);
    // APP1 "Exif\0\0" then a TIFF structure: one directory with one ASCII entry
    // (ImageDescription) whose 12 bytes are at `valueAt`.
    const auto withExif = [&](std::uint32_t valueAt, std::uint32_t next) {
        std::string tiff = std::string("II*\0", 4) + le(8, 4) + le(1, 2) + le(270, 2) + le(2, 2) + le(12, 4) +
                           le(valueAt, 4) + le(next, 4) + "hello world";
        tiff += '\0';
        const std::string data = std::string("Exif\0\0", 6) + tiff;
        return jpeg.substr(0, 2) + "\xFF\xE1" + be(static_cast<std::uint32_t>(data.size() + 2), 2) + data + jpeg.substr(2);
    };
    EXPECT_EQ(readStoredImage(write("ok.jpg", withExif(26, 0))).width, 8);
    EXPECT_TRUE(has(refusal(write("value.jpg", withExif(4000, 0))), "EXIF metadata (APP1 segment at byte 2)'s tag 270"));
    EXPECT_TRUE(has(refusal(write("next.jpg", withExif(26, 9000))), "names a directory at byte"));
}

// An image held in memory (one embedded in a mesh file) goes through the same checks and
// the same decoder as a file: every image of the fuzz corpus, good or damaged, reads to the
// same pixels or is refused with the same message, naming the mesh file and the place given.
TEST_F(TextureChecks, ImagesInMemoryAreCheckedAndReadAsFilesAre) {
    int files = 0, refused = 0;
    for (const auto& e : fs::directory_iterator(corpus("checker.png").parent_path())) {
        if (!e.is_regular_file()) continue;
        ++files;
        const fs::path p = e.path();
        SCOPED_TRACE(p.filename().string());
        const std::string data = test::readFileBytes(p);
        const std::string format = p.extension() == ".tga" ? "tga" : "";
        std::string fileWhy, memoryWhy;
        StoredImage fromFile, fromMemory;
        try {
            fromFile = readStoredImage(p);
        } catch (const InputError& err) {
            fileWhy = err.diagnostics().front().message;
        }
        try {
            fromMemory = readStoredImage(data, format, "kit.glb", "images[3].bufferView");
        } catch (const InputError& err) {
            EXPECT_EQ(err.diagnostics().front().file, "kit.glb");
            EXPECT_EQ(err.diagnostics().front().where, "images[3].bufferView");
            memoryWhy = err.diagnostics().front().message;
        }
        if (!fileWhy.empty()) ++refused;
        EXPECT_EQ(memoryWhy.empty(), fileWhy.empty()) << "file: " << fileWhy << "\nmemory: " << memoryWhy;
        // The checks' own refusals read alike (the decoder's messages may name the source).
        if (fileWhy.rfind("cannot read image: ", 0) == 0 && fileWhy.find(p.string()) == std::string::npos) {
            EXPECT_EQ(memoryWhy, fileWhy);
        }
        // What the checks refuse without decoding is refused from the file too.
        if (const std::string why = imageBytesProblem(data, format); !why.empty()) {
            EXPECT_TRUE(has(memoryWhy, why)) << memoryWhy;
            EXPECT_FALSE(fileWhy.empty());
        }
        EXPECT_EQ(fromMemory.width, fromFile.width);
        EXPECT_EQ(fromMemory.height, fromFile.height);
        EXPECT_EQ(fromMemory.channels, fromFile.channels);
        EXPECT_TRUE(fromMemory.pixels == fromFile.pixels);
    }
    EXPECT_GE(files, 15);
    EXPECT_GE(refused, 5);
    // What is no image at all, and an empty one.
    EXPECT_TRUE(has(imageBytesProblem("GIF89a\x01\x00\x01\x00", "gif"), "not a PNG, JPEG, TIFF, OpenEXR, BMP, HDR or TGA image"));
    EXPECT_TRUE(has(imageBytesProblem("", "png"), "empty"));
}
