// Cube-map layouts (glint/bake/layout.hpp), written to disk, read back and held to the
// conventions of docs/layouts.md direction by direction. The directions a layout's pixels
// stand for are computed here from the documented conventions (the OpenGL face table of
// docs/conventions.md, OpenEXR's ImfEnvmap formulas), not from the arrangement code.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <OpenImageIO/imageio.h>

#include "glint/bake/baker.hpp"
#include "glint/bake/direction_table.hpp"
#include "glint/bake/layout.hpp"
#include "glint/io/image.hpp"
#include "glint/math/cube.hpp"
#include "glint/math/texture_space.hpp"
#include "test_support.hpp"

using namespace glint;

namespace {


// [SECTION] the documented conventions

// OpenGL face orientation (docs/conventions.md): s left to right, t top to bottom.
glm::dvec3 glDirection(CubeFace f, double s, double t) {
    const double sc = 2.0 * s - 1.0, tc = 2.0 * t - 1.0;
    switch (f) {
        case CubeFace::PX: return glm::normalize(glm::dvec3{1.0, -tc, -sc});
        case CubeFace::NX: return glm::normalize(glm::dvec3{-1.0, -tc, sc});
        case CubeFace::PY: return glm::normalize(glm::dvec3{sc, 1.0, tc});
        case CubeFace::NY: return glm::normalize(glm::dvec3{sc, -1.0, -tc});
        case CubeFace::PZ: return glm::normalize(glm::dvec3{sc, -tc, 1.0});
        case CubeFace::NZ: return glm::normalize(glm::dvec3{-sc, -tc, -1.0});
    }
    return {};
}

glm::dvec3 glTexel(CubeFace f, int n, int column, int row) {
    return glDirection(f, (column + 0.5) / n, (row + 0.5) / n);
}

// OpenEXR's cube face (ImfEnvmap.cpp, Imf::CubeMap::direction and pixelPosition): face f
// is rows [f N, f N + N) of an N x 6N image; with a = 2x/(N-1) - 1 and b = 2y/(N-1) - 1
// for the pixel (x, y) inside it, the direction is
//   +X (1, -b, a)   -X (-1, -b, -a)   +Y (a, 1, -b)   -Y (a, -1, b)   +Z (-a, -b, 1)   -Z (a, -b, -1).
// OpenEXR's samples lie on the face edges (spacing 2/(N-1)); `inset` pulls them in so
// that an edge sample stays on its own face.
glm::dvec3 exrDirection(CubeFace f, int n, int x, int y, double inset = 1.0 - 1e-9) {
    const double a = (2.0 * x / (n - 1) - 1.0) * inset, b = (2.0 * y / (n - 1) - 1.0) * inset;
    switch (f) {
        case CubeFace::PX: return glm::normalize(glm::dvec3{1.0, -b, a});
        case CubeFace::NX: return glm::normalize(glm::dvec3{-1.0, -b, -a});
        case CubeFace::PY: return glm::normalize(glm::dvec3{a, 1.0, -b});
        case CubeFace::NY: return glm::normalize(glm::dvec3{a, -1.0, b});
        case CubeFace::PZ: return glm::normalize(glm::dvec3{-a, -b, 1.0});
        case CubeFace::NZ: return glm::normalize(glm::dvec3{a, -b, -1.0});
    }
    return {};
}

// OpenEXR's lat-long (docs/conventions.md): longitude pi (1 - 2x/(W-1)), latitude pi (0.5 - y/(H-1)).
glm::dvec2 exrLatLong(int w, int h, int x, int y) {
    return {kPi * (1.0 - 2.0 * x / (w - 1)), kPi * (0.5 - static_cast<double>(y) / (h - 1))};
}

constexpr std::optional<CubeFace> kEmpty = std::nullopt;

// The direction pixel (x, y) of image `image` stands for under a layout's documented
// convention; empty for the unused cells of the crosses.
std::optional<glm::dvec3> documentedDirection(CubeLayout layout, int n, int image, int x, int y) {
    using F = CubeFace;
    const int cx = x / n, cy = y / n, lx = x % n, ly = y % n;
    switch (layout) {
        case CubeLayout::Faces: return glTexel(kCubeFaces[static_cast<std::size_t>(image)], n, x, y);
        case CubeLayout::ExrCube: return exrDirection(kCubeFaces[static_cast<std::size_t>(cy)], n, lx, ly);
        case CubeLayout::Row: return glTexel(kCubeFaces[static_cast<std::size_t>(cx)], n, lx, ly);
        case CubeLayout::HCross: {
            const std::optional<CubeFace> grid[3][4] = {{kEmpty, F::PY, kEmpty, kEmpty},
                                                        {F::NX, F::PZ, F::PX, F::NZ},
                                                        {kEmpty, F::NY, kEmpty, kEmpty}};
            const auto f = grid[cy][cx];
            if (!f) return std::nullopt;
            return glTexel(*f, n, lx, ly);
        }
        case CubeLayout::VCross: {
            const std::optional<CubeFace> grid[4][3] = {
                {kEmpty, F::PY, kEmpty}, {F::NX, F::PZ, F::PX}, {kEmpty, F::NY, kEmpty}, {kEmpty, F::NZ, kEmpty}};
            const auto f = grid[cy][cx];
            if (!f) return std::nullopt;
            if (*f == F::NZ) return glTexel(*f, n, n - 1 - lx, n - 1 - ly);   // turned 180 degrees
            return glTexel(*f, n, lx, ly);
        }
        case CubeLayout::LatLong: break;
    }
    ADD_FAILURE() << "no cube texels in " << layoutName(layout);
    return std::nullopt;
}

double angleBetween(const glm::dvec3& a, const glm::dvec3& b) {
    return std::acos(std::clamp(glm::dot(glm::normalize(a), glm::normalize(b)), -1.0, 1.0));
}

constexpr CubeLayout kArranged[] = {CubeLayout::Faces, CubeLayout::ExrCube, CubeLayout::HCross, CubeLayout::VCross,
                                    CubeLayout::Row};

// [SECTION] test content

// Each texel holds its own direction: RGB = texelDirection, A = 1.
CubeMapImage directionCube(int n) {
    CubeMapImage cube;
    cube.size = n;
    for (const CubeFace f : kCubeFaces)
        for (int r = 0; r < n; ++r)
            for (int c = 0; c < n; ++c) {
                const glm::dvec3 d = texelDirection(f, n, c, r);
                cube.rgba.insert(cube.rgba.end(), {static_cast<float>(d.x), static_cast<float>(d.y),
                                                   static_cast<float>(d.z), 1.0f});
            }
    return cube;
}

Outline polygon(std::initializer_list<glm::dvec2> pts) {
    Outline o;
    for (const auto& p : pts) o.points.push_back({p, 1.0, false});
    return o;
}

LayerSpec layer(Outline o, glm::dvec3 color) {
    LayerSpec l;
    l.name = "test";
    l.shape.outlines.push_back(std::move(o));
    l.color = color;
    l.softness = 0.01;
    return l;
}

// A sphere with a lopsided shape on every face, so that a face mirrored or turned in
// any layout shows different values: an L on +Z, a disc off the centre of +X, triangles
// on -X, -Z (across the u seam), +Y and -Y.
SphereSpec asymmetricSphere() {
    Outline disc;
    for (int i = 0; i < 24; ++i) {
        const double a = 2.0 * kPi * i / 24.0;
        disc.points.push_back({{0.78 + 0.04 * std::cos(a), 0.42 + 0.08 * std::sin(a)}, 1.0, false});
    }
    SphereSpec s;
    s.origin = {0.0, 1.5, 0.0};
    s.layers = {
        layer(polygon({{0.42, 0.45}, {0.55, 0.45}, {0.55, 0.50}, {0.47, 0.50}, {0.47, 0.62}, {0.42, 0.62}}), {1, 0, 0}),
        layer(std::move(disc), {0, 1, 0}),
        layer(polygon({{0.18, 0.55}, {0.30, 0.55}, {0.18, 0.68}}), {0, 0, 1}),
        layer(polygon({{0.96, 0.36}, {1.07, 0.36}, {0.96, 0.47}}), {1, 1, 0}),
        layer(polygon({{0.55, 0.80}, {0.70, 0.80}, {0.70, 0.92}}), {0, 1, 1}),
        layer(polygon({{0.05, 0.10}, {0.20, 0.10}, {0.05, 0.20}}), {1, 0, 1}),
    };
    return s;
}

SceneSpec testScene() {
    SceneSpec s;
    s.eye = {0.5, 2.0, 4.0};
    s.light = Light::point({2, 4, 3});
    return s;
}

glm::vec4 stored(const StoredImage& img, int x, int y) {
    return {img.at(x, y, 0), img.at(x, y, 1), img.at(x, y, 2), img.at(x, y, 3)};
}

std::filesystem::path writeLayoutImage(const std::filesystem::path& dir, CubeLayout layout, const LayoutImage& li,
                                       ImageWriteOptions o) {
    const std::string token = li.face ? "." + std::string(faceToken(*li.face)) : std::string();
    const std::filesystem::path p =
        dir / (std::string(layoutName(layout)) + token + "." + std::string(formatName(o.format)));
    o.attributes = layoutAttributes(layout, o.format);
    writeImage(p, li.image.width, li.image.height, li.image.rgba.data(), o);
    return p;
}

ImageWriteOptions exrFloat() {
    ImageWriteOptions o = ImageWriteOptions::defaultsFor(ImageFormat::Exr);
    o.depth = SampleDepth::Float;
    return o;
}

// The value of OpenEXR header attribute `name` of type `type`, read from the file's bytes
// (magic, version, then name\0 type\0 int32 size, value, ... up to an empty name).
std::optional<std::string> exrHeaderAttribute(const std::filesystem::path& p, const std::string& name,
                                              const std::string& type) {
    std::ifstream in(p, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (bytes.size() < 8 || bytes.compare(0, 4, "\x76\x2f\x31\x01") != 0) return std::nullopt;
    std::size_t at = 8;
    const auto cstring = [&](std::string& out) {
        const std::size_t end = bytes.find('\0', at);
        if (end == std::string::npos) return false;
        out = bytes.substr(at, end - at);
        at = end + 1;
        return true;
    };
    while (true) {
        std::string n, t;
        if (!cstring(n) || n.empty() || !cstring(t) || at + 4 > bytes.size()) return std::nullopt;
        std::uint32_t size = 0;
        for (int i = 3; i >= 0; --i) size = size << 8 | static_cast<unsigned char>(bytes[at + static_cast<std::size_t>(i)]);
        at += 4;
        if (at + size > bytes.size()) return std::nullopt;
        if (n == name && t == type) return bytes.substr(at, size);
        at += size;
    }
}

}  // namespace

// [SECTION] names, sizes, attributes

TEST(Layout, NamesSizesAndAttributes) {
    for (const CubeLayout l : kCubeLayouts) EXPECT_EQ(layoutFromName(layoutName(l)), l);
    EXPECT_EQ(layoutFromName("exr-cube"), CubeLayout::ExrCube);
    EXPECT_EQ(layoutFromName("hcross"), CubeLayout::HCross);
    EXPECT_EQ(layoutFromName("latlong"), CubeLayout::LatLong);
    EXPECT_EQ(layoutFromName("HCross"), std::nullopt);
    EXPECT_EQ(layoutFromName("cross"), std::nullopt);
    EXPECT_EQ(layoutFromName(""), std::nullopt);
    EXPECT_EQ(layoutNameList(), "faces, exr-cube, hcross, vcross, row, latlong");

    EXPECT_TRUE(layoutNeedsFaceToken(CubeLayout::Faces));
    for (const CubeLayout l : kCubeLayouts)
        if (l != CubeLayout::Faces) {
            EXPECT_FALSE(layoutNeedsFaceToken(l)) << layoutName(l);
        }

    const auto size = [](CubeLayout l) {
        const LayoutSize s = layoutSize(l, 32);
        return std::vector<int>{s.images, s.width, s.height};
    };
    EXPECT_EQ(size(CubeLayout::Faces), (std::vector<int>{6, 32, 32}));
    EXPECT_EQ(size(CubeLayout::ExrCube), (std::vector<int>{1, 32, 192}));
    EXPECT_EQ(size(CubeLayout::HCross), (std::vector<int>{1, 128, 96}));
    EXPECT_EQ(size(CubeLayout::VCross), (std::vector<int>{1, 96, 128}));
    EXPECT_EQ(size(CubeLayout::Row), (std::vector<int>{1, 192, 32}));
    EXPECT_EQ(size(CubeLayout::LatLong), (std::vector<int>{1, 128, 64}));

    using Attrs = std::vector<std::pair<std::string, std::string>>;
    EXPECT_EQ(layoutAttributes(CubeLayout::ExrCube, ImageFormat::Exr), (Attrs{{"textureformat", "CubeFace Environment"}}));
    EXPECT_EQ(layoutAttributes(CubeLayout::LatLong, ImageFormat::Exr), (Attrs{{"textureformat", "LatLong Environment"}}));
    EXPECT_TRUE(layoutAttributes(CubeLayout::ExrCube, ImageFormat::Png).empty());
    EXPECT_TRUE(layoutAttributes(CubeLayout::HCross, ImageFormat::Exr).empty());
    EXPECT_TRUE(layoutAttributes(CubeLayout::Faces, ImageFormat::Exr).empty());
}

TEST(Layout, LatLongIsNotArranged) {
    EXPECT_THROW((void)arrangeCube(CubeLayout::LatLong, directionCube(2)), std::invalid_argument);
    EXPECT_THROW((void)layoutSource(CubeLayout::LatLong, 2, 0, 0, 0), std::invalid_argument);
    EXPECT_THROW((void)layoutSource(CubeLayout::HCross, 2, 0, 8, 0), std::invalid_argument);
    EXPECT_THROW((void)layoutSource(CubeLayout::Faces, 2, 6, 0, 0), std::invalid_argument);
    EXPECT_THROW((void)arrangeCube(CubeLayout::Row, CubeMapImage{}), std::invalid_argument);
}

TEST(Layout, SourceIsTheInverseOfTheArrangement) {
    for (const int n : {1, 2, 5})
        for (const CubeLayout l : kArranged) {
            const CubeMapImage cube = directionCube(n);
            const std::vector<LayoutImage> images = arrangeCube(l, cube);
            const LayoutSize size = layoutSize(l, n);
            ASSERT_EQ(static_cast<int>(images.size()), size.images);
            std::vector<int> shown(6 * static_cast<std::size_t>(n * n), 0);
            for (int i = 0; i < size.images; ++i) {
                const RgbaImage& img = images[static_cast<std::size_t>(i)].image;
                ASSERT_EQ(img.width, size.width);
                ASSERT_EQ(img.height, size.height);
                EXPECT_EQ(images[static_cast<std::size_t>(i)].face,
                          l == CubeLayout::Faces ? std::optional(kCubeFaces[static_cast<std::size_t>(i)]) : std::nullopt);
                for (int y = 0; y < img.height; ++y)
                    for (int x = 0; x < img.width; ++x) {
                        const std::optional<CubeTexel> t = layoutSource(l, n, i, x, y);
                        const glm::vec4 want = t ? cube.texel(t->face, t->column, t->row) : glm::vec4(0.0f);
                        ASSERT_EQ(img.pixel(x, y), want) << layoutName(l) << " n=" << n << " (" << x << "," << y << ")";
                        if (t) ++shown[static_cast<std::size_t>((static_cast<int>(t->face) * n + t->row) * n + t->column)];
                    }
            }
            for (const int count : shown) ASSERT_EQ(count, 1) << layoutName(l) << ": every texel shown once";
        }
}

// The overload for a cube that is not needed afterwards (bake_job's: exr-cube takes over
// the cube's buffer, faces are copied without zeroing) gives the same images, at even
// and odd sizes (the middle row and column of a mirrored odd face stay in place).
TEST(Layout, ArrangingATemporaryCubeGivesTheSameImages) {
    for (const int n : {1, 2, 5, 8})
        for (const CubeLayout l : kArranged) {
            const CubeMapImage cube = directionCube(n);
            const std::vector<LayoutImage> want = arrangeCube(l, cube);
            CubeMapImage temporary = cube;
            const float* buffer = temporary.rgba.data();
            const std::vector<LayoutImage> got = arrangeCube(l, std::move(temporary));
            ASSERT_EQ(got.size(), want.size()) << layoutName(l);
            for (std::size_t i = 0; i < got.size(); ++i) {
                EXPECT_EQ(got[i].face, want[i].face) << layoutName(l);
                EXPECT_EQ(got[i].image.width, want[i].image.width) << layoutName(l);
                EXPECT_EQ(got[i].image.height, want[i].image.height) << layoutName(l);
                EXPECT_TRUE(got[i].image.rgba == want[i].image.rgba) << layoutName(l) << " n=" << n << " image " << i;
            }
            if (l == CubeLayout::ExrCube) {
                EXPECT_EQ(got.front().image.rgba.data(), buffer) << "exr-cube keeps the buffer";
            }
        }
}

// [SECTION] written, read back, direction by direction

TEST(Layout, EveryLayoutWrittenAndReadBackShowsTheDocumentedDirections) {
    const int n = 16;
    const double texelAngle = (kPi / 2.0) / n;
    const CubeMapImage cube = directionCube(n);
    const auto dir = test::scratchDir("layout_directions");
    for (const CubeLayout l : kArranged) {
        const std::vector<LayoutImage> images = arrangeCube(l, cube);
        for (std::size_t i = 0; i < images.size(); ++i) {
            const StoredImage img = readStoredImage(writeLayoutImage(dir, l, images[i], exrFloat()));
            const LayoutSize size = layoutSize(l, n);
            ASSERT_EQ(img.width, size.width);
            ASSERT_EQ(img.height, size.height);
            ASSERT_EQ(img.channels, 4);
            int used = 0;
            for (int y = 0; y < img.height; ++y)
                for (int x = 0; x < img.width; ++x) {
                    const glm::vec4 p = stored(img, x, y);
                    const std::optional<glm::dvec3> want = documentedDirection(l, n, static_cast<int>(i), x, y);
                    if (!want) {
                        ASSERT_EQ(p, glm::vec4(0.0f)) << layoutName(l) << " empty cell (" << x << "," << y << ")";
                        continue;
                    }
                    ++used;
                    const glm::dvec3 got{p.x, p.y, p.z};
                    ASSERT_EQ(p.w, 1.0f);
                    // The texel in the documented direction is the one stored there...
                    const CubeTexel t = texelOf(*want, n);
                    ASSERT_LT(glm::length(got - texelDirection(t.face, n, t.column, t.row)), 1e-6)
                        << layoutName(l) << " (" << x << "," << y << ")";
                    // ... and it is less than a texel away (OpenEXR samples on the face edges).
                    ASSERT_LT(angleBetween(got, *want), l == CubeLayout::ExrCube ? 0.5 * texelAngle : 1e-6)
                        << layoutName(l) << " (" << x << "," << y << ")";
                }
            EXPECT_EQ(used, l == CubeLayout::Faces ? n * n : 6 * n * n);
        }
    }
}

TEST(Layout, PngHorizontalCrossReadsBackWithTransparentEmptyCells) {
    const int n = 8;
    CubeMapImage cube = directionCube(n);
    for (std::size_t i = 0; i < cube.rgba.size(); i += 4)   // RGB (d + 1) / 2, within [0, 1] for PNG
        for (std::size_t c = 0; c < 3; ++c) cube.rgba[i + c] = 0.5f * (cube.rgba[i + c] + 1.0f);
    const std::vector<LayoutImage> images = arrangeCube(CubeLayout::HCross, cube);
    ASSERT_EQ(images.size(), 1u);
    ImageWriteOptions o = ImageWriteOptions::defaultsFor(ImageFormat::Png);
    o.depth = SampleDepth::U16;
    o.encoding = ColorEncoding::Linear;
    const StoredImage img =
        readStoredImage(writeLayoutImage(test::scratchDir("layout_png"), CubeLayout::HCross, images[0], o));
    ASSERT_EQ(img.width, 4 * n);
    ASSERT_EQ(img.height, 3 * n);
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) {
            const std::optional<glm::dvec3> want = documentedDirection(CubeLayout::HCross, n, 0, x, y);
            const glm::vec4 p = stored(img, x, y);
            if (!want) {
                ASSERT_EQ(p.w, 0.0f) << "(" << x << "," << y << ")";
                continue;
            }
            ASSERT_EQ(p.w, 1.0f);
            const glm::dvec3 got = 2.0 * glm::dvec3{p.x, p.y, p.z} - 1.0;
            ASSERT_LT(glm::length(got - *want), 1e-4) << "(" << x << "," << y << ")";
        }
}

