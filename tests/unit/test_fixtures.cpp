// Presets written by Glint before node types carried their behaviour and before the
// operation nodes (versions 1 and 2, copies in tests/data/fixtures/pre-operations/) load
// and bake byte-identically: the SHA-256 of every file `glint bake` writes for them equals
// the one that Glint (commit fc55250) wrote, recorded in expected.json.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "glint/graph/preset.hpp"
#include "glint/io/sha256.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;

namespace glint {
namespace {

fs::path fixtures() { return test::dataDir() / "fixtures" / "pre-operations"; }

TEST(PresetFixtures, OlderPresetsLoadAndBakeByteIdentically) {
    std::ifstream in(fixtures() / "expected.json");
    const auto expected = nlohmann::json::parse(in);
    ASSERT_GE(expected.at("runs").size(), 6u);
    int index = 0;
    for (const auto& run : expected.at("runs")) {
        const std::string preset = run.at("preset");
        SCOPED_TRACE(preset + " run " + std::to_string(index));
        EXPECT_TRUE(validatePreset(fixtures() / preset).empty());
        // The preset beside the bundled mesh in a fresh folder, as the recording was made.
        const fs::path dir = test::scratchDir("fixture_" + std::to_string(index++));
        fs::copy_file(fixtures() / preset, dir / preset);
        fs::copy_file(test::resourceDir() / "hair_sample.obj", dir / "hair_sample.obj");
        std::string cmd = "cd '" + dir.string() + "' && '" + GLINT_CLI_PATH + "' bake " + preset + " -q --threads 2";
        for (const auto& a : run.at("args")) cmd += " '" + a.get<std::string>() + "'";
        const test::CliRun r = test::runCommand(cmd);
        ASSERT_EQ(r.code, 0) << r.output;
        std::size_t files = 0;
        for (const auto& e : fs::directory_iterator(dir / "out")) {
            (void)e;
            ++files;
        }
        EXPECT_EQ(files, run.at("files").size());
        for (const auto& [name, hash] : run.at("files").items()) {
            EXPECT_EQ(sha256OfFile(dir / "out" / name), hash.get<std::string>()) << name;
        }
    }
}

}  // namespace
}  // namespace glint
