// What fuzzing found in Assimp's readers (docs/meshes.md, "Hostile files"): PMX counts,
// text lengths and indices it trusts (core/src/io/pmx_scan.cpp), FBX connections it
// follows for ever (fbx_scan.cpp), and crashes no pre-scan rules out, contained in a
// process of their own (assimp_process.cpp). The inputs are the fuzz corpus's seeds and
// regression files (tests/fuzz/corpus/mesh_*/).
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "glint/error.hpp"
#include "glint/io/mesh.hpp"
#include "test_support.hpp"

using namespace glint;
namespace fs = std::filesystem;

namespace {

fs::path corpus(const std::string& harness, const std::string& name) {
    return fs::path(GLINT_TEST_DATA_DIR).parent_path() / "fuzz" / "corpus" / harness / name;
}

std::string refusal(const fs::path& p) {
    try {
        (void)loadMesh(p);
    } catch (const InputError& e) {
        EXPECT_EQ(e.diagnostics().front().file, p.string());
        return e.diagnostics().front().where + ": " + e.diagnostics().front().message;
    }
    ADD_FAILURE() << p << " loaded";
    return {};
}

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// The seed quad_textured.pmx (tests/unit/test_fuzz_seeds.cpp writes it): UTF-8, 4-byte
// indices, 4 vertices of 41 bytes (BDEF1) counted at byte 41, 6 face indices, 1 texture,
// 1 material, 1 bone.
constexpr std::size_t kVertices = 41, kVertexBytes = 12 + 12 + 8 + 1 + 4 + 4;   // position, normal, UV, BDEF1 and its bone, edge
constexpr std::size_t kFaces = kVertices + 4 + 4 * kVertexBytes;

void put32(std::string& s, std::size_t at, std::int32_t v) { std::memcpy(s.data() + at, &v, 4); }

}  // namespace

TEST(AssimpPrescans, PmxCountsLengthsAndIndicesAreChecked) {
    const fs::path dir = test::scratchDir("assimp_prescans");
    const std::string seed = test::readFileBytes(corpus("mesh_pmx", "quad_textured.pmx"));
    ASSERT_GT(seed.size(), kFaces + 28);
    test::writeFileBytes(dir / "ok.pmx", seed);
    EXPECT_EQ(loadMesh(dir / "ok.pmx").triangles.size(), 2u);
    // Found by fuzz_mesh_pmx: a 426-byte file whose count made Assimp allocate 4.2 GB.
    const fs::path found = corpus("mesh_pmx", "regress-pmx-count-4gb.pmx");
    EXPECT_TRUE(has(refusal(found), "PMX: ")) << refusal(found);
    const auto variant = [&](const std::string& name, auto edit) {
        std::string b = seed;
        edit(b);
        test::writeFileBytes(dir / name, b);
        return refusal(dir / name);
    };
    // A vertex count far beyond the file, a face index past the vertices, a text longer
    // than the file, a material drawing more faces than there are.
    EXPECT_TRUE(has(variant("count.pmx", [](std::string& b) { put32(b, kVertices, 0x04000000); }),
                    "byte 45: PMX: the file announces 67108864 vertices of at least 41 bytes each"));
    EXPECT_TRUE(has(variant("face.pmx", [](std::string& b) { put32(b, kFaces + 4 + 8, 4); }),
                    "PMX: face index 2 is 4, not one of the 4 vertices"));
    EXPECT_TRUE(has(variant("text.pmx", [](std::string& b) { put32(b, 17, 1 << 30); }),
                    "PMX: a model name or comment announces 1073741824 bytes"));
    EXPECT_TRUE(has(variant("weight.pmx", [](std::string& b) { b[kVertices + 4 + 32] = 7; }),
                    "PMX: vertex 0 has weight type 7 (0 to 4)"));
    const std::size_t textures = kFaces + 4 + 6 * 4;
    EXPECT_TRUE(has(variant("textures.pmx", [&](std::string& b) { put32(b, textures, 1000); }),
                    "PMX: the file announces 1000 textures"));
    // A header that is not PMX 2.0/2.1, or index sizes that are not 1, 2 or 4.
    EXPECT_TRUE(has(variant("version.pmx", [](std::string& b) { b[7] = 0x41; }), "PMX version"));
    EXPECT_TRUE(has(variant("index.pmx", [](std::string& b) { b[11] = 3; }), "PMX: vertex index size 3 (1, 2 or 4)"));
}

// Found by the fuzz harnesses: Assimp 5.2's Collada, DirectX and MD2 readers dereference
// NULL or wild pointers on these small damaged files (SIGSEGV; the release build saw some
// of them as "internal error: std::bad_alloc"), and its FBX converter recursed for ever on
// a model connected to itself. Assimp reads in a process of its own
// (core/src/io/assimp_process.cpp): each is this file's InputError, and the next load works.
TEST(AssimpPrescans, AssimpCrashesEndOnlyItsOwnProcess) {
    const struct {
        const char* harness;
        const char* name;
        const char* says;
    } found[] = {
        {"mesh_dae", "regress-dae-null-deref.dae", "Assimp's reader crashed on it (SIGSEGV"},
        {"mesh_x", "regress-x-null-deref.x", "Assimp's reader crashed on it (SIGSEGV"},
        {"mesh_md2", "regress-md2-wild-read.md2", "Assimp's reader crashed on it (SIGSEGV"},
        {"mesh_fbx", "regress-fbx-model-connected-to-itself.fbx", "FBX: object 2000 is connected to itself"},
    };
    for (const auto& f : found) {
        const fs::path p = corpus(f.harness, f.name);
        ASSERT_TRUE(fs::exists(p)) << p;
        EXPECT_TRUE(has(refusal(p), f.says)) << f.name << ": " << refusal(p);
        // The seed it was mutated from still loads, in this process's next call.
        for (const auto& e : fs::directory_iterator(p.parent_path()))
            if (e.path().filename().string().rfind("regress-", 0) != 0) {
                EXPECT_GE(loadMesh(e.path()).triangles.size(), 1u) << e.path();
            }
    }
    // Through glint render: exit 2 naming the file, as for any bad mesh.
    const test::CliRun r = test::runCommand(std::string(GLINT_CLI_PATH) + " render " +
                                            (test::resourceDir() / "angel_ring.json").string() + " --mesh " +
                                            corpus("mesh_x", "regress-x-null-deref.x").string() +
                                            " --size 8x8 --samples 1 --cube-size 8 -q --out " +
                                            (test::scratchDir("assimp_containment_cli") / "r.png").string());
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_TRUE(has(r.output, "regress-x-null-deref.x: Assimp's reader crashed on it")) << r.output;
}
