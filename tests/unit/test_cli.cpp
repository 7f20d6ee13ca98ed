// The `glint` executable end to end: exit codes, files written, nothing written on bad
// input, bit-identical output whatever --threads.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <vector>

#include <cstdio>
#include <filesystem>
#include <regex>
#include <fstream>
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "glint/graph/node_type.hpp"
#include "glint/bake/pattern.hpp"
#include "glint/io/image.hpp"
#include "glint/math/cube.hpp"
#include "glint/graph/preset.hpp"
#include "pose_test_support.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using namespace glint;

namespace {

using test::CliRun;

CliRun runGlint(const std::string& args) { return test::runCommand(std::string(GLINT_CLI_PATH) + " " + args); }

std::string angelRing() { return (test::resourceDir() / "angel_ring.json").string(); }
std::string minimal() { return (test::dataDir() / "presets" / "minimal.json").string(); }

std::string readBytes(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
}

bool emptyOrMissing(const fs::path& dir) { return !fs::exists(dir) || fs::is_empty(dir); }

}  // namespace

TEST(Cli, HelpAndVersion) {
    const CliRun help = runGlint("--help");
    EXPECT_EQ(help.code, 0);
    EXPECT_NE(help.output.find("bake"), std::string::npos);
    EXPECT_NE(help.output.find("validate"), std::string::npos);
    const CliRun bakeHelp = runGlint("bake --help");
    EXPECT_EQ(bakeHelp.code, 0);
    EXPECT_NE(bakeHelp.output.find("--threads"), std::string::npos);
    EXPECT_EQ(runGlint("--version").code, 0);
    EXPECT_EQ(runGlint("").code, 2);
    EXPECT_EQ(runGlint("frobnicate").code, 2);
}

TEST(Cli, BakesSixFacesOfTheSample) {
    const fs::path dir = test::scratchDir("cli_bake");
    const CliRun r = runGlint("bake " + angelRing() + " --size 32 --frame 7 --out " + (dir / "ring_{face}.####.png").string() +
                        " --latlong " + (dir / "ring_latlong.exr").string());
    ASSERT_EQ(r.code, 0) << r.output;
    for (const CubeFace f : kCubeFaces) {
        const fs::path p = dir / ("ring_" + std::string(faceToken(f)) + ".0007.png");
        ASSERT_TRUE(fs::exists(p)) << p;
        const StoredImage img = readStoredImage(p);
        EXPECT_EQ(img.width, 32);
        EXPECT_EQ(img.height, 32);
        EXPECT_NE(r.output.find(p.string()), std::string::npos);
    }
    const StoredImage lat = readStoredImage(dir / "ring_latlong.exr");
    EXPECT_EQ(lat.width, 128);
    EXPECT_EQ(lat.height, 64);
    const CliRun p = runGlint("bake " + angelRing() + " --size 32 -q --out " + (dir / "q_{face}.png").string() +
                              " --preview " + (dir / "preview.png").string());
    ASSERT_EQ(p.code, 0) << p.output;
    EXPECT_TRUE(p.output.empty()) << p.output;
    const StoredImage pic = readStoredImage(dir / "preview.png");
    ASSERT_EQ(pic.channels, 4);
    for (int y = 0; y < pic.height; y += 7)
        for (int x = 0; x < pic.width; x += 5) ASSERT_EQ(pic.at(x, y, 3), 1.0f);
    for (const CubeFace f : kCubeFaces) fs::remove(dir / ("q_" + std::string(faceToken(f)) + ".png"));
    fs::remove(dir / "preview.png");
    // The camera is in front and the ring follows the view: +Z holds highlight, -Z none.
    const StoredImage pz = readStoredImage(dir / "ring_pz.0007.png");
    const StoredImage nz = readStoredImage(dir / "ring_nz.0007.png");
    float pzSum = 0, nzSum = 0;
    for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 32; ++x) {
            pzSum += pz.at(x, y, 3);
            nzSum += nz.at(x, y, 3);
        }
    EXPECT_GT(pzSum, 10.0f);
    EXPECT_EQ(nzSum, 0.0f);
    std::size_t files = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++files;
    EXPECT_EQ(files, 7u) << "temporary files left behind";
}