TEST(Layout, BakedSphereInEveryLayoutMatchesTheCubeDirectionByDirection) {
    const int n = 12;
    const SphereSpec sphere = asymmetricSphere();
    const SceneSpec scene = testScene();
    Baker baker({2, 0});
    const CubeMapImage cube = baker.bakeCube(sphere, scene, n);

    // Every face is lopsided both ways, so a mirrored or turned face would not match.
    for (const CubeFace f : kCubeFaces) {
        int lit = 0, unlikeMirrorX = 0, unlikeMirrorY = 0;
        for (int r = 0; r < n; ++r)
            for (int c = 0; c < n; ++c) {
                lit += cube.texel(f, c, r).w > 0.01f;
                unlikeMirrorX += cube.texel(f, c, r) != cube.texel(f, n - 1 - c, r);
                unlikeMirrorY += cube.texel(f, c, r) != cube.texel(f, c, n - 1 - r);
            }
        EXPECT_GT(lit, 2) << faceToken(f);
        EXPECT_GT(unlikeMirrorX, 2) << faceToken(f);
        EXPECT_GT(unlikeMirrorY, 2) << faceToken(f);
    }

    const auto dir = test::scratchDir("layout_baked");
    for (const CubeLayout l : kArranged) {
        const std::vector<LayoutImage> images = arrangeCube(l, cube);
        for (std::size_t i = 0; i < images.size(); ++i) {
            const StoredImage img = readStoredImage(writeLayoutImage(dir, l, images[i], exrFloat()));
            int lit = 0;
            for (int y = 0; y < img.height; ++y)
                for (int x = 0; x < img.width; ++x) {
                    const std::optional<glm::dvec3> d = documentedDirection(l, n, static_cast<int>(i), x, y);
                    const CubeTexel t = d ? texelOf(*d, n) : CubeTexel{};
                    const glm::vec4 want = d ? cube.texel(t.face, t.column, t.row) : glm::vec4(0.0f);
                    ASSERT_EQ(stored(img, x, y), want) << layoutName(l) << " (" << x << "," << y << ")";
                    lit += want.w > 0.01f;
                }
            EXPECT_GT(lit, 0) << layoutName(l);
        }
    }

    // latlong: baked directly at 4N x 2N, each pixel against the bake evaluated at the
    // direction OpenEXR's lat-long convention gives it.
    const LayoutSize ls = layoutSize(CubeLayout::LatLong, n);
    const RgbaImage lat = baker.bakeLatLong(sphere, scene, ls.width, ls.height);
    ImageWriteOptions o = exrFloat();
    o.attributes = layoutAttributes(CubeLayout::LatLong, ImageFormat::Exr);
    const auto latPath = dir / "latlong.exr";
    writeImage(latPath, lat.width, lat.height, lat.rgba.data(), o);
    const StoredImage img = readStoredImage(latPath);
    ASSERT_EQ(img.width, 4 * n);
    ASSERT_EQ(img.height, 2 * n);
    std::vector<double> us, vs;
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) {
            const glm::dvec2 ll = exrLatLong(img.width, img.height, x, y);
            const glm::dvec3 d{std::sin(ll.x) * std::cos(ll.y), std::sin(ll.y), std::cos(ll.x) * std::cos(ll.y)};
            const glm::dvec2 uv = uvFromDirection(d);
            const bool pole = std::abs(std::abs(ll.y) - kPi / 2) < 1e-9;   // u from the longitude there
            us.push_back(wrapU(pole ? 0.5 + ll.x / (2.0 * kPi) : uv.x));
            vs.push_back(uv.y);
        }
    const DirectionTable table(img.width, us, vs);
    std::vector<float> direct(static_cast<std::size_t>(table.pixelCount()) * 4);
    baker.bakeInto(table, ls.height, sphere, scene, direct.data());
    int lit = 0;
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) {
            const std::size_t k = (static_cast<std::size_t>(y) * static_cast<std::size_t>(img.width) + static_cast<std::size_t>(x)) * 4;
            for (int c = 0; c < 4; ++c)
                ASSERT_NEAR(img.at(x, y, c), direct[k + static_cast<std::size_t>(c)], 1e-4) << "latlong (" << x << "," << y << ")";
            lit += direct[k + 3] > 0.01f;
        }
    EXPECT_GT(lit, 10);
}

