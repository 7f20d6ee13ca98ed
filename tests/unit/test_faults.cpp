// Farm faults (docs/security.md, "Output files and interrupted runs"): a full disk, a
// read-only output folder, damaged files met by --resume, SIGTERM before the first
// image, and a process killed while it saves a preset. Each must end with a clear
// error naming the path, a non-zero exit, and no file under its final name that is not
// a complete image (or, for a preset, the complete old or new text).
#include <signal.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "glint/error.hpp"
#include "glint/graph/preset.hpp"
#include "glint/io/file.hpp"
#include "glint/io/image.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using namespace glint;

namespace {

test::CliRun runGlint(const std::string& args) { return test::runCommand(std::string(GLINT_CLI_PATH) + " " + args); }
std::string animated() { return (test::resourceDir() / "angel_ring_animated.json").string(); }

std::string readBytes(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
}

std::vector<fs::path> filesIn(const fs::path& dir) {
    std::vector<fs::path> out;
    for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path());
    std::sort(out.begin(), out.end());
    return out;
}

// A small tmpfs mounted for the test (needs root, as CI runs; skipped otherwise).
class SmallDisk {
public:
    SmallDisk(const std::string& name, const std::string& options) : dir_(test::scratchDir(name) / "disk") {
        fs::create_directories(dir_);
        if (::mount("tmpfs", dir_.c_str(), "tmpfs", 0, options.c_str()) != 0) why_ = std::strerror(errno);
    }
    ~SmallDisk() {
        if (why_.empty()) ::umount2(dir_.c_str(), MNT_DETACH);
    }
    SmallDisk(const SmallDisk&) = delete;
    SmallDisk& operator=(const SmallDisk&) = delete;
    bool mounted() const { return why_.empty(); }
    const std::string& why() const { return why_; }
    const fs::path& dir() const { return dir_; }

private:
    fs::path dir_;
    std::string why_;
};

// Every file under a final name is a complete image; no temporary is left.
void expectOnlyCompleteImages(const fs::path& dir) {
    for (const fs::path& p : filesIn(dir)) {
        const std::string name = p.filename().string();
        EXPECT_NE(name[0], '.') << "temporary left behind: " << p;
        if (name[0] == '.') continue;
        EXPECT_EQ(imageFileProblem(p), "") << p;
    }
}

}  // namespace

TEST(AtomicWrite, FullDiskFailsNamingThePathAndLeavesNothing) {
    const SmallDisk disk("fault_atomic", "size=64k");
    if (!disk.mounted()) GTEST_SKIP() << "cannot mount a tmpfs here: " << disk.why();
    const fs::path target = disk.dir() / "big.bin";
    const std::string big(1 << 20, 'x');
    try {
        writeFileAtomically(target, big);
        FAIL() << "a 1 MiB write to a 64 KiB disk succeeded";
    } catch (const RuntimeFailure& e) {
        EXPECT_NE(std::string(e.what()).find(target.string()), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("No space left"), std::string::npos) << e.what();
    }
    EXPECT_TRUE(fs::is_empty(disk.dir()));
    // A write that fits still works, and replaces an old file only when it is complete.
    writeFileAtomically(target, "old");
    EXPECT_THROW(writeFileAtomically(target, big), RuntimeFailure);
    EXPECT_EQ(readBytes(target), "old");
    EXPECT_EQ(filesIn(disk.dir()).size(), 1u);
}

