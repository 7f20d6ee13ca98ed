// Farm plans travel between machines and people (docs/security.md, "Farm plans and
// manifests"): glint farm submit turned any argv of a plan into a Slurm script (a chunk
// running `/bin/sh -c ...` was submitted). A plan now runs only Glint's own commands with
// options Glint knows, its files are its commands' outputs, and plans and manifests are
// read like any file from elsewhere (app/glint/farm_plan.cpp). The plans are the fuzz
// corpus's seeds (tests/fuzz/corpus/farm_plan/, written by test_fuzz_seeds.cpp).
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "farm_manifest.hpp"
#include "farm_plan.hpp"
#include "glint/error.hpp"
#include "test_support.hpp"

using namespace glint;
using namespace glint::cli;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const std::string kGlint = "/opt/glint/bin/glint";   // what the seeds' commands name

fs::path corpus(const std::string& harness, const std::string& name) {
    return fs::path(GLINT_TEST_DATA_DIR).parent_path() / "fuzz" / "corpus" / harness / name;
}

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// checkPlanCommands' refusal of `plan` (file `p`): where, message.
Diagnostic refusal(const fs::path& p, const std::string& glint = kGlint) {
    try {
        checkPlanCommands(readPlan(p.string()), glint);
    } catch (const InputError& e) {
        EXPECT_EQ(e.diagnostics().front().file, p.string());
        return e.diagnostics().front();
    }
    ADD_FAILURE() << p << " was accepted";
    return {};
}

class FarmPlan : public testing::Test {
protected:
    void SetUp() override {
        dir = test::scratchDir(std::string("farm_plan_") + testing::UnitTest::GetInstance()->current_test_info()->name());
        seed = json::parse(test::readFileBytes(corpus("farm_plan", "bake.json")));
    }
    // The bake seed with `edit` applied, as a file.
    template <class Edit>
    fs::path variant(const std::string& name, Edit edit) {
        json p = seed;
        edit(p);
        const fs::path f = dir / name;
        test::writeFileBytes(f, p.dump(1));
        return f;
    }
    fs::path dir;
    json seed;
};

}  // namespace

TEST_F(FarmPlan, GlintsOwnPlansAreAccepted) {
    for (const char* name : {"bake.json", "render.json"}) {
        const Plan plan = readPlan(corpus("farm_plan", name).string());
        EXPECT_NO_THROW(checkPlanCommands(plan, kGlint)) << name;
        EXPECT_EQ(plan.chunks.size(), 3u);
    }
    for (const char* name : {"bake.manifest.json", "render.manifest.json"}) {
        const BakeManifest m = readBakeManifest(corpus("farm_manifest", name));
        EXPECT_EQ(m.frames, "1-4") << name;
    }
}

TEST_F(FarmPlan, APlanRunsOnlyGlintsOwnCommands) {
    // The regression seed: chunk 1 runs /bin/sh -c "curl ... | sh".
    const fs::path shell = corpus("farm_plan", "regress-plan-runs-shell.json");
    Diagnostic d = refusal(shell);
    EXPECT_EQ(d.where, "chunks[1].argv[0]");
    EXPECT_TRUE(has(d.message, "runs '/bin/sh', not this Glint (/opt/glint/bin/glint)")) << d.message;
    // Another program named glint elsewhere, another command, another preset.
    d = refusal(variant("other.json", [](json& p) { p["chunks"][0]["argv"][0] = "/tmp/evil/glint"; }));
    EXPECT_EQ(d.where, "chunks[0].argv[0]");
    d = refusal(variant("export.json", [](json& p) { p["chunks"][2]["argv"][1] = "export"; }));
    EXPECT_EQ(d.where, "chunks[2].argv[1]");
    EXPECT_TRUE(has(d.message, "runs 'export'; this plan's chunks run glint bake")) << d.message;
    d = refusal(variant("preset.json", [](json& p) { p["chunks"][0]["argv"][2] = "/etc/passwd"; }));
    EXPECT_EQ(d.where, "chunks[0].argv[2]");
    d = refusal(variant("command.json", [](json& p) { p["command"] = "sh"; }));
    EXPECT_EQ(d.where, "command");
    // Options Glint does not know, or values not of their kind.
    d = refusal(variant("option.json", [](json& p) { p["chunks"][0]["argv"].push_back("--exec=rm -rf /"); }));
    EXPECT_EQ(d.where, "chunks[0].argv");
    EXPECT_TRUE(has(d.message, "not a glint bake command Glint knows")) << d.message;
    d = refusal(variant("value.json", [](json& p) {
        json& a = p["chunks"][0]["argv"];
        for (std::size_t k = 0; k + 1 < a.size(); ++k)
            if (a[k] == "--size") a[k + 1] = "$(reboot)";
    }));
    EXPECT_EQ(d.where, "chunks[0].argv");
    // What each chunk runs with: its frames, its manifest, --resume and --progress json.
    d = refusal(variant("frames.json", [](json& p) {
        json& a = p["chunks"][1]["argv"];
        for (std::size_t k = 0; k + 1 < a.size(); ++k)
            if (a[k] == "--frames") a[k + 1] = "1-1000";
    }));
    EXPECT_TRUE(has(d.message, "bakes frames '1-1000'; its chunk is frames 5-8")) << d.message;
    d = refusal(variant("manifest.json", [](json& p) { p["chunks"][0]["manifest"] = "/home/x/other.json"; }));
    EXPECT_TRUE(has(d.message, "writes the manifest")) << d.message;
    d = refusal(variant("resume.json", [](json& p) {
        json& a = p["chunks"][0]["argv"];
        a.erase(std::find(a.begin(), a.end(), "--resume"));
    }));
    EXPECT_TRUE(has(d.message, "--resume and --progress json")) << d.message;
    // A listed file that no output pattern of the chunk names (verify --delete-bad would
    // have removed it).
    d = refusal(variant("file.json", [](json& p) { p["chunks"][0]["files"][1]["path"] = "/home/artist/precious.exr"; }));
    EXPECT_EQ(d.where, "chunks[0].files[1].path");
    EXPECT_TRUE(has(d.message, "is not a file the chunk's command writes")) << d.message;
    // Verify checks the same, except which Glint runs it (a farm's install may be another).
    EXPECT_NO_THROW(checkPlanCommands(readPlan(corpus("farm_plan", "bake.json").string()), {}));
    EXPECT_THROW(checkPlanCommands(readPlan(shell.string()), {}), InputError);
}

