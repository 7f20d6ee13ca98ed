#pragma once
// What the engines tests share (label engines, docs/engines.md): scratch folders, running
// the tools and the real clients, the shots every client renders (tests/engines/data/
// engine_shots.json on the bundled hair) with Glint's own render of them, and the
// comparison of a highlight picture against Glint's (IoU, centroid, interior colour).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "glint/io/image.hpp"

namespace glint::engines_test {

namespace fs = std::filesystem;

// A new, empty folder under the tests' scratch folder.
inline fs::path scratch(const std::string& name) {
    const fs::path p = fs::path(GLINT_SCRATCH_DIR) / "engines" / name;
    fs::remove_all(p);
    fs::create_directories(p.parent_path());
    return p;
}

inline std::string readText(const fs::path& p) {
    std::ifstream f(p, std::ios::binary);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
}

inline void writeText(const fs::path& p, const std::string& text) {
    std::ofstream f(p, std::ios::binary);
    f << text;
}

// Runs a shell command; its output goes to `log`. Returns the exit status.
inline int run(const std::string& command, const fs::path& log) {
    const int rc = std::system((command + " > '" + log.string() + "' 2>&1").c_str());
    return rc == -1 ? -1 : WEXITSTATUS(rc);
}

// The tools must be there (scripts/setup-deps.sh installs them): a missing one fails.
inline void requireTool(const std::string& tool) {
    ASSERT_EQ(std::system(("command -v " + tool + " > /dev/null 2>&1").c_str()), 0)
        << tool << " is not installed: run scripts/setup-deps.sh";
}

// The exported HLSL with the wrapper, compiled as an engine's HLSL would be, to GLSL 4.50.
inline std::string hlslToGlsl(const std::string& hlsl, const fs::path& work, const std::string& stem) {
    const fs::path src = work / (stem + ".hlsl"), spv = work / (stem + ".spv"), out = work / (stem + ".frag.glsl");
    const fs::path log = work / (stem + ".log");
    writeText(src, hlsl);
    const int rc1 = run("glslangValidator -D -V -S frag -e main -o '" + spv.string() + "' '" + src.string() + "'", log);
    EXPECT_EQ(rc1, 0) << "glslangValidator (HLSL) failed on " << src << ":\n" << readText(log);
    if (rc1 != 0) return {};
    const int rc2 = run("spirv-cross --version 450 --output '" + out.string() + "' '" + spv.string() + "'", log);
    EXPECT_EQ(rc2, 0) << "spirv-cross failed on " << spv << ":\n" << readText(log);
    if (rc2 != 0) return {};
    return readText(out);
}


// ---- The shots -------------------------------------------------------------------
// tests/engines/data/engine_shots.json: the bundled angel ring on the bundled hair, six
// frames with the camera keyed (constant) around the target [0, 1.55, 0]:
//   1 front, 2 side (+X), 3 behind (the ring across the u seam), 4 above (dv held at
//   dv_max), 5 and 6 at 45 degrees with alpha_view keyed 1 -> 0.5 (a keyed parameter).
// A directional light. The camera of each frame is in the package's glint_params.json.
inline constexpr int kShotFrames = 6;
inline constexpr int kShotWidth = 160;
inline constexpr int kShotHeight = 120;
inline const char* const kShotNames[kShotFrames] = {"front", "side", "behind", "above", "keyed_1", "keyed_05"};

// The preset and the hair copied into `dir` (so that the preset's mesh resolves).
inline fs::path prepareShots(const fs::path& dir) {
    fs::create_directories(dir);
    fs::copy_file(fs::path(GLINT_ENGINE_DATA_DIR) / "engine_shots.json", dir / "engine_shots.json",
                  fs::copy_options::overwrite_existing);
    fs::copy_file(fs::path(GLINT_RESOURCE_DIR) / "hair_sample.obj", dir / "hair_sample.obj",
                  fs::copy_options::overwrite_existing);
    return dir / "engine_shots.json";
}

// glint export of the shots for `target` into dir / "package" (frames 1-6).
inline fs::path exportShots(const fs::path& preset, const std::string& target, const fs::path& dir,
                            const std::string& extra = {}) {
    fs::create_directories(dir);
    const fs::path out = dir / "package";
    const fs::path log = dir / "export.log";
    const int rc = run("'" + std::string(GLINT_CLI_PATH) + "' export '" + preset.string() + "' --target " + target +
                           " --out '" + out.string() + "' --frames 1-6 --force -q " + extra,
                       log);
    EXPECT_EQ(rc, 0) << "glint export --target " << target << " failed:\n" << readText(log);
    return out;
}

// glint render of the six shots as the clients draw them: the shots' size, one sample, no
// outline, a black background, 8-bit sRGB PNGs dir / "STEM.0001.png" ... "STEM.0006.png"
// (its log: dir / "STEM.log"). `view`: highlight (the highlight term alone, the mesh
// black where it is 0) or final; `lookup`: direct or cube (faces of `cubeSize`; the direct
// lookup samples masks 2 x cubeSize tall). Returns glint render's exit status.
inline int renderShots(const fs::path& preset, const fs::path& dir, const std::string& stem, const std::string& view,
                       const std::string& lookup, int cubeSize) {
    char size[32];
    std::snprintf(size, sizeof size, "%dx%d", kShotWidth, kShotHeight);
    return run("'" + std::string(GLINT_CLI_PATH) + "' render '" + preset.string() + "' --frames 1-6 --size " + size +
                   " --view " + view + " --lookup " + lookup + " --cube-size " + std::to_string(cubeSize) +
                   " --samples 1 --no-outline --background 0,0,0 -q --out '" + (dir / (stem + ".####.png")).string() + "'",
               dir / (stem + ".log"));
}

// Glint's picture of the shots: the highlight term, direct lookup, dir / "glint.0001.png"
// ... "glint.0006.png". The masks Glint samples are as tall as the package's (glint
// export's default --mask-size 256): --cube-size 128.
inline void renderGlintShots(const fs::path& preset, const fs::path& dir) {
    EXPECT_EQ(renderShots(preset, dir, "glint", "highlight", "direct", 128), 0) << "glint render failed:\n"
                                                                                  << readText(dir / "glint.log");
}

inline fs::path glintShot(const fs::path& dir, int frame) {
    char name[32];
    std::snprintf(name, sizeof name, "glint.%04d.png", frame);
    return dir / name;
}

// ---- The comparison --------------------------------------------------------------
struct Comparison {
    double iou = 0.0;
    double centroidError = 0.0;   // as a fraction of the width
    double interiorError = 0.0;   // max |colour difference| in the highlight's interior, x 255
    double interiorMean = 0.0;    // mean of the same, x 255
    int regionPixels = 0;         // the reference's region
    bool passes() const { return iou >= 0.95 && centroidError <= 0.01 && interiorError <= 2.0; }
};

// Compares two pictures of the same size, values in [0, 1], `channels` per pixel (the
// first three are RGB), row order alike. The highlight region: pixels whose colour exceeds
// 2/255 in some channel; the interior: pixels of the reference's region whose 8
// neighbours are in it too.
inline Comparison compareHighlight(const float* got, const float* want, int width, int height, int channels) {
    const auto at = [&](const float* im, int x, int y, int c) {
        return im[(static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) *
                      static_cast<std::size_t>(channels) + static_cast<std::size_t>(c)];
    };
    const auto in = [&](const float* im, int x, int y) {
        if (x < 0 || y < 0 || x >= width || y >= height) return false;
        return std::max({at(im, x, y, 0), at(im, x, y, 1), at(im, x, y, 2)}) > 2.0f / 255.0f;
    };
    Comparison c;
    int both = 0, either = 0, nGot = 0, nWant = 0, nInterior = 0;
    double gx = 0, gy = 0, wx = 0, wy = 0, sum = 0;
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const bool a = in(got, x, y), b = in(want, x, y);
            both += a && b;
            either += a || b;
            if (a) ++nGot, gx += x, gy += y;
            if (b) ++nWant, wx += x, wy += y;
            bool interior = b;
            for (int dy = -1; dy <= 1 && interior; ++dy)
                for (int dx = -1; dx <= 1 && interior; ++dx) interior = in(want, x + dx, y + dy);
            if (!interior) continue;
            ++nInterior;
            for (int ch = 0; ch < 3; ++ch) {
                // Rounded to 1e-3: 8-bit pictures differ by whole steps, which float
                // arithmetic would put a hair above (2/255 as 2.0000150).
                const double e = std::round(255000.0 * std::fabs(static_cast<double>(at(got, x, y, ch) - at(want, x, y, ch)))) / 1000.0;
                c.interiorError = std::max(c.interiorError, e);
                sum += e;
            }
        }
    c.regionPixels = nWant;
    c.interiorMean = nInterior > 0 ? sum / (3.0 * nInterior) : 0.0;
    c.iou = either > 0 ? static_cast<double>(both) / either : 1.0;
    if (nGot > 0 && nWant > 0)
        c.centroidError = std::hypot(gx / nGot - wx / nWant, gy / nGot - wy / nWant) / width;
    else
        c.centroidError = nGot == nWant ? 0.0 : 1.0;
    return c;
}

