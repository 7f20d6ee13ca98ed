#include "glint/math/cube.hpp"

#include <cmath>

namespace glint {
namespace {
constexpr std::array<std::string_view, 6> kTokens{"px", "nx", "py", "ny", "pz", "nz"};
}

std::string_view faceToken(CubeFace face) { return kTokens[static_cast<std::size_t>(face)]; }

std::optional<CubeFace> faceFromToken(std::string_view token) {
    for (std::size_t i = 0; i < kTokens.size(); ++i)
        if (kTokens[i] == token) return static_cast<CubeFace>(i);
    return std::nullopt;
}

FaceCoord faceCoordOf(const glm::dvec3& d) {
    const double ax = std::abs(d.x), ay = std::abs(d.y), az = std::abs(d.z);
    double sc = 0.0, tc = 0.0, ma = 0.0;
    CubeFace face{};
    if (ax >= ay && ax >= az) {
        ma = ax;
        face = d.x >= 0.0 ? CubeFace::PX : CubeFace::NX;
        sc = d.x >= 0.0 ? -d.z : d.z;
        tc = -d.y;
    } else if (ay >= az) {
        ma = ay;
        face = d.y >= 0.0 ? CubeFace::PY : CubeFace::NY;
        sc = d.x;
        tc = d.y >= 0.0 ? d.z : -d.z;
    } else {
        ma = az;
        face = d.z >= 0.0 ? CubeFace::PZ : CubeFace::NZ;
        sc = d.z >= 0.0 ? d.x : -d.x;
        tc = -d.y;
    }
    return {face, (sc / ma + 1.0) * 0.5, (tc / ma + 1.0) * 0.5};
}

glm::dvec3 directionOf(const FaceCoord& fc) {
    const double a = 2.0 * fc.s - 1.0;   // sc / |ma|
    const double b = 2.0 * fc.t - 1.0;   // tc / |ma|
    glm::dvec3 d{};
    switch (fc.face) {
        case CubeFace::PX: d = {1.0, -b, -a}; break;
        case CubeFace::NX: d = {-1.0, -b, a}; break;
        case CubeFace::PY: d = {a, 1.0, b}; break;
        case CubeFace::NY: d = {a, -1.0, -b}; break;
        case CubeFace::PZ: d = {a, -b, 1.0}; break;
        case CubeFace::NZ: d = {-a, -b, -1.0}; break;
    }
    const double len = std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
    return d / len;
}

glm::dvec3 texelDirection(CubeFace face, int size, int column, int row) {
    const double n = static_cast<double>(size);
    return directionOf({face, (column + 0.5) / n, (row + 0.5) / n});
}

CubeTexel texelOf(const glm::dvec3& d, int size) {
    const FaceCoord fc = faceCoordOf(d);
    const auto index = [size](double x) {
        int i = static_cast<int>(std::floor(x * size));
        return i < 0 ? 0 : (i >= size ? size - 1 : i);
    };
    return {fc.face, index(fc.s), index(fc.t)};
}

}  // namespace glint
