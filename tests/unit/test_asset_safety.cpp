// Hostile meshes, shots and textures (docs/security.md): every input class of issue 13's
// mesh part, written by the test itself, must give an InputError naming the file and
// the place (JSON path, line, element), never a crash, a hang or a huge allocation; and
// references inside assets resolve only to regular files in the allowed folders.
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "glint/error.hpp"
#include "glint/io/asset_access.hpp"
#include "glint/io/image.hpp"
#include "glint/io/mesh.hpp"
#include "glint/io/scene_import.hpp"
#include "test_support.hpp"

using namespace glint;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

void writeBytes(const fs::path& p, const std::string& bytes) {
    std::ofstream out(p, std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

std::string u32(std::uint32_t v) {
    std::string s(4, '\0');
    for (int i = 0; i < 4; ++i) s[static_cast<std::size_t>(i)] = static_cast<char>((v >> (8 * i)) & 0xFFu);
    return s;
}

std::string f32(float v) {
    std::string s(4, '\0');
    std::memcpy(s.data(), &v, 4);
    return s;
}

std::string base64(const std::string& bytes) {
    static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    std::size_t i = 0;
    const auto b = [&](std::size_t k) { return static_cast<unsigned>(static_cast<unsigned char>(bytes[k])); };
    for (; i + 2 < bytes.size(); i += 3) {
        const unsigned v = (b(i) << 16) | (b(i + 1) << 8) | b(i + 2);
        for (int s = 18; s >= 0; s -= 6) out += kAlphabet[(v >> s) & 63u];
    }
    if (i + 1 == bytes.size()) {
        const unsigned v = b(i) << 16;
        out += kAlphabet[(v >> 18) & 63u];
        out += kAlphabet[(v >> 12) & 63u];
        out += "==";
    } else if (i + 2 == bytes.size()) {
        const unsigned v = (b(i) << 16) | (b(i + 1) << 8);
        out += kAlphabet[(v >> 18) & 63u];
        out += kAlphabet[(v >> 12) & 63u];
        out += kAlphabet[(v >> 6) & 63u];
        out += '=';
    }
    return out;
}

// One triangle: positions (3 x VEC3 float, bytes 0..35) and indices (3 x ushort, bytes
// 36..41, padded to 44) in one buffer; a camera node so that importScene reads it too.
std::string triangleBuffer() {
    std::string bin;
    for (float v : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) bin += f32(v);
    bin += std::string("\0\0\1\0\2\0", 6);
    bin += std::string(2, '\0');
    return bin;
}

json triangleGltf(const std::string& bufferUri) {
    json g;
    g["asset"] = {{"version", "2.0"}};
    g["buffers"] = {{{"byteLength", 44}}};
    if (!bufferUri.empty()) g["buffers"][0]["uri"] = bufferUri;
    g["bufferViews"] = {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 36}},
                        {{"buffer", 0}, {"byteOffset", 36}, {"byteLength", 6}}};
    g["accessors"] = {{{"bufferView", 0}, {"componentType", 5126}, {"count", 3}, {"type", "VEC3"},
                       {"min", {0, 0, 0}}, {"max", {1, 1, 0}}},
                      {{"bufferView", 1}, {"componentType", 5123}, {"count", 3}, {"type", "SCALAR"}}};
    g["meshes"] = {{{"name", "tri"}, {"primitives", {{{"attributes", {{"POSITION", 0}}}, {"indices", 1}}}}}};
    g["cameras"] = {{{"type", "perspective"}, {"perspective", {{"yfov", 0.8}, {"znear", 0.1}}}}};
    g["nodes"] = {{{"name", "Tri"}, {"mesh", 0}}, {{"name", "Cam"}, {"camera", 0}, {"translation", {0, 0, 5}}}};
    g["scenes"] = {{{"nodes", {0, 1}}}};
    g["scene"] = 0;
    return g;
}

json embeddedTriangle() { return triangleGltf("data:application/octet-stream;base64," + base64(triangleBuffer())); }

std::string glb(const std::string& jsonText, const std::string& bin) {
    std::string text = jsonText;
    while (text.size() % 4 != 0) text += ' ';
    std::string b = bin;
    while (b.size() % 4 != 0) b += '\0';
    std::string out = "glTF" + u32(2) + u32(static_cast<std::uint32_t>(12 + 8 + text.size() + 8 + b.size()));
    out += u32(static_cast<std::uint32_t>(text.size())) + "JSON" + text;
    out += u32(static_cast<std::uint32_t>(b.size())) + std::string("BIN\0", 4) + b;
    return out;
}

// The InputError of `fn`, checked to name `file`; its first diagnostic.
template <class Fn>
Diagnostic inputError(const fs::path& file, Fn fn) {
    testing::internal::CaptureStderr();
    Diagnostic d;
    try {
        fn();
        ADD_FAILURE() << "no InputError for " << file;
    } catch (const InputError& e) {
        EXPECT_FALSE(e.diagnostics().empty());
        if (!e.diagnostics().empty()) d = e.diagnostics().front();
        EXPECT_EQ(d.file, file.string()) << e.what();
    } catch (const std::exception& e) {
        ADD_FAILURE() << "wrong exception type for " << file << ": " << e.what();
    }
    EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
    return d;
}

Diagnostic meshError(const fs::path& file, const AssetAccess& access = {}) {
    return inputError(file, [&] { (void)loadMesh(file, access); });
}

Diagnostic sceneError(const fs::path& file) {
    SceneImportOptions o;
    return inputError(file, [&] { (void)importScene(file, o); });
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

class AssetSafety : public testing::Test {
protected:
    void SetUp() override {
        const auto* info = testing::UnitTest::GetInstance()->current_test_info();
        dir = test::scratchDir(std::string("asset_safety_") + info->name());
    }
    fs::path dir;
};

}  // namespace

// ---- the valid baseline ------------------------------------------------------------------

TEST_F(AssetSafety, TheTriangleLoadsAsGltfAndGlbAndImportsAsAShot) {
    const fs::path gltf = dir / "tri.gltf";
    writeBytes(gltf, embeddedTriangle().dump());
    const MeshData a = loadMesh(gltf);
    EXPECT_EQ(a.triangleCount(), 1u);
    EXPECT_TRUE(a.warnings.empty());
    const fs::path bin = dir / "tri.glb";
    writeBytes(bin, glb(triangleGltf("").dump(), triangleBuffer()));
    EXPECT_EQ(loadMesh(bin).triangleCount(), 1u);
    SceneImportOptions o;
    EXPECT_EQ(importScene(bin, o).samples.size(), 1u);
    // An external buffer beside the file.
    writeBytes(dir / "tri.bin", triangleBuffer());
    const fs::path ext = dir / "external.gltf";
    writeBytes(ext, triangleGltf("tri.bin").dump());
    EXPECT_EQ(loadMesh(ext).triangleCount(), 1u);
    EXPECT_EQ(importScene(ext, o).samples.size(), 1u);
}

