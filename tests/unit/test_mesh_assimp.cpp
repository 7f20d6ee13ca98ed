// core/io/mesh through Assimp: real sample files from Debian's assimp-testmodels package
// (/usr/share/assimp/models) for glTF 2.0, FBX, Collada, DirectX .x and MD2, sub-mesh
// look-up, and broken files (truncated, garbage, empty) of every Assimp format.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "glint/error.hpp"
#include "glint/io/character.hpp"
#include "glint/io/mesh.hpp"
#include "glint/io/scene_import.hpp"
#include "mesh_test_support.hpp"
#include "test_support.hpp"

using namespace glint;
namespace fs = std::filesystem;

using glint::test::loadError;

namespace {

const fs::path kModels = "/usr/share/assimp/models";

// The sample, or an empty path (the test then skips) when the package lacks it.
fs::path model(const std::string& relative) {
    const fs::path p = kModels / relative;
    return fs::is_regular_file(p) ? p : fs::path();
}

#define GLINT_REQUIRE_MODEL(var, relative)                                                          \
    const fs::path var = model(relative);                                                           \
    if (var.empty()) GTEST_SKIP() << (kModels / (relative)).string()                                \
                                  << " is missing (install Debian's assimp-testmodels package)"

std::vector<unsigned char> readBytes(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void writeBytes(const fs::path& p, const std::vector<unsigned char>& bytes, std::size_t count) {
    std::ofstream out(p, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(std::min(count, bytes.size())));
}

bool finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// Everything loadMesh promises about a MeshData; returns it for further checks.
MeshData loadChecked(const fs::path& file) {
    testing::internal::CaptureStderr();
    MeshData m;
    try {
        m = loadMesh(file);
    } catch (const std::exception& e) {
        testing::internal::GetCapturedStderr();
        ADD_FAILURE() << file << ": " << e.what();
        return m;
    }
    EXPECT_EQ(testing::internal::GetCapturedStderr(), "") << "stderr output while loading " << file;

    EXPECT_GT(m.triangleCount(), 0u) << file;
    EXPECT_EQ(m.normals.size(), m.positions.size()) << file;
    EXPECT_TRUE(m.uvs.empty() || m.uvs.size() == m.positions.size()) << file;
    for (std::size_t i = 0; i < m.positions.size(); ++i) {
        EXPECT_TRUE(finite(m.positions[i])) << file << " vertex " << i;
        if (i < m.normals.size()) {
            EXPECT_NEAR(glm::length(m.normals[i]), 1.0f, 1e-4f) << file << " vertex " << i;
        }
        if (::testing::Test::HasFailure()) break;
    }
    const bool inRange = std::all_of(m.triangles.begin(), m.triangles.end(), [&](const glm::uvec3& t) {
        return t.x < m.vertexCount() && t.y < m.vertexCount() && t.z < m.vertexCount();
    });
    EXPECT_TRUE(inRange) << file;
    if (!inRange) return m;

    // Sub-meshes: contiguous, in order, covering every triangle, uniquely named.
    EXPECT_FALSE(m.subMeshes.empty()) << file;
    std::size_t next = 0;
    std::set<std::string> names;
    const Aabb all = boundingBox(m);
    for (std::size_t s = 0; s < m.subMeshes.size(); ++s) {
        const SubMesh& sub = m.subMeshes[s];
        EXPECT_EQ(sub.firstTriangle, next) << file << " sub-mesh " << s;
        EXPECT_GT(sub.triangleCount, 0u) << file << " sub-mesh " << s;
        next = sub.firstTriangle + sub.triangleCount;
        EXPECT_FALSE(sub.name.empty()) << file << " sub-mesh " << s;
        EXPECT_TRUE(names.insert(sub.name).second) << file << ": duplicate sub-mesh name " << sub.name;
        const auto found = findSubMesh(m, sub.name);
        EXPECT_TRUE(found.has_value() && *found == s) << sub.name;
        const Aabb box = boundingBox(m, s);
        EXPECT_FALSE(box.empty()) << file << " sub-mesh " << s;
        for (int a = 0; a < 3; ++a) {
            EXPECT_GE(box.min[a], all.min[a]);
            EXPECT_LE(box.max[a], all.max[a]);
        }
    }
    EXPECT_EQ(next, m.triangleCount()) << file;

    // A sensible box: finite, not flat in every direction.
    EXPECT_FALSE(all.empty()) << file;
    EXPECT_TRUE(std::isfinite(all.min.x) && std::isfinite(all.max.x)) << file;
    const glm::dvec3 size = all.size();
    EXPECT_GT(std::max({size.x, size.y, size.z}), 0.0) << file;
    EXPECT_GT(size.x + size.y + size.z - std::min({size.x, size.y, size.z}), 0.0) << file;
    return m;
}


// One real sample of each Assimp format.
const std::vector<std::string>& samples() {
    static const std::vector<std::string> s{
        "glTF2/BoxTextured-glTF/BoxTextured.gltf", "glTF2/BoxTextured-glTF-Binary/BoxTextured.glb",
        "FBX/spider.fbx",                          "Collada/teapots.DAE",
        "X/Testwuson.X",                           "MD2/faerie.md2",
    };
    return s;
}

}  // namespace

// ---- Extensions --------------------------------------------------------------------------

TEST(MeshAssimp, ExtensionsAreListed) {
    const auto& exts = supportedMeshExtensions();
    for (const char* e : {".obj", ".off", ".ply", ".stl", ".om", ".gltf", ".glb", ".fbx", ".dae", ".x", ".md2", ".pmx"})
        EXPECT_NE(std::find(exts.begin(), exts.end(), e), exts.end()) << e;
    // Assimp 5.2 has no PMD reader.
    EXPECT_EQ(std::find(exts.begin(), exts.end(), ".pmd"), exts.end());
}

// ---- Real files of each format -----------------------------------------------------------

TEST(MeshAssimp, GltfWithTexture) {
    GLINT_REQUIRE_MODEL(file, "glTF2/BoxTextured-glTF/BoxTextured.gltf");
    const MeshData m = loadChecked(file);
    EXPECT_EQ(m.triangleCount(), 12u);
    EXPECT_EQ(m.vertexCount(), 24u);
    EXPECT_TRUE(m.hasUvs());
    ASSERT_EQ(m.subMeshes.size(), 1u);
    EXPECT_EQ(m.subMeshes[0].material, "Texture");
    EXPECT_EQ(m.subMeshes[0].baseColorTexture, (file.parent_path() / "CesiumLogoFlat.png").string());
    // The unit cube, whatever the node transform turns it into, stays a unit cube.
    const glm::dvec3 size = boundingBox(m).size();
    EXPECT_NEAR(size.x, 1.0, 1e-5);
    EXPECT_NEAR(size.y, 1.0, 1e-5);
    EXPECT_NEAR(size.z, 1.0, 1e-5);
    // File normals are the cube's face normals.
    for (const auto& n : m.normals)
        EXPECT_NEAR(std::max({std::abs(n.x), std::abs(n.y), std::abs(n.z)}), 1.0f, 1e-5f);
}

TEST(MeshAssimp, GlbMatchesGltf) {
    GLINT_REQUIRE_MODEL(gltf, "glTF2/BoxTextured-glTF/BoxTextured.gltf");
    GLINT_REQUIRE_MODEL(glb, "glTF2/BoxTextured-glTF-Binary/BoxTextured.glb");
    const MeshData a = loadChecked(gltf), b = loadChecked(glb);
    ASSERT_EQ(a.vertexCount(), b.vertexCount());
    ASSERT_EQ(a.triangleCount(), b.triangleCount());
    for (std::size_t i = 0; i < a.vertexCount(); ++i)
        EXPECT_LT(glm::length(a.positions[i] - b.positions[i]), 1e-6f);
}

TEST(MeshAssimp, GltfManyNodesAndTransforms) {
    GLINT_REQUIRE_MODEL(file, "glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb");
    const MeshData m = loadChecked(file);
    EXPECT_GT(m.subMeshes.size(), 20u);
    EXPECT_GT(m.triangleCount(), 10000u);
}

TEST(MeshAssimp, GltfNonFiniteIsAnError) {
    GLINT_REQUIRE_MODEL(file, "glTF2/BoxWithInfinites-glTF-Binary/BoxWithInfinites.glb");
    const std::string msg = loadError(file);
    EXPECT_NE(msg.find("finite"), std::string::npos) << msg;
}

TEST(MeshAssimp, Fbx) {
    GLINT_REQUIRE_MODEL(file, "FBX/spider.fbx");
    const MeshData m = loadChecked(file);
    EXPECT_GT(m.triangleCount(), 100u);
    EXPECT_GT(m.subMeshes.size(), 1u);
    for (const auto& s : m.subMeshes) EXPECT_FALSE(s.material.empty()) << s.name;
}

TEST(MeshAssimp, FbxNamedCubes) {
    GLINT_REQUIRE_MODEL(file, "FBX/cubes_with_names.fbx");
    const MeshData m = loadChecked(file);
    EXPECT_GE(m.subMeshes.size(), 2u);
    for (const char* name : {"Cube2", "Cube3"}) {
        const auto i = findSubMesh(m, name);
        ASSERT_TRUE(i.has_value()) << name;
        EXPECT_EQ(m.subMeshes[*i].triangleCount, 12u) << name;
        EXPECT_FALSE(m.subMeshes[*i].material.empty()) << name;
    }
}

TEST(MeshAssimp, FbxWithoutNamesGetsUniqueNames) {
    GLINT_REQUIRE_MODEL(file, "FBX/cubes_nonames.fbx");
    const MeshData m = loadChecked(file);   // names also checked non-empty and unique there
    ASSERT_FALSE(m.subMeshes.empty());
    EXPECT_EQ(m.subMeshes[0].name.rfind("mesh_", 0), 0u) << m.subMeshes[0].name;
}

TEST(MeshAssimp, Collada) {
    GLINT_REQUIRE_MODEL(file, "Collada/teapots.DAE");
    const MeshData m = loadChecked(file);
    EXPECT_GT(m.triangleCount(), 1000u);
    EXPECT_GE(m.subMeshes.size(), 2u);
}

TEST(MeshAssimp, ColladaInstancesArePlacedByTheirNodes) {
    GLINT_REQUIRE_MODEL(file, "Collada/teapot_instancenodes.DAE");
    const MeshData m = loadChecked(file);
    ASSERT_GE(m.subMeshes.size(), 2u);
    // Instances of one mesh: same triangle count, different places.
    const Aabb a = boundingBox(m, 0), b = boundingBox(m, 1);
    EXPECT_GT(glm::length(a.centre() - b.centre()), 1e-3);
}

TEST(MeshAssimp, ColladaTexture) {
    GLINT_REQUIRE_MODEL(file, "Collada/duck.dae");
    const MeshData m = loadChecked(file);
    EXPECT_TRUE(m.hasUvs());
    ASSERT_FALSE(m.subMeshes.empty());
    EXPECT_EQ(m.subMeshes[0].baseColorTexture, (file.parent_path() / "duckCM.tga").string());
}

TEST(MeshAssimp, DirectX) {
    GLINT_REQUIRE_MODEL(file, "X/Testwuson.X");
    const MeshData m = loadChecked(file);
    EXPECT_GT(m.triangleCount(), 100u);
}

TEST(MeshAssimp, DirectXAnimTest) {
    GLINT_REQUIRE_MODEL(file, "X/anim_test.x");
    (void)loadChecked(file);
}

TEST(MeshAssimp, Md2) {
    for (const char* name : {"MD2/faerie.md2", "MD2/sydney.md2"}) {
        GLINT_REQUIRE_MODEL(file, name);
        const MeshData m = loadChecked(file);
        EXPECT_GT(m.triangleCount(), 100u) << name;
        EXPECT_TRUE(m.hasUvs()) << name;
        ASSERT_EQ(m.subMeshes.size(), 1u) << name;
    }
}

// A PMX 2.0 file written field by field after the published format description (UTF-8
// text, 4-byte indices): a unit quad of two triangles in two materials ("hair" and
// "face"), one bone. Debian's assimp-testmodels has no MMD sample, so this is the file.
std::vector<unsigned char> minimalPmx() {
    std::vector<unsigned char> b;
    const auto raw = [&](const void* p, std::size_t n) {
        const auto* c = static_cast<const unsigned char*>(p);
        b.insert(b.end(), c, c + n);
    };
    const auto i32 = [&](std::int32_t v) { raw(&v, 4); };
    const auto f32 = [&](float v) { raw(&v, 4); };
    const auto u8 = [&](unsigned char v) { b.push_back(v); };
    const auto text = [&](const std::string& t) {
        i32(static_cast<std::int32_t>(t.size()));
        raw(t.data(), t.size());
    };
    raw("PMX ", 4);
    f32(2.0f);
    u8(8);
    for (const int g : {1, 0, 4, 4, 4, 4, 4, 4}) u8(static_cast<unsigned char>(g));   // UTF-8, no extra vec4, index sizes 4
    text("quad");
    text("quad");
    text("");
    text("");
    const float verts[4][8] = {{0, 0, 0, 0, 0, 1, 0, 1}, {1, 0, 0, 0, 0, 1, 1, 1}, {1, 1, 0, 0, 0, 1, 1, 0}, {0, 1, 0, 0, 0, 1, 0, 0}};
    i32(4);
    for (const auto& v : verts) {
        for (const float x : v) f32(x);
        u8(0);      // BDEF1
        i32(0);     // bone 0
        f32(1.0f);  // edge scale
    }
    i32(6);
    for (const std::int32_t i : {0, 1, 2, 0, 2, 3}) i32(i);
    i32(0);   // textures
    i32(2);   // materials
    for (const char* name : {"hair", "face"}) {
        text(name);
        text(name);
        for (int k = 0; k < 4; ++k) f32(0.8f);   // diffuse
        for (int k = 0; k < 3; ++k) f32(0.0f);   // specular
        f32(5.0f);
        for (int k = 0; k < 3; ++k) f32(0.2f);   // ambient
        u8(0);                                   // flags
        for (int k = 0; k < 4; ++k) f32(0.0f);   // edge colour
        f32(1.0f);                               // edge size
        i32(-1);                                 // texture
        i32(-1);                                 // sphere texture
        u8(0);                                   // sphere mode
        u8(1);                                   // shared toon
        u8(0);                                   // toon 0
        text("");                                // memo
        i32(3);                                  // indices of this material
    }
    i32(1);   // bones
    text("root");
    text("root");
    for (int k = 0; k < 3; ++k) f32(0.0f);
    i32(-1);                          // no parent
    i32(0);                           // layer
    std::int16_t flags = 0;
    raw(&flags, 2);
    for (int k = 0; k < 3; ++k) f32(0.0f);   // tail offset
    i32(0);   // morphs
    i32(0);   // display frames
    i32(0);   // rigid bodies
    i32(0);   // joints
    return b;
}

TEST(MeshAssimp, Pmx) {
    const fs::path dir = test::scratchDir("pmx");
    const fs::path file = dir / "quad.pmx";
    const std::vector<unsigned char> bytes = minimalPmx();
    {
        std::ofstream out(file, std::ios::binary);
        out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    }
    const MeshData m = loadMesh(file);
    EXPECT_EQ(m.triangleCount(), 2u);
    EXPECT_TRUE(m.hasUvs());
    ASSERT_EQ(m.subMeshes.size(), 2u);
    EXPECT_EQ(m.subMeshes[0].triangleCount, 1u);
    EXPECT_EQ(m.subMeshes[1].triangleCount, 1u);
    const Aabb box = boundingBox(m);
    EXPECT_NEAR(glm::length(box.size()), std::sqrt(2.0), 1e-5);
    // As a character: the bone and its weights come through Assimp, the materials name the
    // sub-meshes' hair (docs/characters.md).
    const Character c = loadCharacter(file);
    EXPECT_TRUE(c.isSkinned());
    EXPECT_EQ(c.jointNames(), std::vector<std::string>{"root"});
    EXPECT_EQ(c.mesh.subMeshes[0].material, "hair");
    // A truncated PMX is refused with the file named.
    const fs::path cut = dir / "cut.pmx";
    {
        std::ofstream out(cut, std::ios::binary);
        out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size() / 2));
    }
    EXPECT_NE(loadError(cut).find("cut.pmx"), std::string::npos);
}