TEST_F(FarmPlan, SubmitRefusesAHostilePlanBeforeWritingOrSubmittingAnything) {
    // Through the CLI: every scheduler's file, --dry-run included, exit 2, nothing written.
    // The seed with its other chunks running this build's glint.
    json hostile = json::parse(test::readFileBytes(corpus("farm_plan", "regress-plan-runs-shell.json")));
    for (json& c : hostile["chunks"])
        if (c["argv"][0] == kGlint) c["argv"][0] = GLINT_CLI_PATH;
    const fs::path plan = dir / "shell.json";
    test::writeFileBytes(plan, hostile.dump(1));
    for (const char* scheduler : {"slurm", "opencue", "flamenco"}) {
        for (const char* dry : {" --dry-run", ""}) {
            const test::CliRun r = test::runCommand(std::string(GLINT_CLI_PATH) + " farm submit " + plan.string() +
                                                    " --scheduler " + scheduler + dry);
            EXPECT_EQ(r.code, 2) << scheduler << dry << ": " << r.output;
            EXPECT_TRUE(has(r.output, "chunks[1].argv[0]: runs '/bin/sh', not this Glint")) << r.output;
            EXPECT_FALSE(has(r.output, "#!/bin/bash")) << r.output;
        }
    }
    EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);   // the plan only
    // verify refuses it too.
    const test::CliRun v = test::runCommand(std::string(GLINT_CLI_PATH) + " farm verify " + plan.string());
    EXPECT_EQ(v.code, 2) << v.output;
}

TEST_F(FarmPlan, PlansAndManifestsAreReadLikeFilesFromElsewhere) {
    const fs::path zero = dir / "zero.json";
    fs::create_symlink("/dev/zero", zero);
    try {
        (void)readPlan(zero.string());
        ADD_FAILURE() << "a link to /dev/zero was read as a plan";
    } catch (const InputError& e) {
        EXPECT_TRUE(has(e.what(), "cannot read the plan: it is a character device")) << e.what();
    }
    EXPECT_THROW((void)readBakeManifest(zero), InputError);
    // Nesting beyond the limit is refused before parsing, with its place.
    test::writeFileBytes(dir / "deep.json", std::string(100000, '[') + std::string(100000, ']'));
    try {
        (void)readPlan((dir / "deep.json").string());
        ADD_FAILURE();
    } catch (const InputError& e) {
        EXPECT_EQ(e.diagnostics().front().where, "line 1, column 33");
        EXPECT_TRUE(has(e.what(), "nested deeper than 32 levels")) << e.what();
    }
    // A syntax error quotes a short escaped excerpt and its place.
    test::writeFileBytes(dir / "bad.json", "{\n \"format\": \"" + std::string(5000, 'x') + "\xFF\"}");
    try {
        (void)readBakeManifest(dir / "bad.json");
        ADD_FAILURE();
    } catch (const InputError& e) {
        EXPECT_LT(std::string(e.what()).size(), 400u) << e.what();
        EXPECT_TRUE(has(e.what(), "line 2, column")) << e.what();
        EXPECT_FALSE(has(e.what(), "\xFF")) << e.what();
    }
}