// ---- "Memory safety in the mesh importer" ----------------------------------------------------

TEST_F(AssetSafety, SparseAccessorsAreCheckedAgainstTheirAccessorAndViews) {
    // Sparse count 108 over a 3-element accessor (Assimp read past a heap block).
    json g = embeddedTriangle();
    g["accessors"][0]["sparse"] = {{"count", 108},
                                   {"indices", {{"bufferView", 1}, {"componentType", 5123}}},
                                   {"values", {{"bufferView", 0}}}};
    const fs::path p = dir / "sparse.gltf";
    writeBytes(p, g.dump());
    Diagnostic d = meshError(p);
    EXPECT_EQ(d.where, "accessors[0].sparse.count");
    EXPECT_TRUE(contains(d.message, "108")) << d.message;
    d = sceneError(p);
    EXPECT_EQ(d.where, "accessors[0].sparse.count");

    // Within the count, but an index past the accessor's end (index values 0, 1, 2 read
    // as the sparse indices of a 2-element... here: count 3 of which index 2 ok; patch to 7).
    std::string bin = triangleBuffer();
    bin[38] = 7;   // the second ushort of the index view: 1 -> 7
    g = triangleGltf("data:application/octet-stream;base64," + base64(bin));
    g["accessors"][0]["sparse"] = {{"count", 3},
                                   {"indices", {{"bufferView", 1}, {"componentType", 5123}}},
                                   {"values", {{"bufferView", 0}}}};
    writeBytes(p, g.dump());
    d = meshError(p);
    EXPECT_EQ(d.where, "accessors[0].sparse.indices");
    EXPECT_TRUE(contains(d.message, "index 1 is 7")) << d.message;

    // Values that do not fit in their view.
    g = embeddedTriangle();
    g["accessors"][0]["sparse"] = {{"count", 3},
                                   {"indices", {{"bufferView", 1}, {"componentType", 5123}}},
                                   {"values", {{"bufferView", 1}}}};
    writeBytes(p, g.dump());
    EXPECT_EQ(meshError(p).where, "accessors[0].sparse.values");
}

TEST_F(AssetSafety, PlyBytesUnderAGlbNameNeverReachAssimp) {
    const std::string ply = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                            "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                            "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
    for (const char* name : {"ply.glb", "ply.gltf", "ply.fbx", "ply.dae", "ply.pmx"}) {
        const fs::path p = dir / name;
        writeBytes(p, ply);
        const Diagnostic d = meshError(p);
        EXPECT_TRUE(contains(d.message, "content is PLY")) << d.message;
    }
    const fs::path shot = dir / "ply_shot.glb";
    writeBytes(shot, ply);
    EXPECT_TRUE(contains(sceneError(shot).message, "content is PLY"));
}

TEST_F(AssetSafety, PlyValuesThatOpenMeshCannotReadAreRefusedTheSameWayEveryTime) {
    // `inf` in a colour property (OpenMesh's stream fails there and the counts after it
    // were left unset: 2.2 GB allocations or "no faces" from run to run).
    const std::string header = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                               "property float z\nproperty uchar red\nelement face 1\n"
                               "property list uchar int vertex_indices\nend_header\n";
    const fs::path p = dir / "inf.ply";
    writeBytes(p, header + "0 0 0 inf\n1 0 0 7\n0 1 0 7\n3 0 1 2\n");
    for (int run = 0; run < 4; ++run) {
        const Diagnostic d = meshError(p);
        EXPECT_EQ(d.where, "line 11");
        EXPECT_TRUE(contains(d.message, "property 'red'")) << d.message;
    }
    const struct {
        const char* body;
        const char* where;
        const char* says;
    } cases[] = {
        {"0 0 0 300\n1 0 0 7\n0 1 0 7\n3 0 1 2\n", "line 11", "out of range for uchar"},
        {"0 0 0 1.5\n1 0 0 7\n0 1 0 7\n3 0 1 2\n", "line 11", "not an integer"},
        {"0 0 0 1 9\n1 0 0 7\n0 1 0 7\n3 0 1 2\n", "line 11", "expected 4"},
        {"0 0 0 1\n1 0 0 7\n0 1 0 7\n3 0 1\n", "line 14", "announces 3 values"},
        {"0 0 0 1\n1 0 0 7\n0 1 0 7\n3 0 1 nan\n", "line 14", "not an integer"},
        {"0 nan 0 1\n1 0 0 7\n0 1 0 7\n3 0 1 2\n", "line 11", "non-finite"},
    };
    for (const auto& c : cases) {
        writeBytes(p, header + c.body);
        const Diagnostic d = meshError(p);
        EXPECT_EQ(d.where, c.where) << c.body;
        EXPECT_TRUE(contains(d.message, c.says)) << c.body << " -> " << d.message;
    }
}