TEST(Cli, OutputIsBitIdenticalWhateverThreads) {
    const fs::path dir = test::scratchDir("cli_threads");
    for (const int t : {1, 2, 5}) {
        const CliRun r = runGlint("bake " + angelRing() + " --size 48 --camera 2,2.5,3 --light 1,4,2 --threads " +
                            std::to_string(t) + " --out " + (dir / ("t" + std::to_string(t) + "_{face}.exr")).string());
        ASSERT_EQ(r.code, 0) << r.output;
    }
    for (const CubeFace f : kCubeFaces) {
        const std::string face(faceToken(f));
        const std::string one = readBytes(dir / ("t1_" + face + ".exr"));
        EXPECT_FALSE(one.empty());
        EXPECT_EQ(one, readBytes(dir / ("t2_" + face + ".exr"))) << face;
        EXPECT_EQ(one, readBytes(dir / ("t5_" + face + ".exr"))) << face;
    }
}

TEST(Cli, CameraOverrideMovesTheHighlight) {
    const fs::path dir = test::scratchDir("cli_camera");
    ASSERT_EQ(runGlint("bake " + angelRing() + " --size 16 --camera 5,1.6,0 -q --out " + (dir / "{face}.png").string()).code, 0);
    const StoredImage px = readStoredImage(dir / "px.png");
    const StoredImage nx = readStoredImage(dir / "nx.png");
    float pxSum = 0, nxSum = 0;
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 16; ++x) {
            pxSum += px.at(x, y, 3);
            nxSum += nx.at(x, y, 3);
        }
    EXPECT_GT(pxSum, 2.0f);   // camera at +X: the ring faces +X
    EXPECT_EQ(nxSum, 0.0f);
}

TEST(Cli, MinimalPresetFromTheReadmeBakes) {
    const fs::path dir = test::scratchDir("cli_minimal");
    const CliRun r = runGlint("bake " + minimal() + " --size 16 --out " + (dir / "m_{face}.tif").string() + " --depth 16");
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_TRUE(fs::exists(dir / "m_pz.tif"));
}

