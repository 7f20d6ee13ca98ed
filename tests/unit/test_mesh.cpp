// core/io/mesh: the generated sample hair, the file formats through small hand-written
// files, computed normals against known values, and every kind of broken input.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "glint/error.hpp"
#include "glint/io/mesh.hpp"
#include "mesh_test_support.hpp"
#include "test_support.hpp"

using namespace glint;
namespace fs = std::filesystem;

using glint::test::loadError;

namespace {

constexpr double kPi = 3.14159265358979323846;

fs::path meshFixture(const std::string& name) { return glint::test::dataDir() / "meshes" / name; }

void writeText(const fs::path& p, const std::string& text) {
    std::ofstream out(p, std::ios::binary);
    out << text;
}

void writeBytes(const fs::path& p, const std::vector<unsigned char>& bytes) {
    std::ofstream out(p, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

std::vector<unsigned char> readBytes(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}


double angleDeg(const glm::dvec3& a, const glm::dvec3& b) {
    return std::acos(std::clamp(glm::dot(glm::normalize(a), glm::normalize(b)), -1.0, 1.0)) * 180.0 / kPi;
}

const MeshData& sample() {
    static const MeshData m = loadMesh(glint::test::resourceDir() / "hair_sample.obj");
    return m;
}

// Tetrahedron (0,0,0), (1,0,0), (0,1,0), (0,0,1), faces outward.
const char* kTetraOff =
    "OFF\n# tetrahedron\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";

void expectTetra(const MeshData& m) {
    ASSERT_EQ(m.vertexCount(), 4u);
    ASSERT_EQ(m.triangleCount(), 4u);
    ASSERT_EQ(m.normals.size(), 4u);
    ASSERT_EQ(m.subMeshes.size(), 1u);
    EXPECT_EQ(m.subMeshes[0].firstTriangle, 0u);
    EXPECT_EQ(m.subMeshes[0].triangleCount, 4u);
    const Aabb box = boundingBox(m);
    EXPECT_NEAR(box.min.x, 0.0, 1e-6);
    EXPECT_NEAR(box.max.z, 1.0, 1e-6);
    // Every triangle faces away from the centroid.
    const glm::vec3 centroid(0.25f);
    for (const auto& t : m.triangles) {
        const glm::vec3 a = m.positions[t.x], b = m.positions[t.y], c = m.positions[t.z];
        EXPECT_GT(glm::dot(glm::cross(b - a, c - a), (a + b + c) / 3.0f - centroid), 0.0f);
    }
}

}  // namespace

// ---- The generated sample ----------------------------------------------------------------

TEST(MeshSample, LoadsWithSensibleSize) {
    const MeshData& m = sample();
    EXPECT_GT(m.triangleCount(), 10000u);
    EXPECT_LT(m.triangleCount(), 100000u);
    ASSERT_EQ(m.normals.size(), m.positions.size());
    ASSERT_EQ(m.subMeshes.size(), 1u);
    EXPECT_EQ(m.subMeshes[0].name, "hair_sample");
    EXPECT_EQ(m.subMeshes[0].triangleCount, m.triangleCount());
    for (std::size_t i = 0; i < m.positions.size(); ++i) {
        const glm::vec3& p = m.positions[i];
        ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) << i;
        ASSERT_NEAR(glm::length(m.normals[i]), 1.0f, 1e-4f) << i;
    }
    for (const auto& t : m.triangles) ASSERT_TRUE(t.x < m.vertexCount() && t.y < m.vertexCount() && t.z < m.vertexCount());
}

TEST(MeshSample, BoundingBoxFitsTheHead) {
    const Aabb box = boundingBox(sample());
    const glm::dvec3 c = box.centre();
    EXPECT_NEAR(c.x, 0.0, 0.05);
    EXPECT_NEAR(c.y, 1.6, 0.15);
    EXPECT_NEAR(c.z, 0.0, 0.15);
    // Around a head of radius 1 at (0, 1.55, 0): a little wider than it, and above the neck.
    EXPECT_GT(box.max.y, 2.55);
    EXPECT_LT(box.max.y, 2.8);
    EXPECT_GT(box.min.y, 0.4);
    EXPECT_GT(box.size().x, 2.0);
    EXPECT_LT(box.size().x, 3.0);
    EXPECT_GT(box.size().z, 2.0);
    EXPECT_LT(box.size().z, 3.0);
    // Left-right symmetric up to the asymmetry of the bangs.
    EXPECT_NEAR(box.min.x, -box.max.x, 0.1);
}

TEST(MeshSample, FacesPlusZWithBangsOverTheForehead) {
    // In front (+Z) the hair stops above the eyes; at the back it falls much lower.
    const MeshData& m = sample();
    double frontLowest = 1e9, backLowest = 1e9;
    for (const auto& p : m.positions) {
        if (std::abs(p.x) < 0.4f && p.z > 0.6f) frontLowest = std::min(frontLowest, double(p.y));
        if (std::abs(p.x) < 0.4f && p.z < -0.6f) backLowest = std::min(backLowest, double(p.y));
    }
    EXPECT_GT(frontLowest, 1.2);
    EXPECT_LT(frontLowest, 1.75);
    EXPECT_LT(backLowest, 0.9);
}

TEST(MeshSample, NormalsPointOutward) {
    const MeshData& m = sample();
    const glm::dvec3 o = boundingBox(m).centre();
    std::size_t outward = 0;
    double sum = 0.0;
    for (std::size_t i = 0; i < m.positions.size(); ++i) {
        const double d = glm::dot(glm::dvec3(m.normals[i]), glm::normalize(glm::dvec3(m.positions[i]) - o));
        if (d > 0.0) ++outward;
        sum += d;
    }
    const double fraction = double(outward) / double(m.positions.size());
    EXPECT_GT(fraction, 0.65) << "vertices whose normal points away from O";
    EXPECT_GT(sum / double(m.positions.size()), 0.3) << "mean cosine to the pseudonormal";
}

TEST(MeshSample, GroovesMakeTrueNormalsDifferFromThePseudonormal) {
    // gamma (the blend between true normal and sphere pseudonormal) only matters when
    // they differ: measure the angle between them on the outward-facing surface.
    const MeshData& m = sample();
    const glm::dvec3 o = boundingBox(m).centre();
    std::vector<double> angles;
    for (std::size_t i = 0; i < m.positions.size(); ++i) {
        const glm::dvec3 pseudo = glm::dvec3(m.positions[i]) - o;
        const double a = angleDeg(glm::dvec3(m.normals[i]), pseudo);
        if (a < 90.0) angles.push_back(a);
    }
    ASSERT_GT(angles.size(), 1000u);
    double mean = 0.0;
    for (double a : angles) mean += a;
    mean /= double(angles.size());
    double var = 0.0;
    for (double a : angles) var += (a - mean) * (a - mean);
    const double spread = std::sqrt(var / double(angles.size()));
    EXPECT_GT(mean, 12.0);
    EXPECT_GT(spread, 8.0);
    // And the grooves themselves: neighbouring normals on the cap disagree by several
    // degrees, much more than a smooth sphere tessellated as finely would give.
    double neighbour = 0.0;
    std::size_t counted = 0;
    for (const auto& t : m.triangles) {
        neighbour += angleDeg(glm::dvec3(m.normals[t.x]), glm::dvec3(m.normals[t.y]));
        ++counted;
    }
    EXPECT_GT(neighbour / double(counted), 8.0);
}

// ---- Formats -----------------------------------------------------------------------------

TEST(MeshFormats, OffTetrahedron) {
    const auto dir = glint::test::scratchDir("mesh_off");
    writeText(dir / "tetra.off", kTetraOff);
    const MeshData m = loadMesh(dir / "tetra.off");
    expectTetra(m);
    EXPECT_EQ(m.subMeshes[0].name, "tetra");
    EXPECT_FALSE(m.hasUvs());
}

TEST(MeshFormats, ObjWithNormalsAndUvsKeepsTheFilesNormals) {
    const auto dir = glint::test::scratchDir("mesh_obj");
    // Normals deliberately not the geometric ones: the file's normals must be kept.
    writeText(dir / "Tetra.OBJ",
              "# tetrahedron\no tetra\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n"
              "vt 0 0\nvt 1 0\nvt 0 1\nvt 1 1\n"
              "vn 0 0 2\nvn 0 0 2\nvn 0 0 2\nvn 0 0 2\n"
              "f 1/1/1 3/3/3 2/2/2\nf 1/1/1 2/2/2 4/4/4\nf 1/1/1 4/4/4 3/3/3\nf 2/2/2 3/3/3 4/4/4\n");
    const MeshData m = loadMesh(dir / "Tetra.OBJ");
    expectTetra(m);
    for (const auto& n : m.normals) {
        EXPECT_NEAR(n.x, 0.0f, 1e-6f);
        EXPECT_NEAR(n.z, 1.0f, 1e-6f);   // normalised
    }
    ASSERT_TRUE(m.hasUvs());
    EXPECT_NEAR(m.uvs[3].x, 1.0f, 1e-6f);
    EXPECT_NEAR(m.uvs[3].y, 1.0f, 1e-6f);
}

TEST(MeshFormats, ObjQuadsAndNegativeIndices) {
    const auto dir = glint::test::scratchDir("mesh_objquad");
    writeText(dir / "quad.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf -4 -3 -2 -1\n");
    const MeshData m = loadMesh(dir / "quad.obj");
    ASSERT_EQ(m.triangleCount(), 2u);
    for (const auto& n : m.normals) EXPECT_NEAR(n.z, 1.0f, 1e-6f);
}

TEST(MeshFormats, AsciiPly) {
    const auto dir = glint::test::scratchDir("mesh_ply");
    writeText(dir / "tetra.ply",
              "ply\nformat ascii 1.0\ncomment tetrahedron\nelement vertex 4\nproperty float x\n"
              "property float y\nproperty float z\nelement face 4\nproperty list uchar int vertex_indices\n"
              "end_header\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
    expectTetra(loadMesh(dir / "tetra.ply"));
}

TEST(MeshFormats, AsciiStlMergesCorners) {
    const auto dir = glint::test::scratchDir("mesh_stl");
    auto facet = [](const char* a, const char* b, const char* c) {
        return std::string("facet normal 0 0 0\n outer loop\n  vertex ") + a + "\n  vertex " + b + "\n  vertex " + c +
               "\n endloop\nendfacet\n";
    };
    writeText(dir / "tetra.stl", "solid tetra\n" + facet("0 0 0", "0 1 0", "1 0 0") + facet("0 0 0", "1 0 0", "0 0 1") +
                                     facet("0 0 0", "0 0 1", "0 1 0") + facet("1 0 0", "0 1 0", "0 0 1") +
                                     "endsolid tetra\n");
    expectTetra(loadMesh(dir / "tetra.stl"));
}

TEST(MeshFormats, SaveAndLoadRoundTripsEveryFormat) {
    const auto dir = glint::test::scratchDir("mesh_roundtrip");
    writeText(dir / "tetra.off", kTetraOff);
    MeshData original = loadMesh(dir / "tetra.off");
    original.uvs = {{0.0f, 0.0f}, {1.0f, 0.0f}, {0.0f, 1.0f}, {0.5f, 0.5f}};
    for (const char* ext : {".om", ".obj", ".off", ".ply", ".stl"}) {
        SCOPED_TRACE(ext);
        const fs::path file = dir / (std::string("copy") + ext);
        saveMesh(original, file);
        const MeshData back = loadMesh(file);
        expectTetra(back);
        EXPECT_EQ(back.subMeshes[0].name, "copy");
        // Same points (STL may reorder them: compare as sets).
        for (const auto& p : original.positions) {
            const bool found = std::any_of(back.positions.begin(), back.positions.end(),
                                           [&](const glm::vec3& q) { return glm::length(p - q) < 1e-6f; });
            EXPECT_TRUE(found);
        }
        if (std::string(ext) == ".om" || std::string(ext) == ".obj") {
            for (std::size_t i = 0; i < 4; ++i) {
                EXPECT_NEAR(glm::length(back.positions[i] - original.positions[i]), 0.0f, 1e-6f);
                EXPECT_NEAR(glm::dot(back.normals[i], original.normals[i]), 1.0f, 1e-5f);
            }
        }
        if (std::string(ext) == ".om") {
            ASSERT_TRUE(back.hasUvs());
            EXPECT_NEAR(back.uvs[3].x, 0.5f, 1e-6f);
        }
    }
}

TEST(MeshFormats, SaveRejectsUnknownExtensionAndBadIndices) {
    const auto dir = glint::test::scratchDir("mesh_save_bad");
    MeshData m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    m.triangles = {{0, 1, 2}};
    EXPECT_THROW(saveMesh(m, dir / "x.fbx"), InputError);
    m.triangles = {{0, 1, 3}};
    EXPECT_THROW(saveMesh(m, dir / "x.obj"), InputError);
}

// ---- Computed normals --------------------------------------------------------------------

TEST(MeshNormals, CubeCornersAreDiagonalWhateverTheTriangulation) {
    // The same cube as 6 quads and as 12 triangles with mixed diagonals: the area and
    // angle weights make each corner normal exactly the diagonal.
    const auto dir = glint::test::scratchDir("mesh_cube");
    const std::string points = "-1 -1 -1\n1 -1 -1\n1 1 -1\n-1 1 -1\n-1 -1 1\n1 -1 1\n1 1 1\n-1 1 1\n";
    writeText(dir / "quads.off", "OFF\n8 6 12\n" + points +
                                     "4 0 3 2 1\n4 4 5 6 7\n4 0 1 5 4\n4 2 3 7 6\n4 1 2 6 5\n4 0 4 7 3\n");
    writeText(dir / "tris.off", "OFF\n8 12 18\n" + points +
                                    "3 0 3 2\n3 0 2 1\n3 4 5 7\n3 5 6 7\n3 0 1 5\n3 0 5 4\n"
                                    "3 2 3 6\n3 3 7 6\n3 1 2 6\n3 1 6 5\n3 0 4 3\n3 4 7 3\n");
    for (const char* name : {"quads.off", "tris.off"}) {
        SCOPED_TRACE(name);
        const MeshData m = loadMesh(dir / name);
        ASSERT_EQ(m.vertexCount(), 8u);
        ASSERT_EQ(m.triangleCount(), 12u);
        for (std::size_t i = 0; i < 8; ++i) {
            const glm::vec3 expected = glm::normalize(m.positions[i]);
            EXPECT_NEAR(glm::dot(m.normals[i], expected), 1.0f, 1e-6f) << "vertex " << i;
        }
        const Aabb box = boundingBox(m);
        EXPECT_NEAR(glm::length(box.centre()), 0.0, 1e-12);
        EXPECT_NEAR(box.size().x, 2.0, 1e-12);
    }
}

TEST(MeshNormals, RegularTetrahedronPointsAwayFromItsCentre) {
    const std::vector<glm::vec3> p{{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
    const std::vector<glm::uvec3> t{{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}};
    const auto n = computeVertexNormals(p, t);
    ASSERT_EQ(n.size(), 4u);
    for (std::size_t i = 0; i < 4; ++i) EXPECT_NEAR(glm::dot(n[i], glm::normalize(p[i])), 1.0f, 1e-6f);
}

TEST(MeshNormals, FlatTrianglesAndUnusedVertices) {
    // A right triangle split unevenly: all normals +Z; an unused vertex gets the
    // direction from the box centre.
    const std::vector<glm::vec3> p{{0, 0, 0}, {2, 0, 0}, {0, 1, 0}, {1.5f, 0.25f, 0}, {0, 0, 5}};
    const std::vector<glm::uvec3> t{{0, 1, 3}, {0, 3, 2}, {3, 1, 2}, {0, 0, 1}};
    const auto n = computeVertexNormals(p, t);
    for (std::size_t i = 0; i < 4; ++i) EXPECT_NEAR(n[i].z, 1.0f, 1e-6f) << i;
    EXPECT_NEAR(glm::length(n[4]), 1.0f, 1e-6f);
    EXPECT_GT(n[4].z, 0.5f);
}

TEST(MeshNormals, FileWithZeroNormalsFallsBackToComputed) {
    const auto dir = glint::test::scratchDir("mesh_zero_normals");
    writeText(dir / "t.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 0\nvn 0 0 0\nvn 0 0 0\nf 1//1 2//2 3//3\n");
    const MeshData m = loadMesh(dir / "t.obj");
    for (const auto& n : m.normals) EXPECT_NEAR(n.z, 1.0f, 1e-6f);
}

// ---- Broken input ------------------------------------------------------------------------

TEST(MeshErrors, MissingFile) {
    const std::string msg = loadError(meshFixture("does_not_exist.obj"));
    EXPECT_NE(msg.find("not found"), std::string::npos) << msg;
}

TEST(MeshErrors, UnknownExtension) {
    const std::string msg = loadError(meshFixture("triangle.xyz"));
    EXPECT_NE(msg.find("unknown mesh format"), std::string::npos) << msg;
}

TEST(MeshErrors, EmptyFile) {
    const std::string msg = loadError(meshFixture("empty.obj"));
    EXPECT_NE(msg.find("empty"), std::string::npos) << msg;
}

TEST(MeshErrors, GarbageText) { loadError(meshFixture("garbage.obj")); }

TEST(MeshErrors, TruncatedFiles) {
    EXPECT_NE(loadError(meshFixture("truncated.off")).find("line "), std::string::npos);
    EXPECT_NE(loadError(meshFixture("truncated.ply")).find("truncated"), std::string::npos);
    EXPECT_NE(loadError(meshFixture("truncated.stl")).find("truncated"), std::string::npos);
}

TEST(MeshErrors, FaceIndexOutOfRange) {
    const std::string obj = loadError(meshFixture("index_out_of_range.obj"));
    EXPECT_NE(obj.find("line 8"), std::string::npos) << obj;
    EXPECT_NE(obj.find("out of range"), std::string::npos) << obj;
    const std::string off = loadError(meshFixture("index_out_of_range.off"));
    EXPECT_NE(off.find("line 9"), std::string::npos) << off;
    const std::string ply = loadError(meshFixture("index_out_of_range.ply"));
    EXPECT_NE(ply.find("line 13"), std::string::npos) << ply;
}

TEST(MeshErrors, NonFiniteCoordinates) {
    const std::string obj = loadError(meshFixture("nan_vertex.obj"));
    EXPECT_NE(obj.find("line 3"), std::string::npos) << obj;
    EXPECT_NE(obj.find("non-finite"), std::string::npos) << obj;
    const std::string off = loadError(meshFixture("infinite_vertex.off"));
    EXPECT_NE(off.find("line 5"), std::string::npos) << off;
}

TEST(MeshErrors, NoFaces) {
    EXPECT_NE(loadError(meshFixture("no_faces.off")).find("no faces"), std::string::npos);
    EXPECT_NE(loadError(meshFixture("no_faces.obj")).find("no faces"), std::string::npos);
}

TEST(MeshErrors, BinaryNonFiniteCoordinate) {
    const auto dir = glint::test::scratchDir("mesh_binary_nan");
    MeshData m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, std::nanf(""), 0}};
    m.triangles = {{0, 1, 2}};
    m.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
    saveMesh(m, dir / "nan.om");
    saveMesh(m, dir / "nan.ply");
    EXPECT_NE(loadError(dir / "nan.om").find("non-finite"), std::string::npos);
    EXPECT_NE(loadError(dir / "nan.ply").find("non-finite"), std::string::npos);
}

TEST(MeshErrors, GarbageBytesInEveryFormat) {
    const auto dir = glint::test::scratchDir("mesh_garbage");
    std::uint32_t state = 12345u;
    std::vector<unsigned char> bytes(3000);
    for (auto& b : bytes) {
        state = state * 1664525u + 1013904223u;
        b = static_cast<unsigned char>(state >> 24);
    }
    for (const char* ext : {".obj", ".off", ".ply", ".stl", ".om"}) {
        SCOPED_TRACE(ext);
        const fs::path file = dir / (std::string("garbage") + ext);
        writeBytes(file, bytes);
        loadError(file);
    }
}

TEST(MeshErrors, TruncatedBinaryFilesNeverCrash) {
    // Cut valid binary files at many lengths: each load either succeeds or throws
    // InputError naming the file.
    const auto dir = glint::test::scratchDir("mesh_truncated_binary");
    writeText(dir / "tetra.off", kTetraOff);
    const MeshData tetra = loadMesh(dir / "tetra.off");
    for (const char* ext : {".om", ".ply", ".stl"}) {
        SCOPED_TRACE(ext);
        const fs::path whole = dir / (std::string("whole") + ext);
        saveMesh(tetra, whole);
        const auto bytes = readBytes(whole);
        ASSERT_GT(bytes.size(), 20u);
        for (std::size_t n = 1; n < bytes.size(); n += 3) {
            const fs::path cut = dir / (std::string("cut") + std::to_string(n) + ext);
            writeBytes(cut, std::vector<unsigned char>(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(n)));
            testing::internal::CaptureStderr();
            try {
                const MeshData m = loadMesh(cut);
                EXPECT_GT(m.triangleCount(), 0u);
            } catch (const InputError& e) {
                EXPECT_NE(std::string(e.what()).find(cut.filename().string()), std::string::npos);
            }
            EXPECT_EQ(testing::internal::GetCapturedStderr(), "") << cut;
        }
    }
}

TEST(MeshErrors, CorruptedFilesNeverCrash) {
    // Deterministic byte mutations of valid files in every format: each load either
    // succeeds or throws InputError naming the file, and prints nothing.
    const auto dir = glint::test::scratchDir("mesh_corrupted");
    writeText(dir / "cube.off", "OFF\n8 6 12\n-1 -1 -1\n1 -1 -1\n1 1 -1\n-1 1 -1\n-1 -1 1\n1 -1 1\n1 1 1\n-1 1 1\n"
                                "4 0 3 2 1\n4 4 5 6 7\n4 0 1 5 4\n4 2 3 7 6\n4 1 2 6 5\n4 0 4 7 3\n");
    const MeshData cube = loadMesh(dir / "cube.off");
    std::uint32_t state = 99u;
    auto next = [&] {
        state = state * 1664525u + 1013904223u;
        return state >> 8;
    };
    for (const char* ext : {".om", ".ply", ".stl", ".obj", ".off"}) {
        SCOPED_TRACE(ext);
        const fs::path whole = dir / (std::string("whole") + ext);
        saveMesh(cube, whole);
        const auto bytes = readBytes(whole);
        for (int round = 0; round < 150; ++round) {
            auto mutated = bytes;
            for (int k = 0; k <= round % 4; ++k) {
                const std::size_t at = next() % mutated.size();
                mutated[at] = round % 3 == 0 ? static_cast<unsigned char>("0123456789-. \n"[next() % 15])
                                             : static_cast<unsigned char>(next());
            }
            const fs::path file = dir / (std::string("mutated") + ext);
            writeBytes(file, mutated);
            testing::internal::CaptureStderr();
            try {
                const MeshData m = loadMesh(file);
                EXPECT_GT(m.triangleCount(), 0u);
                for (const auto& t : m.triangles) EXPECT_TRUE(t.x < m.vertexCount() && t.y < m.vertexCount() && t.z < m.vertexCount());
            } catch (const InputError& e) {
                EXPECT_NE(std::string(e.what()).find("mutated"), std::string::npos);
            }
            EXPECT_EQ(testing::internal::GetCapturedStderr(), "") << "round " << round;
        }
    }
}

TEST(MeshErrors, DirectoryIsNotAMesh) {
    const auto dir = glint::test::scratchDir("mesh_dir.obj");
    loadError(dir);
}