// Found by the 10-minute fuzz runs (tests/fuzz/corpus/mesh_*/regress-*): what the pre-scans
// accepted and OpenMesh then misread.
TEST_F(AssetSafety, FuzzFoundOffPlyAndObjHeadersAreRefusedBeforeOpenMesh) {
    const struct {
        const char* name;
        std::string body;
        const char* where;
        const char* says;
    } cases[] = {
        // OFF: an edge count that is not a number left OpenMesh's counts unset (a 15 GB reserve).
        {"e.off", std::string("OFF 0 0 \x07\x8b#x\n"), "line 1", "three whole numbers"},
        {"two.off", "OFF\n3 1\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "line 2", "three whole numbers"},
        // nOFF / 4OFF: higher-dimensional, left to OpenMesh unchecked (2 GB from 67 bytes).
        {"n.off", "STnOFF BINARF\n4\n1 0 0\n", "line 1", "higher-dimensional OFF"},
        // Counts on the header line with nothing after them: OpenMesh misread them (7 GB).
        {"empty.off", "OFF 0 0 0#\n", "line 1", "has no vertices"},
        // PLY: an element with a count but no property (41 GB reserved from 424 bytes) and
        // an element declared twice.
        {"noprop.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 433333333\nend_header\n", "",
         "element 'vertex' has no properties"},
        {"twice.ply",
         "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
         "element vertex 3\nproperty float x\nend_header\n0 0 0\n",
         "line 7", "declared twice"},
        // OBJ: a comment after a face's corners, which OpenMesh reads as corners (vertex -1).
        {"comment.obj", "v 0 1 0\nv 0 1 0\nvt 1 0\nv 0 1 0\nf 1/ 2 3#b i/4\n", "line 5", "comment after a face"},
    };
    for (const auto& c : cases) {
        const fs::path p = dir / c.name;
        writeBytes(p, c.body);
        const Diagnostic d = meshError(p);
        EXPECT_EQ(d.where, c.where) << c.name << " -> " << d.message;
        EXPECT_TRUE(contains(d.message, c.says)) << c.name << " -> " << d.message;
    }
}

// ---- "Meshes" ----------------------------------------------------------------------------------

TEST_F(AssetSafety, DeepNodeChainsAreRefusedBeforeAssimpRecurses) {
    const auto chain = [&](std::size_t depth) {
        json g = embeddedTriangle();
        json nodes = json::array();
        for (std::size_t i = 0; i < depth; ++i) {
            json n = {{"name", "n" + std::to_string(i)}};
            if (i + 1 < depth) n["children"] = {i + 1};
            else n["mesh"] = 0;
            nodes.push_back(n);
        }
        nodes.push_back({{"name", "Cam"}, {"camera", 0}});
        g["nodes"] = nodes;
        g["scenes"] = {{{"nodes", {0, depth}}}};
        return g;
    };
    const fs::path p = dir / "chain.gltf";
    writeBytes(p, chain(20000).dump());
    Diagnostic d = meshError(p);
    EXPECT_EQ(d.where, "nodes[" + std::to_string(asset_limits::kMaxNodeDepth) + "]");
    EXPECT_TRUE(contains(d.message, "deeper than 256")) << d.message;
    EXPECT_EQ(sceneError(p).where, d.where);
    // Within the limit the chain loads, and every transform applies.
    writeBytes(p, chain(200).dump());
    EXPECT_EQ(loadMesh(p).triangleCount(), 1u);
    // A node that is its own ancestor, and a node with two parents.
    json g = embeddedTriangle();
    g["nodes"][0]["children"] = {1};
    g["nodes"][1]["children"] = {0};
    writeBytes(p, g.dump());
    EXPECT_TRUE(contains(meshError(p).message, "cycle")) << meshError(p).message;
    g = embeddedTriangle();
    g["nodes"].push_back({{"children", {0}}});
    g["nodes"].push_back({{"children", {0}}});
    writeBytes(p, g.dump());
    EXPECT_EQ(meshError(p).where, "nodes[3].children[0]");
}

TEST_F(AssetSafety, DeepJsonNestingIsRefusedWithItsLine) {
    json g = embeddedTriangle();
    std::string text = g.dump();
    text.insert(text.size() - 1, ",\"extras\":\n" + std::string(5000, '[') + std::string(5000, ']'));
    const fs::path p = dir / "nested.gltf";
    writeBytes(p, text);
    const Diagnostic d = meshError(p);
    EXPECT_EQ(d.where, "line 2");
    EXPECT_TRUE(contains(d.message, "deeper than 64")) << d.message;
    // Unterminated arrays: the same, without reading further.
    writeBytes(p, "{\"asset\":" + std::string(1 << 20, '['));
    EXPECT_TRUE(contains(meshError(p).message, "deeper than")) << meshError(p).message;
}

TEST_F(AssetSafety, GlbChunkLengthsAreCheckedAgainstTheFileSize) {
    const std::string good = glb(triangleGltf("").dump(), triangleBuffer());
    const fs::path p = dir / "bad.glb";
    std::string bad = good;
    bad.replace(12, 4, u32(0x7FFFFFFFu));   // JSON chunk length 2^31 - 1
    writeBytes(p, bad);
    Diagnostic d = meshError(p);
    EXPECT_EQ(d.where, "GLB chunk 0");
    EXPECT_TRUE(contains(d.message, "2147483647")) << d.message;
    EXPECT_EQ(sceneError(p).where, "GLB chunk 0");
    bad = good;
    bad.replace(8, 4, u32(0x7FFFFFFFu));   // total length
    writeBytes(p, bad);
    EXPECT_EQ(meshError(p).where, "GLB header");
    bad = good.substr(0, good.size() - 8);   // BIN chunk cut short, header length patched to match
    bad.replace(8, 4, u32(static_cast<std::uint32_t>(bad.size())));
    writeBytes(p, bad);
    EXPECT_EQ(meshError(p).where, "GLB chunk 1");
    // A buffer longer than the BIN chunk.
    json g = triangleGltf("");
    g["buffers"][0]["byteLength"] = 4096;
    writeBytes(p, glb(g.dump(), triangleBuffer()));
    EXPECT_EQ(meshError(p).where, "buffers[0].byteLength");
}

TEST_F(AssetSafety, OffCountsOnTheHeaderLineAreReadAsCounts) {
    // OpenMesh takes the line after the header as the counts: "OFF 4 1 0" then vertices
    // gave an empty mesh, or (fuzz_mesh_off, tests/fuzz/corpus/mesh_off/regress-*) the
    // first vertex "0 8 0" read as 8 faces and a coordinate as a corner count: 1.5 GB, 20 s.
    const fs::path p = dir / "header.off";
    writeBytes(p, "OFF 4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n");
    MeshData m = loadMesh(p);
    EXPECT_EQ(m.positions.size(), 4u);
    EXPECT_EQ(m.triangleCount(), 2u);
    writeBytes(p, "# made by hand\nOFF # keyword\n4 1 0\n0 0 0\n1 0 0 # a comment\n1 1 0\n0 1 0\n\n4 0 1 2 3\n");
    m = loadMesh(p);
    EXPECT_EQ(m.positions.size(), 4u);
    EXPECT_EQ(m.triangleCount(), 2u);
    writeBytes(p, "OFF 4 1 0\n0 8 0\n1 0 0\n1 1 1\n0 111111111111111111111111111111111111 0\n4 0 1 2 3\n");
    m = loadMesh(p);
    EXPECT_EQ(m.positions.size(), 4u);
    EXPECT_FLOAT_EQ(m.positions[0].y, 8.f);
}

TEST_F(AssetSafety, BinaryOffCountsAreCheckedBeforeOpenMeshLoops) {
    // 63-byte binary OFF files (OpenMesh looped for minutes on these).
    const auto off = [&](std::int32_t nv, std::int32_t nf) {
        std::string s = "OFF BINARY\n" + u32(static_cast<std::uint32_t>(nv)) + u32(static_cast<std::uint32_t>(nf)) + u32(0);
        for (int v = 0; v < 3; ++v) s += f32(0.f) + f32(static_cast<float>(v == 1)) + f32(static_cast<float>(v == 2));
        s += u32(3) + u32(0) + u32(1) + u32(2);
        return s;
    };
    const fs::path p = dir / "bin.off";
    writeBytes(p, off(3, 1));
    EXPECT_EQ(loadMesh(p).triangleCount(), 1u);
    for (const std::int32_t nf : {-1, 0x7FFFFFFF}) {
        writeBytes(p, off(3, nf).substr(0, 63));
        const Diagnostic d = meshError(p);
        EXPECT_FALSE(d.message.empty());
    }
    writeBytes(p, off(0x7FFFFFFF, 1));
    EXPECT_TRUE(contains(meshError(p).message, "2147483647 vertices")) << meshError(p).message;
    std::string badIndex = off(3, 1);
    badIndex.replace(badIndex.size() - 4, 4, u32(9));
    writeBytes(p, badIndex);
    const Diagnostic d = meshError(p);
    EXPECT_EQ(d.where, "face 0");
    EXPECT_TRUE(contains(d.message, "vertex 9")) << d.message;
}

TEST_F(AssetSafety, AccessorsMustFitTheirViewsAndAgreeWithTheirPrimitive) {
    const fs::path p = dir / "acc.gltf";
    const struct {
        const char* patch;
        const char* where;
    } cases[] = {
        {R"([{"op":"replace","path":"/accessors/0/count","value":4000000}])", "accessors[0]"},
        {R"([{"op":"replace","path":"/accessors/0/type","value":"MAT4"},{"op":"remove","path":"/accessors/0/min"},
             {"op":"remove","path":"/accessors/0/max"}])",
         "accessors[0]"},
        {R"([{"op":"replace","path":"/bufferViews/0/byteLength","value":4000}])", "bufferViews[0]"},
        {R"([{"op":"replace","path":"/accessors/1/componentType","value":5126}])", "accessors[1]"},
        {R"([{"op":"add","path":"/accessors/-","value":{"bufferView":0,"componentType":5126,"count":2,"type":"VEC3"}},
             {"op":"add","path":"/meshes/0/primitives/0/attributes/NORMAL","value":2}])",
         "meshes[0].primitives[0].attributes.NORMAL"},
        {R"([{"op":"add","path":"/accessors/-","value":{"componentType":5126,"count":100000000,"type":"MAT4"}}])",
         "accessors[2]"},
        {R"([{"op":"replace","path":"/meshes/0/primitives/0/indices","value":7}])", "meshes[0].primitives[0].indices"},
        {R"([{"op":"replace","path":"/nodes/0/mesh","value":-1}])", "nodes[0].mesh"},
        {R"([{"op":"replace","path":"/scenes/0/nodes/1","value":99}])", "scenes[0].nodes[1]"},
        {R"([{"op":"replace","path":"/asset/version","value":"1.0"}])", "asset.version"},
    };
    for (const auto& c : cases) {
        const json g = embeddedTriangle().patch(json::parse(c.patch));
        writeBytes(p, g.dump());
        const Diagnostic d = meshError(p);
        EXPECT_EQ(d.where, c.where) << c.patch << " -> " << d.message;
    }
    // An index value past the vertices.
    std::string bin = triangleBuffer();
    bin[40] = 3;
    writeBytes(p, triangleGltf("data:application/octet-stream;base64," + base64(bin)).dump());
    const Diagnostic d = meshError(p);
    EXPECT_EQ(d.where, "meshes[0].primitives[0].indices");
    EXPECT_TRUE(contains(d.message, "is 3")) << d.message;
}