TEST(Cli, PngCompressionChangesTheFilesNotThePixels) {
    // --png-compression fast|default|small: default is the files of a bake without it.
    const fs::path dir = test::scratchDir("cli_png_compression");
    std::map<std::string, std::uintmax_t> sizes;
    for (const std::string c : {"", "fast", "default", "small"}) {
        const std::string name = c.empty() ? "none" : c;
        const CliRun r = runGlint("bake " + angelRing() + " --size 64 -q --out " + (dir / (name + "_{face}.png")).string() +
                                  " --latlong " + (dir / (name + "_ll.png")).string() +
                                  (c.empty() ? std::string() : " --png-compression " + c));
        ASSERT_EQ(r.code, 0) << r.output;
        sizes[name] = fs::file_size(dir / (name + "_pz.png")) + fs::file_size(dir / (name + "_ll.png"));
    }
    const auto bytes = [](const fs::path& p) {
        std::ifstream in(p, std::ios::binary);
        return std::string{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    };
    for (const std::string file : {"_pz.png", "_ll.png"}) {
        EXPECT_EQ(bytes(dir / ("none" + file)), bytes(dir / ("default" + file))) << file;
        const StoredImage ref = readStoredImage(dir / ("default" + file));
        for (const std::string c : {"fast", "small"}) {
            const StoredImage img = readStoredImage(dir / (c + file));
            EXPECT_EQ(img.pixels, ref.pixels) << c << file;
            EXPECT_NE(bytes(dir / (c + file)), bytes(dir / ("default" + file))) << c << file;
        }
    }
    EXPECT_GT(sizes["fast"], sizes["default"]);
    EXPECT_LE(sizes["small"], sizes["default"]);
}

TEST(Cli, PngAndExrBakesNeedNoOpenImageIO) {
    // PNG and OpenEXR go through libpng and OpenEXR directly; OpenImageIO lives in
    // glint-oiio.so, opened only for TIFF and textures (docs/architecture.md). With the
    // module made unfindable, PNG and EXR bakes (and --resume's check of their files)
    // work, and a TIFF bake fails with exit 1, naming where the module was looked for,
    // and leaves nothing behind.
    const fs::path dir = test::scratchDir("cli_no_oiio");
    const std::string env = "env GLINT_OIIO_MODULE=" + (dir / "missing-glint-oiio.so").string() + " ";
    const auto bake = [&](const std::string& args) {
        return test::runCommand(env + std::string(GLINT_CLI_PATH) + " bake " + angelRing() + " --size 16 -q " + args);
    };
    CliRun r = bake("--out " + (dir / "f_{face}.png").string());
    EXPECT_EQ(r.code, 0) << r.output;
    r = bake("--layout exr-cube --out " + (dir / "c.exr").string() + " --latlong " + (dir / "l.exr").string());
    EXPECT_EQ(r.code, 0) << r.output;
    r = bake("--resume --out " + (dir / "f_{face}.png").string());
    EXPECT_EQ(r.code, 0) << r.output;
    EXPECT_EQ(imageFileProblem(dir / "c.exr", 16, 96), "");
    r = bake("--out " + (dir / "t_{face}.tif").string());
    EXPECT_EQ(r.code, 1) << r.output;
    EXPECT_NE(r.output.find("missing-glint-oiio.so (not found)"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("GLINT_OIIO_MODULE"), std::string::npos) << r.output;
    for (const auto& e : fs::directory_iterator(dir))
        EXPECT_EQ(e.path().extension().string() == ".tif" || e.path().filename().string().find(".tmp") != std::string::npos,
                  false)
            << e.path();
    // The same bake with the module found writes the TIFF faces.
    r = test::runCommand(std::string(GLINT_CLI_PATH) + " bake " + angelRing() + " --size 16 -q --out " +
                         (dir / "t_{face}.tif").string());
    EXPECT_EQ(r.code, 0) << r.output;
    EXPECT_EQ(readStoredImage(dir / "t_px.tif").width, 16);
}

TEST(Cli, BadUsageExitsTwoAndWritesNothing) {
    const fs::path dir = test::scratchDir("cli_bad");
    const std::string out = " --out " + (dir / "o" / "x_{face}.png").string();
    struct Case {
        std::string args;
        std::string mentions;
    };
    const Case cases[] = {
        {"bake " + angelRing() + " --size 16 --out " + (dir / "o" / "x.png").string(), "{face}"},
        {"bake " + angelRing() + " --size 0" + out, "--size"},
        {"bake " + angelRing() + " --size 16 --camera 1,2" + out, "--camera"},
        {"bake " + angelRing() + " --size 16 --camera 1,2,x" + out, "--camera"},
        {"bake " + angelRing() + " --size 16 --format jpg" + out, "jpg"},
        {"bake " + angelRing() + " --size 16 --format exr" + out, "--format"},
        {"bake " + angelRing() + " --size 16 --depth 8 --out " + (dir / "o" / "x_{face}.exr").string(), "OpenEXR"},
        {"bake " + angelRing() + " --size 16 --out " + (dir / "o" / "x_{face}_##_##.png").string(), "frame"},
        {"bake " + angelRing() + " --size 16 --out " + (dir / "o" / "x_{face}").string(), "format"},
        {"bake " + (dir / "missing.json").string() + " --size 16" + out, "missing.json"},
        {"bake " + angelRing() + " --size 16 --node nope" + out, "nope"},
        {"bake " + angelRing() + " --size 16 --threads 0" + out, "--threads"},
        {"bake " + angelRing() + " --size 16 --out /proc/glint_{face}.png", "/proc"},
        {"bake " + angelRing() + " --size 16 --png-compression tiny" + out, "--png-compression"},
        {"bake " + angelRing() + " --size 16 --png-compression fast --out " + (dir / "o" / "x_{face}.exr").string(),
         "writes no PNG"},
    };
    for (const Case& c : cases) {
        const CliRun r = runGlint(c.args);
        EXPECT_EQ(r.code, 2) << c.args << "\n" << r.output;
        EXPECT_NE(r.output.find(c.mentions), std::string::npos) << c.args << "\n" << r.output;
        EXPECT_TRUE(emptyOrMissing(dir / "o")) << c.args;
    }
}

TEST(Cli, BadPresetNamesFileAndJsonPath) {
    const fs::path dir = test::scratchDir("cli_bad_preset");
    const fs::path bad = dir / "bad.json";
    std::ofstream(bad) << R"({"format": "glint-preset", "version": 1, "nodes": [
      {"id": "h", "type": "highlight", "params": {"alpha_view": "one", "shape": [{"points": [[0.1, 0.2], [0.3], [0.4, 0.5]]}]}},
      {"id": "s", "type": "guide_sphere", "params": {"center": [0, 0, 0]}, "inputs": {"layers": ["h"]}}]})";
    const CliRun r = runGlint("bake " + bad.string() + " --size 8 --out " + (dir / "o" / "{face}.png").string());
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.output.find("bad.json"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("nodes[0].params.alpha_view"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("nodes[0].params.shape[0].points[1]"), std::string::npos) << r.output;
    EXPECT_TRUE(emptyOrMissing(dir / "o"));

    const CliRun v = runGlint("validate " + bad.string());
    EXPECT_EQ(v.code, 2);
    EXPECT_NE(v.output.find("nodes[0].params.alpha_view"), std::string::npos) << v.output;
    EXPECT_NE(v.output.find("points[1]"), std::string::npos) << v.output;
    const CliRun ok = runGlint("validate " + angelRing() + " " + minimal());
    EXPECT_EQ(ok.code, 0) << ok.output;
    EXPECT_NE(ok.output.find("ok"), std::string::npos);
}

