// meshBounds and its cache (docs/meshes.md, "The bounds cache"): the box of a loaded mesh,
// kept under the file's SHA-256 so that a bake needing only the default guide-sphere
// centre does not load the mesh again.

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "glint/error.hpp"
#include "glint/io/mesh.hpp"
#include "test_support.hpp"

using namespace glint;
namespace fs = std::filesystem;

namespace {

std::vector<fs::path> entries(const fs::path& folder) {
    std::vector<fs::path> out;
    if (!fs::exists(folder)) return out;
    for (const auto& e : fs::recursive_directory_iterator(folder))
        if (e.is_regular_file()) out.push_back(e.path());
    return out;
}

void expectSameBox(const Aabb& a, const Aabb& b) {
    for (int i = 0; i < 3; ++i) {
        EXPECT_EQ(a.min[i], b.min[i]) << i;
        EXPECT_EQ(a.max[i], b.max[i]) << i;
    }
}

void write(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

}  // namespace

TEST(MeshBounds, AHitGivesTheBoxOfTheLoadedMeshExactly) {
    const fs::path dir = test::scratchDir("mesh_bounds_hit");
    const MeshBoundsCache cache{dir / "cache", "9.9.9"};
    const fs::path mesh = test::resourceDir() / "hair_sample.obj";
    const Aabb loaded = boundingBox(loadMesh(mesh));
    const Aabb first = meshBounds(mesh, {}, cache);   // a miss: loads and stores
    expectSameBox(first, loaded);
    const auto stored = entries(dir / "cache");
    ASSERT_EQ(stored.size(), 1u);
    EXPECT_EQ(stored[0].extension(), ".obj");
    EXPECT_EQ(stored[0].parent_path().filename(), "9.9.9-r2");
    expectSameBox(meshBounds(mesh, {}, cache), loaded);   // a hit: the same numbers, bit for bit
    // The entry is what a hit reads: another (valid) box in it is what comes back.
    write(stored[0], "glint-mesh-bounds 1\n0x1p+0\n0x1p+1\n0x1p+2\n0x1p+3\n0x1p+4\n0x1p+5\n");
    const Aabb planted = meshBounds(mesh, {}, cache);
    EXPECT_EQ(planted.min.x, 1.0);
    EXPECT_EQ(planted.max.z, 32.0);
    // Another version of Glint does not use it.
    expectSameBox(meshBounds(mesh, {}, MeshBoundsCache{dir / "cache", "9.9.10"}), loaded);
    EXPECT_EQ(entries(dir / "cache").size(), 2u);
}

TEST(MeshBounds, DamagedEntriesAreIgnoredAndRewritten) {
    const fs::path dir = test::scratchDir("mesh_bounds_damaged");
    const MeshBoundsCache cache{dir / "cache", "1"};
    const fs::path mesh = dir / "tri.obj";
    write(mesh, "v 0 0 0\nv 2 0 0\nv 0 3 -1\nv 9 9 9\nf 1 2 3\n");   // vertex 4 is not in a face
    const Aabb loaded = boundingBox(loadMesh(mesh));
    EXPECT_EQ(loaded.max.x, 2.0);
    expectSameBox(meshBounds(mesh, {}, cache), loaded);
    const fs::path entry = entries(dir / "cache").at(0);
    for (const std::string& bad : {std::string(), std::string("glint-mesh-bounds 1\n1 2 3\n"),
                                  std::string("glint-mesh-bounds 1\n1 2 3 0 0 0\n"),   // min above max
                                  std::string("glint-mesh-bounds 1\nnan 0 0 1 1 1\n"),
                                  std::string("glint-mesh-bounds 2\n0 0 0 1 1 1\n"),
                                  std::string("glint-mesh-bounds 1\n0 0 0 1 1 1 junk\n")}) {
        write(entry, bad);
        expectSameBox(meshBounds(mesh, {}, cache), loaded);
        std::ifstream in(entry, std::ios::binary);
        const std::string now{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
        EXPECT_EQ(now.rfind("glint-mesh-bounds 1\n", 0), 0u) << "rewritten after: " << bad;
    }
    // Other bytes, another key: the box of the new bytes.
    write(mesh, "v 0 0 0\nv 5 0 0\nv 0 3 -1\nf 1 2 3\n");
    EXPECT_EQ(meshBounds(mesh, {}, cache).max.x, 5.0);
    EXPECT_EQ(entries(dir / "cache").size(), 2u);
}

TEST(MeshBounds, NoCacheOrAnUnwritableOneStillGivesTheBox) {
    const fs::path dir = test::scratchDir("mesh_bounds_none");
    const fs::path mesh = dir / "tri.obj";
    write(mesh, "v 0 0 0\nv 2 0 0\nv 0 3 -1\nf 1 2 3\n");
    const Aabb loaded = boundingBox(loadMesh(mesh));
    expectSameBox(meshBounds(mesh, {}, MeshBoundsCache{}), loaded);
    write(dir / "blocked", "a file where the cache folder would be");
    expectSameBox(meshBounds(mesh, {}, MeshBoundsCache{dir / "blocked", "1"}), loaded);
    EXPECT_TRUE(fs::is_regular_file(dir / "blocked"));
}

TEST(MeshBounds, AHitStillRefusesWhatLoadMeshRefusesFirst) {
    const fs::path dir = test::scratchDir("mesh_bounds_refused");
    const MeshBoundsCache cache{dir / "cache", "1"};
    const fs::path mesh = dir / "tri.obj";
    write(mesh, "v 0 0 0\nv 2 0 0\nv 0 3 -1\nf 1 2 3\n");
    (void)meshBounds(mesh, {}, cache);
    // The same bytes under a name whose format they are not: refused as loadMesh does.
    fs::copy_file(mesh, dir / "tri.ply");
    EXPECT_THROW((void)meshBounds(dir / "tri.ply", {}, cache), InputError);
    EXPECT_THROW((void)meshBounds(dir / "missing.obj", {}, cache), InputError);
    EXPECT_THROW((void)meshBounds("/dev/zero", {}, cache), InputError);
    // A mesh that fails to load stores nothing.
    write(dir / "broken.obj", "v 0 0 0\nf 1 2 3\n");
    EXPECT_THROW((void)meshBounds(dir / "broken.obj", {}, cache), InputError);
    EXPECT_EQ(entries(dir / "cache").size(), 1u);
}