TEST_F(AssetSafety, AnimationOutputsMustCoverTheirKeys) {
    json g = embeddedTriangle();
    // 3 key times (reusing the positions' x as floats needs a SCALAR view: bytes 0..11).
    g["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 12}});
    g["accessors"].push_back({{"bufferView", 2}, {"componentType", 5126}, {"count", 3}, {"type", "SCALAR"}});
    g["accessors"].push_back({{"bufferView", 0}, {"componentType", 5126}, {"count", 2}, {"type", "VEC3"}});
    g["animations"] = {{{"samplers", {{{"input", 2}, {"output", 3}}}},
                        {"channels", {{{"sampler", 0}, {"target", {{"node", 1}, {"path", "translation"}}}}}}}};
    const fs::path p = dir / "anim.gltf";
    writeBytes(p, g.dump());
    const Diagnostic d = sceneError(p);
    EXPECT_EQ(d.where, "animations[0].samplers[0].output");
    EXPECT_TRUE(contains(d.message, "2 values for 3 keys")) << d.message;
}

// ---- "Imported assets are confined" ----------------------------------------------------------

TEST_F(AssetSafety, BufferAndImageReferencesStayInsideTheAssetFolder) {
    const fs::path home = dir / "asset";
    const fs::path shared = dir / "shared";
    fs::create_directories(home);
    fs::create_directories(shared);
    writeBytes(shared / "tri.bin", triangleBuffer());
    writeBytes(home / "tri.bin", triangleBuffer());
    ASSERT_EQ(::mkfifo((home / "fifo.bin").c_str(), 0600), 0);
    fs::create_symlink(shared / "tri.bin", home / "link.bin");
    const fs::path p = home / "refs.gltf";
    const struct {
        std::string uri;
        const char* says;
    } refused[] = {
        {"/dev/zero", "absolute path"},
        {"/etc/passwd", "absolute path"},
        {"../shared/tri.bin", "outside the asset's folder"},
        {"sub/../../shared/tri.bin", "outside the asset's folder"},
        {"link.bin", "outside the asset's folder"},
        {"fifo.bin", "a FIFO"},
        {"http://example.com/tri.bin", "URL"},
        {"file:///etc/passwd", "URL"},
        {"C:/Users/artist/tri.bin", "absolute path"},
        {"missing.bin", "does not exist"},
    };
    for (const auto& r : refused) {
        writeBytes(p, triangleGltf(r.uri).dump());
        const Diagnostic d = meshError(p);
        EXPECT_EQ(d.where, "buffers[0].uri") << r.uri;
        EXPECT_TRUE(contains(d.message, r.says)) << r.uri << " -> " << d.message;
        EXPECT_EQ(sceneError(p).where, "buffers[0].uri") << r.uri;
    }
    // An image URI naming a device is refused the same way (never opened).
    json g = embeddedTriangle();
    g["images"] = {{{"uri", "/dev/zero"}}};
    g["textures"] = {{{"source", 0}}};
    g["materials"] = {{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}}};
    g["meshes"][0]["primitives"][0]["material"] = 0;
    writeBytes(p, g.dump());
    Diagnostic d = meshError(p);
    EXPECT_EQ(d.where, "images[0].uri");
    EXPECT_TRUE(contains(d.message, "/dev/zero")) << d.message;
    // A folder named with --asset-path admits its files, absolute or relative.
    AssetAccess access;
    access.extraFolders.push_back(shared);
    for (const std::string& uri : {std::string("../shared/tri.bin"), (shared / "tri.bin").string(), std::string("link.bin")}) {
        writeBytes(p, triangleGltf(uri).dump());
        EXPECT_EQ(loadMesh(p, access).triangleCount(), 1u) << uri;
        SceneImportOptions o;
        o.assets = access;
        EXPECT_EQ(importScene(p, o).samples.size(), 1u) << uri;
    }
    // The same files without the option: refused.
    writeBytes(p, triangleGltf((shared / "tri.bin").string()).dump());
    EXPECT_TRUE(contains(meshError(p).message, "absolute path"));
    // A buffer file shorter than its byteLength.
    writeBytes(home / "short.bin", triangleBuffer().substr(0, 20));
    writeBytes(p, triangleGltf("short.bin").dump());
    d = meshError(p);
    EXPECT_EQ(d.where, "buffers[0].byteLength");
    EXPECT_TRUE(contains(d.message, "short.bin has 20 bytes")) << d.message;
    // A data URI holding fewer bytes than announced, or not base64.
    writeBytes(p, triangleGltf("data:application/octet-stream;base64," + base64(triangleBuffer().substr(0, 30))).dump());
    EXPECT_EQ(meshError(p).where, "buffers[0].byteLength");
    writeBytes(p, triangleGltf("data:application/octet-stream;base64,@@@@").dump());
    EXPECT_EQ(meshError(p).where, "buffers[0].uri");
}

