// Hostile input, round two (docs/security.md): presets that are not files, JSON errors
// that echoed their input whole, model transforms that leave the doubles, and a preset's
// mesh confined like an asset's references (absolute buffer URIs in an --asset-path
// folder: test_asset_safety.cpp). Each case is the input that failed before its fix; the files among them
// are the fuzz corpus's regression seeds (tests/fuzz/corpus/preset/regress-*).
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "glint/error.hpp"
#include "glint/graph/preset.hpp"
#include "glint/io/text_file.hpp"
#include "test_support.hpp"

using namespace glint;
namespace fs = std::filesystem;

namespace {

fs::path presetCorpus(const std::string& name) {
    return fs::path(GLINT_TEST_DATA_DIR).parent_path() / "fuzz" / "corpus" / "preset" / name;
}

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

test::CliRun runGlint(const std::string& args) { return test::runCommand(std::string(GLINT_CLI_PATH) + " " + args); }

// The first problem loadPreset reports for `p`.
Diagnostic presetError(const fs::path& p) {
    try {
        (void)loadPreset(p);
    } catch (const InputError& e) {
        return e.diagnostics().front();
    }
    ADD_FAILURE() << p << " loaded";
    return {};
}

class HostileFiles : public testing::Test {
protected:
    void SetUp() override {
        dir = test::scratchDir(std::string("hostile_files_") + testing::UnitTest::GetInstance()->current_test_info()->name());
    }
    fs::path dir;
};

}  // namespace

// A preset argument that is a link to /dev/zero was read until the memory limit (2.1 GB),
// then reported as "unexpected end of input"; a FIFO blocked `glint bake` for ever.
TEST_F(HostileFiles, APresetMustBeARegularFile) {
    const fs::path zero = dir / "zero.json";
    fs::create_symlink("/dev/zero", zero);
    Diagnostic d = presetError(zero);
    EXPECT_EQ(d.file, zero.string());
    EXPECT_TRUE(has(d.message, "it is a character device, not a file")) << d.message;
    const test::CliRun bake = runGlint("bake " + zero.string() + " --size 8 --out " + (dir / "o" / "{face}.png").string());
    EXPECT_EQ(bake.code, 2) << bake.output;
    EXPECT_TRUE(has(bake.output, zero.string() + ": cannot read preset: it is a character device")) << bake.output;
    EXPECT_FALSE(fs::exists(dir / "o"));

    // A FIFO: refused without waiting for a writer. (Before the fix the reader blocked in
    // open(); the writer below lets such a reader finish, so a regression fails here
    // instead of hanging.)
    const fs::path fifo = dir / "fifo.json";
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    std::thread writer([&] {
        std::this_thread::sleep_for(std::chrono::milliseconds(500));
        const int fd = ::open(fifo.c_str(), O_WRONLY | O_NONBLOCK);
        if (fd >= 0) {
            (void)!::write(fd, "{}", 2);
            ::close(fd);
        }
    });
    d = presetError(fifo);
    writer.join();
    EXPECT_TRUE(has(d.message, "it is a FIFO (a pipe), not a file")) << d.message;
    const test::CliRun validate = runGlint("validate " + fifo.string());
    EXPECT_EQ(validate.code, 2) << validate.output;
    EXPECT_TRUE(has(validate.output, "FIFO")) << validate.output;

    // A folder, a missing file, and a file over the limit still say what they are.
    EXPECT_TRUE(has(presetError(dir).message, "it is a folder"));
    EXPECT_TRUE(has(presetError(dir / "missing.json").message, "no such file"));
    try {
        (void)readTextFile(presetCorpus("angel_ring.json"), 100, "preset", "x.json");
        ADD_FAILURE() << "a file over the limit was read";
    } catch (const InputError& e) {
        EXPECT_TRUE(has(e.what(), "file too large")) << e.what();
    }
}