// ---- Sub-mesh selection ------------------------------------------------------------------

TEST(MeshAssimp, FindSubMeshAndItsBox) {
    GLINT_REQUIRE_MODEL(file, "Collada/teapots.DAE");
    const MeshData m = loadChecked(file);
    ASSERT_GE(m.subMeshes.size(), 2u);
    const std::string last = m.subMeshes.back().name;
    const auto i = findSubMesh(m, last);
    ASSERT_TRUE(i.has_value());
    EXPECT_EQ(*i, m.subMeshes.size() - 1);
    EXPECT_FALSE(findSubMesh(m, "no such sub-mesh").has_value());
    EXPECT_FALSE(findSubMesh(m, "").has_value());
    // The sub-mesh's box holds exactly its own triangles' corners.
    const SubMesh& s = m.subMeshes[*i];
    Aabb expect;
    for (std::size_t t = s.firstTriangle; t < s.firstTriangle + s.triangleCount; ++t)
        for (unsigned v : {m.triangles[t].x, m.triangles[t].y, m.triangles[t].z}) expect.extend(glm::dvec3(m.positions[v]));
    const Aabb box = boundingBox(m, *i);
    EXPECT_EQ(box.min, expect.min);
    EXPECT_EQ(box.max, expect.max);
    EXPECT_TRUE(boundingBox(m, m.subMeshes.size()).empty());
}