TEST(Layout, ExrHeadersSayWhichEnvironmentMap) {
    const auto dir = test::scratchDir("layout_header");
    const std::vector<float> pixels(4 * 4 * 24, 0.25f);
    struct Case {
        CubeLayout layout;
        int w, h;
        char envmap;            // OpenEXR's Envmap: 0 latlong, 1 cube
        const char* textureformat;
    };
    for (const Case& c : {Case{CubeLayout::ExrCube, 4, 24, 1, "CubeFace Environment"},
                          Case{CubeLayout::LatLong, 8, 4, 0, "LatLong Environment"}}) {
        ImageWriteOptions o = ImageWriteOptions::defaultsFor(ImageFormat::Exr);
        o.attributes = layoutAttributes(c.layout, ImageFormat::Exr);
        const auto p = dir / (std::string(layoutName(c.layout)) + ".exr");
        writeImage(p, c.w, c.h, pixels.data(), o);
        EXPECT_EQ(exrHeaderAttribute(p, "envmap", "envmap"), std::string(1, c.envmap)) << layoutName(c.layout);
        auto in = OIIO::ImageInput::open(p.string());
        ASSERT_TRUE(in);
        EXPECT_EQ(in->spec().get_string_attribute("textureformat"), c.textureformat);
    }
    // No envmap attribute on the other layouts.
    ImageWriteOptions o = ImageWriteOptions::defaultsFor(ImageFormat::Exr);
    o.attributes = layoutAttributes(CubeLayout::HCross, ImageFormat::Exr);
    writeImage(dir / "hcross.exr", 4, 3, pixels.data(), o);
    EXPECT_EQ(exrHeaderAttribute(dir / "hcross.exr", "envmap", "envmap"), std::nullopt);
    EXPECT_TRUE(exrHeaderAttribute(dir / "hcross.exr", "channels", "chlist").has_value());   // the reader works
}