// Two image files (PNG, EXR, ...) as stored, rows from the top.
inline Comparison compareHighlightFiles(const fs::path& got, const fs::path& want) {
    const StoredImage a = readStoredImage(got), b = readStoredImage(want);
    EXPECT_EQ(a.width, b.width) << got;
    EXPECT_EQ(a.height, b.height) << got;
    EXPECT_GE(a.channels, 3) << got;
    EXPECT_GE(b.channels, 3) << want;
    if (a.width != b.width || a.height != b.height || a.channels < 3 || b.channels < 3) return {};
    if (a.channels == b.channels) return compareHighlight(a.pixels.data(), b.pixels.data(), a.width, a.height, a.channels);
    // Different channel counts: compare RGB.
    std::vector<float> ra, rb;
    for (std::size_t i = 0; i < static_cast<std::size_t>(a.width) * static_cast<std::size_t>(a.height); ++i)
        for (std::size_t c = 0; c < 3; ++c) {
            ra.push_back(a.pixels[i * static_cast<std::size_t>(a.channels) + c]);
            rb.push_back(b.pixels[i * static_cast<std::size_t>(b.channels) + c]);
        }
    return compareHighlight(ra.data(), rb.data(), a.width, a.height, 3);
}

inline void printComparison(const std::string& what, const Comparison& c) {
    std::printf("%-28s IoU %.4f  centroid %.5f W  interior colour max %.3f mean %.3f /255  (%d px)\n", what.c_str(),
                c.iou, c.centroidError, c.interiorError, c.interiorMean, c.regionPixels);
}

}  // namespace glint::engines_test
