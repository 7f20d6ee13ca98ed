#include "glint/bake/layout.hpp"

#include <algorithm>
#include <array>
#include <cstddef>
#include <span>
#include <iterator>
#include <stdexcept>
#include <utility>

namespace glint {

namespace {

// How a face sits in its cell: the cell pixel (x, y) shows face texel
//   None (x, y); MirrorX (N-1-x, y); MirrorY (x, N-1-y); Turn180 (N-1-x, N-1-y).
enum class Turn { None, MirrorX, MirrorY, Turn180 };

struct Cell {
    CubeFace face;
    int column;   // cell position in units of N
    int row;
    Turn turn;
};

constexpr Cell kExrCube[] = {
    {CubeFace::PX, 0, 0, Turn::MirrorX}, {CubeFace::NX, 0, 1, Turn::MirrorX}, {CubeFace::PY, 0, 2, Turn::MirrorY},
    {CubeFace::NY, 0, 3, Turn::MirrorY}, {CubeFace::PZ, 0, 4, Turn::MirrorX}, {CubeFace::NZ, 0, 5, Turn::MirrorX},
};
constexpr Cell kHCross[] = {
    {CubeFace::PY, 1, 0, Turn::None}, {CubeFace::NX, 0, 1, Turn::None}, {CubeFace::PZ, 1, 1, Turn::None},
    {CubeFace::PX, 2, 1, Turn::None}, {CubeFace::NZ, 3, 1, Turn::None}, {CubeFace::NY, 1, 2, Turn::None},
};
constexpr Cell kVCross[] = {
    {CubeFace::PY, 1, 0, Turn::None}, {CubeFace::NX, 0, 1, Turn::None}, {CubeFace::PZ, 1, 1, Turn::None},
    {CubeFace::PX, 2, 1, Turn::None}, {CubeFace::NY, 1, 2, Turn::None}, {CubeFace::NZ, 1, 3, Turn::Turn180},
};
constexpr Cell kRow[] = {
    {CubeFace::PX, 0, 0, Turn::None}, {CubeFace::NX, 1, 0, Turn::None}, {CubeFace::PY, 2, 0, Turn::None},
    {CubeFace::NY, 3, 0, Turn::None}, {CubeFace::PZ, 4, 0, Turn::None}, {CubeFace::NZ, 5, 0, Turn::None},
};

// The cells of image `image` of a layout.
std::span<const Cell> cellsOf(CubeLayout layout, int image, Cell& single) {
    switch (layout) {
        case CubeLayout::Faces:
            single = Cell{kCubeFaces[static_cast<std::size_t>(image)], 0, 0, Turn::None};
            return {&single, 1};
        case CubeLayout::ExrCube: return kExrCube;
        case CubeLayout::HCross: return kHCross;
        case CubeLayout::VCross: return kVCross;
        case CubeLayout::Row: return kRow;
        case CubeLayout::LatLong: break;
    }
    throw std::invalid_argument("the latlong layout is baked, not arranged from a cube map");
}

CubeTexel texelIn(const Cell& cell, int n, int x, int y) {
    const bool flipX = cell.turn == Turn::MirrorX || cell.turn == Turn::Turn180;
    const bool flipY = cell.turn == Turn::MirrorY || cell.turn == Turn::Turn180;
    return CubeTexel{cell.face, flipX ? n - 1 - x : x, flipY ? n - 1 - y : y};
}

}  // namespace

std::string_view layoutName(CubeLayout layout) {
    switch (layout) {
        case CubeLayout::Faces: return "faces";
        case CubeLayout::ExrCube: return "exr-cube";
        case CubeLayout::HCross: return "hcross";
        case CubeLayout::VCross: return "vcross";
        case CubeLayout::Row: return "row";
        case CubeLayout::LatLong: return "latlong";
    }
    return "faces";
}

std::optional<CubeLayout> layoutFromName(std::string_view name) {
    for (CubeLayout l : kCubeLayouts)
        if (layoutName(l) == name) return l;
    return std::nullopt;
}

std::string layoutNameList() {
    std::string s;
    for (CubeLayout l : kCubeLayouts) {
        if (!s.empty()) s += ", ";
        s += layoutName(l);
    }
    return s;
}

bool layoutNeedsFaceToken(CubeLayout layout) { return layout == CubeLayout::Faces; }

LayoutSize layoutSize(CubeLayout layout, int n) {
    switch (layout) {
        case CubeLayout::Faces: return {6, n, n};
        case CubeLayout::ExrCube: return {1, n, 6 * n};
        case CubeLayout::HCross: return {1, 4 * n, 3 * n};
        case CubeLayout::VCross: return {1, 3 * n, 4 * n};
        case CubeLayout::Row: return {1, 6 * n, n};
        case CubeLayout::LatLong: return {1, 4 * n, 2 * n};
    }
    return {};
}

std::vector<std::pair<std::string, std::string>> layoutAttributes(CubeLayout layout, ImageFormat format) {
    if (format != ImageFormat::Exr) return {};
    if (layout == CubeLayout::ExrCube) return {{"textureformat", "CubeFace Environment"}};
    if (layout == CubeLayout::LatLong) return {{"textureformat", "LatLong Environment"}};
    return {};
}

std::vector<LayoutImage> arrangeCube(CubeLayout layout, const CubeMapImage& cube) {
    const int n = cube.size;
    const auto un = static_cast<std::size_t>(n);
    if (n <= 0 || cube.rgba.size() != 6 * un * un * 4)
        throw std::invalid_argument("arrangeCube: the cube map has no faces or the wrong number of values");
    const LayoutSize size = layoutSize(layout, n);
    std::vector<LayoutImage> out;
    out.reserve(static_cast<std::size_t>(size.images));
    for (int i = 0; i < size.images; ++i) {
        Cell single{};
        const std::span<const Cell> cells = cellsOf(layout, i, single);
        LayoutImage li;
        if (layout == CubeLayout::Faces) li.face = kCubeFaces[static_cast<std::size_t>(i)];
        li.image.width = size.width;
        li.image.height = size.height;
        const auto w = static_cast<std::size_t>(size.width);
        li.image.rgba.assign(w * static_cast<std::size_t>(size.height) * 4, 0.0f);
        for (const Cell& cell : cells) {
            for (int y = 0; y < n; ++y) {
                for (int x = 0; x < n; ++x) {
                    const CubeTexel t = texelIn(cell, n, x, y);
                    const std::size_t from =
                        ((static_cast<std::size_t>(t.face) * un + static_cast<std::size_t>(t.row)) * un +
                         static_cast<std::size_t>(t.column)) * 4;
                    const std::size_t to = (static_cast<std::size_t>(cell.row * n + y) * w +
                                            static_cast<std::size_t>(cell.column * n + x)) * 4;
                    std::copy_n(cube.rgba.begin() + static_cast<std::ptrdiff_t>(from), 4,
                                li.image.rgba.begin() + static_cast<std::ptrdiff_t>(to));
                }
            }
        }
        out.push_back(std::move(li));
    }
    return out;
}

std::vector<LayoutImage> arrangeCube(CubeLayout layout, CubeMapImage&& cube) {
    const int n = cube.size;
    const auto un = static_cast<std::size_t>(n);
    const std::size_t faceValues = un * un * 4;
    if (n <= 0 || cube.rgba.size() != 6 * faceValues || (layout != CubeLayout::Faces && layout != CubeLayout::ExrCube))
        return arrangeCube(layout, std::as_const(cube));
    std::vector<LayoutImage> out;
    if (layout == CubeLayout::Faces) {
        // Each image is one face as it is: a slice of the cube's values, copied once
        // without being zeroed first.
        out.reserve(6);
        for (const CubeFace face : kCubeFaces) {
            LayoutImage li;
            li.face = face;
            li.image.width = n;
            li.image.height = n;
            const auto first = cube.rgba.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(face) * faceValues);
            li.image.rgba.assign(first, first + static_cast<std::ptrdiff_t>(faceValues));
            out.push_back(std::move(li));
        }
        return out;
    }
    // exr-cube stacks the faces in the cube's own order, each mirrored: the cube's buffer
    // becomes the image, each face mirrored where it lies (no second buffer).
    for (std::size_t k = 0; k < std::size(kExrCube); ++k)
        if (static_cast<std::size_t>(kExrCube[k].face) != k || kExrCube[k].row != static_cast<int>(k) || kExrCube[k].column != 0)
            return arrangeCube(layout, std::as_const(cube));
    using Pixel = std::array<float, 4>;
    const auto pixel = [&](std::size_t face, std::size_t row, std::size_t column) {
        return cube.rgba.begin() + static_cast<std::ptrdiff_t>(face * faceValues + (row * un + column) * 4);
    };
    for (const Cell& cell : kExrCube) {
        const auto face = static_cast<std::size_t>(cell.face);
        const bool flipX = cell.turn == Turn::MirrorX || cell.turn == Turn::Turn180;
        const bool flipY = cell.turn == Turn::MirrorY || cell.turn == Turn::Turn180;
        if (flipY)
            for (std::size_t y = 0; y < un / 2; ++y)
                std::swap_ranges(pixel(face, y, 0), pixel(face, y, 0) + static_cast<std::ptrdiff_t>(un * 4),
                                 pixel(face, un - 1 - y, 0));
        if (flipX)
            for (std::size_t y = 0; y < un; ++y)
                for (std::size_t x = 0; x < un / 2; ++x) {
                    Pixel a, b;
                    std::copy_n(pixel(face, y, x), 4, a.begin());
                    std::copy_n(pixel(face, y, un - 1 - x), 4, b.begin());
                    std::copy_n(b.begin(), 4, pixel(face, y, x));
                    std::copy_n(a.begin(), 4, pixel(face, y, un - 1 - x));
                }
    }
    LayoutImage li;
    li.image.width = n;
    li.image.height = 6 * n;
    li.image.rgba = std::move(cube.rgba);
    cube.rgba.clear();
    cube.size = 0;
    out.push_back(std::move(li));
    return out;
}

std::optional<CubeTexel> layoutSource(CubeLayout layout, int faceSize, int image, int x, int y) {
    if (layout == CubeLayout::LatLong) throw std::invalid_argument("layoutSource: the latlong layout has no cube texels");
    const LayoutSize size = layoutSize(layout, faceSize);
    if (faceSize <= 0 || image < 0 || image >= size.images || x < 0 || y < 0 || x >= size.width || y >= size.height)
        throw std::invalid_argument("layoutSource: pixel (" + std::to_string(x) + ", " + std::to_string(y) +
                                    ") of image " + std::to_string(image) + " is outside the " +
                                    std::string(layoutName(layout)) + " layout");
    Cell single{};
    for (const Cell& cell : cellsOf(layout, image, single))
        if (x / faceSize == cell.column && y / faceSize == cell.row)
            return texelIn(cell, faceSize, x % faceSize, y % faceSize);
    return std::nullopt;
}

}  // namespace glint