// OpenEXR's own exrenvmap (package openexr) resamples our exr-cube into a lat-long and
// our lat-long into a cube: both agree with our bakes, and not with their mirror images.
TEST(Layout, OpenExrEnvmapToolReadsOurExrCubeAndLatLong) {
    if (std::system("command -v exrenvmap > /dev/null 2>&1") != 0) GTEST_SKIP() << "exrenvmap (package openexr) not installed";
    const int n = 32;
    const SphereSpec sphere = asymmetricSphere();
    const SceneSpec scene = testScene();
    Baker baker({2, 0});
    const RgbaImage cube = arrangeCube(CubeLayout::ExrCube, baker.bakeCube(sphere, scene, n)).front().image;
    const LayoutSize ls = layoutSize(CubeLayout::LatLong, n);
    const RgbaImage lat = baker.bakeLatLong(sphere, scene, ls.width, ls.height);
    const auto dir = test::scratchDir("layout_exrenvmap");
    ImageWriteOptions o = exrFloat();
    o.attributes = layoutAttributes(CubeLayout::ExrCube, ImageFormat::Exr);
    writeImage(dir / "cube.exr", cube.width, cube.height, cube.rgba.data(), o);
    o.attributes = layoutAttributes(CubeLayout::LatLong, ImageFormat::Exr);
    writeImage(dir / "lat.exr", lat.width, lat.height, lat.rgba.data(), o);
    const std::string d = "'" + dir.string() + "/";
    // No -ci / -li: exrenvmap goes by the envmap attribute.
    ASSERT_EQ(std::system(("exrenvmap -l -w " + std::to_string(ls.width) + " -f 0.5 3 " + d + "cube.exr' " + d +
                           "cube_as_lat.exr' > /dev/null 2>&1").c_str()), 0);
    ASSERT_EQ(std::system(("exrenvmap -c -w " + std::to_string(n) + " -f 0.5 3 " + d + "lat.exr' " + d +
                           "lat_as_cube.exr' > /dev/null 2>&1").c_str()), 0);
    // Mean |alpha difference| against ours, ours mirrored left-right and ours mirrored top-bottom.
    const auto differences = [](const StoredImage& theirs, const RgbaImage& ours) {
        std::array<double, 3> sum{};
        const auto a = [&](int x, int y) { return static_cast<double>(ours.pixel(x, y).w); };
        for (int y = 0; y < ours.height; ++y)
            for (int x = 0; x < ours.width; ++x) {
                const double t = theirs.at(x, y, 3);
                sum[0] += std::abs(t - a(x, y));
                sum[1] += std::abs(t - a(ours.width - 1 - x, y));
                sum[2] += std::abs(t - a(x, ours.height - 1 - y));
            }
        for (double& v : sum) v /= ours.width * ours.height;
        return sum;
    };
    for (const auto& [file, ours] : {std::pair{"cube_as_lat.exr", &lat}, std::pair{"lat_as_cube.exr", &cube}}) {
        const StoredImage theirs = readStoredImage(dir / file);
        ASSERT_EQ(theirs.width, ours->width);
        ASSERT_EQ(theirs.height, ours->height);
        const std::array<double, 3> diff = differences(theirs, *ours);
        EXPECT_LT(diff[0], 0.01) << file;
        EXPECT_LT(diff[0], 0.2 * diff[1]) << file;
        EXPECT_LT(diff[0], 0.2 * diff[2]) << file;
    }
}