TEST(FullDisk, PngFacesSequenceFailsWithExitOneAndNoBrokenFile) {
    const SmallDisk disk("fault_png", "size=2m");
    if (!disk.mounted()) GTEST_SKIP() << "cannot mount a tmpfs here: " << disk.why();
    const test::CliRun r = runGlint("bake " + animated() + " --frames 1-200 --size 64 --progress none -q --out " +
                                    (disk.dir() / "f_{face}.####.png").string());
    EXPECT_EQ(r.code, 1) << r.output;
    EXPECT_NE(r.output.find("No space left on device"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(disk.dir().string()), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("baked 200"), std::string::npos) << r.output;
    ASSERT_FALSE(filesIn(disk.dir()).empty());
    expectOnlyCompleteImages(disk.dir());
}

// TIFF is written by OpenImageIO (libtiff), whose message on a full disk was only
// "TIFFWriteScanline failed ... (Write error at scanline 160)": the disk is named full as
// for PNG and OpenEXR.
TEST(FullDisk, TiffSaysTheDiskIsFull) {
    const SmallDisk disk("fault_tiff", "size=256k");
    if (!disk.mounted()) GTEST_SKIP() << "cannot mount a tmpfs here: " << disk.why();
    const test::CliRun r = runGlint("bake " + animated() + " --frames 1-200 --size 64 --progress none -q --out " +
                                    (disk.dir() / "f_{face}.####.tif").string());
    EXPECT_EQ(r.code, 1) << r.output;
    EXPECT_NE(r.output.find("No space left on device"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(disk.dir().string()), std::string::npos) << r.output;
    ASSERT_FALSE(filesIn(disk.dir()).empty());
    expectOnlyCompleteImages(disk.dir());
}

TEST(FullDisk, ExrCubeFailsAndResumeOnAFreedDiskCompletesTheShot) {
    const fs::path ref = test::scratchDir("fault_exr_ref");
    const std::string args = " --frames 1-60 --size 64 --layout exr-cube --threads 1 --progress none -q --out ";
    ASSERT_EQ(runGlint("bake " + animated() + args + (ref / "c.####.exr").string()).code, 0);
    const SmallDisk disk("fault_exr", "size=256k");
    if (!disk.mounted()) GTEST_SKIP() << "cannot mount a tmpfs here: " << disk.why();
    const std::string out = (disk.dir() / "c.####.exr").string();
    const test::CliRun r = runGlint("bake " + animated() + args + out);
    ASSERT_EQ(r.code, 1) << r.output;
    EXPECT_NE(r.output.find("No space left on device"), std::string::npos) << r.output;
    expectOnlyCompleteImages(disk.dir());
    const std::size_t kept = filesIn(disk.dir()).size();
    ASSERT_GT(kept, 0u);
    ASSERT_LT(kept, 60u);
    // Free the disk by moving what was baked to a big one, then resume there.
    const fs::path big = test::scratchDir("fault_exr_resume");
    for (const fs::path& p : filesIn(disk.dir())) fs::copy_file(p, big / p.filename());
    const test::CliRun resumed = runGlint("bake " + animated() + " --resume" + args + (big / "c.####.exr").string());
    ASSERT_EQ(resumed.code, 0) << resumed.output;
    ASSERT_EQ(filesIn(big).size(), 60u);
    for (const fs::path& p : filesIn(ref)) EXPECT_EQ(readBytes(p), readBytes(big / p.filename())) << p.filename();
}

TEST(Resume, BakesAgainWhatIsTruncatedEmptyOrFromAnotherFrame) {
    const fs::path dir = test::scratchDir("fault_resume_check");
    const std::string args = " --frames 1-6 --size 32 --threads 1 --progress none --out ";
    ASSERT_EQ(runGlint("bake " + animated() + args + (dir / "ref" / "{face}.####.png").string() + " -q").code, 0);
    const fs::path run = dir / "run";
    fs::copy(dir / "ref", run);
    // Damage three frames the way a full disk, an interrupted copy and a mix-up do.
    const std::string px2 = readBytes(run / "px.0002.png");
    { std::ofstream(run / "px.0002.png", std::ios::binary | std::ios::trunc) << px2.substr(0, px2.size() / 2); }
    { std::ofstream(run / "nz.0004.png", std::ios::binary | std::ios::trunc); }
    fs::copy_file(run / "py.0001.png", run / "py.0005.png", fs::copy_options::overwrite_existing);
    const test::CliRun r = runGlint("bake " + animated() + " --resume" + args + (run / "{face}.####.png").string());
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("px.0002.png: "), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("frame 2 baked again"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("nz.0004.png: empty file"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("py.0005.png: glint:frame is '1', expected '5'"), std::string::npos) << r.output;
    for (const fs::path& p : filesIn(dir / "ref")) EXPECT_EQ(readBytes(p), readBytes(run / p.filename())) << p.filename();
}

TEST(AtomicWrite, EveryFormatAndDepthReadsBackWhole) {
    const fs::path dir = test::scratchDir("fault_formats");
    std::vector<float> px(6 * 5 * 4);
    for (std::size_t i = 0; i < px.size(); ++i) px[i] = static_cast<float>(i % 11) / 10.0f;
    struct Case {
        ImageFormat format;
        SampleDepth depth;
        ColorEncoding encoding;
    };
    const Case cases[] = {{ImageFormat::Png, SampleDepth::U8, ColorEncoding::Srgb},
                          {ImageFormat::Png, SampleDepth::U16, ColorEncoding::Linear},
                          {ImageFormat::Exr, SampleDepth::Half, ColorEncoding::Linear},
                          {ImageFormat::Exr, SampleDepth::Float, ColorEncoding::Linear},
                          {ImageFormat::Tiff, SampleDepth::U8, ColorEncoding::Srgb},
                          {ImageFormat::Tiff, SampleDepth::U16, ColorEncoding::Srgb},
                          {ImageFormat::Tiff, SampleDepth::Float, ColorEncoding::Linear}};
    int k = 0;
    for (const Case& c : cases) {
        ImageWriteOptions o = ImageWriteOptions::defaultsFor(c.format);
        o.depth = c.depth;
        o.encoding = c.encoding;
        o.attributes = {{"glint:frame", "3"}};
        const fs::path p = dir / ("img" + std::to_string(k++) + "." + std::string(formatName(c.format)));
        writeImage(p, 6, 5, px.data(), o);
        EXPECT_EQ(imageFileProblem(p, 6, 5), "") << p;
        const StoredImage back = readStoredImage(p);
        EXPECT_EQ(back.width, 6) << p;
        EXPECT_EQ(back.channels, 4) << p;
        if (c.format == ImageFormat::Exr && c.depth == SampleDepth::Float) {
            for (std::size_t i = 0; i < px.size(); ++i) EXPECT_EQ(back.pixels[i], px[i]) << p << " sample " << i;
        }
    }
    for (const fs::path& p : filesIn(dir)) EXPECT_NE(p.filename().string()[0], '.') << "temporary left: " << p;
}

TEST(Resume, ImageFileProblemNamesWhatIsWrong) {
    const fs::path dir = test::scratchDir("fault_problem");
    std::vector<float> px(8 * 4 * 4, 0.5f);
    writeImage(dir / "a.png", 8, 4, px.data(), ImageWriteOptions::defaultsFor(ImageFormat::Png));
    writeImage(dir / "a.exr", 8, 4, px.data(), ImageWriteOptions::defaultsFor(ImageFormat::Exr));
    for (const char* name : {"a.png", "a.exr"}) {
        EXPECT_EQ(imageFileProblem(dir / name, 8, 4), "") << name;
        EXPECT_EQ(imageFileProblem(dir / name, 4, 4), "is 8x4, expected 4x4") << name;
        const std::string bytes = readBytes(dir / name);
        const fs::path cut = dir / (std::string("cut_") + name);
        std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() - 20);
        EXPECT_NE(imageFileProblem(cut, 8, 4), "") << name;
    }
    EXPECT_EQ(imageFileProblem(dir / "none.png"), "missing");
    EXPECT_EQ(imageFileProblem(dir), "not a regular file");
}

TEST(ReadOnlyFolder, BakeExitsTwoNamingTheFolder) {
    const SmallDisk disk("fault_readonly", "size=1m");
    if (!disk.mounted()) GTEST_SKIP() << "cannot mount a tmpfs here: " << disk.why();
    ASSERT_EQ(::mount(nullptr, disk.dir().c_str(), nullptr, MS_REMOUNT | MS_RDONLY, nullptr), 0) << std::strerror(errno);
    const test::CliRun r = runGlint("bake " + animated() + " --frames 1-3 --size 16 --out " +
                                    (disk.dir() / "sub" / "{face}.####.png").string());
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find(disk.dir().string()), std::string::npos) << r.output;
    EXPECT_TRUE(fs::is_empty(disk.dir()));
}

// SIGTERM once the bake has installed its handler, while it is still loading and checking
// (the sample's mesh is loaded for the sphere centre): exit 1 with the resume hint.
TEST(Signals, TermBeforeTheFirstImageExitsOne) {
    const fs::path dir = test::scratchDir("fault_sigterm");
    const std::string cmd = std::string(GLINT_CLI_PATH) + " bake " + (test::resourceDir() / "angel_ring.json").string() +
                            " --frames 1-3000 --size 16 --threads 1 --progress none -q --out " +
                            (dir / "o" / "{face}.####.png").string() + " 2>" + (dir / "err.txt").string() +
                            " & pid=$!; "
                            // Wait until SIGTERM (bit 15) is caught, then send it.
                            "for i in $(seq 1 4000); do "
                            "  m=$(awk '/^SigCgt/ {print $2}' /proc/$pid/status 2>/dev/null); "
                            "  [ -n \"$m\" ] && [ $(( 0x$m & 0x4000 )) -ne 0 ] && break; sleep 0.001; done; "
                            "kill -TERM $pid; wait $pid; echo $?";
    FILE* pipe = ::popen(cmd.c_str(), "r");
    ASSERT_TRUE(pipe);
    int code = -1;
    ASSERT_EQ(std::fscanf(pipe, "%d", &code), 1);
    ::pclose(pipe);
    EXPECT_EQ(code, 1) << readBytes(dir / "err.txt");
    EXPECT_NE(readBytes(dir / "err.txt").find("interrupted"), std::string::npos) << readBytes(dir / "err.txt");
    if (fs::exists(dir / "o")) expectOnlyCompleteImages(dir / "o");
}

// A process killed at random moments while it saves a preset (what Studio's Save and
// autosave call) never leaves the file damaged: it holds the old or the new text.
TEST(PresetSave, KilledDuringSaveKeepsTheOldOrTheNewFile) {
    const fs::path dir = test::scratchDir("fault_save");
    const fs::path file = dir / "work.json";
    Document doc = loadPreset(test::resourceDir() / "angel_ring_animated.json");
    savePreset(doc, file);
    const std::string oldText = readBytes(file);
    doc.name = "renamed while saving";
    const std::string newText = presetToJson(doc);
    std::mt19937 rng(20261216);
    for (int round = 0; round < 12; ++round) {
        const pid_t pid = ::fork();
        ASSERT_GE(pid, 0);
        if (pid == 0) {
            for (;;) {
                savePreset(doc, file);
                Document back = doc;
                back.name = loadPreset(test::resourceDir() / "angel_ring_animated.json").name;
                savePreset(back, file);
            }
        }
        ::usleep(std::uniform_int_distribution<unsigned>(2000, 40000)(rng));
        ::kill(pid, SIGKILL);
        int status = 0;
        ::waitpid(pid, &status, 0);
        const std::string now = readBytes(file);
        EXPECT_TRUE(now == oldText || now == newText) << "round " << round << ": " << now.size() << " bytes";
        EXPECT_NO_THROW((void)loadPreset(file));
    }
}


// kill -9 at random moments (fixed seed), each run resuming the last: only complete
// images are ever seen, and a last --resume gives the same bytes as one whole run.
TEST(Kill9, BakeAtRandomMomentsThenResumeIsByteIdentical) {
    const fs::path dir = test::scratchDir("fault_kill_bake");
    const std::string args = " --frames 1-30 --size 64 --threads 1 -q --progress none --layout hcross --out ";
    ASSERT_EQ(runGlint("bake " + animated() + args + (dir / "ref" / "h.####.png").string()).code, 0);
    const fs::path out = dir / "run";
    const std::string cmd = std::string(GLINT_CLI_PATH) + " bake " + animated() + " --resume" + args + (out / "h.####.png").string();
    std::mt19937 rng(7);
    for (int round = 0; round < 6; ++round) {
        test::runThenKill(cmd, std::uniform_int_distribution<unsigned>(20000, 400000)(rng));
        if (!fs::exists(out)) continue;
        for (const fs::path& p : filesIn(out)) {
            if (p.filename().string()[0] != '.') {
                EXPECT_EQ(imageFileProblem(p, 256, 192), "") << "round " << round << ": " << p;
            }
        }
    }
    const test::CliRun r = runGlint("bake " + animated() + " --resume" + args + (out / "h.####.png").string());
    ASSERT_EQ(r.code, 0) << r.output;
    const std::vector<fs::path> refs = filesIn(dir / "ref");
    ASSERT_EQ(filesIn(out).size(), refs.size());   // the stale temporaries were removed too
    for (const fs::path& p : refs) EXPECT_EQ(readBytes(p), readBytes(out / p.filename())) << p.filename();
}