// A JSON syntax error echoed the parser's last token whole: a megabyte string with one bad
// UTF-8 byte gave a megabyte error line, with the raw 0xFF byte in it.
TEST_F(HostileFiles, JsonErrorsQuoteAShortEscapedExcerpt) {
    const fs::path bad = presetCorpus("regress-bad-utf8-in-long-string.json");
    ASSERT_GT(fs::file_size(bad), 3000u);
    const Diagnostic d = presetError(bad);
    EXPECT_LT(d.message.size(), 300u) << d.message;
    EXPECT_TRUE(has(d.message, "ill-formed UTF-8")) << d.message;
    EXPECT_TRUE(has(d.message, "aaaa\\xFF'")) << d.message;
    EXPECT_TRUE(has(d.where, "line 1, column")) << d.where;
    const test::CliRun v = runGlint("validate " + bad.string());
    EXPECT_EQ(v.code, 2);
    EXPECT_LT(v.output.size(), 600u) << v.output.size();
    EXPECT_EQ(v.output.find('\xFF'), std::string::npos);
    // The excerpt itself: short, cut where it was shortened, escaped.
    EXPECT_EQ(excerptForMessage("abc"), "'abc'");
    EXPECT_EQ(excerptForMessage(std::string(100, 'x'), 4), "'xxxx...'");
    EXPECT_EQ(excerptForMessage("ab\ncd\xFF", 40, true), "'ab\\ncd\\xFF'");
    EXPECT_EQ(excerptForMessage(std::string(50, 'y') + "\x1b", 5, true), "'...yyyy\\x1B'");
    // A key and an unknown node name from the file are quoted the same way.
    const fs::path longKey = dir / "key.json";
    test::writeFileBytes(longKey, "{\"format\": \"glint-preset\", \"version\": 1, \"output\": \"" + std::string(2000, 'n') +
                                      "\\u001b\", \"nodes\": []}");
    const Diagnostic k = presetError(longKey);
    EXPECT_LT(k.message.size(), 200u) << k.message;
    EXPECT_EQ(k.message.find('\x1b'), std::string::npos);
}

// validate accepted these, then bake ended with "internal error: mask: polygon point is not
// finite" naming no file: a model transform the doubles cannot invert.
TEST_F(HostileFiles, AModelTransformThatCannotBeInvertedIsRefusedWhereValidateSeesIt) {
    for (const char* name : {"regress-model-scale-1e155.json", "regress-model-scale-1e308.json"}) {
        const fs::path p = presetCorpus(name);
        const std::vector<Diagnostic> problems = validatePreset(p);
        ASSERT_EQ(problems.size(), 1u) << name;
        EXPECT_EQ(problems[0].where, "scene.model") << name;
        EXPECT_TRUE(has(problems[0].message, "cannot be inverted in double precision")) << problems[0].message;
        const test::CliRun bake = runGlint("bake " + p.string() + " --size 8 -q --out " + (dir / "o" / "{face}.png").string());
        EXPECT_EQ(bake.code, 2) << bake.output;
        EXPECT_TRUE(has(bake.output, p.string() + ": scene.model:")) << bake.output;
        EXPECT_FALSE(has(bake.output, "internal error")) << bake.output;
    }
    // Large scales that the doubles hold still bake; so does an animated scale, refused
    // only at the frames that leave the doubles (named by its channel).
    nlohmann::json j = nlohmann::json::parse(test::readFileBytes(presetCorpus("regress-model-scale-1e155.json")));
    j["scene"]["model"]["scale"] = {1e100, 1e100, 1};
    test::writeFileBytes(dir / "big.json", j.dump());
    EXPECT_TRUE(validatePreset(dir / "big.json").empty());
    EXPECT_EQ(runGlint("bake " + (dir / "big.json").string() + " --size 8 -q --out " + (dir / "b" / "{face}.png").string()).code, 0);
    j["scene"]["model"]["scale"] = {1, 1, 1};
    j["frame_range"] = {1, 3};
    j["scene"]["animation"] = {{"model.scale.x", {{"keys", {{1, 1}, {2, 1}, {3, 1e160}}}}},
                               {"model.scale.y", {{"keys", {{1, 1}, {2, 1}, {3, 1e160}}}}}};
    test::writeFileBytes(dir / "animated.json", j.dump());
    const std::vector<Diagnostic> animated = validatePreset(dir / "animated.json");
    ASSERT_EQ(animated.size(), 1u);
    EXPECT_EQ(animated[0].where, "scene.animation.model.scale.x");
    EXPECT_TRUE(has(animated[0].message, "at frame 3")) << animated[0].message;
}