// [SECTION] the crosses join at their edges

TEST(Layout, CrossEdgesJoin) {
    const int n = 16;
    const double texelAngle = (kPi / 2.0) / n;
    // Largest angle between the directions of neighbouring used pixels, and how many
    // neighbour pairs straddle two different faces.
    const auto worstStep = [&](CubeLayout l, int& acrossFaces) {
        const LayoutSize s = layoutSize(l, n);
        double worst = 0.0;
        acrossFaces = 0;
        for (int y = 0; y < s.height; ++y)
            for (int x = 0; x < s.width; ++x) {
                const auto a = layoutSource(l, n, 0, x, y);
                if (!a) continue;
                for (const auto& [dx, dy] : {std::pair{1, 0}, std::pair{0, 1}}) {
                    if (x + dx >= s.width || y + dy >= s.height) continue;
                    const auto b = layoutSource(l, n, 0, x + dx, y + dy);
                    if (!b) continue;
                    acrossFaces += a->face != b->face;
                    worst = std::max(worst, angleBetween(texelDirection(a->face, n, a->column, a->row),
                                                         texelDirection(b->face, n, b->column, b->row)));
                }
            }
        return worst;
    };
    for (const CubeLayout l : {CubeLayout::HCross, CubeLayout::VCross}) {
        int across = 0;
        EXPECT_LT(worstStep(l, across), 2.0 * texelAngle) << layoutName(l);
        EXPECT_EQ(across, 5 * n) << layoutName(l) << ": five shared edges";
    }
    // The 6 x 1 row is a strip of faces, not a net: it does not join (the check can fail).
    int across = 0;
    EXPECT_GT(worstStep(CubeLayout::Row, across), 10.0 * texelAngle);
}

