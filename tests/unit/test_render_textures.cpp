// glint render with base colour textures from hostile files (label gpu; docs/security.md):
// the two TGAs of the fuzz corpus (tests/fuzz/corpus/image/regress-tga-*) crashed `glint
// render` with SIGSEGV inside OpenImageIO when a glTF used them; they are now refused by
// the texture checks, the render goes on without that texture and says so.
#include <cstring>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "glint/io/image.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// A textured triangle: positions, UVs and indices in a data URI, its material's base
// colour texture the image `uri`.
std::string texturedTriangle(const std::string& uri) {
    std::string bin;
    const auto f32 = [&](float v) { bin.append(reinterpret_cast<const char*>(&v), 4); };
    for (const float v : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 1.f}) f32(v);
    bin += std::string("\0\0\1\0\2\0\0\0", 8);
    static constexpr char kB64[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string b64;
    for (std::size_t i = 0; i < bin.size(); i += 3) {
        const auto at = [&](std::size_t k) { return k < bin.size() ? static_cast<unsigned char>(bin[k]) : 0u; };
        const unsigned v = (at(i) << 16) | (at(i + 1) << 8) | at(i + 2);
        for (int s = 18, n = 0; n < 4; s -= 6, ++n)
            b64 += i + static_cast<std::size_t>(n) - 1 < bin.size() || n < 2 ? kB64[(v >> s) & 63u] : '=';
    }
    json g;
    g["asset"] = {{"version", "2.0"}};
    g["buffers"] = {{{"byteLength", bin.size()}, {"uri", "data:application/octet-stream;base64," + b64}}};
    g["bufferViews"] = {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 36}},
                        {{"buffer", 0}, {"byteOffset", 36}, {"byteLength", 24}},
                        {{"buffer", 0}, {"byteOffset", 60}, {"byteLength", 6}}};
    g["accessors"] = {{{"bufferView", 0}, {"componentType", 5126}, {"count", 3}, {"type", "VEC3"},
                       {"min", {0, 0, 0}}, {"max", {1, 1, 0}}},
                      {{"bufferView", 1}, {"componentType", 5126}, {"count", 3}, {"type", "VEC2"}},
                      {{"bufferView", 2}, {"componentType", 5123}, {"count", 3}, {"type", "SCALAR"}}};
    g["images"] = {{{"uri", uri}}};
    g["textures"] = {{{"source", 0}}};
    g["materials"] = {{{"name", "hair"}, {"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}}};
    g["meshes"] = {{{"name", "tri"},
                    {"primitives", {{{"attributes", {{"POSITION", 0}, {"TEXCOORD_0", 1}}}, {"indices", 2}, {"material", 0}}}}}};
    g["nodes"] = {{{"name", "Tri"}, {"mesh", 0}}};
    g["scenes"] = {{{"nodes", {0}}}};
    g["scene"] = 0;
    return g.dump();
}

}  // namespace

TEST(RenderTextures, TgasThatCrashedGlintRenderAreLeftOutWithAWarning) {
    const fs::path dir = glint::test::scratchDir("render_textures");
    const fs::path corpus = fs::path(GLINT_TEST_DATA_DIR).parent_path() / "fuzz" / "corpus" / "image";
    const std::string preset = (glint::test::resourceDir() / "angel_ring.json").string();
    for (const char* tga : {"regress-tga-colour-map-first-entry.tga", "regress-tga-rle-24bit-index.tga"}) {
        fs::copy_file(corpus / tga, dir / tga, fs::copy_options::overwrite_existing);
        const fs::path mesh = dir / (std::string(tga) + ".gltf");
        glint::test::writeFileBytes(mesh, texturedTriangle(tga));
        const fs::path out = dir / (std::string(tga) + ".png");
        const glint::test::CliRun r = glint::test::runCommand(std::string(GLINT_CLI_PATH) + " render " + preset + " --mesh " +
                                                             mesh.string() + " --size 32x32 --samples 1 --cube-size 32 -q --out " +
                                                             out.string());
        EXPECT_EQ(r.code, 0) << tga << ": " << r.output;   // it was 139 (SIGSEGV)
        EXPECT_NE(r.output.find("base colour texture not loaded: " + (dir / tga).string() + ": cannot read image: "),
                  std::string::npos) << r.output;
        EXPECT_EQ(glint::imageFileProblem(out, 32, 32), "") << tga;
    }
}
