#include "glint/bake/direction_table.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <utility>

#include "glint/math/angles.hpp"
#include "glint/math/cube.hpp"
#include "glint/math/texture_space.hpp"

namespace glint {
namespace {

// The tile of (u, v), clamped to the grid (NaN: tile 0). Truncation is floor here: the
// values below zero are clamped anyway.
int tileIndex(double u, double v) {
    const auto cell = [](double x, int cells) {
        const double scaled = x * cells;
        if (!(scaled > 0.0)) return 0;
        return scaled >= cells ? cells - 1 : static_cast<int>(scaled);
    };
    return cell(v, DirectionTable::kTilesV) * DirectionTable::kTilesU + cell(u, DirectionTable::kTilesU);
}

// One cache per kind of table, keyed by resolution. Tables are immutable once built.
template <class Key, class Make>
std::shared_ptr<const DirectionTable> cached(const Key& key, Make&& make) {
    static std::mutex mutex;
    static std::map<Key, std::shared_ptr<const DirectionTable>> tables;
    {
        const std::lock_guard lock(mutex);
        if (auto it = tables.find(key); it != tables.end()) return it->second;
    }
    auto table = make();   // built outside the lock; a racing build of the same key is harmless
    const std::lock_guard lock(mutex);
    return tables.emplace(key, std::move(table)).first->second;
}

void checkSize(int value, const char* what) {
    if (value <= 0 || value > 16384)
        throw std::invalid_argument(std::string(what) + " must be in [1, 16384], got " + std::to_string(value));
}

// (u, v) of every texel of the six faces, from the cube's symmetries (face orientation:
// docs/conventions.md), each value the rule's mapping (uvFromDirection, the rule's glintUv)
// of its texel's direction. With a = 2 (column + 1/2) / N - 1 and b = 2 (row + 1/2) / N - 1
// (cube.cpp `directionOf`), the side faces look along PX (1, -b, -a), NX (-1, -b, a),
// PZ (a, -b, 1), NZ (-a, -b, -1): their u depends on the column alone, and their
// v = 1/2 + atan2(-b, sqrt(1 + a^2)) / pi is the same on all four and unchanged by a -> -a.
// PY (a, 1, b) needs atan2 per texel, its v is unchanged by a -> -a and b -> -b, and NY
// (a, -1, -b) is PY upside down: u of the mirrored row, v mirrored about 1/2. About
// 2 N^2 inverse trigonometric calls instead of 12 N^2; the values are uvFromDirection's of
// the unnormalized directions, as texelDirection's to rounding (tests/unit/test_layout.cpp).
void fillCube(int faceSize, std::vector<float>& u, std::vector<float>& v) {
    const auto n = static_cast<std::size_t>(faceSize);
    const std::size_t face = n * n;
    u.resize(6 * face);
    v.resize(6 * face);
    std::vector<double> c(n);
    for (std::size_t k = 0; k < n; ++k) c[k] = 2.0 * ((static_cast<double>(k) + 0.5) / static_cast<double>(n)) - 1.0;
    const auto at = [&](CubeFace f, std::size_t row, std::size_t col) {
        return static_cast<std::size_t>(f) * face + row * n + col;
    };
    const std::size_t half = (n + 1) / 2;
    // The side faces and the top and bottom faces' v on one thread, the top and bottom
    // faces' u (the atan2 of every texel) on another.
    const auto sideFaces = [&] {
        const CubeFace sides[4] = {CubeFace::PX, CubeFace::NX, CubeFace::PZ, CubeFace::NZ};
        std::vector<float> sideU(4 * n);
        for (std::size_t col = 0; col < n; ++col) {
            const double a = c[col];
            sideU[0 * n + col] = static_cast<float>(wrapU(uvFromDirection({1.0, 0.0, -a}).x));    // PX
            sideU[1 * n + col] = static_cast<float>(wrapU(uvFromDirection({-1.0, 0.0, a}).x));    // NX
            sideU[2 * n + col] = static_cast<float>(wrapU(uvFromDirection({a, 0.0, 1.0}).x));     // PZ
            sideU[3 * n + col] = static_cast<float>(wrapU(uvFromDirection({-a, 0.0, -1.0}).x));   // NZ
        }
        for (std::size_t row = 0; row < n; ++row) {
            const double b = c[row];
            for (std::size_t col = 0; col < half; ++col) {
                const double a = c[col];
                const auto vv = static_cast<float>(uvFromDirection({1.0, -b, -a}).y);   // PX's, the sides' v
                for (const CubeFace f : sides) {
                    v[at(f, row, col)] = vv;
                    v[at(f, row, n - 1 - col)] = vv;
                }
            }
            for (std::size_t s = 0; s < 4; ++s)
                std::copy_n(sideU.begin() + static_cast<std::ptrdiff_t>(s * n), n,
                            u.begin() + static_cast<std::ptrdiff_t>(at(sides[s], row, 0)));
        }
        // The top and bottom faces' v.
        for (std::size_t row = 0; row < half; ++row) {
            const double b = c[row];
            for (std::size_t col = 0; col < half; ++col) {
                const double a = c[col];
                const auto top = static_cast<float>(uvFromDirection({a, 1.0, b}).y);       // PY
                const auto bottom = static_cast<float>(uvFromDirection({a, -1.0, -b}).y);  // NY
                for (const std::size_t r : {row, n - 1 - row})
                    for (const std::size_t k : {col, n - 1 - col}) {
                        v[at(CubeFace::PY, r, k)] = top;
                        v[at(CubeFace::NY, r, k)] = bottom;
                    }
            }
        }
    };
    const auto topU = [&] {
        for (std::size_t row = 0; row < n; ++row) {
            const double b = c[row];
            for (std::size_t col = 0; col < n; ++col) {
                const auto uu = static_cast<float>(wrapU(uvFromDirection({c[col], 1.0, b}).x));
                u[at(CubeFace::PY, row, col)] = uu;
                u[at(CubeFace::NY, n - 1 - row, col)] = uu;
            }
        }
    };
    if (n >= 64) {
        std::jthread other(topU);
        sideFaces();
    } else {
        sideFaces();
        topU();
    }
    // The pole itself (odd N): u has no meaning there; keep the direct formula's choice,
    // atan2(0, -0) on NY against atan2(0, +0) on PY.
    if (n % 2 == 1) u[at(CubeFace::NY, n / 2, n / 2)] = static_cast<float>(wrapU(uvFromDirection({0.0, -1.0, -0.0}).x));
}

}  // namespace

DirectionTable::DirectionTable(int rowLength, const std::vector<double>& u, const std::vector<double>& v)
    : DirectionTable(rowLength, std::vector<float>(u.begin(), u.end()), std::vector<float>(v.begin(), v.end())) {}

DirectionTable::DirectionTable(int rowLength, std::vector<float>&& u, std::vector<float>&& v)
    : u_(std::move(u)), v_(std::move(v)) {
    const std::size_t n = u_.size();
    if (v_.size() != n || rowLength <= 0 || n % static_cast<std::size_t>(rowLength) != 0)
        throw std::invalid_argument("DirectionTable: u/v sizes do not make whole rows");

    const auto row = static_cast<std::size_t>(rowLength);
    chunkStart_.reserve(n / row * ((row + kChunk - 1) / kChunk) + 1);
    for (std::size_t rowStart = 0; rowStart < n; rowStart += row)
        for (std::size_t c = rowStart; c < rowStart + row; c += kChunk)
            chunkStart_.push_back(static_cast<std::uint32_t>(c));
    chunkStart_.push_back(static_cast<std::uint32_t>(n));

    // The distinct tiles of each chunk, then the chunks of each tile by counting sort
    // (ascending chunk order within a tile).
    constexpr std::size_t tiles = static_cast<std::size_t>(kTilesU) * kTilesV;
    const auto chunks = static_cast<std::size_t>(chunkCount());
    std::vector<std::uint32_t> chunkTileStart(chunks + 1, 0);
    std::vector<std::uint16_t> chunkTiles;
    chunkTiles.reserve(chunks * 2);
    tileStart_.assign(tiles + 1, 0);
    for (std::size_t c = 0; c < chunks; ++c) {
        const std::size_t first = chunkTiles.size();
        int last = -1;
        for (std::uint32_t i = chunkStart_[c]; i < chunkStart_[c + 1]; ++i) {
            // The tile of the values the baker samples at (floats).
            const int t = tileIndex(static_cast<double>(u_[i]), static_cast<double>(v_[i]));
            if (t == last) continue;
            last = t;
            if (std::find(chunkTiles.begin() + static_cast<std::ptrdiff_t>(first), chunkTiles.end(), t) != chunkTiles.end())
                continue;
            chunkTiles.push_back(static_cast<std::uint16_t>(t));
            ++tileStart_[static_cast<std::size_t>(t) + 1];
        }
        chunkTileStart[c + 1] = static_cast<std::uint32_t>(chunkTiles.size());
    }
    for (std::size_t t = 0; t < tiles; ++t) tileStart_[t + 1] += tileStart_[t];
    tileChunks_.resize(tileStart_.back());
    std::vector<std::uint32_t> fill(tileStart_.begin(), tileStart_.end() - 1);
    for (std::size_t c = 0; c < chunks; ++c)
        for (std::uint32_t k = chunkTileStart[c]; k < chunkTileStart[c + 1]; ++k)
            tileChunks_[fill[chunkTiles[k]]++] = static_cast<std::uint32_t>(c);
}

std::shared_ptr<const DirectionTable> DirectionTable::cube(int faceSize) {
    checkSize(faceSize, "cube face size");
    return cached(faceSize, [faceSize] { return std::make_shared<const DirectionTable>(buildCube(faceSize)); });
}

DirectionTable DirectionTable::buildCube(int faceSize) {
    checkSize(faceSize, "cube face size");
    std::vector<float> u, v;
    fillCube(faceSize, u, v);
    return DirectionTable(faceSize, std::move(u), std::move(v));
}

std::shared_ptr<const DirectionTable> DirectionTable::latLong(int width, int height) {
    checkSize(width, "lat-long width");
    checkSize(height, "lat-long height");
    return cached(std::pair{width, height}, [width, height] {
        const auto n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
        std::vector<double> u(n), v(n);
        const double wd = width > 1 ? width - 1.0 : 1.0;
        const double hd = height > 1 ? height - 1.0 : 1.0;
        std::size_t i = 0;
        for (int y = 0; y < height; ++y)
            for (int x = 0; x < width; ++x, ++i) {
                const double lon = kPi * (1.0 - 2.0 * x / wd);
                const double lat = kPi * (0.5 - y / hd);
                const glm::dvec3 d{std::sin(lon) * std::cos(lat), std::sin(lat), std::cos(lon) * std::cos(lat)};
                const glm::dvec2 uv = uvFromDirection(d);
                u[i] = wrapU(uv.x);
                v[i] = uv.y;
            }
        return std::make_shared<const DirectionTable>(width, u, v);
    });
}

}  // namespace glint