// [SECTION] the pictures of docs/layouts.md

namespace {

// A 3 x 5 pixel font for the face labels: '+', '-', 'X', 'Y', 'Z' (rows from the top).
const char* glyph(char c) {
    switch (c) {
        case '+': return "....#.###.#....";
        case '-': return "......###......";
        case 'X': return "#.##.#.#.#.##.#";
        case 'Y': return "#.##.#.#..#..#.";
        case 'Z': return "###..#.#.#..###";
    }
    return "...............";
}

void drawLabel(RgbaImage& img, int x0, int y0, const std::string& text, int scale) {
    const auto put = [&](int x, int y, float v) {
        if (x < 0 || y < 0 || x >= img.width || y >= img.height) return;
        float* p = &img.rgba[(static_cast<std::size_t>(y) * static_cast<std::size_t>(img.width) + static_cast<std::size_t>(x)) * 4];
        p[0] = p[1] = p[2] = v;
        p[3] = 1.0f;
    };
    for (int pass = 0; pass < 2; ++pass)   // a dark shadow, then the white letters
        for (std::size_t k = 0; k < text.size(); ++k) {
            const char* g = glyph(text[k]);
            for (int gy = 0; gy < 5; ++gy)
                for (int gx = 0; gx < 3; ++gx) {
                    if (g[gy * 3 + gx] != '#') continue;
                    for (int sy = 0; sy < scale; ++sy)
                        for (int sx = 0; sx < scale; ++sx) {
                            const int x = x0 + (static_cast<int>(k) * 4 + gx) * scale + sx, y = y0 + gy * scale + sy;
                            if (pass == 0) put(x + 1, y + 1, 0.0f);
                            else put(x, y, 1.0f);
                        }
                }
        }
}

std::string faceLabel(CubeFace f) {
    static const char* names[] = {"+X", "-X", "+Y", "-Y", "+Z", "-Z"};
    return names[static_cast<int>(f)];
}

// The diagram colour at direction d: its face's colour (X red, Y green, Z blue, the
// negative faces darker), lighter above the equator, with 30-degree grid lines, the
// equator dark and the front meridian (+Z, longitude 0) white; `highlight` on top.
glm::vec4 diagramColour(const glm::dvec3& d, double lineWidth, float highlight) {
    static const glm::dvec3 colours[] = {{0.90, 0.30, 0.28}, {0.50, 0.14, 0.13}, {0.35, 0.82, 0.35},
                                         {0.14, 0.42, 0.16}, {0.32, 0.45, 0.95}, {0.14, 0.20, 0.50}};
    const glm::dvec3 u = glm::normalize(d);
    const double lat = std::asin(std::clamp(u.y, -1.0, 1.0)), lon = std::atan2(u.x, u.z);
    const double step = kPi / 6.0;
    const auto offGrid = [&](double a) { return std::abs(a - step * std::round(a / step)); };
    glm::dvec3 c = colours[static_cast<int>(faceCoordOf(u).face)] * (lat >= 0.0 ? 1.0 : 0.72);
    if (offGrid(lat) < lineWidth || offGrid(lon) * std::cos(lat) < lineWidth) c *= 0.6;
    if (std::abs(lat) < lineWidth) c = {0.05, 0.05, 0.05};
    if (std::abs(lon) < 0.25 && std::abs(lon) * std::cos(lat) < 1.5 * lineWidth) c = {1.0, 1.0, 0.85};
    c = c * (1.0 - static_cast<double>(highlight)) + glm::dvec3(static_cast<double>(highlight));
    return {static_cast<float>(srgbDecode(c.x)), static_cast<float>(srgbDecode(c.y)),
            static_cast<float>(srgbDecode(c.z)), 1.0f};
}

void putPixel(RgbaImage& img, int x, int y, const glm::vec4& v) {
    float* p = &img.rgba[(static_cast<std::size_t>(y) * static_cast<std::size_t>(img.width) + static_cast<std::size_t>(x)) * 4];
    p[0] = v.x;
    p[1] = v.y;
    p[2] = v.z;
    p[3] = v.w;
}

}  // namespace