TEST_F(AssetSafety, ObjMaterialLibrariesAreConfined) {
    const fs::path p = dir / "m.obj";
    const std::string body = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    for (const char* lib : {"../../../../../../dev/zero", "/dev/zero", "../outside.mtl"}) {
        writeBytes(p, std::string("mtllib ") + lib + "\n" + body);
        const Diagnostic d = meshError(p);
        EXPECT_EQ(d.where, "line 1") << lib;
        EXPECT_TRUE(contains(d.message, lib)) << d.message;
    }
    writeBytes(dir / "ok.mtl", "newmtl skin\nKd 1 0.8 0.7\n");
    writeBytes(p, "mtllib ok.mtl\n" + body);
    EXPECT_EQ(loadMesh(p).triangleCount(), 1u);
}

TEST_F(AssetSafety, DevicesFifosAndHugeFilesAreNotRead) {
    Diagnostic d = meshError("/dev/zero");
    EXPECT_TRUE(contains(d.message, "not a regular file")) << d.message;
    const fs::path fifo = dir / "pipe.obj";
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    d = meshError(fifo);
    EXPECT_TRUE(contains(d.message, "FIFO")) << d.message;
    const fs::path shotFifo = dir / "pipe.glb";
    ASSERT_EQ(::mkfifo(shotFifo.c_str(), 0600), 0);
    EXPECT_TRUE(contains(sceneError(shotFifo).message, "FIFO"));
    // A sparse 2 GiB file: refused by its size, without reading it.
    const fs::path huge = dir / "huge.obj";
    {
        std::ofstream out(huge, std::ios::binary);
        out << "v 0 0 0\n";
    }
    fs::resize_file(huge, std::uintmax_t{2} << 30);
    d = meshError(huge);
    EXPECT_TRUE(contains(d.message, "1024 MiB")) << d.message;
}

TEST_F(AssetSafety, RefusedTexturePathsOfOtherFormatsAreLeftOutWithAWarning) {
    // A Collada triangle whose diffuse texture is /dev/zero: the mesh loads, the texture
    // is not kept, and the warning says why.
    const std::string dae = R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><up_axis>Y_UP</up_axis></asset>
  <library_images><image id="img"><init_from>/dev/zero</init_from></image></library_images>
  <library_effects><effect id="fx"><profile_COMMON>
    <newparam sid="surf"><surface type="2D"><init_from>img</init_from></surface></newparam>
    <newparam sid="samp"><sampler2D><source>surf</source></sampler2D></newparam>
    <technique sid="t"><lambert><diffuse><texture texture="samp" texcoord="uv"/></diffuse></lambert></technique>
  </profile_COMMON></effect></library_effects>
  <library_materials><material id="mat" name="mat"><instance_effect url="#fx"/></material></library_materials>
  <library_geometries><geometry id="g"><mesh>
    <source id="p"><float_array id="pa" count="9">0 0 0 1 0 0 0 1 0</float_array>
      <technique_common><accessor source="#pa" count="3" stride="3">
        <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
      </accessor></technique_common></source>
    <vertices id="v"><input semantic="POSITION" source="#p"/></vertices>
    <triangles material="m" count="1"><input semantic="VERTEX" source="#v" offset="0"/><p>0 1 2</p></triangles>
  </mesh></geometry></library_geometries>
  <library_visual_scenes><visual_scene id="s"><node id="n" name="tri">
    <instance_geometry url="#g"><bind_material><technique_common>
      <instance_material symbol="m" target="#mat"/></technique_common></bind_material></instance_geometry>
  </node></visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#s"/></scene>
</COLLADA>
)";
    const fs::path p = dir / "tex.dae";
    writeBytes(p, dae);
    testing::internal::CaptureStderr();
    const MeshData m = loadMesh(p);
    EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
    ASSERT_EQ(m.subMeshes.size(), 1u);
    EXPECT_EQ(m.subMeshes[0].baseColorTexture, "");
    ASSERT_EQ(m.warnings.size(), 1u);
    EXPECT_TRUE(contains(m.warnings[0], "/dev/zero")) << m.warnings[0];
}

TEST_F(AssetSafety, ImportersThatRecurseOverDeepTreesAreContained) {
    // 20,000 nested Collada nodes: Assimp recurses over them (on its own large stack);
    // Glint refuses the depth with the file named.
    std::string nodes;
    constexpr int kDepth = 20000;
    for (int i = 0; i < kDepth; ++i) nodes += "<node id=\"n" + std::to_string(i) + "\">";
    for (int i = 0; i < kDepth; ++i) nodes += "</node>";
    const std::string dae = "<?xml version=\"1.0\"?>\n<COLLADA xmlns=\"http://www.collada.org/2005/11/COLLADASchema\" "
                            "version=\"1.4.1\"><library_visual_scenes><visual_scene id=\"s\">" + nodes +
                            "</visual_scene></library_visual_scenes><scene><instance_visual_scene url=\"#s\"/></scene></COLLADA>\n";
    const fs::path p = dir / "deep.dae";
    writeBytes(p, dae);
    const Diagnostic d = meshError(p);
    EXPECT_FALSE(d.message.empty());
}

