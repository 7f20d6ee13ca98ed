// glint export --target blender in the real client (docs/engines/blender.md). Label engines.
//
// One Blender process (blender -b --factory-startup, tests/engines/blender/render_shots.py)
// imports the bundled hair with Blender's OBJ importer, runs the package's glint_blender.py
// (setup_shot: the material node group, its keyed inputs, the camera and light of
// glint_params.json keyed per frame, the drivers), and renders the six shots at 160x120
// with Cycles on the CPU (1 sample at each pixel's centre, no denoising, view transform
// Standard: 8-bit sRGB PNGs like Glint's), the highlight term alone ("Highlight Only").
// It renders four packages on the same scene: the shots, the same with du's sign flipped
// in the generated script (must fail), the shots with two layers and the four operations
// the target builds (rotate, split; translate, scale on a screened layer moved by the
// light), and those with gamma 0.7 (the normals count), also with the full shade (the toon
// diffuse and the map on it) against glint render --view final.
// Each picture is compared with `glint render --lookup direct --view highlight` of the
// same frame. Baked mode (--mode baked: lat-long images per frame) has its own tests below. The side shot (camera on +X) and the one from behind only pass if Glint's
// model-local frame lands in Blender as docs/engines/blender.md says.
#include <nlohmann/json.hpp>

#include "engine_matrix.hpp"
#include "engine_test_support.hpp"