// Writes docs/images/layout_*.png. Run by hand:
//   glint_unit_tests --gtest_also_run_disabled_tests --gtest_filter=Layout.DISABLED_WriteDocumentationImages
TEST(Layout, DISABLED_WriteDocumentationImages) {
    const int n = 48;
    const double lineWidth = 0.55 * (kPi / 2.0) / n;
    const auto out = test::dataDir() / ".." / ".." / "docs" / "images";
    Baker baker({2, 0});
    const SphereSpec sphere = asymmetricSphere();
    const SceneSpec scene = testScene();
    const CubeMapImage lit = baker.bakeCube(sphere, scene, n);
    CubeMapImage cube;
    cube.size = n;
    for (const CubeFace f : kCubeFaces)
        for (int r = 0; r < n; ++r)
            for (int c = 0; c < n; ++c) {
                const glm::vec4 v = diagramColour(texelDirection(f, n, c, r), lineWidth, std::min(1.0f, lit.texel(f, c, r).w));
                cube.rgba.insert(cube.rgba.end(), {v.x, v.y, v.z, v.w});
            }
    const ImageWriteOptions png = ImageWriteOptions::defaultsFor(ImageFormat::Png);
    for (const CubeLayout l : {CubeLayout::ExrCube, CubeLayout::HCross, CubeLayout::VCross, CubeLayout::Row}) {
        RgbaImage img = arrangeCube(l, cube).front().image;
        for (int y = 0; y < img.height; y += n)
            for (int x = 0; x < img.width; x += n)
                if (const auto t = layoutSource(l, n, 0, x, y)) drawLabel(img, x + 3, y + 3, faceLabel(t->face), 2);
        std::string name(layoutName(l));
        std::replace(name.begin(), name.end(), '-', '_');
        writeImage(out / ("layout_" + name + ".png"), img.width, img.height, img.rgba.data(), png);
    }
    // latlong: the same picture at each pixel's direction, the face labels at the face centres.
    const LayoutSize ls = layoutSize(CubeLayout::LatLong, n);
    const RgbaImage latLit = baker.bakeLatLong(sphere, scene, ls.width, ls.height);
    RgbaImage img{ls.width, ls.height, std::vector<float>(static_cast<std::size_t>(ls.width * ls.height) * 4)};
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) {
            const glm::dvec2 ll = exrLatLong(img.width, img.height, x, y);
            const glm::dvec3 d{std::sin(ll.x) * std::cos(ll.y), std::sin(ll.y), std::cos(ll.x) * std::cos(ll.y)};
            putPixel(img, x, y, diagramColour(d, 0.55 * kPi / (img.height - 1), std::min(1.0f, latLit.pixel(x, y).w)));
        }
    const struct { CubeFace f; double lon, lat; } centres[] = {{CubeFace::PX, kPi / 2, 0.0}, {CubeFace::NX, -kPi / 2, 0.0},
                                                             {CubeFace::PY, 0.25, 1.0},      {CubeFace::NY, 0.25, -1.0},
                                                             {CubeFace::PZ, 0.25, 0.0},      {CubeFace::NZ, kPi - 0.3, 0.0}};
    for (const auto& c : centres) {
        const int x = static_cast<int>(std::lround((1.0 - c.lon / kPi) / 2.0 * (img.width - 1)));
        const int y = static_cast<int>(std::lround((0.5 - c.lat / kPi) * (img.height - 1)));
        drawLabel(img, x - 7, y - 12, faceLabel(c.f), 2);
    }
    writeImage(out / "layout_latlong.png", img.width, img.height, img.rgba.data(), png);
}

