// `glint render` end to end: sequences, the turntable, bad input (exit 2, nothing
// written), --resume.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <regex>
#include <fstream>
#include <random>
#include <vector>

#include "glint/io/image.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using namespace glint;

namespace {

test::CliRun runGlint(const std::string& args) { return test::runCommand(std::string(GLINT_CLI_PATH) + " " + args); }

std::string angelRing() { return (test::resourceDir() / "angel_ring.json").string(); }

// Pixels of the white ring: bright and unsaturated.
int ringPixels(const StoredImage& img) {
    int n = 0;
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x)
            if (img.at(x, y, 0) > 0.95f && img.at(x, y, 1) > 0.95f && img.at(x, y, 2) > 0.95f) ++n;
    return n;
}

// The ring's mean row and column.
std::pair<double, double> ringCentre(const StoredImage& img) {
    double sx = 0, sy = 0;
    int n = 0;
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x)
            if (img.at(x, y, 0) > 0.95f && img.at(x, y, 1) > 0.95f && img.at(x, y, 2) > 0.95f) {
                sx += x;
                sy += y;
                ++n;
            }
    return {n ? sx / n : -1.0, n ? sy / n : -1.0};
}

TEST(RenderCli, TurntableKeepsTheRingFacingTheCamera) {
    const fs::path dir = test::scratchDir("render_turntable");
    const auto r = runGlint("render " + angelRing() + " --size 160x120 --cube-size 128 --frames 1-4 --turntable --out " +
                            (dir / "tt.####.png").string());
    ASSERT_EQ(r.code, 0) << r.output;
    // Not a terminal: a line per frame, its time in two decimals (not 0.0851694 s).
    EXPECT_TRUE(std::regex_search(r.output, std::regex(R"(\nframe 3 \(3/4\) [0-9]+\.[0-9]{2} s, [0-9.:]+ s? ?left\n)")))
        << r.output;
    EXPECT_FALSE(std::regex_search(r.output, std::regex(R"([0-9]\.[0-9]{4,} s)"))) << r.output;
    std::vector<StoredImage> frames;
    for (int f = 1; f <= 4; ++f) {
        char name[32];
        std::snprintf(name, sizeof name, "tt.%04d.png", f);
        ASSERT_TRUE(fs::exists(dir / name)) << r.output;
        frames.push_back(readStoredImage(dir / name));
        EXPECT_EQ(frames.back().width, 160);
        EXPECT_EQ(frames.back().height, 120);
        EXPECT_EQ(frames.back().colorSpace, "sRGB");
    }
    // (alpha_v, beta_v) = (1, 1): the ring moves with the camera, so from every side of
    // the turntable it is in view, centred left-right in the upper half of the frame,
    // while the hair under it changes (front, side, back, side).
    for (const StoredImage& img : frames) {
        EXPECT_GT(ringPixels(img), 200);
        const auto [cx, cy] = ringCentre(img);
        EXPECT_NEAR(cx, 80.0, 12.0);
        EXPECT_LT(cy, 60.0);
    }
    EXPECT_NE(frames[0].pixels, frames[2].pixels);
}

// Another mesh than the preset's (CGAL's head, a different size and place): --fit puts
// all of it in the middle of the frame.
TEST(RenderCli, FitFramesAnyMesh) {
    const fs::path dir = test::scratchDir("render_fit");
    const std::string cmd = "tar -xzf /usr/share/doc/libcgal-dev/data.tar.gz -C " + dir.string() + " data/meshes/head.off";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << "libcgal-demo missing: run scripts/setup-deps.sh";
    const auto r = runGlint("render " + angelRing() + " --mesh " + (dir / "data/meshes/head.off").string() +
                            " --fit --orbit 20,10 --size 120x120 --cube-size 64 --samples 1 --out " + (dir / "head.png").string());
    ASSERT_EQ(r.code, 0) << r.output;
    const StoredImage img = readStoredImage(dir / "head.png");
    const float bg = img.at(0, 0, 0);
    double sx = 0, sy = 0;
    int n = 0, edge = 0;
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x)
            if (img.at(x, y, 0) != bg) {
                sx += x;
                sy += y;
                ++n;
                if (x == 0 || y == 0 || x == img.width - 1 || y == img.height - 1) ++edge;
            }
    EXPECT_GT(n, img.width * img.height / 6);   // the head fills a good part of the frame
    EXPECT_EQ(edge, 0);                         // and all of it is inside
    EXPECT_NEAR(sx / n, 60.0, 15.0);
    EXPECT_NEAR(sy / n, 60.0, 15.0);
}