TEST(Cli, MissingMeshForTheDefaultCentreIsBadInput) {
    const fs::path dir = test::scratchDir("cli_no_mesh");
    std::ifstream in(angelRing());
    std::string text{std::istreambuf_iterator<char>(in), {}};
    std::ofstream(dir / "ring.json") << text;   // its hair_sample.obj is not beside it here
    const CliRun r = runGlint("bake " + (dir / "ring.json").string() + " --size 8 --out " + (dir / "o" / "{face}.png").string());
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("hair_sample.obj"), std::string::npos) << r.output;
    EXPECT_TRUE(emptyOrMissing(dir / "o"));
}

TEST(Cli, NodesListsTheRegistry) {
    const CliRun r = runGlint("nodes");
    EXPECT_EQ(r.code, 0);
    for (const char* t : {"highlight", "guide_sphere", "toon_shading", "alpha_view", "gamma", "rotate", "split", "gap"})
        EXPECT_NE(r.output.find(t), std::string::npos) << t;
    const CliRun j = runGlint("nodes --json");
    EXPECT_EQ(j.code, 0);
    const auto types = nlohmann::json::parse(j.output);
    ASSERT_TRUE(types.is_array());
    ASSERT_EQ(types.size(), builtinNodeTypes().types().size());
    EXPECT_EQ(types[4]["type"], "rotate");
    EXPECT_EQ(types[4]["params"][2]["name"], "angle");
    EXPECT_EQ(types[4]["params"][2]["unit"], "deg");
}


// [SECTION] sequences

namespace {

std::string animated() { return (test::resourceDir() / "angel_ring_animated.json").string(); }

std::vector<std::string> namesIn(const fs::path& dir) {
    std::vector<std::string> out;
    if (!fs::exists(dir)) return out;
    for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
    std::sort(out.begin(), out.end());
    return out;
}

void expectSameFiles(const fs::path& a, const fs::path& b) {
    const auto names = namesIn(a);
    ASSERT_FALSE(names.empty());
    ASSERT_EQ(names, namesIn(b));
    for (const auto& n : names) EXPECT_EQ(readBytes(a / n), readBytes(b / n)) << n;
}

}  // namespace

TEST(CliSequence, ChunksAreByteIdenticalToAWholeRun) {
    const fs::path dir = test::scratchDir("cli_chunks");
    const std::string common = " --size 24 -q --progress none";
    for (const std::string layout : {"faces", "exr-cube"}) {
        const std::string pat = layout == "faces" ? "r_{face}.####.png" : "r.####.exr";
        ASSERT_EQ(runGlint("bake " + animated() + " --frames 1001-1006 --layout " + layout + common + " --out " +
                           (dir / layout / "whole" / pat).string()).code, 0);
        for (const std::string chunk : {"1001-1002", "1003-1005", "1006"})
            ASSERT_EQ(runGlint("bake " + animated() + " --frames " + chunk + " --threads 1 --layout " + layout + common +
                               " --out " + (dir / layout / "chunks" / pat).string()).code, 0);
        expectSameFiles(dir / layout / "whole", dir / layout / "chunks");
    }
    EXPECT_EQ(namesIn(dir / "faces" / "whole").size(), 36u);
}

