// Output patterns and image files: names, padding, colour encoding, atomic writes.
#include <cmath>
#include <filesystem>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "glint/bake/pattern.hpp"
#include "glint/error.hpp"
#include "glint/io/image.hpp"
#include "test_support.hpp"

using namespace glint;
namespace fs = std::filesystem;

TEST(Pattern, ExpandsFaceAndPaddedFrame) {
    const auto p = OutputPattern::parse("out/hair_{face}.####.png");
    EXPECT_TRUE(p.hasFace());
    EXPECT_EQ(p.padding(), 4);
    EXPECT_EQ(p.expand(1, CubeFace::PX), "out/hair_px.0001.png");
    EXPECT_EQ(p.expand(1001, CubeFace::NZ), "out/hair_nz.1001.png");
    EXPECT_EQ(p.expand(123456, CubeFace::PY), "out/hair_py.123456.png");
    EXPECT_EQ(p.expand(-5, CubeFace::NY), "out/hair_ny.-0005.png");
    EXPECT_EQ(OutputPattern::parse("a_%04d_{face}.exr").expand(7, CubeFace::NX), "a_0007_nx.exr");
    EXPECT_EQ(OutputPattern::parse("a_%d.exr").expand(7), "a_7.exr");
    EXPECT_EQ(OutputPattern::parse("100%%_{face}.png").expand(3, CubeFace::PZ), "100%_pz.png");
    const auto still = OutputPattern::parse("{face}.png");
    EXPECT_FALSE(still.hasFrame());
    EXPECT_EQ(still.expand(9, CubeFace::PY), "py.png");
}

TEST(Pattern, RejectsBadPatternsNamingTheOption) {
    for (const char* bad : {"", "a_##_##.png", "a_%04x.png", "a_{frame}.png", "a_{face.png", "a_%04d_#.png"}) {
        try {
            (void)OutputPattern::parse(bad, "--out");
            ADD_FAILURE() << "accepted '" << bad << "'";
        } catch (const InputError& e) {
            EXPECT_EQ(e.diagnostics().at(0).where, "--out") << bad;
        }
    }
}

TEST(Image, PngIsSrgbUnpremultipliedAndAtomic) {
    const fs::path dir = test::scratchDir("image_png");
    const float px[] = {0.5f, 0.25f, 0.0f, 0.5f,    // half-covered: straight colour (1, 0.5, 0)
                        0.0f, 0.0f, 0.0f, 0.0f,
                        0.2140411f, 0.2140411f, 0.2140411f, 1.0f,   // linear 0.214 = sRGB 0.5
                        2.0f, 1.0f, 1.0f, 1.0f};
    writeImage(dir / "a.png", 2, 2, px, ImageWriteOptions::defaultsFor(ImageFormat::Png));
    const StoredImage img = readStoredImage(dir / "a.png");
    ASSERT_EQ(img.width, 2);
    ASSERT_EQ(img.channels, 4);
    EXPECT_NEAR(img.at(0, 0, 0), 1.0f, 1e-6);
    EXPECT_NEAR(img.at(0, 0, 1), static_cast<float>(srgbEncode(0.5)), 0.5f / 255);
    EXPECT_NEAR(img.at(0, 0, 3), 0.5f, 0.51f / 255);
    EXPECT_NEAR(img.at(0, 1, 0), 0.5f, 0.6f / 255);
    EXPECT_EQ(img.at(1, 1, 0), 1.0f);   // clamped
    EXPECT_EQ(img.colorSpace, "sRGB");
    int files = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++files;
    EXPECT_EQ(files, 1) << "temporary file left behind";
}

TEST(Image, ExrKeepsLinearPremultipliedHdr) {
    const fs::path dir = test::scratchDir("image_exr");
    const float px[] = {3.5f, 0.25f, 0.125f, 0.5f};
    ImageWriteOptions o = ImageWriteOptions::defaultsFor(ImageFormat::Exr);
    o.depth = SampleDepth::Float;
    writeImage(dir / "a.exr", 1, 1, px, o);
    const StoredImage img = readStoredImage(dir / "a.exr");
    EXPECT_EQ(img.at(0, 0, 0), 3.5f);
    EXPECT_EQ(img.at(0, 0, 3), 0.5f);
    writeImage(dir / "b.tif", 1, 1, px, {ImageFormat::Tiff, SampleDepth::U16, ColorEncoding::Linear, {}});
    const StoredImage t = readStoredImage(dir / "b.tif");
    EXPECT_NEAR(t.at(0, 0, 1), 0.5f, 1.0f / 65535);
}

TEST(Image, FailedWritesLeaveNothing) {
    const fs::path dir = test::scratchDir("image_fail");
    const float px[] = {0, 0, 0, 0};
    EXPECT_THROW(writeImage(dir / "missing" / "a.png", 1, 1, px, ImageWriteOptions::defaultsFor(ImageFormat::Png)),
                 RuntimeFailure);
    EXPECT_THROW(writeImage(dir / "a.exr", 1, 1, px, {ImageFormat::Exr, SampleDepth::U8, ColorEncoding::Linear, {}}),
                 RuntimeFailure);
    EXPECT_TRUE(fs::is_empty(dir));
    EXPECT_EQ(formatFromExtension("x/y.TIFF"), ImageFormat::Tiff);
    EXPECT_FALSE(formatFromExtension("x/y.jpg"));
}

TEST(Image, IntegerCodesAreTheRoundedSrgbEncoding) {
    const fs::path dir = test::scratchDir("image_ramp");
    constexpr int kW = 4096;
    std::vector<float> ramp(kW * 4);
    for (int i = 0; i < kW; ++i) {
        const float v = static_cast<float>(i) / (kW - 1);
        ramp[static_cast<std::size_t>(i) * 4 + 0] = v;          // opaque: colour as is
        ramp[static_cast<std::size_t>(i) * 4 + 1] = v * 0.5f;   // half as bright
        ramp[static_cast<std::size_t>(i) * 4 + 2] = 0.0f;
        ramp[static_cast<std::size_t>(i) * 4 + 3] = 1.0f;
    }
    for (const auto& [depth, maxCode] : {std::pair{SampleDepth::U8, 255.0}, std::pair{SampleDepth::U16, 65535.0}}) {
        writeImage(dir / "ramp.png", kW, 1, ramp.data(), {ImageFormat::Png, depth, ColorEncoding::Srgb, {}});
        const StoredImage img = readStoredImage(dir / "ramp.png");
        int off = 0;
        for (int i = 0; i < kW; ++i)
            for (int c = 0; c < 2; ++c) {
                const double v = ramp[static_cast<std::size_t>(i) * 4 + static_cast<std::size_t>(c)];
                const double want = std::round(srgbEncode(v) * maxCode);
                const double got = std::round(static_cast<double>(img.at(i, 0, c)) * maxCode);
                ASSERT_LE(std::abs(got - want), 1.0) << i;
                off += got != want;
            }
        EXPECT_LE(off, 2) << "codes off by one (ties at exact half steps only)";
    }
}