// ---- textures ----------------------------------------------------------------------------------

TEST_F(AssetSafety, TextureReadingRefusesDevicesWrongContentAndHugeHeaders) {
    Diagnostic d = inputError("/dev/zero", [] { (void)readStoredImage("/dev/zero"); });
    EXPECT_TRUE(contains(d.message, "not a regular file")) << d.message;
    const fs::path text = dir / "fake.png";
    writeBytes(text, "ply\nformat ascii 1.0\n");
    d = inputError(text, [&] { (void)readStoredImage(text); });
    EXPECT_TRUE(contains(d.message, "not a PNG")) << d.message;
    // A real 2 x 2 PNG, then the same with its header announcing 20000 x 20000 (the CRC
    // fixed up, so only Glint's limit refuses it).
    const fs::path png = dir / "t.png";
    const std::vector<float> rgba(16, 0.5f);
    writeImage(png, 2, 2, rgba.data(), ImageWriteOptions::defaultsFor(ImageFormat::Png));
    EXPECT_EQ(readStoredImage(png).width, 2);
    std::ifstream in(png, std::ios::binary);
    std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    ASSERT_GT(bytes.size(), 33u);
    const auto be = [](std::uint32_t v) {
        return std::string{static_cast<char>(v >> 24), static_cast<char>(v >> 16), static_cast<char>(v >> 8),
                           static_cast<char>(v)};
    };
    const auto announce = [&](std::uint32_t side, const fs::path& to) {
        bytes.replace(16, 8, be(side) + be(side));
        std::uint32_t crc = 0xFFFFFFFFu;
        for (std::size_t i = 12; i < 29; ++i) {   // "IHDR" and its 13 bytes
            crc ^= static_cast<unsigned char>(bytes[i]);
            for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
        }
        bytes.replace(29, 4, be(crc ^ 0xFFFFFFFFu));
        writeBytes(to, bytes);
    };
    const fs::path big = dir / "big.png";
    announce(20000, big);
    d = inputError(big, [&] { (void)readStoredImage(big); });
    EXPECT_TRUE(contains(d.message, "20000 x 20000")) << d.message;
    // Within the side and sample limits, but 4096 x 4096 x 4 samples from a file of a few
    // dozen bytes: refused from the header, before the gigabyte is allocated.
    const fs::path tiny = dir / "tiny.png";
    announce(4096, tiny);
    d = inputError(tiny, [&] { (void)readStoredImage(tiny); });
    EXPECT_TRUE(contains(d.message, "4096 x 4096")) << d.message;
    EXPECT_TRUE(contains(d.message, "more than a file of " + std::to_string(bytes.size()) + " bytes can hold")) << d.message;
    // A PNG whose chunk after IHDR announces 1.7 GB in a file of a few hundred bytes
    // (libpng allocated it; found by fuzz_image): refused before libpng.
    std::string pngChunk = bytes.substr(0, 33) + be(1697972340) + "tEXt" + "Software" + std::string(1, '\0') + "x";
    const fs::path hugeChunk = dir / "chunk.png";
    writeBytes(hugeChunk, pngChunk);
    d = inputError(hugeChunk, [&] { (void)readStoredImage(hugeChunk); });
    EXPECT_TRUE(contains(d.message, "PNG chunk 'tEXt' at byte 33 announces 1697972340 bytes")) << d.message;
    // An OpenEXR header whose attribute announces 2^31 - 1 bytes in a 40-byte file (OpenEXR
    // allocated what an attribute announced; found by fuzz_image): refused before OpenEXR.
    std::string exr = std::string("\x76\x2f\x31\x01\x02\x00\x00\x00", 8) + std::string("comments\0string\0", 16) +
                      std::string("\xff\xff\xff\x7f", 4) + "0123456789AB";
    const fs::path hugeAttribute = dir / "attribute.exr";
    writeBytes(hugeAttribute, exr);
    d = inputError(hugeAttribute, [&] { (void)readStoredImage(hugeAttribute); });
    EXPECT_TRUE(contains(d.message, "attribute 'comments' announces 2147483647 bytes")) << d.message;
    // A header without a dataWindow (OpenEXR allocated 2 GB for one of 682 bytes) and one
    // whose dataWindow is larger than the limit are refused the same way.
    const std::string channels = std::string("channels\0chlist\0", 16) + std::string("\x13\0\0\0", 4) +
                                 std::string("R\0\x01\0\0\0\0\0\0\0\x01\0\0\0\x01\0\0\0\0", 19);
    exr = std::string("\x76\x2f\x31\x01\x02\x00\x00\x00", 8) + channels + std::string("\0", 1) + std::string(64, 'x');
    writeBytes(hugeAttribute, exr);
    d = inputError(hugeAttribute, [&] { (void)readStoredImage(hugeAttribute); });
    EXPECT_TRUE(contains(d.message, "no dataWindow")) << d.message;
    exr = std::string("\x76\x2f\x31\x01\x02\x00\x00\x00", 8) + channels + std::string("dataWindow\0box2i\0", 17) +
          std::string("\x10\0\0\0", 4) + std::string("\0\0\0\0\0\0\0\0\xff\xff\0\0\x01\0\0\0", 16) +
          std::string("\0", 1) + std::string(64, 'x');
    writeBytes(hugeAttribute, exr);
    d = inputError(hugeAttribute, [&] { (void)readStoredImage(hugeAttribute); });
    EXPECT_TRUE(contains(d.message, "dataWindow is 65536 x 2 pixels")) << d.message;
    // The same check passes Glint's own EXR files.
    const fs::path good = dir / "good.exr";
    writeImage(good, 2, 2, rgba.data(), ImageWriteOptions::defaultsFor(ImageFormat::Exr));
    EXPECT_EQ(readStoredImage(good).width, 2);
}