TEST(CliSequence, FramesFollowTheAnimation) {
    const fs::path dir = test::scratchDir("cli_anim");
    ASSERT_EQ(runGlint("bake " + animated() + " --frames 1,25 --size 16 -q --out " + (dir / "{face}.####.png").string()).code, 0);
    // The camera orbits from -X (frame 1) to the front (frame 25): the ring faces it.
    const auto coverage = [&](const std::string& face, int frame) {
        const StoredImage img = readStoredImage(dir / (face + "." + padFrame(frame, 4) + ".png"));
        float sum = 0;
        for (int y = 0; y < img.height; ++y)
            for (int x = 0; x < img.width; ++x) sum += img.at(x, y, 3);
        return sum;
    };
    EXPECT_GT(coverage("nx", 1), coverage("pz", 1));
    EXPECT_GT(coverage("pz", 25), coverage("nx", 25));
}

TEST(CliSequence, EveryLayoutHasItsSizeAndEnvmapAttribute) {
    const fs::path dir = test::scratchDir("cli_layouts");
    struct L {
        std::string name, ext;
        int w, h;
    };
    for (const L& l : {L{"exr-cube", "exr", 16, 96}, L{"hcross", "png", 64, 48}, L{"vcross", "png", 48, 64},
                       L{"row", "png", 96, 16}, L{"latlong", "exr", 64, 32}}) {
        const fs::path out = dir / (l.name + ".0007." + l.ext);
        const CliRun r = runGlint("bake " + angelRing() + " --size 16 --frame 7 -q --layout " + l.name + " --out " +
                                  (dir / (l.name + ".####." + l.ext)).string());
        ASSERT_EQ(r.code, 0) << l.name << r.output;
        const StoredImage img = readStoredImage(out);
        EXPECT_EQ(img.width, l.w) << l.name;
        EXPECT_EQ(img.height, l.h) << l.name;
    }
    const std::string cube = readBytes(dir / "exr-cube.0007.exr");
    EXPECT_NE(cube.find("envmap"), std::string::npos);
}

// On a terminal: one line redrawn in place (carriage returns, no newline until the end),
// no file list, and a summary that says how many frames and files, where, and how fast.
TEST(CliSequence, ProgressOnATerminalIsOneLineUpdatedInPlace) {
    const fs::path dir = test::scratchDir("cli_progress_tty");
    const CliRun r = test::runOnTerminal(std::string(GLINT_CLI_PATH) + " bake " + animated() +
                                         " --frames 1-6 --size 8 --threads 1 --out " + (dir / "{face}.####.png").string());
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;   // the summary alone
    EXPECT_NE(r.output.find('\r'), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find(".0003.png\r\n"), std::string::npos) << "no file list on a terminal:\n" << r.output;
    EXPECT_NE(r.output.find("baked 6/6 frames (100%)"), std::string::npos) << r.output;
    EXPECT_TRUE(std::regex_search(r.output, std::regex(R"(frames/s|s a frame)"))) << r.output;
    const std::regex summary(R"(baked 6 frames \(36 files\) to \S+\{face\}\.####\.png in [0-9]+\.[0-9]{2} s)");
    EXPECT_TRUE(std::regex_search(r.output, summary)) << r.output;
    for (int f = 1; f <= 6; ++f) EXPECT_TRUE(fs::exists(dir / ("px.000" + std::to_string(f) + ".png")));
}