// ---- Broken files ------------------------------------------------------------------------

TEST(MeshAssimpBroken, MissingFile) {
    const fs::path dir = test::scratchDir("mesh_assimp_missing");
    for (const char* ext : {".gltf", ".glb", ".fbx", ".dae", ".x", ".md2", ".pmx"}) {
        const std::string msg = loadError(dir / (std::string("nothing") + ext));
        EXPECT_NE(msg.find("not found"), std::string::npos) << msg;
    }
}

TEST(MeshAssimpBroken, EmptyFiles) {
    const fs::path dir = test::scratchDir("mesh_assimp_empty");
    for (const char* ext : {".gltf", ".glb", ".fbx", ".dae", ".x", ".md2", ".pmx", ".GLB"}) {
        const fs::path p = dir / (std::string("empty") + ext);
        writeBytes(p, {}, 0);
        const std::string msg = loadError(p);
        EXPECT_NE(msg.find("empty"), std::string::npos) << msg;
    }
}

TEST(MeshAssimpBroken, GarbageBytes) {
    const fs::path dir = test::scratchDir("mesh_assimp_garbage");
    std::vector<unsigned char> bytes(4096);
    std::uint32_t state = 12345u;
    for (auto& b : bytes) {
        state = state * 1664525u + 1013904223u;
        b = static_cast<unsigned char>(state >> 24);
    }
    for (const char* ext : {".gltf", ".glb", ".fbx", ".dae", ".x", ".md2", ".pmx"}) {
        for (std::size_t n : {std::size_t{3}, std::size_t{64}, bytes.size()}) {
            const fs::path p = dir / ("garbage" + std::to_string(n) + ext);
            writeBytes(p, bytes, n);
            // Refused by the content check before Assimp sees it (docs/meshes.md).
            const std::string msg = loadError(p);
            EXPECT_NE(msg.find("the content is not"), std::string::npos) << msg;
        }
    }
}