TEST_F(AssetSafety, BmpHeadersAreCheckedBeforeOpenImageIODecodesThem) {
    const auto le = [](std::uint32_t v, int n) {
        std::string s;
        for (int i = 0; i < n; ++i) s += static_cast<char>((v >> (8 * i)) & 0xFFu);
        return s;
    };
    // "BM", file size, reserved, pixel offset 54; a 40-byte info header; then the pixels.
    const auto bmp = [&](std::int32_t w, std::int32_t h, std::uint32_t bpp, std::uint32_t compression,
                         const std::string& pixels) {
        std::string s = "BM" + le(static_cast<std::uint32_t>(54 + pixels.size()), 4) + le(0, 4) + le(54, 4);
        s += le(40, 4) + le(static_cast<std::uint32_t>(w), 4) + le(static_cast<std::uint32_t>(h), 4) + le(1, 2) +
             le(bpp, 2) + le(compression, 4) + le(static_cast<std::uint32_t>(pixels.size()), 4) + le(2835, 4) +
             le(2835, 4) + le(0, 4) + le(0, 4);
        return s + pixels;
    };
    const fs::path p = dir / "t.bmp";
    // A real 2 x 2 24-bit BMP (rows padded to 4 bytes) reads; its top-down twin too.
    const std::string rows = std::string("\x00\x00\xff\x00\xff\x00\x00\x00", 8) + std::string("\xff\x00\x00\xff\xff\xff\x00\x00", 8);
    writeBytes(p, bmp(2, 2, 24, 0, rows));
    StoredImage img = readStoredImage(p);
    EXPECT_EQ(img.width, 2);
    EXPECT_EQ(img.height, 2);
    writeBytes(p, bmp(2, -2, 24, 0, rows));
    EXPECT_EQ(readStoredImage(p).height, 2);
    // Found by fuzz_image (tests/fuzz/corpus/image/regress-bmp-rle-width.bmp): a 59-byte
    // BMP announcing 33554433 x 77 pixels, RLE8 at 24 bits per pixel; OpenImageIO decodes
    // RLE inside open() and threw std::length_error out of it.
    const char found[] =
        "\x42\x4d\x46\x00\x00\x00\x00\x00\x00\x00\x36\x00\x30\x00\x28\x00"
        "\x00\x00\x01\x00\x00\x02\x4d\x00\x00\x00\x01\x00\x18\x00\x01\x00"
        "\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x1a\x33\x80\x1a\x33"
        "\x80\x00\x00\x1a\x33\x80\x1a\x33\x80\x00\x00";
    writeBytes(p, std::string(found, sizeof found - 1));
    Diagnostic d = inputError(p, [&] { (void)readStoredImage(p); });
    EXPECT_TRUE(contains(d.message, "RLE8 compression with 24 bits per pixel")) << d.message;
    EXPECT_TRUE(contains(imageFileProblem(p, 0, 0), "RLE8 compression with 24 bits per pixel"));
    // The same mismatch at a size that OpenImageIO's open() decodes made its scanline
    // reader crash (SIGSEGV): refused from the header.
    writeBytes(p, bmp(16, 16, 24, 1, std::string("\x00\x01", 2)));
    d = inputError(p, [&] { (void)readStoredImage(p); });
    EXPECT_TRUE(contains(d.message, "RLE8 compression with 24 bits per pixel")) << d.message;
    // A well-formed RLE8 header, but 4096 x 4096 pixels from a few bytes: refused before
    // OpenImageIO allocates them.
    writeBytes(p, bmp(4096, 4096, 8, 1, std::string("\x00\x01", 2)));
    d = inputError(p, [&] { (void)readStoredImage(p); });
    EXPECT_TRUE(contains(d.message, "4096 x 4096")) << d.message;
    EXPECT_TRUE(contains(d.message, "more than a file of")) << d.message;
    writeBytes(p, bmp(33554433, 77, 24, 0, rows));
    d = inputError(p, [&] { (void)readStoredImage(p); });
    EXPECT_TRUE(contains(d.message, "33554433 x 77")) << d.message;
    // farm verify's decoder reports such a file instead of crashing.
    EXPECT_TRUE(contains(imageFileProblem(p, 0, 0), "33554433 x 77"));
}

