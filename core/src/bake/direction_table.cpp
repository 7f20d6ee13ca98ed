#include "glint/bake/direction_table.hpp"

#include <cmath>
#include <map>
#include <mutex>
#include <stdexcept>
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

DirectionTable::DirectionTable(int pixelCount, const std::vector<double>& u, const std::vector<double>& v)
    : pixelCount_(pixelCount) {
    const auto n = static_cast<std::size_t>(pixelCount);
    if (u.size() != n || v.size() != n) throw std::invalid_argument("DirectionTable: u/v size mismatch");
    constexpr std::size_t tiles = static_cast<std::size_t>(kTilesU) * kTilesV;
    std::vector<int> tileOf(n);
    tileStart_.assign(tiles + 1, 0);
    for (std::size_t i = 0; i < n; ++i) {
        tileOf[i] = tileIndex(u[i], v[i]);
        ++tileStart_[static_cast<std::size_t>(tileOf[i]) + 1];
    }
    for (std::size_t t = 0; t < tiles; ++t) tileStart_[t + 1] += tileStart_[t];
    std::vector<std::uint32_t> cursor(tileStart_.begin(), tileStart_.end() - 1);
    pixel_.resize(n);
    u_.resize(n);
    v_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        const std::uint32_t at = cursor[static_cast<std::size_t>(tileOf[i])]++;
        pixel_[at] = static_cast<std::uint32_t>(i);
        u_[at] = static_cast<float>(u[i]);
        v_[at] = static_cast<float>(v[i]);
    }
}

std::shared_ptr<const DirectionTable> DirectionTable::cube(int faceSize) {
    checkSize(faceSize, "cube face size");
    return cached(faceSize, [faceSize] {
        const auto n = static_cast<std::size_t>(faceSize);
        std::vector<double> u(6 * n * n), v(6 * n * n);
        std::size_t i = 0;
        for (const CubeFace face : kCubeFaces)
            for (int row = 0; row < faceSize; ++row)
                for (int col = 0; col < faceSize; ++col, ++i) {
                    const glm::dvec2 uv = uvFromDirection(texelDirection(face, faceSize, col, row));
                    u[i] = wrapU(uv.x);
                    v[i] = uv.y;
                }
        return std::make_shared<const DirectionTable>(static_cast<int>(6 * n * n), u, v);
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
        return std::make_shared<const DirectionTable>(static_cast<int>(n), u, v);
    });
}

}  // namespace glint