TEST(RenderCli, BadInputWritesNothing) {
    const fs::path dir = test::scratchDir("render_bad");
    const std::string out = " --out " + (dir / "f.####.png").string();
    const std::vector<std::pair<std::string, std::string>> cases{
        {"render " + angelRing() + " --size 12by4" + out, "--size"},
        {"render " + angelRing() + " --size 0x10" + out, "--size"},
        {"render " + angelRing() + " --lookup sphere" + out, "--lookup"},
        {"render " + angelRing() + " --view shiny" + out, "--view"},
        {"render " + angelRing() + " --submesh nope" + out, "--submesh"},
        {"render " + angelRing() + " --out " + (dir / "f.####.exr").string(), "--out"},
        {"render " + angelRing() + " --frames 1-3 --out " + (dir / "f.png").string(), "frame number"},
        {"render " + angelRing() + " --turntable --orbit 10,10" + out, "--turntable"},
        {"render " + angelRing() + " --orbit 10" + out, "--orbit"},
        {"render " + angelRing() + " --mesh " + (test::dataDir() / "meshes" / "missing.obj").string() + out, "missing.obj"},
        {"render " + (test::dataDir() / "presets" / "bad_version.json").string() + out, "bad_version.json"},
    };
    for (const auto& [args, mention] : cases) {
        const auto r = runGlint(args);
        EXPECT_EQ(r.code, 2) << args << "\n" << r.output;
        EXPECT_NE(r.output.find(mention), std::string::npos) << args << "\n" << r.output;
    }
    EXPECT_TRUE(fs::is_empty(dir));
}

TEST(RenderCli, ResumeSkipsFinishedFramesAndSubMeshIsChecked) {
    const fs::path dir = test::scratchDir("render_resume");
    const std::string base = "render " + angelRing() + " --size 64x48 --cube-size 32 --samples 1 --out " + (dir / "r.####.png").string();
    ASSERT_EQ(runGlint(base + " --frames 1-2").code, 0);
    const auto before = fs::last_write_time(dir / "r.0001.png");
    // On a terminal: the in-place line and a summary that counts the frames kept.
    const auto r = test::runOnTerminal(std::string(GLINT_CLI_PATH) + " " + base + " --frames 1-3 --resume");
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("\rrendered 3/3 frames (100%), 2 skipped"), std::string::npos) << r.output;
    EXPECT_TRUE(std::regex_search(r.output, std::regex(R"(rendered 1 frame to \S+r\.####\.png, 2 skipped \(already complete\) in )")))
        << r.output;
    EXPECT_EQ(fs::last_write_time(dir / "r.0001.png"), before);
    EXPECT_TRUE(fs::exists(dir / "r.0003.png"));
    const auto views = runGlint("render " + angelRing() + " --size 64x48 --cube-size 32 --view highlight --lookup direct --out " +
                                (dir / "h.png").string());
    EXPECT_EQ(views.code, 0) << views.output;
}

// kill -9 of a render at random moments (fixed seed), each run resuming the last: only
// complete frames are ever under their final names, and a last --resume gives the same
// bytes as one whole render.
TEST(RenderCli, KilledAtRandomMomentsResumesToTheSameBytes) {
    const fs::path dir = test::scratchDir("render_kill");
    const std::string args = " --size 64x48 --cube-size 32 --samples 1 --turntable --frames 1-8 -q --out ";
    ASSERT_EQ(runGlint("render " + angelRing() + args + (dir / "ref" / "r.####.png").string()).code, 0);
    const fs::path out = dir / "run";
    const std::string cmd = std::string(GLINT_CLI_PATH) + " render " + angelRing() + " --resume" + args + (out / "r.####.png").string();
    std::mt19937 rng(11);
    for (int round = 0; round < 4; ++round) {
        test::runThenKill(cmd, std::uniform_int_distribution<unsigned>(100000, 1500000)(rng));
        if (!fs::exists(out)) continue;
        for (const auto& e : fs::directory_iterator(out)) {
            if (e.path().filename().string()[0] != '.') {
                EXPECT_EQ(imageFileProblem(e.path(), 64, 48), "") << e.path();
            }
        }
    }
    const auto r = runGlint("render " + angelRing() + " --resume" + args + (out / "r.####.png").string());
    ASSERT_EQ(r.code, 0) << r.output;
    const auto bytes = [](const fs::path& p) {
        std::ifstream in(p, std::ios::binary);
        return std::string(std::istreambuf_iterator<char>(in), {});
    };
    for (int f = 1; f <= 8; ++f) {
        const std::string name = "r.000" + std::to_string(f) + ".png";
        EXPECT_EQ(bytes(dir / "ref" / name), bytes(out / name)) << name;
    }
    const auto names = std::distance(fs::directory_iterator(out), fs::directory_iterator{});
    EXPECT_EQ(names, 8) << "stale temporaries are removed by --resume";
}

}  // namespace