// Not a terminal (a log, a pipe): the files one per line on stdout and a line per frame
// on stderr, with its time in two decimals and the time left.
TEST(CliSequence, ProgressTextListsTheFilesWhenNotATerminal) {
    const fs::path dir = test::scratchDir("cli_progress_text");
    const std::string out = (dir / "{face}.####.png").string();
    const std::string base = std::string(GLINT_CLI_PATH) + " bake " + animated() + " --frames 1-3 --size 8 --out " + out;
    const CliRun files = test::runCommand("{ " + base + " 2>/dev/null; }");
    ASSERT_EQ(files.code, 0) << files.output;
    EXPECT_EQ(std::count(files.output.begin(), files.output.end(), '\n'), 18) << files.output;   // 3 frames x 6 faces
    EXPECT_NE(files.output.find((dir / "nz.0002.png").string() + "\n"), std::string::npos) << files.output;
    const CliRun lines = test::runCommand("{ " + base + " 2>&1 >/dev/null; }");
    ASSERT_EQ(lines.code, 0) << lines.output;
    EXPECT_TRUE(std::regex_search(lines.output, std::regex(R"(frame [1-3] \(2/3\) [0-9]+\.[0-9]{2} s, [0-9]+\.[0-9]{2} s left\n)")))
        << lines.output;
    EXPECT_TRUE(std::regex_search(lines.output, std::regex(R"(baked 3 frames \(18 files\) in [0-9]+\.[0-9]{2} s)"))) << lines.output;
    EXPECT_EQ(lines.output.find('\r'), std::string::npos) << lines.output;
    // --progress line asks for the in-place line even in a log; stdout still lists the files.
    const CliRun forced = test::runCommand("{ " + base + " --progress line 2>&1 >/dev/null; }");
    EXPECT_NE(forced.output.find('\r'), std::string::npos) << forced.output;
    EXPECT_EQ(runGlint("bake " + animated() + " --progress loud --size 8 --out " + out).code, 2);
}

TEST(CliSequence, ProgressJsonIsOneObjectPerLine) {
    const fs::path dir = test::scratchDir("cli_progress");
    const std::string cmd = std::string(GLINT_CLI_PATH) + " bake " + animated() + " --frames 1-4 --size 8 --progress json --out " +
                            (dir / "{face}.####.png").string() + " 2>&1 >/dev/null";
    FILE* pipe = ::popen(cmd.c_str(), "r");
    ASSERT_TRUE(pipe);
    char line[8192];
    int frames = 0, done = 0;
    while (std::fgets(line, sizeof line, pipe)) {
        const auto j = nlohmann::json::parse(line);
        if (j.at("event") == "frame") {
            ++frames;
            EXPECT_EQ(j.at("count"), 4);
            EXPECT_EQ(j.at("files").size(), 6u);
            EXPECT_TRUE(j.contains("eta_s"));
        }
        if (j.at("event") == "done") ++done;
    }
    EXPECT_EQ(::pclose(pipe), 0);
    EXPECT_EQ(frames, 4);
    EXPECT_EQ(done, 1);
}

TEST(CliSequence, ResumeCompletesAKilledRun) {
    const fs::path dir = test::scratchDir("cli_resume");
    const std::string args = " --frames 1-40 --size 96 --threads 1 -q --progress none --layout faces --out ";
    ASSERT_EQ(runGlint("bake " + animated() + args + (dir / "ref" / "{face}.####.exr").string()).code, 0);
    // Start the same bake and kill it hard once some frames are done.
    const fs::path out = dir / "run";
    const std::string bg = std::string(GLINT_CLI_PATH) + " bake " + animated() + args + (out / "{face}.####.exr").string() +
                           " >/dev/null 2>&1 & echo $!";
    FILE* pipe = ::popen(bg.c_str(), "r");
    ASSERT_TRUE(pipe);
    int pid = 0;
    ASSERT_EQ(std::fscanf(pipe, "%d", &pid), 1);
    ::pclose(pipe);
    for (int i = 0; i < 2000 && namesIn(out).size() < 30; ++i) ::usleep(5000);
    ::kill(pid, SIGKILL);
    for (int i = 0; i < 200 && ::kill(pid, 0) == 0; ++i) ::usleep(10000);
    const auto partial = namesIn(out);
    EXPECT_LT(partial.size(), 240u) << "the bake finished before it could be killed";
    // Every file under its final name is complete (readable, right size).
    for (const auto& n : partial) {
        if (n[0] == '.') continue;
        EXPECT_EQ(readStoredImage(out / n).width, 96) << n;
    }
    const CliRun r = runGlint("bake " + animated() + " --resume" + args + (out / "{face}.####.exr").string());
    ASSERT_EQ(r.code, 0) << r.output;
    expectSameFiles(dir / "ref", out);   // no stale temporaries either
}

