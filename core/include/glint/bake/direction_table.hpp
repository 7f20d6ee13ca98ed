#pragma once
// The output pixels of a bake as directions, with each pixel's texture-space (u, v)
// computed once per resolution and reused for every frame (DESIGN.md section 1, step II).
//
// Pixels are binned into a grid of tiles over the canvas so that a highlight layer only
// visits the pixels its shifted mask can reach: the cost of a frame grows with the
// highlights' area, not with the sphere's.

#include <cstdint>
#include <memory>
#include <vector>

namespace glint {

class DirectionTable {
public:
    static constexpr int kTilesU = 128;
    static constexpr int kTilesV = 64;

    // The 6 faces of an N x N cube map in OpenGL order and orientation; pixel index
    // = face * N * N + row * N + column (rows from the top of each face).
    // Cached: every call with the same N returns the same table.
    static std::shared_ptr<const DirectionTable> cube(int faceSize);

    // A W x H lat-long image in OpenEXR's convention: longitude +pi at the left edge,
    // -pi at the right, latitude +pi/2 at the top; pixel (x, y) has longitude
    // pi * (1 - 2x / (W - 1)) and latitude pi * (0.5 - y / (H - 1)). Cached likewise.
    static std::shared_ptr<const DirectionTable> latLong(int width, int height);

    int pixelCount() const { return pixelCount_; }

    // Pixels of tile (tu, tv), tu in [0, kTilesU), tv in [0, kTilesV) (tv = 0 at v = 0):
    // entries [tileBegin(t), tileBegin(t + 1)) of pixel(), u() and v(), t = tv * kTilesU + tu.
    std::uint32_t tileBegin(int tile) const { return tileStart_[static_cast<std::size_t>(tile)]; }
    const std::uint32_t* pixel() const { return pixel_.data(); }
    const float* u() const { return u_.data(); }
    const float* v() const { return v_.data(); }

    // Builds a table from (u, v) per pixel; used by the factories above and by tests.
    DirectionTable(int pixelCount, const std::vector<double>& u, const std::vector<double>& v);

private:
    int pixelCount_ = 0;
    std::vector<std::uint32_t> tileStart_;   // kTilesU * kTilesV + 1 offsets
    std::vector<std::uint32_t> pixel_;
    std::vector<float> u_, v_;
};

}  // namespace glint