TEST_F(AssetSafety, JpegIptcBlocksAreCheckedBeforeOpenImageIOReadsThem) {
    // A real JPEG (oiiotool's 8 x 8 checker, the fuzz seed) with an APP13 segment put
    // right after its SOI marker.
    const fs::path seed = fs::path(GLINT_TEST_DATA_DIR).parent_path() / "fuzz" / "corpus" / "image" / "checker.jpg";
    std::ifstream in(seed, std::ios::binary);
    const std::string jpeg((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    ASSERT_GT(jpeg.size(), 2u);
    const auto be16 = [](std::size_t v) { return std::string{static_cast<char>(v >> 8), static_cast<char>(v & 0xFF)}; };
    // "Photoshop 3.0\0", resource "8BIM" 0x0404 with an empty name, a 4-byte size, datasets.
    const auto withIptc = [&](std::size_t announced, const std::string& datasets) {
        const std::string data = std::string("Photoshop 3.0\0" "8BIM\x04\x04\0\0\0\0", 24) + be16(announced) + datasets;
        return jpeg.substr(0, 2) + "\xFF\xED" + be16(data.size() + 2) + data + jpeg.substr(2);
    };
    const std::string caption = std::string("\x1C\x02\x78", 3) + be16(5) + "hello";   // 2:120, caption
    const fs::path p = dir / "t.jpg";
    writeBytes(p, withIptc(caption.size(), caption));
    EXPECT_EQ(readStoredImage(p).width, 8);
    EXPECT_EQ(imageFileProblem(p, 8, 8), "");
    // Found by fuzz_image (tests/fuzz/corpus/image/regress-jpeg-iptc-overrun.jpg): an IPTC
    // block announcing more bytes than its segment holds, whose dataset's length runs
    // past the segment; OpenImageIO's open() read 92 bytes beyond it (ASan).
    writeBytes(p, withIptc(97, std::string("\x1C\x02\x41", 3) + be16(92) + "short"));
    Diagnostic d = inputError(p, [&] { (void)readStoredImage(p); });
    EXPECT_TRUE(contains(d.message, "IPTC metadata (APP13 segment at byte 2) runs past its segment")) << d.message;
    EXPECT_TRUE(contains(imageFileProblem(p, 0, 0), "runs past its segment"));
    // libjpeg skips stray bytes before a marker, and so does the check (found by fuzz_image:
    // regress-jpeg-iptc-after-garbage.jpg).
    std::string stray = withIptc(97, std::string("\x1C\x02\x41", 3) + be16(92) + "short");
    stray.insert(2, std::string("\xFF\xFE\x00\x04hi\0\x17", 8));   // a comment, then two stray bytes
    writeBytes(p, stray);
    d = inputError(p, [&] { (void)readStoredImage(p); });
    EXPECT_TRUE(contains(d.message, "(APP13 segment at byte 10) runs past its segment")) << d.message;
    // An APP0 segment whose length (0) counts less than its own two bytes: libjpeg reads it
    // as empty and goes on after them, to the APP13, and so does the check (found by
    // fuzz_image: regress-jpeg-iptc-after-bogus-length.jpg).
    std::string bogus = withIptc(97, std::string("\x1C\x02\x41", 3) + be16(92) + "short");
    bogus.insert(2, std::string("\xFF\xE0\x00\x00", 4));
    writeBytes(p, bogus);
    d = inputError(p, [&] { (void)readStoredImage(p); });
    EXPECT_TRUE(contains(d.message, "(APP13 segment at byte 6) runs past its segment")) << d.message;
    // A segment that ends inside the "Photoshop 3.0" signature or the resource header.
    std::string cut = jpeg.substr(0, 2) + "\xFF\xED" + be16(2 + 9) + "Photoshop" + jpeg.substr(2);
    writeBytes(p, cut);
    d = inputError(p, [&] { (void)readStoredImage(p); });
    EXPECT_TRUE(contains(d.message, "runs past its segment")) << d.message;
    cut = jpeg.substr(0, 2) + "\xFF\xED" + be16(2 + 20) + std::string("Photoshop 3.0\0" "8BIM\x04\x04", 20) + jpeg.substr(2);
    writeBytes(p, cut);
    d = inputError(p, [&] { (void)readStoredImage(p); });
    EXPECT_TRUE(contains(d.message, "runs past its segment")) << d.message;
    // Other APP13 contents are left to the reader.
    writeBytes(p, jpeg.substr(0, 2) + "\xFF\xED" + be16(2 + 5) + "notes" + jpeg.substr(2));
    EXPECT_EQ(readStoredImage(p).width, 8);
}

// An absolute buffer URI inside an --asset-path folder passed the confinement check and
// then failed with two paths glued together ("assets//.../shared.bin does not exist").
TEST_F(AssetSafety, AbsoluteReferencesInsideAssetFoldersResolveAsWritten) {
    fs::create_directories(dir / "assets");
    fs::create_directories(dir / "shared");
    writeBytes(dir / "shared" / "shared.bin", triangleBuffer());
    const fs::path shared = fs::canonical(dir / "shared");
    const fs::path gltf = dir / "assets" / "tri.gltf";
    writeBytes(gltf, triangleGltf((shared / "shared.bin").string()).dump());
    AssetAccess access;
    access.extraFolders = {shared};
    const MeshData mesh = loadMesh(gltf, access);
    EXPECT_EQ(mesh.triangles.size(), 1u);
    // From a relative asset path too (Assimp glues the folder as given).
    const fs::path cwd = fs::current_path();
    fs::current_path(dir);
    EXPECT_EQ(loadMesh("assets/tri.gltf", access).triangles.size(), 1u);
    fs::current_path(cwd);
    // Without the folder named, refused as outside the folders assets may read.
    try {
        (void)loadMesh(gltf);
        ADD_FAILURE() << "an absolute buffer URI outside the asset's folder was read";
    } catch (const InputError& e) {
        EXPECT_TRUE(contains(e.what(), "outside the folders assets may read")) << e.what();
    }
    // An absolute path to a file in the asset's own folder is refused as what it is.
    writeBytes(dir / "assets" / "own.bin", triangleBuffer());
    const fs::path own = fs::canonical(dir / "assets") / "own.bin";
    writeBytes(gltf, triangleGltf(own.string()).dump());
    try {
        (void)loadMesh(gltf);
        ADD_FAILURE() << "an absolute buffer URI was read without --asset-path";
    } catch (const InputError& e) {
        EXPECT_TRUE(contains(e.what(), "lies in the asset's own folder but is absolute")) << e.what();
        EXPECT_TRUE(contains(e.what(), "write it relative to the asset ('own.bin')")) << e.what();
        EXPECT_FALSE(contains(e.what(), "outside the folders")) << e.what();
    }
}

// ---- the CLI ----------------------------------------------------------------------------------

TEST_F(AssetSafety, ImportSceneRefusesAHostileShotWithExitTwoAndWritesNothing) {
    const fs::path preset = test::resourceDir() / "angel_ring.json";
    const fs::path shot = dir / "shot.gltf";
    writeBytes(shot, triangleGltf("/dev/zero").dump());
    const fs::path out = dir / "out.json";
    const test::CliRun r = test::runCommand(std::string(GLINT_CLI_PATH) + " import-scene " + preset.string() +
                                            " --scene " + shot.string() + " --out " + out.string());
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_TRUE(contains(r.output, shot.string())) << r.output;
    EXPECT_TRUE(contains(r.output, "buffers[0].uri")) << r.output;
    EXPECT_FALSE(fs::exists(out));
    // With --asset-path naming the folder of an outside buffer, the same shot imports.
    fs::create_directories(dir / "bufs");
    writeBytes(dir / "bufs" / "tri.bin", triangleBuffer());
    fs::create_directories(dir / "shots");
    writeBytes(dir / "shots" / "shot.gltf", triangleGltf("../bufs/tri.bin").dump());
    const std::string base = std::string(GLINT_CLI_PATH) + " import-scene " + preset.string() + " --scene " +
                             (dir / "shots" / "shot.gltf").string() + " --frames 1-2 --out " + out.string();
    EXPECT_EQ(test::runCommand(base).code, 2);
    EXPECT_FALSE(fs::exists(out));
    const test::CliRun ok = test::runCommand(base + " --asset-path " + (dir / "bufs").string());
    EXPECT_EQ(ok.code, 0) << ok.output;
    EXPECT_TRUE(fs::exists(out));
}

TEST_F(AssetSafety, FilesReadThroughOpenImageIOAreCheckedForAttributesToo) {
    // A JPEG (a format Glint doesn't write, so read through glint-oiio.so) has no
    // glint:frame: --resume and farm verify say so, as for PNG and OpenEXR files.
    const fs::path seed = fs::path(GLINT_TEST_DATA_DIR).parent_path() / "fuzz" / "corpus" / "image" / "checker.jpg";
    EXPECT_EQ(imageFileProblem(seed, 8, 8), "");
    EXPECT_EQ(imageFileProblem(seed, 8, 8, {{"glint:frame", "5"}}), "glint:frame is '', expected '5'");
    EXPECT_EQ(imageFileProblem(seed, 16, 8, {{"glint:frame", "5"}}), "is 8x8, expected 16x8");   // size first
}