namespace glint {
namespace {

using namespace engines_test;

// The package at the export's default mask height (256); the references sample masks of
// that height (glint render --cube-size 128: its masks are 2 x the cube size).
const char* const kSameMasks = "";

// The six shots are held to Comparison::passes() (IoU >= 0.95, centroid within 1% of the
// width, interior colour within 2/255): measured in Cycles and EEVEE IoU 0.990-0.998,
// interior max 1/255, mean <= 0.022/255. (Before glint render computed v with atan2 —
// llvmpipe's asin is ~4e-4 rad off — the same shots measured 2-4/255, which looked like a
// 0.02 px registration offset between Glint's rasteriser and Blender's camera.)
// The operations shots (four operations, two layers, a light-driven shift) measure
// interior max 2-3/255, mean <= 0.03/255, on the pixels where a rotated or split edge
// crosses a pixel centre: they are held at 3/255 (kOpsInteriorMax), IoU and centroid as
// passes().
constexpr double kOpsInteriorMax = 3.0;
constexpr double kInteriorMeanMax = 0.25;

bool matches(const Comparison& c) { return c.passes(); }

bool matchesOps(const Comparison& c) {
    return c.iou >= 0.95 && c.centroidError <= 0.01 && c.interiorError <= kOpsInteriorMax &&
           c.interiorMean <= kInteriorMeanMax;
}

fs::path shotFile(const fs::path& dir, const std::string& prefix, int frame) {
    char name[64];
    std::snprintf(name, sizeof name, "%s.%04d.png", prefix.c_str(), frame);
    return dir / name;
}

// The shots with operations: the ring turned by 25 degrees and split across (gap 0.03),
// and a second copy of it, screened in blue, moved down by a translate and widened by a
// scale along u, moved by the light too (alpha_light 0.3, beta_light 0.25: the sun's
// driver). With `gamma` below 1 the normal (Geometry > Normal to object space) counts.
fs::path prepareOpsShots(const fs::path& dir, double gamma) {
    const fs::path preset = prepareShots(dir);
    nlohmann::json j = nlohmann::json::parse(readText(preset));
    nlohmann::json& nodes = j["nodes"];
    nlohmann::json ring2 = nodes[0];
    ring2["id"] = "ring2";
    ring2["params"]["blend"] = "screen";
    ring2["params"]["color"] = {0.3, 0.55, 1.0};
    ring2["animation"] = nlohmann::json::object();
    ring2["params"]["alpha_light"] = 0.3;  // the light's angles drive this layer too
    ring2["params"]["beta_light"] = 0.25;
    nodes.push_back(ring2);
    nodes.push_back({{"id", "turn"}, {"type", "rotate"}, {"params", {{"pivot_u", 0.5}, {"pivot_v", 0.62}, {"angle", 25}}},
                     {"inputs", {{"layer", "ring"}}}});
    nodes.push_back({{"id", "cut"}, {"type", "split"},
                     {"params", {{"pivot_u", 0.5}, {"pivot_v", 0.62}, {"angle", 90}, {"gap", 0.03}}},
                     {"inputs", {{"layer", "turn"}}}});
    nodes.push_back({{"id", "down"}, {"type", "translate"}, {"params", {{"du", 0.03}, {"dv", -0.12}}},
                     {"inputs", {{"layer", "ring2"}}}});
    nodes.push_back({{"id", "wide"}, {"type", "scale"},
                     {"params", {{"pivot_u", 0.5}, {"pivot_v", 0.5}, {"angle", 0}, {"scale", 1.3}}},
                     {"inputs", {{"layer", "down"}}}});
    for (nlohmann::json& n : nodes) {
        if (n["id"] == "sphere") n["inputs"]["layers"] = {"cut", "wide"};
        if (n["id"] == "shade") n["params"]["gamma"] = gamma;
    }
    writeText(preset, j.dump(1));
    return preset;
}

TEST(BlenderExport, CyclesMatchesGlintOnTheShots) {
    requireTool("blender");
    const fs::path dir = scratch("blender_shots");
    const fs::path preset = prepareShots(dir);
    renderGlintShots(preset, dir);
    const fs::path package = exportShots(preset, "blender", dir, kSameMasks);
    ASSERT_TRUE(fs::exists(package / "glint_blender.py"));

    // The wrong export: du's sign flipped in the generated node builder.
    const fs::path wrong = dir / "wrong";
    fs::copy(package, wrong, fs::copy_options::recursive);
    std::string script = readText(wrong / "glint_blender.py");
    const std::string du = "b.div(du_num, TWO_PI)  # du";
    const std::size_t at = script.find(du);
    ASSERT_NE(at, std::string::npos) << "the du line is not in glint_blender.py";
    script.replace(at, du.size(), "b.div(du_num, -TWO_PI)  # du");
    writeText(wrong / "glint_blender.py", script);

    // The shots with operations, in Glint and exported; and the same with gamma 0.7.
    const fs::path opsDir = dir / "ops";
    const fs::path opsPreset = prepareOpsShots(opsDir, 1.0);
    renderGlintShots(opsPreset, opsDir);
    const fs::path opsPackage = exportShots(opsPreset, "blender", opsDir, kSameMasks);
    const fs::path gammaDir = dir / "gamma";
    const fs::path gammaPreset = prepareOpsShots(gammaDir, 0.7);
    renderGlintShots(gammaPreset, gammaDir);
    const fs::path gammaPackage = exportShots(gammaPreset, "blender", gammaDir, kSameMasks);
    // Glint's full shade of those (toon diffuse, the map on it), for the group with
    // Highlight Only off.
    ASSERT_EQ(renderShots(gammaPreset, gammaDir, "final", "final", "direct", 128), 0) << readText(gammaDir / "final.log");

    const fs::path log = dir / "blender.log";
    const std::string job = " --job '";
    const int rc = run("blender -b --factory-startup --python-exit-code 1 -P '" + std::string(GLINT_ENGINE_SOURCE_DIR) +
                           "/blender/render_shots.py' -- --mesh '" + (dir / "hair_sample.obj").string() + "'" + job +
                           package.string() + "' '" + (dir / "blender.####").string() + "'" + job + wrong.string() +
                           "' '" + (dir / "wrong.####").string() + "'" + job + opsPackage.string() + "' '" +
                           (opsDir / "blender.####").string() + "'" + job + gammaPackage.string() + "' '" +
                           (gammaDir / "blender.####").string() + "' --full '" + (gammaDir / "blender_final.####").string() +
                           "'",
                       log);
    const std::string out = readText(log);
    ASSERT_EQ(rc, 0) << "blender failed:\n" << out;
    // The drivers (camera and light into the group) run without Python auto-exec.
    EXPECT_NE(out.find("all simple expressions: True"), std::string::npos) << out;
    EXPECT_EQ(out.find("all simple expressions: False"), std::string::npos) << out;

    int wrongFailed = 0;
    for (int f = 1; f <= kShotFrames; ++f) {
        const std::string name = std::string(kShotNames[f - 1]);
        const Comparison c = compareHighlightFiles(shotFile(dir, "blender", f), glintShot(dir, f));
        printComparison("blender " + name, c);
        EXPECT_TRUE(matches(c)) << "frame " << f << " (" << name << ")";
        EXPECT_GT(c.regionPixels, 50) << "frame " << f << ": the reference shows no highlight";
        const Comparison w = compareHighlightFiles(shotFile(dir, "wrong", f), glintShot(dir, f));
        printComparison("wrong du sign, " + name, w);
        wrongFailed += w.iou < 0.95;  // fails on the shape, not on the colour tolerance
        const Comparison o = compareHighlightFiles(shotFile(opsDir, "blender", f), glintShot(opsDir, f));
        printComparison("operations, " + name, o);
        EXPECT_TRUE(matchesOps(o)) << "operations, frame " << f << " (" << name << ")";
        EXPECT_GT(o.regionPixels, 50) << "operations, frame " << f << ": the reference shows no highlight";
        // gamma 0.7: the highlight follows the normals of the hair strands and breaks into
        // strands a pixel or two wide, where a slightly different normal turns single pixels
        // (Blender's custom normals, its own encoding, agree with the file's to 3e-5 on
        // average, 9e-3 at worst; measured: IoU >= 0.995, interior mean <= 0.08/255, max up to
        // 26/255 on one pixel of the shot from behind). The maximum is printed, not held.
        const Comparison g = compareHighlightFiles(shotFile(gammaDir, "blender", f), glintShot(gammaDir, f));
        printComparison("gamma 0.7, " + name, g);
        EXPECT_GE(g.iou, 0.95) << "gamma 0.7, frame " << f;
        EXPECT_LE(g.centroidError, 0.01) << "gamma 0.7, frame " << f;
        EXPECT_LE(g.interiorMean, kInteriorMeanMax) << "gamma 0.7, frame " << f;
        // The full shade: the region is the whole hair (measured: IoU 1.000, interior mean
        // <= 0.07/255; single pixels up to 50/255 where the highlight's strands turn, as above).
        const Comparison full = compareHighlightFiles(shotFile(gammaDir, "blender_final", f), gammaDir / shotFile({}, "final", f));
        printComparison("full shade, " + name, full);
        EXPECT_GE(full.iou, 0.95) << "full shade, frame " << f;
        EXPECT_LE(full.centroidError, 0.01) << "full shade, frame " << f;
        EXPECT_LE(full.interiorMean, kInteriorMeanMax) << "full shade, frame " << f;
    }
    // From the front du is 0 whatever its sign; from the side and behind it is not.
    EXPECT_GE(wrongFailed, 1) << "flipping du's sign must fail the comparison";
}

// The same material in EEVEE (Blender's GL rasteriser: Mesa's llvmpipe under xvfb-run),
// one process, the six shots: 1 TAA sample, pixel filter 0.
TEST(BlenderExport, EeveeMatchesGlintOnTheShots) {
    requireTool("blender");
    requireTool("xvfb-run");
    const fs::path dir = scratch("blender_eevee");
    const fs::path preset = prepareShots(dir);
    renderGlintShots(preset, dir);
    const fs::path package = exportShots(preset, "blender", dir, kSameMasks);
    const fs::path log = dir / "blender.log";
    const int rc = run("xvfb-run -a -s '-screen 0 640x480x24' blender -b --factory-startup --python-exit-code 1 -P '" +
                           std::string(GLINT_ENGINE_SOURCE_DIR) + "/blender/render_shots.py' -- --engine BLENDER_EEVEE --mesh '" +
                           (dir / "hair_sample.obj").string() + "' --job '" + package.string() + "' '" +
                           (dir / "eevee.####").string() + "'",
                       log);
    ASSERT_EQ(rc, 0) << "blender (EEVEE) failed:\n" << readText(log);
    for (int f = 1; f <= kShotFrames; ++f) {
        const std::string name = std::string(kShotNames[f - 1]);
        const Comparison c = compareHighlightFiles(shotFile(dir, "eevee", f), glintShot(dir, f));
        printComparison("eevee " + name, c);
        EXPECT_TRUE(matches(c)) << "frame " << f << " (" << name << ")";
    }
}

// Baked mode: the six shots exported --mode baked at the export's default cube size (256:
// each frame's cube as one strip of its six faces, cubes/cube_KKKK.exr), the group reading
// the face its direction falls on as a GPU reads a cube map, rendered in Cycles as above (one
// process: this package, then the same package with its +X and -X faces swapped in the
// script's face selection) and in EEVEE, against glint render --lookup cube of the same
// cube size. Defect 6 of issue 27: the lat-long images the package held before met the
// goals only at --cube-size 1024 (a lat-long image and a cube sample the sphere on
// different grids); the strip is the cube itself. EngineMatrix.OldBlenderLatLongMisses
// shows the lat-long failing at 256.
TEST(BlenderExport, BakedMatchesGlintCubeLookupInCyclesAndEevee) {
    requireTool("blender");
    requireTool("xvfb-run");
    const fs::path dir = scratch("blender_baked");
    const fs::path preset = prepareShots(dir);
    constexpr int kCube = 256;
    ASSERT_EQ(renderShots(preset, dir, "glint", "highlight", "cube", kCube), 0) << readText(dir / "glint.log");
    const fs::path package = exportShots(preset, "blender", dir, "--mode baked");
    const nlohmann::json params = nlohmann::json::parse(readText(package / "glint_params.json"));
    ASSERT_EQ(params["mode"], "baked");
    ASSERT_EQ(params["cube_strip"]["size"], kCube);
    ASSERT_EQ(params["cube_strip"]["width"], 6 * (kCube + 2));
    ASSERT_EQ(params["frames"].size(), static_cast<std::size_t>(kShotFrames));
    for (const auto& f : params["frames"])
        ASSERT_TRUE(fs::exists(package / f["cube_strip"].get<std::string>())) << f["cube_strip"];

    // The wrong package: +X and -X swapped where the script picks the face.
    const fs::path wrong = dir / "swapped";
    fs::copy(package, wrong, fs::copy_options::recursive);
    std::string script = readText(wrong / "glint_blender.py");
    const std::string faceLine = "b.mul(is_x, b.sub(0.5, b.mul(0.5, sx)))";
    const std::size_t at = script.find(faceLine);
    ASSERT_NE(at, std::string::npos) << "the face selection is not in glint_blender.py";
    script.replace(at, faceLine.size(), "b.mul(is_x, b.add(0.5, b.mul(0.5, sx)))");
    writeText(wrong / "glint_blender.py", script);

    const fs::path log = dir / "blender.log";
    const int rc = run("blender -b --factory-startup --python-exit-code 1 -P '" + std::string(GLINT_ENGINE_SOURCE_DIR) +
                           "/blender/render_shots.py' -- --mesh '" + (dir / "hair_sample.obj").string() + "' --job '" +
                           package.string() + "' '" + (dir / "blender.####").string() + "' --job '" + wrong.string() + "' '" +
                           (dir / "swapped.####").string() + "'",
                       log);
    const std::string out = readText(log);
    ASSERT_EQ(rc, 0) << "blender failed:\n" << out;
    // Frame k reads the k-th strip (the image users' keyed offsets, k - 1).
    for (int f = 1; f <= kShotFrames; ++f) {
        const std::string o = std::to_string(f - 1);
        EXPECT_NE(out.find("GLINT frame " + std::to_string(f) + " "), std::string::npos) << out;
        EXPECT_NE(out.find("baked image offsets [" + o + ", " + o + ", " + o + ", " + o + "]"), std::string::npos) << out;
    }
    const fs::path eeveeLog = dir / "eevee.log";
    const int eeveeRc = run("xvfb-run -a -s '-screen 0 640x480x24' blender -b --factory-startup --python-exit-code 1 -P '" +
                                std::string(GLINT_ENGINE_SOURCE_DIR) + "/blender/render_shots.py' -- --engine BLENDER_EEVEE --mesh '" +
                                (dir / "hair_sample.obj").string() + "' --job '" + package.string() + "' '" +
                                (dir / "eevee.####").string() + "'",
                            eeveeLog);
    ASSERT_EQ(eeveeRc, 0) << "blender (EEVEE) failed:\n" << readText(eeveeLog);
    int wrongFailed = 0;
    for (int f = 1; f <= kShotFrames; ++f) {
        const std::string name = std::string(kShotNames[f - 1]);
        const Comparison c = compareHighlightFiles(shotFile(dir, "blender", f), glintShot(dir, f));
        printComparison("baked " + name, c);
        EXPECT_TRUE(matches(c)) << "baked, frame " << f << " (" << name << ")";
        const Comparison e = compareHighlightFiles(shotFile(dir, "eevee", f), glintShot(dir, f));
        printComparison("baked, EEVEE, " + name, e);
        EXPECT_TRUE(matches(e)) << "baked, EEVEE, frame " << f << " (" << name << ")";
        EXPECT_GT(c.regionPixels, 50) << "frame " << f << ": the reference shows no highlight";
        const Comparison w = compareHighlightFiles(shotFile(dir, "swapped", f), glintShot(dir, f));
        printComparison("baked, +X and -X swapped, " + name, w);
        wrongFailed += !w.passes();
    }
    EXPECT_GE(wrongFailed, 1) << "the cube's +X and -X faces swapped must fail the comparison";
}

// A baked package missing one of its images: the script stops when it builds the group,
// naming the file (and the frame it was for).
TEST(BlenderExport, BakedScriptNamesAMissingImage) {
    requireTool("blender");
    const fs::path dir = scratch("blender_baked_missing");
    const fs::path preset = prepareShots(dir);
    const fs::path package = exportShots(preset, "blender", dir, "--mode baked --cube-size 8");
    const fs::path gone = package / "cubes" / "cube_0003.exr";
    ASSERT_TRUE(fs::remove(gone));
    const fs::path log = dir / "blender.log";
    const int rc = run("blender -b --factory-startup --python-exit-code 1 -P '" + (package / "glint_blender.py").string() +
                           "' -- --setup '" + (dir / "hair_sample.obj").string() + "' --clean",
                       log);
    const std::string out = readText(log);
    EXPECT_NE(rc, 0) << out;
    EXPECT_NE(out.find("the baked image " + gone.string() + " is missing (frame 3 of the package)"), std::string::npos) << out;
}

// Every operation has its nodes, square too (the matrix renders it, BlenderMatrix): the
// package's script builds a square's inputs.
TEST(BlenderExport, ExportsASquareOperation) {
    const fs::path dir = scratch("blender_square");
    const fs::path preset = prepareShots(dir);
    nlohmann::json j = nlohmann::json::parse(readText(preset));
    j["nodes"].push_back({{"id", "boxy"}, {"type", "square"}, {"params", {{"amount", 0.5}}}, {"inputs", {{"layer", "ring"}}}});
    for (nlohmann::json& n : j["nodes"])
        if (n["id"] == "sphere") n["inputs"]["layers"] = {"boxy"};
    writeText(preset, j.dump(1));
    const fs::path log = dir / "export.log";
    ASSERT_EQ(run("'" + std::string(GLINT_CLI_PATH) + "' export '" + preset.string() + "' --target blender --out '" +
                      (dir / "package").string() + "' --frames 1-6",
                  log),
              0)
        << readText(log);
    const std::string script = readText(dir / "package" / "glint_blender.py");
    EXPECT_NE(script.find("\"ops\":[\"square\"]"), std::string::npos);
}

// ---- The shot matrix (engine_matrix.hpp) ---------------------------------------------

// The add-on as a user installs it: one Blender process (under xvfb-run, for EEVEE;
// tests/engines/blender/render_matrix.py) installs glint_blender_addon.zip with
// Preferences > Add-ons > Install, enables it, points its preference at the glint
// executable, and for every package of the matrix (direct and baked, the baked ones at the
// export's default cube size) loads it onto its mesh with the add-on's operator ("Set up
// the shot"); one preset is given as the preset itself, which the add-on exports with
// glint. Every shot in Cycles and in EEVEE against glint render.
TEST(BlenderMatrix, AddonMatchesGlintInCyclesAndEevee) {
    requireTool("blender");
    requireTool("xvfb-run");
    const fs::path dir = scratch("blender_matrix");
    fs::create_directories(dir / "config");
    const std::vector<MatrixPackage> packages = matrixPackages();
    std::string jobs;
    for (const MatrixPackage& p : packages) {
        // The first package through its preset (the add-on runs glint export), the rest as packages.
        const fs::path what = &p == &packages.front() ? p.preset() : p.package("blender");
        jobs += " --job " + p.name + " '" + what.string() + "' '" + p.meshFile().string() + "'";
    }
    const fs::path log = dir / "blender.log";
    const int rc = run("BLENDER_USER_SCRIPTS='" + (dir / "scripts").string() + "' BLENDER_USER_CONFIG='" + (dir / "config").string() +
                           "' xvfb-run -a -s '-screen 0 640x480x24' blender -b --factory-startup --python-exit-code 1 -P '" +
                           std::string(GLINT_ENGINE_SOURCE_DIR) + "/blender/render_matrix.py' -- --addon '" +
                           (packages.front().package("blender") / "glint_blender_addon.zip").string() + "' --glint '" +
                           GLINT_CLI_PATH + "' --out '" + dir.string() + "'" + jobs,
                       log);
    const std::string out = readText(log);
    ASSERT_EQ(rc, 0) << "blender failed:\n" << out;
    EXPECT_NE(out.find("GLINT add-on glint_highlight enabled"), std::string::npos) << out;
    EXPECT_TRUE(fs::exists(dir / "scripts" / "addons" / "glint_highlight" / "__init__.py")) << "the add-on was not installed";
    EXPECT_NE(out.find("GLINT reloaded " + packages.front().preset().string()), std::string::npos) << out;
    for (const MatrixPackage& p : packages)
        EXPECT_NE(out.find("GLINT " + p.name + ": 6 frames"), std::string::npos) << p.name << ": no frame table\n" << out;
    for (const char* engine : {"cycles", "eevee"})
        expectMatrixMatches(std::string("blender ") + engine, [&](const MatrixPackage& p, int f) {
            char name[96];
            std::snprintf(name, sizeof name, "%s.%04d.png", p.name.c_str(), f);
            return dir / engine / name;
        }, packages);
}

}  // namespace
}  // namespace glint