TEST(MeshAssimpBroken, TruncatedRealFiles) {
    const fs::path dir = test::scratchDir("mesh_assimp_truncated");
    std::size_t tried = 0;
    for (const std::string& rel : samples()) {
        const fs::path src = model(rel);
        if (src.empty()) continue;
        const auto bytes = readBytes(src);
        for (const double fraction : {0.02, 0.3, 0.6}) {
            const auto n = static_cast<std::size_t>(fraction * static_cast<double>(bytes.size()));
            const fs::path p = dir / ("cut" + std::to_string(tried++) + "_" + src.filename().string());
            writeBytes(p, bytes, n);
            (void)loadError(p);
        }
    }
    if (tried == 0) GTEST_SKIP() << "no assimp-testmodels samples installed";
}

namespace {
// The InputError message of `f` (a failure when it throws none).
template <class F>
std::string sceneError(F f) {
    try {
        f();
    } catch (const glint::InputError& e) {
        return e.what();
    }
    ADD_FAILURE() << "no InputError";
    return {};
}
}  // namespace

// An FBX shot (docs/scene-import.md, "FBX"): Assimp's sample with a camera, an animated
// skeleton and a unit of centimetres. The camera and its lens come through the character
// loader (the horizontal field of view and aspect as the vertical one, the clip planes in
// metres), every frame samples finite transforms; a file without a camera, a camera or
// node name the file lacks and a format the shot reader does not take are named errors.
TEST(SceneImportFbx, CameraLensAndNodesFromAssimpsSample) {
    GLINT_REQUIRE_MODEL(file, "FBX/animation_with_skeleton.fbx");
    glint::SceneImportOptions o;
    o.firstFrame = 1;
    o.lastFrame = 12;
    const glint::ImportedScene s = glint::importScene(file, o);
    EXPECT_EQ(s.cameraName, "Camera");
    ASSERT_TRUE(s.lens.has_value());
    ASSERT_TRUE(s.lens->aspect.has_value());
    EXPECT_NEAR(*s.lens->aspect, 16.0 / 9.0, 1e-4);
    // Assimp's horizontal field of view, 0.6911 rad (39.6 degrees, a 50 mm lens on 36 mm film).
    EXPECT_NEAR(s.lens->fovYDegrees, 2.0 * std::atan(std::tan(0.5 * 0.691111) / (16.0 / 9.0)) * 180.0 / 3.14159265358979323846, 1e-3);
    ASSERT_TRUE(s.lens->nearPlane && s.lens->farPlane);
    EXPECT_NEAR(*s.lens->nearPlane, 0.1, 1e-6);   // 10 cm
    EXPECT_NEAR(*s.lens->farPlane, 100.0, 1e-3);
    ASSERT_EQ(s.samples.size(), 12u);
    for (const glint::SceneSample& f : s.samples) {
        EXPECT_TRUE(std::isfinite(f.eye.x) && std::isfinite(f.eye.y) && std::isfinite(f.eye.z)) << "frame " << f.frame;
        EXPECT_NEAR(glm::length(f.target - f.eye), 1.0, 1e-9);
        EXPECT_NEAR(glm::dot(f.up, f.target - f.eye), 0.0, 1e-9);
    }

    glint::SceneImportOptions named = o;
    named.camera = "Nope";
    EXPECT_NE(sceneError([&] { glint::importScene(file, named); }).find("no camera named \"Nope\"; the scene has \"Camera\""),
              std::string::npos);
    named = o;
    named.node = "Nope";
    EXPECT_NE(sceneError([&] { glint::importScene(file, named); }).find("no node named \"Nope\""), std::string::npos);
    GLINT_REQUIRE_MODEL(box, "FBX/box.fbx");
    const std::string none = sceneError([&] { glint::importScene(box, o); });
    EXPECT_NE(none.find("box.fbx"), std::string::npos) << none;
    EXPECT_NE(none.find("the scene has no camera"), std::string::npos) << none;
    const fs::path obj = glint::test::scratchDir("scene_fbx") / "shot.obj";
    std::ofstream(obj) << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    const std::string other = sceneError([&] { glint::importScene(obj, o); });
    EXPECT_NE(other.find("or an FBX file (.fbx), got a \".obj\" file"), std::string::npos) << other;
}
