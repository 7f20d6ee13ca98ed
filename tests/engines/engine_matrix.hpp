#pragma once
// The engines' shot matrix (docs/engines.md, "Tested"): presets on meshes other than the
// hair, made here, that cover the space a user's shots live in, and what every client
// test reads of them. tests/engines/engine_matrix.cpp (the CTest fixture
// engine_matrix_setup) writes the meshes, the presets, each target's packages and glint
// render's pictures of every shot into one folder once; the client tests (GLSL and HLSL
// in Glint's EGL context, Godot, Blender Cycles and EEVEE, three.js in Chromium) each
// render every shot in one client launch and compare it here.
//
// The packages, on each of two meshes (an analytic sphere and a head-like mesh):
//   dir    a directional light: three layers (add, screen, over) with a rotate and a split
//          (view-following band, dv clamped), a scale (a light-following spark, intensity
//          2.5) and a translate (a shape drawn below v = 0, brought up by dv);
//   point  a point light: four layers: a view-following ring with a square, a shape
//          across the u seam fixed on the model, a soft shape drawn above v = 1 (over,
//          intensity 1.8) and a light-following one (screen);
//   baked  --mode baked: a layer whose points move with weights other than 1 and a
//          bright layer (intensity 2.2), cube size 256 (the export's default).
// Every package has six frames, each a shot: the camera all round (front, side, behind
// across the u seam, high enough to clamp dv, low, oblique), the model rotated,
// translated, scaled uniformly and non-uniformly, and gamma 1, 0.5 and 0 keyed over them.
#include <cmath>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine_test_support.hpp"

namespace glint::engines_test {

inline constexpr int kMatrixWidth = 320;
inline constexpr int kMatrixHeight = 240;
inline constexpr int kMatrixFrames = 6;
inline constexpr int kMatrixMaskHeight = 256;   // glint export's default --mask-size
inline constexpr int kMatrixCubeSize = 256;     // glint export's default --cube-size (baked)

// The numbers: IoU >= 0.98, centroid within 0.5% of the width, interior colour
// within 2/255.
inline bool matrixPasses(const Comparison& c) {
    return c.iou >= 0.98 && c.centroidError <= 0.005 && c.interiorError <= 2.0;
}

inline const char* const kMatrixMeshes[] = {"sphere", "head"};
inline const char* const kMatrixKinds[] = {"dir", "point", "baked"};
inline const char* const kMatrixShots[kMatrixFrames] = {"front", "side_rotated", "behind_translated",
                                                       "above_scaled", "oblique_stretched", "below_turned"};

// The folder the fixture writes (the client tests read it; CTest runs the fixture first).
inline fs::path matrixDir() { return fs::path(GLINT_SCRATCH_DIR) / "engines" / "matrix"; }

struct MatrixPackage {
    std::string name;    // "sphere_dir", ...
    std::string mesh;    // "sphere" or "head"
    std::string kind;    // "dir", "point" or "baked"
    bool baked() const { return kind == "baked"; }
    fs::path preset() const { return matrixDir() / "presets" / (name + ".json"); }
    fs::path meshFile() const { return matrixDir() / "presets" / (mesh + ".obj"); }   // beside the presets (a preset's mesh lies in its folder)
    // The package glint export wrote for `target`.
    fs::path package(const std::string& target) const { return matrixDir() / target / name; }
    // glint render of frame f, highlight term alone (the reference).
    fs::path reference(int frame) const {
        char n[64];
        std::snprintf(n, sizeof n, "%s.%04d.png", name.c_str(), frame);
        return matrixDir() / "ref" / n;
    }
};

inline std::vector<MatrixPackage> matrixPackages() {
    std::vector<MatrixPackage> out;
    for (const char* m : kMatrixMeshes)
        for (const char* k : kMatrixKinds) out.push_back({std::string(m) + "_" + k, m, k});
    return out;
}

// The folder of the highlight in a Godot package (addons/glint/highlights/NAME/): the one
// folder there.
inline std::string godotHighlightFolder(const fs::path& package) {
    std::vector<std::string> names;
    for (const fs::directory_entry& e : fs::directory_iterator(package / "addons" / "glint" / "highlights"))
        if (e.is_directory()) names.push_back(e.path().filename().string());
    EXPECT_EQ(names.size(), 1u) << package;
    return names.empty() ? std::string() : names.front();
}

// A client's picture of every shot against glint render's: the comparisons printed, the
// failures counted (EXPECT); `got(package, frame)` is the client's picture file.
template <class Got>
void expectMatrixMatches(const std::string& client, Got got, const std::vector<MatrixPackage>& packages) {
    int shots = 0;
    Comparison worst;
    worst.iou = 1.0;
    for (const MatrixPackage& p : packages)
        for (int f = 1; f <= kMatrixFrames; ++f) {
            const fs::path file = got(p, f);
            if (!fs::exists(file)) {
                ADD_FAILURE() << client << ": " << file << " was not written";
                continue;
            }
            const Comparison c = compareHighlightFiles(file, p.reference(f));
            const std::string what = client + " " + p.name + " " + std::to_string(f) + " " + kMatrixShots[f - 1];
            printComparison(what, c);
            ++shots;
            worst.iou = std::min(worst.iou, c.iou);
            worst.centroidError = std::max(worst.centroidError, c.centroidError);
            worst.interiorError = std::max(worst.interiorError, c.interiorError);
            worst.interiorMean = std::max(worst.interiorMean, c.interiorMean);
            EXPECT_GT(c.regionPixels, 100) << what << ": the shot shows little highlight";
            EXPECT_TRUE(matrixPasses(c)) << what << ": IoU " << c.iou << ", centroid " << c.centroidError << " W, interior "
                                         << c.interiorError << "/255";
        }
    std::printf("%s: %d shots, worst IoU %.4f, centroid %.5f W, interior max %.3f, mean %.3f /255\n", client.c_str(), shots,
                worst.iou, worst.centroidError, worst.interiorError, worst.interiorMean);
}

}  // namespace glint::engines_test
