// glint::prepareBakeJob / runBakeJob (the Studio's export): settings are checked before
// anything is written, and the files equal `glint bake`'s byte for byte.
#include <algorithm>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "glint/error.hpp"
#include "glint/graph/bake_job.hpp"
#include "glint/graph/preset.hpp"
#include "glint/io/mesh.hpp"
#include "test_support.hpp"

namespace glint {
namespace {

namespace fs = std::filesystem;

std::string fileBytes(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::vector<std::string> names(const fs::path& dir) {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
    std::sort(out.begin(), out.end());
    return out;
}

struct Loaded {
    fs::path path = test::resourceDir() / "angel_ring_animated.json";
    Document doc = loadPreset(path);
    EvalContext ctx = [this] {
        EvalContext c;
        c.file = path.string();
        c.defaultOrigin = boundingBox(loadMesh(resolveMeshPath(doc, path))).centre();
        return c;
    }();
};

std::string whereOf(const std::function<void()>& fn) {
    try {
        fn();
    } catch (const InputError& e) {
        return e.diagnostics().front().where;
    }
    return "(no error)";
}

TEST(BakeJob, RefusesBadSettingsBeforeWriting) {
    const Loaded l;
    const fs::path dir = test::scratchDir("bake_job_bad");
    BakeJob j;
    j.size = 8;
    j.out = (dir / "ring.####.png").string();   // faces need {face}
    EXPECT_EQ(whereOf([&] { prepareBakeJob(l.doc, l.ctx, j); }), "--out");
    j.out = (dir / "ring_{face}.png").string();
    j.frames = {1, 2};                              // several frames need ####
    EXPECT_EQ(whereOf([&] { prepareBakeJob(l.doc, l.ctx, j); }), "--out");
    j.out = (dir / "ring_{face}.####.bmp").string();
    EXPECT_EQ(whereOf([&] { prepareBakeJob(l.doc, l.ctx, j); }), "--out");
    j.out = (dir / "ring_{face}.####.png").string();
    j.format = ImageFormat::Exr;                    // does not match .png
    EXPECT_EQ(whereOf([&] { prepareBakeJob(l.doc, l.ctx, j); }), "--format");
    j.format.reset();
    j.node = "ring";                                // not a guide_sphere
    EXPECT_EQ(whereOf([&] { prepareBakeJob(l.doc, l.ctx, j); }), "--node");
    j.node.clear();
    j.size = 0;
    EXPECT_EQ(whereOf([&] { prepareBakeJob(l.doc, l.ctx, j); }), "--size");
    EXPECT_TRUE(fs::is_empty(dir));
}

TEST(BakeJob, FilesEqualTheCliBake) {
    const Loaded l;
    const fs::path dir = test::scratchDir("bake_job_cli");
    BakeJob j;
    j.size = 12;
    j.frames = {2, 3, 7};
    j.layout = CubeLayout::VCross;
    j.out = (dir / "job" / "ring.####.png").string();
    j.preview = (dir / "job" / "pv.####.png").string();
    j.threads = 2;
    std::vector<int> reported;
    const BakeJobResult r = runBakeJob(l.doc, l.ctx, prepareBakeJob(l.doc, l.ctx, j),
                                       [&](const BakeJobProgress& p) { reported.push_back(p.frame); });
    EXPECT_EQ(r.baked, 3u);
    EXPECT_FALSE(r.cancelled);
    EXPECT_EQ(r.files.size(), 6u);
    std::sort(reported.begin(), reported.end());
    EXPECT_EQ(reported, (std::vector<int>{2, 3, 7}));

    const test::CliRun cli = test::runCommand(std::string(GLINT_CLI_PATH) + " bake " + l.path.string() +
                                              " --size 12 --frames 2,3,7 --layout vcross -q --out " +
                                              (dir / "cli" / "ring.####.png").string() + " --preview " +
                                              (dir / "cli" / "pv.####.png").string());
    ASSERT_EQ(cli.code, 0) << cli.output;
    ASSERT_EQ(names(dir / "job"), names(dir / "cli"));
    for (const std::string& f : names(dir / "job")) EXPECT_EQ(fileBytes(dir / "job" / f), fileBytes(dir / "cli" / f)) << f;
}

TEST(BakeJob, CancelStopsBetweenImages) {
    const Loaded l;
    const fs::path dir = test::scratchDir("bake_job_cancel");
    BakeJob j;
    j.size = 8;
    j.threads = 1;
    for (int f = 1; f <= 50; ++f) j.frames.push_back(f);
    j.out = (dir / "ring_{face}.####.png").string();
    std::atomic<bool> cancel{false};
    const BakeJobResult r = runBakeJob(l.doc, l.ctx, prepareBakeJob(l.doc, l.ctx, j),
                                       [&](const BakeJobProgress& p) {
                                           if (p.finished == 2) cancel.store(true);
                                       },
                                       &cancel);
    EXPECT_TRUE(r.cancelled);
    EXPECT_EQ(r.baked, 2u);
    EXPECT_EQ(names(dir).size(), 12u);   // two whole frames, no temporaries
}

}  // namespace
}  // namespace glint