TEST(CliSequence, InterruptStopsCleanlyAndSaysHowToResume) {
    const fs::path dir = test::scratchDir("cli_sigint");
    const std::string cmd = std::string(GLINT_CLI_PATH) + " bake " + animated() +
                            " --frames 1-2000 --size 64 --threads 1 -q --progress none --out " +
                            (dir / "{face}.####.png").string() + " 2>" + (dir / "err.txt").string() + " & pid=$!; " +
                            "while [ $(ls " + dir.string() + " | wc -l) -lt 20 ]; do sleep 0.05; done; kill -INT $pid; " +
                            "wait $pid; echo $?";
    FILE* pipe = ::popen(cmd.c_str(), "r");
    ASSERT_TRUE(pipe);
    int code = -1;
    ASSERT_EQ(std::fscanf(pipe, "%d", &code), 1);
    ::pclose(pipe);
    EXPECT_EQ(code, 1);
    EXPECT_NE(readBytes(dir / "err.txt").find("--resume"), std::string::npos) << readBytes(dir / "err.txt");
    for (const auto& n : namesIn(dir)) EXPECT_NE(n[0], '.') << "temporary left: " << n;
}

TEST(CliSequence, BadSequenceUsageExitsTwoAndWritesNothing) {
    const fs::path dir = test::scratchDir("cli_seq_bad");
    const std::string out = (dir / "o" / "{face}.####.png").string();
    struct Case {
        std::string args, mentions;
    };
    const Case cases[] = {
        {"--frames 10-1 --out " + out, "descending"},
        {"--frames 1-10x0 --out " + out, "--frames"},
        {"--frames abc --out " + out, "--frames"},
        {"--frames 1-3 --out " + (dir / "o" / "{face}.png").string(), "frame number"},
        {"--layout cubemap --out " + out, "--layout"},
        {"--layout exr-cube --out " + (dir / "o" / "{face}.####.exr").string(), "{face}"},
        {"--progress loud --out " + out, "--progress"},
        {"--frames 1-3 --latlong " + (dir / "o" / "lat.exr").string() + " --out " + out, "--latlong"},
    };
    for (const Case& c : cases) {
        const CliRun r = runGlint("bake " + animated() + " --size 8 " + c.args);
        EXPECT_EQ(r.code, 2) << c.args << "\n" << r.output;
        EXPECT_NE(r.output.find(c.mentions), std::string::npos) << c.args << "\n" << r.output;
        EXPECT_TRUE(emptyOrMissing(dir / "o")) << c.args;
    }
}

TEST(CliSequence, BadCurvesExitTwoNamingTheKeyAndWriteNothing) {
    const fs::path dir = test::scratchDir("cli_bad_curve");
    std::ifstream in(animated());
    nlohmann::json j = nlohmann::json::parse(in);
    std::size_t ring = 0;
    for (std::size_t i = 0; i < j["nodes"].size(); ++i)
        if (j["nodes"][i]["type"] == "highlight") ring = i;
    j["nodes"][ring]["animation"]["intensity"] = {{"keys", {{1, 1.0}, {10, 0.5}, {10, 0.7}}}};
    j["mesh"] = (test::resourceDir() / "hair_sample.obj").string();
    std::ofstream(dir / "curves.json") << j.dump(2);
    const CliRun r = runGlint("bake " + (dir / "curves.json").string() + " --frames 1-3 --size 8 --out " +
                              (dir / "o" / "{face}.####.png").string());
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("curves.json"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("nodes[" + std::to_string(ring) + "].animation.intensity.keys[2]"), std::string::npos) << r.output;
    EXPECT_TRUE(emptyOrMissing(dir / "o"));
}

