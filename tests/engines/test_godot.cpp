// glint export --target godot in the real client (docs/engines/godot.md). Label engines.
//
// Godot 3.2.3 (Debian's godot3, GLES3 on llvmpipe under xvfb-run) loads the exported
// package, renders the six shots with the package's cameras at 160x120, the highlight
// term alone on black (the material's glint_highlight_only), and writes 8-bit sRGB PNGs
// (Godot's own linear -> sRGB pass, rounded to 8 bits by tests/engines/godot/
// render_shots.gd); each is compared with glint render of the same frame.
//
// The package has the default --mask-size 256 and the reference (renderGlintShots) samples
// masks of that height (glint render --cube-size 128); the script reads glint_masks.f32,
// the float masks glint render samples (with the 8-bit glint_masks.png the interior
// colour error is larger on the ring's soft edge: docs/engines/godot.md).
#include <cstdint>
#include <cstring>

#include <nlohmann/json.hpp>
#include <zlib.h>

#include "engine_matrix.hpp"
#include "engine_test_support.hpp"
#include "glint/io/mesh.hpp"
#include "glint/io/image.hpp"

namespace glint {
namespace {

using namespace engines_test;

// Where the shots' highlight is in an exported Godot project (the add-on's folder for it).
const char* const kShotsData = "addons/glint/highlights/engine_test_shots/";

// Godot under a virtual X server, no audio; its user data (logs, settings) under the
// test's scratch folder instead of ~/.local/share/godot.
std::string godot(const fs::path& dir) {
    const std::string xdg = (dir / "xdg").string();
    return "XDG_DATA_HOME='" + xdg + "/data' XDG_CONFIG_HOME='" + xdg + "/config' XDG_CACHE_HOME='" + xdg +
           "/cache' xvfb-run -a godot3 --audio-driver Dummy";
}

// Runs the test-side script in `package`: shot.NNNN.png into `out`. One Godot start.
// `view`: "highlight" (the highlight term alone) or "final" (the material's default).
int renderInGodot(const fs::path& package, const fs::path& out, const fs::path& log,
                  const std::string& view = "highlight") {
    fs::create_directories(out);
    for (const char* script : {"render_shots.gd", "shot_viewport.gd"})
        fs::copy_file(fs::path(GLINT_ENGINE_SOURCE_DIR) / "godot" / script, package / script, fs::copy_options::overwrite_existing);
    return run("GLINT_SHOT_VIEW=" + view + " GLINT_SHOT_DIR='" + out.string() + "' " + godot(out.parent_path()) + " --path '" +
                   package.string() + "' -s res://render_shots.gd",
               log);
}

// Godot's log shows no script or shader error.
void expectCleanLog(const fs::path& log) {
    const std::string text = readText(log);
    EXPECT_EQ(text.find("SHADER ERROR"), std::string::npos) << text;
    EXPECT_EQ(text.find("SCRIPT ERROR"), std::string::npos) << text;
}

fs::path godotShot(const fs::path& dir, int frame) {
    char name[32];
    std::snprintf(name, sizeof name, "shot.%04d.png", frame);
    return dir / name;
}

// The six shots in Godot against glint render; then the same package with du's sign
// flipped in the shader must fail on at least one shot.
TEST(GodotExport, ShotsInGodotMatchGlint) {
    requireTool("godot3");
    requireTool("xvfb-run");
    const fs::path dir = scratch("godot_shots");
    const fs::path preset = prepareShots(dir);
    renderGlintShots(preset, dir);
    const fs::path package = exportShots(preset, "godot", dir);
    ASSERT_TRUE(fs::exists(package / kShotsData / "glint_highlight.shader"));

    const fs::path shots = dir / "godot";
    const int rc = renderInGodot(package, shots, dir / "godot.log");
    ASSERT_EQ(rc, 0) << "godot3 failed:\n" << readText(dir / "godot.log");
    expectCleanLog(dir / "godot.log");
    for (int f = 1; f <= kShotFrames; ++f) {
        ASSERT_TRUE(fs::exists(godotShot(shots, f))) << godotShot(shots, f) << "\n" << readText(dir / "godot.log");
        const Comparison c = compareHighlightFiles(godotShot(shots, f), glintShot(dir, f));
        printComparison(std::string("godot ") + kShotNames[f - 1], c);
        EXPECT_GT(c.regionPixels, 200) << kShotNames[f - 1];
        EXPECT_TRUE(c.passes()) << kShotNames[f - 1] << ": IoU " << c.iou << ", centroid " << c.centroidError
                                << " W, interior " << c.interiorError << "/255";
    }

    // du's sign flipped in the generated shader: the ring moves the wrong way round.
    const fs::path wrong = dir / "wrong";
    fs::copy(package, wrong, fs::copy_options::recursive);
    std::string shader = readText(wrong / kShotsData / "glint_highlight.shader");
    const std::string du = "float du = (";
    ASSERT_NE(shader.find(du), std::string::npos);
    shader.replace(shader.find(du), du.size(), "float du = -(");
    writeText(wrong / kShotsData / "glint_highlight.shader", shader);
    const fs::path wrongShots = dir / "godot_wrong";
    ASSERT_EQ(renderInGodot(wrong, wrongShots, dir / "godot_wrong.log"), 0) << readText(dir / "godot_wrong.log");
    int failed = 0;
    for (int f = 1; f <= kShotFrames; ++f) {
        const Comparison c = compareHighlightFiles(godotShot(wrongShots, f), glintShot(dir, f));
        printComparison(std::string("godot, du flipped ") + kShotNames[f - 1], c);
        failed += c.passes() ? 0 : 1;
    }
    EXPECT_GE(failed, 1) << "a package with du's sign flipped passed every shot";
}

// The material's default (toon diffuse + highlight, glintShade) against glint render
// --view final of the same frames: the normals (the OBJ reader's winding, the two-sided
// flip) and the toon terms. The region compared is the whole mesh.
TEST(GodotExport, DefaultShadingInGodotMatchesGlint) {
    requireTool("godot3");
    requireTool("xvfb-run");
    const fs::path dir = scratch("godot_final");
    const fs::path preset = prepareShots(dir);
    ASSERT_EQ(renderShots(preset, dir, "glint", "final", "direct", 128), 0) << readText(dir / "glint.log");
    const fs::path package = exportShots(preset, "godot", dir);
    const fs::path shots = dir / "godot";
    ASSERT_EQ(renderInGodot(package, shots, dir / "godot.log", "final"), 0) << readText(dir / "godot.log");
    expectCleanLog(dir / "godot.log");
    for (int f = 1; f <= kShotFrames; ++f) {
        const Comparison c = compareHighlightFiles(godotShot(shots, f), glintShot(dir, f));
        printComparison(std::string("godot final ") + kShotNames[f - 1], c);
        EXPECT_GT(c.regionPixels, 3000) << kShotNames[f - 1];
        EXPECT_TRUE(c.passes()) << kShotNames[f - 1] << ": IoU " << c.iou << ", centroid " << c.centroidError
                                << " W, interior " << c.interiorError << "/255";
    }
}

// `godot3 --path PACKAGE` plays the demo scene (here one iteration: --quit) without a
// script or shader error; a broken shader shows as one.
TEST(GodotExport, DemoSceneRunsWithoutErrors) {
    requireTool("godot3");
    requireTool("xvfb-run");
    const fs::path dir = scratch("godot_demo");
    const fs::path preset = prepareShots(dir);
    const fs::path package = exportShots(preset, "godot", dir);
    ASSERT_EQ(run(godot(dir) + " --path '" + package.string() + "' --quit", dir / "demo.log"), 0)
        << readText(dir / "demo.log");
    expectCleanLog(dir / "demo.log");
    writeText(package / kShotsData / "glint_highlight.shader", readText(package / kShotsData / "glint_highlight.shader") + "\nnot a shader\n");
    run(godot(dir) + " --path '" + package.string() + "' --quit", dir / "broken.log");
    EXPECT_NE(readText(dir / "broken.log").find("SHADER ERROR"), std::string::npos) << readText(dir / "broken.log");
}

// README.txt names each file of the package (a line of its own, then the text indented),
// and every one is there; every file there is named.
TEST(GodotExport, PackageHoldsTheFilesItsReadmeLists) {
    const fs::path dir = scratch("godot_files");
    const fs::path preset = prepareShots(dir);
    const fs::path package = exportShots(preset, "godot", dir);
    std::istringstream readme(readText(package / "README.txt"));
    std::vector<std::string> listed;
    for (std::string line; std::getline(readme, line);)
        if (!line.empty() && line[0] != ' ' && line.find(' ') == std::string::npos && line.find('.') != std::string::npos)
            listed.push_back(line);
    const std::string data = kShotsData;
    for (const std::string& expected : {std::string("project.godot"), data + "glint_highlight.shader", data + "glint_frames.tres",
                                       data + "glint_masks.f32", std::string("addons/glint/glint_highlight.gd"),
                                       std::string("addons/glint/plugin.cfg"), std::string("addons/glint/plugin.gd"),
                                       std::string("addons/glint/glint_frames.gd"), std::string("addons/glint/README.md"),
                                       std::string("addons/glint/glint_obj.gd"), std::string("glint_demo.tscn"),
                                       std::string("glint_demo.gd"), std::string("glint_masks.png"), std::string("glint_params.json"),
                                       std::string("hair_sample.obj"), std::string("masks/layer_NN.png")})
        EXPECT_NE(std::find(listed.begin(), listed.end(), expected), listed.end()) << expected << " is not in README.txt";
    for (const std::string& name : listed) {
        if (name == "masks/layer_NN.png") {
            EXPECT_TRUE(fs::exists(package / "masks" / "layer_00.png"));
            continue;
        }
        EXPECT_TRUE(fs::exists(package / name)) << name << " is listed but not written";
    }
    for (const fs::directory_entry& e : fs::recursive_directory_iterator(package)) {
        if (!e.is_regular_file()) continue;
        const std::string rel = fs::relative(e.path(), package).generic_string();
        if (rel == "README.txt" || rel.rfind("masks/layer_", 0) == 0) continue;
        EXPECT_NE(std::find(listed.begin(), listed.end(), rel), listed.end()) << rel << " is written but not in README.txt";
    }
    // The frame table is a GlintFrames resource naming the shader; the shader has the switch;
    // the plugin adds the node type.
    const std::string table = readText(package / kShotsData / "glint_frames.tres");
    EXPECT_NE(table.find("res://addons/glint/glint_frames.gd"), std::string::npos);
    EXPECT_NE(table.find("shader = \"glint_highlight.shader\""), std::string::npos);
    EXPECT_NE(readText(package / "addons/glint/plugin.gd").find("add_custom_type(\"GlintHighlight\", \"MeshInstance\""), std::string::npos);
    EXPECT_NE(readText(package / "project.godot").find("enabled=PoolStringArray( \"glint\" )"), std::string::npos);
    const std::string shader = readText(package / kShotsData / "glint_highlight.shader");
    EXPECT_NE(shader.find("uniform bool glint_highlight_only"), std::string::npos);
    EXPECT_EQ(shader.find("RULE_FN "), std::string::npos);
    EXPECT_EQ(shader.find("glintData["), std::string::npos);
    // The float masks: width x height x layers float32s.
    const nlohmann::json params = nlohmann::json::parse(readText(package / "glint_params.json"));
    const std::uintmax_t texels = params["mask"]["width"].get<std::uintmax_t>() *
                                  params["mask"]["height"].get<std::uintmax_t>() * params["layers"].size();
    EXPECT_EQ(fs::file_size(package / kShotsData / "glint_masks.f32"), 4 * texels);
}

// A layer whose points move with weights other than 1 changes shape with (du, dv): direct
// mode refuses it, exit 2, naming the layer.
TEST(GodotExport, RefusesALayerWithPointWeights) {
    const fs::path dir = scratch("godot_weights");
    const fs::path preset = prepareShots(dir);
    nlohmann::json j = nlohmann::json::parse(readText(preset));
    for (nlohmann::json& n : j["nodes"])
        if (n["id"] == "ring") n["params"]["shape"][0]["points"][24]["weight"] = 0.5;
    writeText(dir / "weights.json", j.dump(1));
    const fs::path log = dir / "export.log";
    const int rc = run("'" + std::string(GLINT_CLI_PATH) + "' export '" + (dir / "weights.json").string() +
                           "' --target godot --out '" + (dir / "package").string() + "' --frames 1-6",
                       log);
    EXPECT_EQ(rc, 2) << readText(log);
    EXPECT_NE(readText(log).find("highlight 'ring'"), std::string::npos) << readText(log);
    EXPECT_NE(readText(log).find("weights"), std::string::npos) << readText(log);
    // Defect 7 of issue 27: the message said baked mode was not built; it names it as the way.
    EXPECT_NE(readText(log).find("export it with --mode baked"), std::string::npos) << readText(log);
    EXPECT_EQ(readText(log).find("not built yet"), std::string::npos) << readText(log);
    EXPECT_FALSE(fs::exists(dir / "package"));
}

// ---- Baked mode -------------------------------------------------------------------
constexpr int kCubeSize = 256;

// glint render --lookup cube of the six shots (faces of kCubeSize, as the package's):
// dir / "cube.NNNN.png".
fs::path renderGlintCubeShots(const fs::path& preset, const fs::path& dir) {
    EXPECT_EQ(renderShots(preset, dir, "cube", "highlight", "cube", kCubeSize), 0) << readText(dir / "cube.log");
    return dir;
}

fs::path cubeShot(const fs::path& dir, int frame) {
    char name[32];
    std::snprintf(name, sizeof name, "cube.%04d.png", frame);
    return dir / name;
}

// The shots of `package` rendered in Godot, compared with glint render --lookup cube: how
// many pass.
int bakedShotsPassing(const fs::path& package, const fs::path& dir, const std::string& label) {
    const fs::path shots = dir / ("godot_" + label);
    const fs::path log = dir / ("godot_" + label + ".log");
    EXPECT_EQ(renderInGodot(package, shots, log), 0) << readText(log);
    expectCleanLog(log);
    int passing = 0;
    for (int f = 1; f <= kShotFrames; ++f) {
        if (!fs::exists(godotShot(shots, f))) {
            ADD_FAILURE() << godotShot(shots, f) << " was not written\n" << readText(log);
            continue;
        }
        const Comparison c = compareHighlightFiles(godotShot(shots, f), cubeShot(dir, f));
        printComparison("godot baked, " + label + " " + kShotNames[f - 1], c);
        EXPECT_GT(c.regionPixels, 200) << kShotNames[f - 1];
        passing += c.passes() ? 1 : 0;
    }
    return passing;
}

// Every face of the package's cubes (RGBA half floats, one zlib stream each) mirrored top to
// bottom (rows reversed).
void flipFaceRows(const fs::path& package) {
    const nlohmann::json params = nlohmann::json::parse(readText(package / "glint_params.json"));
    const int n = params["cube"]["size"].get<int>();
    const std::size_t row = static_cast<std::size_t>(n) * 8;
    for (const fs::directory_entry& e : fs::directory_iterator(package / kShotsData / "cubes")) {
        const std::string packed = readText(e.path());
        std::string raw(row * static_cast<std::size_t>(n), '\0');
        uLongf size = static_cast<uLongf>(raw.size());
        ASSERT_EQ(uncompress(reinterpret_cast<Bytef*>(raw.data()), &size, reinterpret_cast<const Bytef*>(packed.data()),
                             static_cast<uLong>(packed.size())),
                  Z_OK)
            << e.path();
        ASSERT_EQ(size, raw.size()) << e.path();
        std::string flipped(raw.size(), '\0');
        for (int y = 0; y < n; ++y)
            flipped.replace(static_cast<std::size_t>(n - 1 - y) * row, row, raw, static_cast<std::size_t>(y) * row, row);
        uLongf bound = compressBound(static_cast<uLong>(flipped.size()));
        std::string out(bound, '\0');
        ASSERT_EQ(compress(reinterpret_cast<Bytef*>(out.data()), &bound, reinterpret_cast<const Bytef*>(flipped.data()),
                           static_cast<uLong>(flipped.size())),
                  Z_OK);
        out.resize(bound);
        writeText(e.path(), out);
    }
}

// The six shots exported --mode baked, the hair drawn in Godot with the package's baked
// material (highlight term alone), against glint render --lookup cube: all pass. That is
// what shows the faces' mapping (OpenGL's px..nz to CubeMap SIDE_RIGHT, LEFT, TOP, BOTTOM,
// BACK, FRONT, rows as the files hold them) and the half floats read as they are. Then the
// same package with the +X and -X files swapped, and with every face's rows reversed,
// must each fail at least one shot.
TEST(GodotExport, BakedShotsInGodotMatchGlintCubeLookup) {
    requireTool("godot3");
    requireTool("xvfb-run");
    const fs::path dir = scratch("godot_baked");
    const fs::path preset = prepareShots(dir);
    renderGlintCubeShots(preset, dir);
    const fs::path package = exportShots(preset, "godot", dir, "--mode baked --cube-size " + std::to_string(kCubeSize));
    const fs::path data = package / kShotsData;
    ASSERT_TRUE(fs::exists(data / "glint_baked.shader"));
    ASSERT_TRUE(fs::exists(data / "cubes" / "frame_0001_px.rgbah"));
    EXPECT_FALSE(fs::exists(data / "glint_highlight.shader"));
    const std::string shader = readText(data / "glint_baked.shader");
    EXPECT_NE(shader.find("uniform samplerCube glint_cube"), std::string::npos);
    EXPECT_NE(shader.find("glintBakedHighlight(glint_p, n)"), std::string::npos);
    EXPECT_EQ(shader.find("GLINT_CUBE_SAMPLE"), std::string::npos);
    EXPECT_EQ(bakedShotsPassing(package, dir, "baked"), kShotFrames);

    // +X and -X swapped: the side shot (camera on +X) looks at the wrong face.
    const fs::path swapped = dir / "swapped";
    fs::copy(package, swapped, fs::copy_options::recursive);
    for (int f = 1; f <= kShotFrames; ++f) {
        char px[64], nx[64];
        std::snprintf(px, sizeof px, "cubes/frame_%04d_px.rgbah", f);
        std::snprintf(nx, sizeof nx, "cubes/frame_%04d_nx.rgbah", f);
        const fs::path d = swapped / kShotsData;
        fs::rename(d / px, d / "cubes" / "tmp.rgbah");
        fs::rename(d / nx, d / px);
        fs::rename(d / "cubes" / "tmp.rgbah", d / nx);
    }
    EXPECT_LT(bakedShotsPassing(swapped, dir, "swapped"), kShotFrames) << "a package with +X and -X swapped passed every shot";

    // Every face upside down: the rows' order matters.
    const fs::path flipped = dir / "flipped";
    fs::copy(package, flipped, fs::copy_options::recursive);
    flipFaceRows(flipped);
    EXPECT_LT(bakedShotsPassing(flipped, dir, "flipped"), kShotFrames) << "a package with its faces' rows reversed passed every shot";
}

// The baked material's default (toon diffuse + the frame's cube, glintBakedShade) against
// glint render --view final --lookup cube of the same frames, over the whole mesh.
TEST(GodotExport, BakedDefaultShadingMatchesGlint) {
    requireTool("godot3");
    requireTool("xvfb-run");
    const fs::path dir = scratch("godot_baked_final");
    const fs::path preset = prepareShots(dir);
    ASSERT_EQ(renderShots(preset, dir, "cube", "final", "cube", kCubeSize), 0) << readText(dir / "cube.log");
    const fs::path package = exportShots(preset, "godot", dir, "--mode baked --cube-size " + std::to_string(kCubeSize));
    const fs::path shots = dir / "godot";
    ASSERT_EQ(renderInGodot(package, shots, dir / "godot.log", "final"), 0) << readText(dir / "godot.log");
    expectCleanLog(dir / "godot.log");
    for (int f = 1; f <= kShotFrames; ++f) {
        const Comparison c = compareHighlightFiles(godotShot(shots, f), cubeShot(dir, f));
        printComparison(std::string("godot baked final ") + kShotNames[f - 1], c);
        EXPECT_GT(c.regionPixels, 3000) << kShotNames[f - 1];
        EXPECT_TRUE(c.passes()) << kShotNames[f - 1] << ": IoU " << c.iou << ", centroid " << c.centroidError
                                << " W, interior " << c.interiorError << "/255";
    }
}

// The baked demo plays (`godot3 --path PACKAGE --quit`) without an error; with a face file
// missing, the script's error names the file.
TEST(GodotExport, BakedDemoRunsAndNamesAMissingFace) {
    requireTool("godot3");
    requireTool("xvfb-run");
    const fs::path dir = scratch("godot_baked_demo");
    const fs::path preset = prepareShots(dir);
    const fs::path package = exportShots(preset, "godot", dir, "--mode baked --cube-size 32");
    ASSERT_EQ(run(godot(dir) + " --path '" + package.string() + "' --quit", dir / "demo.log"), 0) << readText(dir / "demo.log");
    expectCleanLog(dir / "demo.log");
    EXPECT_EQ(readText(dir / "demo.log").find("glint:"), std::string::npos) << readText(dir / "demo.log");
    fs::remove(package / kShotsData / "cubes" / "frame_0001_py.rgbah");
    run(godot(dir) + " --path '" + package.string() + "' --quit", dir / "missing.log");
    const std::string log = readText(dir / "missing.log");
    EXPECT_NE(log.find(std::string("glint: cannot open res://") + kShotsData + "cubes/frame_0001_py.rgbah (frame 1's cube face py)"),
              std::string::npos)
        << log;
}

// A baked package's README names its files, and they are there.
TEST(GodotExport, BakedPackageHoldsTheFilesItsReadmeLists) {
    const fs::path dir = scratch("godot_baked_files");
    const fs::path preset = prepareShots(dir);
    const fs::path package = exportShots(preset, "godot", dir, "--mode baked --cube-size 16");
    const std::string readme = readText(package / "README.txt");
    const std::string data = kShotsData;
    for (const std::string& name : {data + "glint_baked.shader", data + "cubes/frame_NNNN_{px,nx,py,ny,pz,nz}.rgbah",
                                   data + "glint_frames.tres", std::string("addons/glint/glint_highlight.gd")})
        EXPECT_NE(readme.find("\n" + name + "\n"), std::string::npos) << name << " is not in README.txt";
    EXPECT_EQ(readme.find("glint_masks.f32"), std::string::npos);
    EXPECT_NE(readText(package / kShotsData / "glint_frames.tres").find("shader = \"glint_baked.shader\""), std::string::npos);
    const nlohmann::json params = nlohmann::json::parse(readText(package / "glint_params.json"));
    ASSERT_EQ(params["frames"].size(), static_cast<std::size_t>(kShotFrames));
    for (const nlohmann::json& f : params["frames"]) {
        ASSERT_EQ(f["cube"].size(), 6u);
        for (const nlohmann::json& name : f["cube"]) EXPECT_TRUE(fs::exists(package / name.get<std::string>())) << name;
    }
}

// ---- The shot matrix (engine_matrix.hpp) ---------------------------------------------

float halfToFloat(std::uint16_t h) {
    const std::uint32_t sign = (h & 0x8000u) << 16, exp = (h >> 10) & 0x1fu, mant = h & 0x3ffu;
    std::uint32_t bits = 0;
    if (exp == 0) {
        if (mant == 0) {
            bits = sign;
        } else {   // subnormal
            int e = -1;
            std::uint32_t m = mant;
            do {
                ++e;
                m <<= 1;
            } while ((m & 0x400u) == 0);
            bits = sign | static_cast<std::uint32_t>(127 - 15 - e) << 23 | (m & 0x3ffu) << 13;
        }
    } else if (exp == 31) {
        bits = sign | 0x7f800000u | mant << 13;
    } else {
        bits = sign | (exp + 127 - 15) << 23 | mant << 13;
    }
    float f = 0.0f;
    std::memcpy(&f, &bits, 4);
    return f;
}

// Godot's viewport texels (RGBA half floats, sRGB-encoded by Godot, rows from the bottom)
// as an 8-bit PNG, rows from the top, each value rounded.
void rgbahToPng(const fs::path& raw, const fs::path& png, int width, int height) {
    const std::string bytes = readText(raw);
    ASSERT_EQ(bytes.size(), static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 8) << raw;
    std::vector<std::uint8_t> px(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x)
            for (int c = 0; c < 4; ++c) {
                const std::size_t from = ((static_cast<std::size_t>(height - 1 - y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) * 4 +
                                          static_cast<std::size_t>(c)) * 2;
                const std::uint16_t h = static_cast<std::uint16_t>(static_cast<unsigned char>(bytes[from]) |
                                                                   static_cast<unsigned char>(bytes[from + 1]) << 8);
                const float v = c == 3 ? 1.0f : std::clamp(halfToFloat(h), 0.0f, 1.0f);
                px[(static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) * 4 + static_cast<std::size_t>(c)] =
                    static_cast<std::uint8_t>(std::lround(v * 255.0f));
            }
    writeDisplayImage(png, width, height, px.data());
}

// The add-on as a user puts it into a project of their own: a fresh project with
// addons/glint/ copied from an export (its plugin enabled), the highlight folders of every
// package of the matrix merged into it (direct and baked), the meshes; one Godot start
// renders every shot with GlintHighlight nodes (tests/engines/godot/render_matrix.gd),
// each against glint render.
TEST(GodotMatrix, AddonInAFreshProjectMatchesGlint) {
    requireTool("godot3");
    requireTool("xvfb-run");
    const fs::path project = scratch("godot_matrix");
    fs::create_directories(project / "meshes");
    writeText(project / "project.godot",
              "config_version=4\n\n[application]\n\nconfig/name=\"Glint matrix\"\n\n[editor_plugins]\n\n"
              "enabled=PoolStringArray( \"glint\" )\n");
    for (const char* script : {"render_matrix.gd", "shot_viewport.gd"})
        fs::copy_file(fs::path(GLINT_ENGINE_SOURCE_DIR) / "godot" / script, project / script);
    std::string jobs;
    for (const MatrixPackage& p : matrixPackages()) {
        // Every export's addons/glint/ merges: the same code, one highlight folder each.
        fs::copy(p.package("godot") / "addons", project / "addons",
                 fs::copy_options::recursive | fs::copy_options::overwrite_existing);
        fs::copy_file(p.meshFile(), project / "meshes" / (p.mesh + ".obj"), fs::copy_options::overwrite_existing);
        const std::string folder = godotHighlightFolder(p.package("godot"));
        const std::string data = "res://addons/glint/highlights/" + folder + "/";
        ASSERT_TRUE(fs::exists(project / "addons/glint/highlights" / folder / "glint_frames.tres")) << data;
        jobs += (jobs.empty() ? "" : ";") + p.name + "|" + data + "|res://meshes/" + p.mesh + ".obj";
    }
    const fs::path out = project / "out";
    fs::create_directories(out);
    const fs::path log = project / "godot.log";
    ASSERT_EQ(run("GLINT_MATRIX='" + jobs + "' GLINT_SHOT_DIR='" + out.string() + "' " + godot(project) + " --path '" +
                      project.string() + "' -s res://render_matrix.gd",
                  log),
              0)
        << readText(log);
    expectCleanLog(log);
    for (const MatrixPackage& p : matrixPackages())
        for (int f = 1; f <= kMatrixFrames; ++f) {
            char name[96];
            std::snprintf(name, sizeof name, "%s.%04d", p.name.c_str(), f);
            const fs::path raw = out / (std::string(name) + ".rgbah");
            if (fs::exists(raw)) rgbahToPng(raw, out / (std::string(name) + ".png"), kMatrixWidth, kMatrixHeight);
        }
    expectMatrixMatches("godot", [&](const MatrixPackage& p, int f) {
        char name[96];
        std::snprintf(name, sizeof name, "%s.%04d.png", p.name.c_str(), f);
        return out / name;
    }, matrixPackages());
}

// Defect 8 of issue 27: a preset whose mesh is not an OBJ exported a Godot demo without a
// mesh and without a word. The package now holds the mesh as an OBJ, and the demo scene
// and README.txt name it.
TEST(GodotExport, DemoGetsAMeshOfAnyFormatGlintReads) {
    const fs::path dir = scratch("godot_off_mesh");
    fs::create_directories(dir);
    const MatrixPackage p = matrixPackages().front();
    saveMesh(loadMesh(p.meshFile()), dir / "ball.off");
    nlohmann::json j = nlohmann::json::parse(readText(p.preset()));
    j["mesh"] = "ball.off";
    writeText(dir / "ball.json", j.dump(1));
    const fs::path log = dir / "export.log";
    ASSERT_EQ(run("'" + std::string(GLINT_CLI_PATH) + "' export '" + (dir / "ball.json").string() + "' --target godot --out '" +
                      (dir / "package").string() + "' --frames 1-2 -q",
                  log),
              0)
        << readText(log);
    EXPECT_TRUE(fs::exists(dir / "package" / "ball.obj"));
    EXPECT_EQ(loadMesh(dir / "package" / "ball.obj").triangleCount(), loadMesh(dir / "ball.off").triangleCount());
    EXPECT_NE(readText(dir / "package" / "glint_demo.tscn").find("mesh_obj = \"res://ball.obj\""), std::string::npos);
    EXPECT_NE(readText(dir / "package" / "README.txt").find("\nball.obj\n    The preset's mesh ball.off written as OBJ"), std::string::npos)
        << readText(dir / "package" / "README.txt");
}

}  // namespace
}  // namespace glint