TEST(Layout, CubeDirectionTableEqualsTheDirectFormulaAtEveryTexel) {
    // DirectionTable::buildCube derives most texels from the cube's symmetries
    // (direction_table.cpp fillCube); each must be uvFromDirection(texelDirection(...)).
    for (const int n : {1, 2, 3, 5, 16, 17, 64}) {
        const DirectionTable t = DirectionTable::buildCube(n);
        ASSERT_EQ(t.pixelCount(), 6 * n * n);
        int i = 0;
        for (int f = 0; f < kCubeFaceCount; ++f)
            for (int row = 0; row < n; ++row)
                for (int col = 0; col < n; ++col, ++i) {
                    const glm::dvec2 uv = uvFromDirection(texelDirection(static_cast<CubeFace>(f), n, col, row));
                    const double du = std::abs(wrapU(uv.x) - static_cast<double>(t.u()[i]));
                    EXPECT_LT(std::min(du, 1.0 - du), 1e-6) << "n " << n << " face " << f << " (" << col << "," << row << ")";
                    EXPECT_NEAR(uv.y, static_cast<double>(t.v()[i]), 1e-6) << "n " << n << " face " << f << " (" << col << "," << row << ")";
                    EXPECT_GE(t.u()[i], 0.0f);
                    EXPECT_LT(t.u()[i], 1.0f);
                }
    }
    // Each tile lists exactly the chunks with a pixel in it, ascending.
    for (const int n : {5, 64}) {
        const DirectionTable t = DirectionTable::buildCube(n);
        std::vector<std::vector<std::uint32_t>> expected(DirectionTable::kTilesU * DirectionTable::kTilesV);
        for (int c = 0; c < t.chunkCount(); ++c)
            for (std::uint32_t i = t.chunkBegin(c); i < t.chunkBegin(c + 1); ++i) {
                const int tu = std::clamp(static_cast<int>(std::floor(static_cast<double>(t.u()[i]) * DirectionTable::kTilesU)), 0, DirectionTable::kTilesU - 1);
                const int tv = std::clamp(static_cast<int>(std::floor(static_cast<double>(t.v()[i]) * DirectionTable::kTilesV)), 0, DirectionTable::kTilesV - 1);
                auto& list = expected[static_cast<std::size_t>(tv * DirectionTable::kTilesU + tu)];
                if (list.empty() || list.back() != static_cast<std::uint32_t>(c)) list.push_back(static_cast<std::uint32_t>(c));
            }
        for (std::size_t tile = 0; tile < expected.size(); ++tile) {
            const auto got = t.chunksInTile(static_cast<int>(tile));
            EXPECT_TRUE(std::equal(got.begin(), got.end(), expected[tile].begin(), expected[tile].end())) << "n " << n << " tile " << tile;
        }
    }
    // The cached table is the same table.
    const auto cached = DirectionTable::cube(17);
    const DirectionTable fresh = DirectionTable::buildCube(17);
    EXPECT_TRUE(std::equal(fresh.u(), fresh.u() + fresh.pixelCount(), cached->u()));
    EXPECT_TRUE(std::equal(fresh.v(), fresh.v() + fresh.pixelCount(), cached->v()));
}
