#pragma once
// Measuring the renders of a character (tests/unit/test_render_character.cpp,
// tests/characters/test_characters.cpp): where the highlight is, in the head frame.

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "glint/io/image.hpp"

namespace glint::test {

// DIR/STEM.####.png for frame f.
inline std::string frameFile(const std::filesystem::path& dir, const std::string& stem, int f) {
    char name[64];
    std::snprintf(name, sizeof name, "%s.%04d.png", stem.c_str(), f);
    return (dir / name).string();
}

// The mean direction, in the head frame, of the highlight's pixels: the pseudonormal view's
// colour (p - O) / |p - O| * 0.5 + 0.5 (linear, then sRGB-encoded, so decoded here) where
// the highlight view is bright. Azimuth about +Y in degrees (0 = the front, +Z, 90 = +X).
struct HighlightDirection {
    int pixels = 0;
    double azimuth = 0.0;
    double elevation = 0.0;
};

inline HighlightDirection highlightDirection(const std::string& highlightPng, const std::string& pseudoPng) {
    const StoredImage h = readStoredImage(highlightPng);
    const StoredImage n = readStoredImage(pseudoPng);
    const auto linear = [](float srgb) { return srgbDecode(static_cast<double>(srgb)); };
    glm::dvec3 sum(0.0);
    HighlightDirection m;
    for (int y = 0; y < h.height; ++y)
        for (int x = 0; x < h.width; ++x) {
            if (!(h.at(x, y, 0) > 0.5f)) continue;
            const glm::dvec3 d(2.0 * linear(n.at(x, y, 0)) - 1.0, 2.0 * linear(n.at(x, y, 1)) - 1.0, 2.0 * linear(n.at(x, y, 2)) - 1.0);
            sum += glm::normalize(d);
            ++m.pixels;
        }
    if (m.pixels == 0) return m;
    const glm::dvec3 d = glm::normalize(sum);
    m.azimuth = std::atan2(d.x, d.z) * 180.0 / 3.14159265358979323846;
    m.elevation = std::asin(d.y) * 180.0 / 3.14159265358979323846;
    return m;
}

}  // namespace glint::test
