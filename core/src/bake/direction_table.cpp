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

int tileIndex(double u, double v) {
    int tu = static_cast<int>(std::floor(u * DirectionTable::kTilesU));
    int tv = static_cast<int>(std::floor(v * DirectionTable::kTilesV));
    tu = tu < 0 ? 0 : (tu >= DirectionTable::kTilesU ? DirectionTable::kTilesU - 1 : tu);
    tv = tv < 0 ? 0 : (tv >= DirectionTable::kTilesV ? DirectionTable::kTilesV - 1 : tv);
    return tv * DirectionTable::kTilesU + tu;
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

}  // namespace

DirectionTable::DirectionTable(int rowLength, const std::vector<double>& u, const std::vector<double>& v) {
    const std::size_t n = u.size();
    if (v.size() != n || rowLength <= 0 || n % static_cast<std::size_t>(rowLength) != 0)
        throw std::invalid_argument("DirectionTable: u/v sizes do not make whole rows");
    u_.assign(u.begin(), u.end());
    v_.assign(v.begin(), v.end());

    const auto row = static_cast<std::size_t>(rowLength);
    for (std::size_t rowStart = 0; rowStart < n; rowStart += row)
        for (std::size_t c = rowStart; c < rowStart + row; c += kChunk)
            chunkStart_.push_back(static_cast<std::uint32_t>(c));
    chunkStart_.push_back(static_cast<std::uint32_t>(n));

    // Tiles per chunk, then a bucket list of chunks per tile (ascending chunk order).
    constexpr std::size_t tiles = static_cast<std::size_t>(kTilesU) * kTilesV;
    std::vector<std::vector<std::uint32_t>> buckets(tiles);
    std::vector<int> seen;   // the few distinct tiles of one chunk
    for (int c = 0; c < chunkCount(); ++c) {
        seen.clear();
        for (std::uint32_t i = chunkBegin(c); i < chunkBegin(c + 1); ++i) {
            const int t = tileIndex(u[i], v[i]);
            if (std::find(seen.begin(), seen.end(), t) == seen.end()) seen.push_back(t);
        }
        for (const int t : seen) buckets[static_cast<std::size_t>(t)].push_back(static_cast<std::uint32_t>(c));
    }
    tileStart_.assign(tiles + 1, 0);
    for (std::size_t t = 0; t < tiles; ++t)
        tileStart_[t + 1] = tileStart_[t] + static_cast<std::uint32_t>(buckets[t].size());
    tileChunks_.reserve(tileStart_.back());
    for (const auto& b : buckets) tileChunks_.insert(tileChunks_.end(), b.begin(), b.end());
}

std::shared_ptr<const DirectionTable> DirectionTable::cube(int faceSize) {
    checkSize(faceSize, "cube face size");
    return cached(faceSize, [faceSize] {
        const auto n = static_cast<std::size_t>(faceSize);
        std::vector<double> u(6 * n * n), v(6 * n * n);
        // One face per task: the trigonometry of 6 N^2 texels is most of the build time.
        const auto fillFace = [&](int f) {
            std::size_t i = static_cast<std::size_t>(f) * n * n;
            for (int row = 0; row < faceSize; ++row)
                for (int col = 0; col < faceSize; ++col, ++i) {
                    const glm::dvec2 uv = uvFromDirection(texelDirection(static_cast<CubeFace>(f), faceSize, col, row));
                    u[i] = wrapU(uv.x);
                    v[i] = uv.y;
                }
        };
        if (faceSize < 64) {
            for (int f = 0; f < kCubeFaceCount; ++f) fillFace(f);
        } else {
            std::vector<std::jthread> tasks;
            for (int f = 0; f < kCubeFaceCount; ++f) tasks.emplace_back(fillFace, f);
        }
        return std::make_shared<const DirectionTable>(faceSize, u, v);
    });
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