TEST(Cli, TheDefaultCentreComesFromTheBoundsCacheTheSecondTime) {
    // The animated sample's guide sphere has no centre: the mesh's box gives it. The
    // second bake reads the box from GLINT_CACHE_DIR instead of loading the mesh, and
    // writes the same bytes; GLINT_CACHE_DIR set empty keeps no cache.
    const fs::path dir = test::scratchDir("cli_bounds_cache");
    const auto bake = [&](const std::string& env, const std::string& name) {
        return test::runCommand(env + " " + std::string(GLINT_CLI_PATH) + " bake " + animated() + " --frame 1 --size 32 -q --layout exr-cube --out " +
                                (dir / (name + ".exr")).string());
    };
    const std::string cache = "GLINT_CACHE_DIR=" + (dir / "cache").string();
    ASSERT_EQ(bake(cache, "first").code, 0);
    ASSERT_EQ(bake(cache, "second").code, 0);
    ASSERT_EQ(bake("GLINT_CACHE_DIR=", "none").code, 0);
    const auto bytes = [](const fs::path& p) {
        std::ifstream in(p, std::ios::binary);
        return std::string{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    };
    EXPECT_EQ(bytes(dir / "first.exr"), bytes(dir / "second.exr"));
    EXPECT_EQ(bytes(dir / "first.exr"), bytes(dir / "none.exr"));
    int stored = 0;
    for (const auto& e : fs::recursive_directory_iterator(dir / "cache")) stored += e.is_regular_file();
    EXPECT_EQ(stored, 1);
}

// glint fit: the Studio's fit from the saved preset's poses (docs/cli.md, "glint fit").
TEST(CliFit, FitsThePresetsPosesAndWritesTheWeights) {
    const fs::path dir = test::scratchDir("cli_fit");
    Document d = test::ringDocument(true);
    test::setPoses(d, test::fourViews(), {0.7, 0.3, 0.6, 0.2});
    savePreset(d, dir / "posed.json");
    const CliRun text = runGlint("fit " + (dir / "posed.json").string() + " --layer a");
    ASSERT_EQ(text.code, 0) << text.output;
    EXPECT_NE(text.output.find("a: 4 poses"), std::string::npos) << text.output;
    EXPECT_TRUE(std::regex_search(text.output, std::regex(R"(alpha_view +1\.0000 +0\.7000)"))) << text.output;
    EXPECT_TRUE(std::regex_search(text.output, std::regex(R"(beta_light +0\.0000 +0\.2000)"))) << text.output;
    EXPECT_TRUE(std::regex_search(text.output, std::regex(R"(rms +[0-9.]+ +0\.0000)"))) << text.output;

    const CliRun json = runGlint("fit " + (dir / "posed.json").string() + " --layer a --json --write " + (dir / "fitted.json").string());
    ASSERT_EQ(json.code, 0) << json.output;
    const auto j = nlohmann::json::parse(json.output);
    EXPECT_NEAR(j.at("weights").at("alpha_view").get<double>(), 0.7, 1e-4);
    EXPECT_NEAR(j.at("weights").at("beta_view").get<double>(), 0.6, 1e-4);
    EXPECT_LT(j.at("rms").get<double>(), 1e-6);
    EXPECT_EQ(j.at("residuals").size(), 4u);
    const Document fitted = loadPreset(dir / "fitted.json");
    EXPECT_NEAR(std::get<double>(*fitted.param("a", "alpha_light")), 0.3, 1e-4);
    EXPECT_EQ(fitted.findNode("a")->poses, d.findNode("a")->poses);   // the poses stay in the preset

    // --hold keeps a weight; bad usage and a degenerate set say why, with exit 2.
    const CliRun held = runGlint("fit " + (dir / "posed.json").string() + " --layer a --hold alpha_light --json");
    ASSERT_EQ(held.code, 0) << held.output;
    EXPECT_EQ(nlohmann::json::parse(held.output).at("weights").at("alpha_light").get<double>(), 0.0);
    EXPECT_EQ(runGlint("fit " + (dir / "posed.json").string() + " --layer a --hold gamma").code, 2);
    const CliRun missing = runGlint("fit " + (dir / "posed.json").string() + " --layer ring");
    EXPECT_EQ(missing.code, 2);
    EXPECT_NE(missing.output.find("no node 'ring'"), std::string::npos) << missing.output;
    Document one = test::ringDocument(false);
    std::vector<test::View> views = test::fourViews();
    views.resize(1);
    test::setPoses(one, views, {0.5, 0.5, 0.5, 0.5});
    savePreset(one, dir / "one.json");
    const CliRun refused = runGlint("fit " + (dir / "one.json").string() + " --layer a --write " + (dir / "not.json").string());
    EXPECT_EQ(refused.code, 2);
    EXPECT_NE(refused.output.find((dir / "one.json").string() + ": a.poses: 'a' has 1 pose: Fit needs at least 2"),
              std::string::npos)
        << refused.output;
    EXPECT_FALSE(fs::exists(dir / "not.json"));
}