// A preset's mesh could name any path (../outside/x.obj was read): it is confined like an
// asset's references, to the preset's folder and the --asset-path folders.
TEST_F(HostileFiles, APresetsMeshIsConfinedToItsFolderAndTheAssetPaths) {
    fs::create_directories(dir / "presets");
    fs::create_directories(dir / "outside");
    fs::copy_file(test::resourceDir() / "hair_sample.obj", dir / "outside" / "x.obj");
    nlohmann::json j = nlohmann::json::parse(test::readFileBytes(test::resourceDir() / "angel_ring.json"));
    for (auto& n : j["nodes"])
        if (n["type"] == "guide_sphere" && n.contains("params")) n["params"].erase("center");   // the mesh gives the centre
    j["mesh"] = "../outside/x.obj";
    const fs::path preset = dir / "presets" / "p.json";
    test::writeFileBytes(preset, j.dump());
    const std::string out = " --size 8 -q --out " + (dir / "o" / "{face}.png").string();
    const test::CliRun refused = test::runCommand("GLINT_CACHE_DIR= " + std::string(GLINT_CLI_PATH) + " bake " + preset.string() + out);
    EXPECT_EQ(refused.code, 2) << refused.output;
    EXPECT_TRUE(has(refused.output, preset.string() + ": mesh: refers to '../outside/x.obj', which lies outside the asset's folder"))
        << refused.output;
    EXPECT_TRUE(has(refused.output, "--asset-path")) << refused.output;
    EXPECT_FALSE(fs::exists(dir / "o"));
    const test::CliRun allowed = test::runCommand("GLINT_CACHE_DIR= " + std::string(GLINT_CLI_PATH) + " bake " + preset.string() +
                                                  out + " --asset-path " + (dir / "outside").string());
    EXPECT_EQ(allowed.code, 0) << allowed.output;
    // The same rule in glint render's and glint export's reading of the preset, and in the API.
    const test::CliRun render = runGlint("render " + preset.string() + " --size 32x32 --samples 1 -q --out " + (dir / "r.png").string());
    EXPECT_EQ(render.code, 2) << render.output;
    EXPECT_TRUE(has(render.output, "mesh: refers to '../outside/x.obj'")) << render.output;
    const test::CliRun exported = runGlint("export " + preset.string() + " --target glsl --out " + (dir / "pkg").string());
    EXPECT_EQ(exported.code, 2) << exported.output;
    EXPECT_TRUE(has(exported.output, "mesh: refers to '../outside/x.obj'")) << exported.output;
    const Document doc = loadPreset(preset);
    EXPECT_THROW((void)confinedMeshPath(doc, preset, {}), InputError);
    AssetAccess access;
    access.extraFolders = {dir / "outside"};
    EXPECT_EQ(confinedMeshPath(doc, preset, access), fs::canonical(dir / "outside" / "x.obj"));
    // A link in the preset's folder that leads out, and a device, are refused the same way.
    fs::create_symlink(dir / "outside" / "x.obj", dir / "presets" / "link.obj");
    j["mesh"] = "link.obj";
    test::writeFileBytes(preset, j.dump());
    EXPECT_THROW((void)confinedMeshPath(loadPreset(preset), preset, {}), InputError);
    j["mesh"] = "/dev/zero";
    test::writeFileBytes(preset, j.dump());
    EXPECT_THROW((void)confinedMeshPath(loadPreset(preset), preset, {}), InputError);
    // The bundled presets name a mesh beside them and bake as before.
    EXPECT_EQ(runGlint("bake " + (test::resourceDir() / "angel_ring.json").string() + out).code, 0);
}
