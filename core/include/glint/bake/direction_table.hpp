#pragma once
// The output pixels of a bake as directions, with each pixel's texture-space (u, v)
// computed once per resolution and reused for every frame (DESIGN.md section 1, step II).
//
// Pixels are grouped into chunks of up to kChunk consecutive pixels of one image row,
// and each chunk is listed under every tile of a 128 x 64 grid over the canvas that
// its pixels' (u, v) fall in. A highlight layer visits only the chunks of the tiles its
// shifted mask can reach, in memory order: the cost of a frame grows with the
// highlights' area, not with the sphere's.

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

namespace glint {

class DirectionTable {
public:
    static constexpr int kTilesU = 128;
    static constexpr int kTilesV = 64;
    static constexpr int kChunk = 32;

    // The 6 faces of an N x N cube map in OpenGL order and orientation; pixel index
    // = face * N * N + row * N + column (rows from the top of each face).
    // Cached: every call with the same N returns the same table.
    static std::shared_ptr<const DirectionTable> cube(int faceSize);
    // The same table built afresh, not cached (for benchmarks and tests).
    static DirectionTable buildCube(int faceSize);

    // A W x H lat-long image in OpenEXR's convention: longitude +pi at the left edge,
    // -pi at the right, latitude +pi/2 at the top; pixel (x, y) has longitude
    // pi * (1 - 2x / (W - 1)) and latitude pi * (0.5 - y / (H - 1)). Cached likewise.
    static std::shared_ptr<const DirectionTable> latLong(int width, int height);

    // From (u, v) per pixel, the image made of rows of `rowLength` pixels (u in [0, 1)).
    DirectionTable(int rowLength, const std::vector<double>& u, const std::vector<double>& v);
    // The same from the stored values; the chunks are binned by these floats, the values
    // the baker samples at.
    DirectionTable(int rowLength, std::vector<float>&& u, std::vector<float>&& v);

    int pixelCount() const { return static_cast<int>(u_.size()); }
    const float* u() const { return u_.data(); }
    const float* v() const { return v_.data(); }

    int chunkCount() const { return static_cast<int>(chunkStart_.size()) - 1; }
    // Pixels [chunkBegin(c), chunkBegin(c + 1)).
    std::uint32_t chunkBegin(int chunk) const { return chunkStart_[static_cast<std::size_t>(chunk)]; }

    // The chunks with a pixel in tile t = tv * kTilesU + tu (tv = 0 at v = 0), ascending.
    std::span<const std::uint32_t> chunksInTile(int tile) const {
        const auto t = static_cast<std::size_t>(tile);
        return {tileChunks_.data() + tileStart_[t], tileStart_[t + 1] - tileStart_[t]};
    }

private:
    std::vector<float> u_, v_;
    std::vector<std::uint32_t> chunkStart_;   // chunkCount + 1 offsets into pixels
    std::vector<std::uint32_t> tileStart_;    // kTilesU * kTilesV + 1 offsets into tileChunks_
    std::vector<std::uint32_t> tileChunks_;
};

}  // namespace glint
