// Characters in the renderer and in `glint render` (docs/characters.md): the GPU's
// skinning against the CPU reference, the hair's highlight riding the turning head
// (measured in the head frame with the pseudonormal view), the highlight on the hair only,
// the material colours, chunks of a sequence byte-identical to the whole, the lens of the
// file's camera, VRM files.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <optional>
#include <utility>
#include <string>
#include <vector>

#include "character_fixture.hpp"
#include "character_measure.hpp"
#include "glint/graph/character_rig.hpp"
#include "glint/graph/evaluate.hpp"
#include "glint/graph/preset.hpp"
#include "glint/io/character.hpp"
#include "glint/io/image.hpp"
#include "glint/math/shading.hpp"
#include "render_test_support.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using namespace glint;

namespace {

constexpr double kPiD = 3.14159265358979323846;

test::CliRun runGlint(const std::string& args) { return test::runCommand(std::string(GLINT_CLI_PATH) + " " + args); }

// A folder with the test character (kit.glb) and a preset for it (kit.json) whose small
// highlight spot sits at the front of the guide sphere (u 0.47..0.53, v 0.6..0.68) and
// follows the view by alphaView.
struct KitShot {
    fs::path dir, glb, preset;
};

KitShot kitShot(const std::string& name, double alphaView, const std::string& scene = {}, const test::TestCharacterOptions& o = {}) {
    KitShot k;
    k.dir = test::scratchDir(name);
    k.glb = test::writeTestCharacter(k.dir, "kit", o);
    test::Json p = test::Json::parse(test::testCharacterPreset("kit.glb", alphaView, scene));
    test::Json spot = test::Json::array({{0.47, 0.6}, {0.53, 0.6}, {0.53, 0.68}, {0.47, 0.68}});
    p["nodes"][0]["params"]["shape"] = test::Json::array({{{"points", spot}}});
    k.preset = k.dir / "kit.json";
    test::writeFileBytes(k.preset, p.dump(1));
    return k;
}

// The body's texture: 16 x 16, a red left half, a green right half.
void writeHalvesTexture(const fs::path& file) {
    std::vector<std::uint8_t> tex(16 * 16 * 4, 255);
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 16; ++x) {
            std::uint8_t* p = tex.data() + (y * 16 + x) * 4;
            p[0] = x < 8 ? 255 : 0;
            p[1] = x < 8 ? 0 : 255;
            p[2] = 0;
        }
    writeDisplayImage(file, 16, 16, tex.data());
}

}  // namespace

// The renderer's vertex stage against deformMesh: the same frame drawn skinned on the GPU
// and from the CPU-deformed mesh drawn rigid.
TEST(RenderCharacter, GpuSkinningEqualsTheCpuReference) {
    test::glContext();
    const KitShot k = kitShot("render_character_gpu_cpu", 1.0, R"({"head": "Head"})");
    const auto c = std::make_shared<const Character>(loadCharacter(k.glb));
    const Document doc = loadPreset(k.preset);
    const auto rig = std::make_shared<const CharacterRig>(c, rigOptions(doc, {}), characterClock(*c, doc, std::nullopt));
    EvalContext ctx;
    ctx.defaultOrigin = rig->defaultOrigin();
    ctx.modelFrame = rig;
    ctx.frame = 9.0;
    const Evaluated e = evaluate(doc, ctx);
    render::FrameInputs in = render::frameInputs(e, 20.0);
    in.camera.nearPlane = 0.5;
    in.camera.farPlane = 3.0;
    in.deformation = rig->deformationAt(9.0, e.sceneState.model);
    ASSERT_FALSE(in.deformation.empty());
    render::RenderSettings s;
    s.samples = 1;
    s.outline = false;
    s.lookup = render::HighlightLookup::Direct;
    s.highlightSubMeshes = rig->hair();
    constexpr int W = 160, H = 120;
    render::OffscreenTarget target(W, H);
    for (const render::DebugView view : {render::DebugView::TrueNormals, render::DebugView::Final}) {
        s.view = view;
        render::Renderer gpu;
        gpu.setMesh(c->mesh, &c->skin);
        gpu.render(in, s, target.target());
        const render::Rgba8Image a = target.read();
        render::Renderer cpu;
        cpu.setMesh(deformMesh(c->mesh, c->skin, in.deformation));
        render::FrameInputs rigid = in;
        rigid.deformation = {};
        cpu.render(rigid, s, target.target());
        const render::Rgba8Image b = target.read();
        int covered = 0, differ = 0, maxDiff = 0;
        for (std::size_t i = 0; i < a.rgba.size(); i += 4) {
            int d = 0;
            for (std::size_t ch = 0; ch < 3; ++ch) d = std::max(d, std::abs(int(a.rgba[i + ch]) - int(b.rgba[i + ch])));
            if (a.rgba[i] != 51 || a.rgba[i + 1] != 52) ++covered;   // not the background
            if (d > 2) ++differ;
            maxDiff = std::max(maxDiff, d);
        }
        EXPECT_GT(covered, W * H / 10) << "the character fills part of the frame";
        // Pixels on silhouettes may flip between the two (float rounding of the same triangles).
        EXPECT_LE(differ, W * H / 200) << render::debugViewName(view) << ": max difference " << maxDiff;
    }
}

// The head turns from frame 1 to 12; a spot that follows neither view nor light stays put
// in the head frame; one that follows the view (alpha = beta = 1) turns the other way in
// the head frame as the head turns under the still camera: the ring rides the head.
TEST(RenderCharacter, TheHighlightRidesTheTurningHead) {
    const test::TestCharacterOptions opt;
    for (const double alpha : {0.0, 1.0}) {
        const KitShot k = kitShot(alpha == 0.0 ? "render_character_ride0" : "render_character_ride1", alpha);
        const std::string common = " " + k.preset.string() + " --head Head --size 192x144 --fov 12 --samples 1 --lookup direct "
                                   "--frames 1,6,12 -q --no-outline";
        const auto h = runGlint("render" + common + " --view highlight --out " + (k.dir / "h.####.png").string());
        ASSERT_EQ(h.code, 0) << h.output;
        const auto n = runGlint("render" + common + " --view pseudonormals --out " + (k.dir / "n.####.png").string());
        ASSERT_EQ(n.code, 0) << n.output;
        std::vector<test::HighlightDirection> m;
        for (const int f : {1, 6, 12}) {
            m.push_back(test::highlightDirection(test::frameFile(k.dir, "h", f), test::frameFile(k.dir, "n", f)));
            ASSERT_GT(m.back().pixels, 20) << "frame " << f;
        }
        for (std::size_t i = 0; i < m.size(); ++i) {
            const int f = i == 0 ? 1 : i == 1 ? 6 : 12;
            const double yaw = test::testHeadYawDegrees(opt, (f - 1) / 24.0);
            const double want = m[0].azimuth - alpha * yaw;   // the eye's azimuth in the head frame turns by -yaw
            EXPECT_NEAR(m[i].azimuth, want, 3.0) << "alpha " << alpha << ", frame " << f << " (head yaw " << yaw << ")";
            EXPECT_NEAR(m[i].elevation, m[0].elevation, 3.0) << "alpha " << alpha << ", frame " << f;
        }
        EXPECT_NEAR(m[0].azimuth, 0.0, 3.0) << "the spot is at the front of the head";
    }
}

// --view highlight: the hair's highlight alone, the other sub-meshes black (they still hide
// what is behind them); the final view: every sub-mesh in its material's colour, the body's
// texture where it has one.
TEST(RenderCharacter, HighlightOnTheHairOnlyAndMaterialColours) {
    test::TestCharacterOptions o;
    o.texture = true;
    const KitShot k = kitShot("render_character_parts", 1.0, R"({"head": "Head"})", o);
    writeHalvesTexture(k.dir / "body.png");
    const std::string common = " " + k.preset.string() + " --size 96x128 --samples 1 --lookup direct --frame 1 -q --camera 0,-0.35,2.4 --fov 24";
    const auto h = runGlint("render" + common + " --view highlight --out " + (k.dir / "h.png").string());
    ASSERT_EQ(h.code, 0) << h.output;
    const auto f = runGlint("render" + common + " --out " + (k.dir / "f.png").string());
    ASSERT_EQ(f.code, 0) << f.output;
    const StoredImage hi = readStoredImage(k.dir / "h.png");
    const StoredImage fi = readStoredImage(k.dir / "f.png");
    // The body's middle (the lower part of the image): black in the highlight view.
    int bodyBlack = 0, bodyPixels = 0, red = 0, green = 0;
    for (int y = 100; y < 118; ++y)
        for (int x = 30; x < 66; ++x) {
            ++bodyPixels;
            if (hi.at(x, y, 0) == 0.0f && hi.at(x, y, 1) == 0.0f && hi.at(x, y, 2) == 0.0f) ++bodyBlack;
            if (fi.at(x, y, 0) > 2.0f * fi.at(x, y, 1) + 0.05f) ++red;
            if (fi.at(x, y, 1) > 2.0f * fi.at(x, y, 0) + 0.05f) ++green;
        }
    EXPECT_EQ(bodyBlack, bodyPixels) << "the body is black in --view highlight";
    EXPECT_GT(red, bodyPixels / 4) << "the texture's red half";
    EXPECT_GT(green, bodyPixels / 4) << "the texture's green half";
    // The background is not black (so black above is the body's), and the highlight is on.
    EXPECT_GT(hi.at(1, 1, 0), 0.1f);
    int bright = 0;
    for (int y = 0; y < hi.height; ++y)
        for (int x = 0; x < hi.width; ++x) bright += hi.at(x, y, 0) > 0.5f ? 1 : 0;
    EXPECT_GT(bright, 5);
    // The hair's material colour (brownish, r > b) under the final view, above the face.
    double r = 0, b = 0;
    for (int x = 40; x < 56; ++x) {
        r += double(fi.at(x, 56, 0));
        b += double(fi.at(x, 56, 2));
    }
    EXPECT_GT(r, 1.3 * b) << "the hair is drawn in HairMat's colour";
}

// A base colour texture stored in the GLB (an image in a bufferView, as Blender and VRoid
// export them): its bytes come through the character's loading (Assimp's process, the
// message), are checked and decoded from memory and drawn on the body as a file texture is.
// Damaged ones are named by the file and the image's JSON path: refused at load when the
// checks see it (the body keeps its material colour), or when decoding fails, in the
// renderer's warning; glint render still draws the frame.
TEST(RenderCharacter, EmbeddedTexturesAreDrawnAndDamagedOnesNamed) {
    const fs::path dir = test::scratchDir("render_character_embedded");
    writeHalvesTexture(dir / "body.png");
    const std::string png = test::readFileBytes(dir / "body.png");
    const auto shot = [&](const std::string& name, const std::string& bytes) {
        test::TestCharacterOptions o;
        o.embeddedTexture = bytes;
        return kitShot("render_character_embedded_" + name, 1.0, R"({"head": "Head"})", o);
    };
    // Pixels of the body's middle that are red and green in a final render.
    const auto render = [&](const KitShot& k, std::string& output) {
        const auto f = runGlint("render " + k.preset.string() + " --size 96x128 --samples 1 --lookup direct --frame 1 -q " +
                                "--camera 0,-0.35,2.4 --fov 24 --out " + (k.dir / "f.png").string());
        EXPECT_EQ(f.code, 0) << f.output;
        output = f.output;
        const StoredImage fi = readStoredImage(k.dir / "f.png");
        std::pair<int, int> rg{0, 0};
        for (int y = 100; y < 118; ++y)
            for (int x = 30; x < 66; ++x) {
                if (fi.at(x, y, 0) > 2.0f * fi.at(x, y, 1) + 0.05f) ++rg.first;
                if (fi.at(x, y, 1) > 2.0f * fi.at(x, y, 0) + 0.05f) ++rg.second;
            }
        return rg;
    };
    constexpr int kBodyPixels = 18 * 36;

    const KitShot good = shot("good", png);
    {
        const Character c = loadCharacter(good.glb);
        ASSERT_EQ(c.mesh.images.size(), 1u);
        EXPECT_EQ(c.mesh.images[0].where, "images[0].bufferView");
        EXPECT_EQ(c.mesh.images[0].file, good.glb.string());
        EXPECT_EQ(*c.mesh.images[0].bytes, png);
        const SubMesh& body = c.mesh.subMeshes[*findSubMesh(c.mesh, "Body")];
        EXPECT_EQ(body.baseColorImage, std::optional<std::size_t>(0));
        EXPECT_TRUE(body.baseColorTexture.empty());
        EXPECT_TRUE(c.mesh.warnings.empty()) << c.mesh.warnings.front();
    }
    std::string output;
    const auto [red, green] = render(good, output);
    EXPECT_GT(red, kBodyPixels / 4) << "the embedded texture's red half";
    EXPECT_GT(green, kBodyPixels / 4) << "the embedded texture's green half";
    EXPECT_EQ(output.find("warning"), std::string::npos) << output;

    // Damaged pixel data behind a good header: the decoder refuses it; the frame is drawn
    // without it, and the warning names the file and the image.
    std::string damaged = png;
    const std::size_t idat = damaged.find("IDAT");
    ASSERT_NE(idat, std::string::npos);
    for (std::size_t k = idat + 6; k < idat + 14 && k < damaged.size(); ++k) damaged[k] = static_cast<char>(damaged[k] ^ 0x5A);
    const KitShot bad = shot("damaged", damaged);
    const auto [badRed, badGreen] = render(bad, output);
    EXPECT_EQ(badRed + badGreen, 0) << "the body in its material's colour";
    EXPECT_NE(output.find("glint: warning: " + bad.glb.string() +
                          ": sub-mesh 'Body': base colour texture images[0].bufferView of kit.glb not loaded: cannot read image: "),
              std::string::npos)
        << output;

    // Refused at load, before any decoder sees them: a chunk announcing more bytes than the
    // image holds, and bytes that are no image Glint reads.
    std::string longChunk = png;
    const std::size_t ihdr = longChunk.find("IHDR");
    ASSERT_NE(ihdr, std::string::npos);
    longChunk[ihdr - 4] = '\x7f';
    const KitShot refusedChunk = shot("chunk", longChunk);
    const Character c1 = loadCharacter(refusedChunk.glb);
    ASSERT_EQ(c1.mesh.warnings.size(), 1u);
    EXPECT_NE(c1.mesh.warnings[0].find("sub-mesh 'Body': base colour texture images[0].bufferView of kit.glb: the PNG chunk 'IHDR' at byte 8 announces"),
              std::string::npos)
        << c1.mesh.warnings[0];
    EXPECT_FALSE(c1.mesh.subMeshes[*findSubMesh(c1.mesh, "Body")].baseColorImage.has_value());
    test::TestCharacterOptions gif;
    gif.embeddedTexture = std::string("GIF89a\x10\x00\x10\x00", 10);
    gif.embeddedMime = "image/gif";
    const Character c2 = loadCharacter(test::writeTestCharacter(dir, "gif", gif));
    ASSERT_EQ(c2.mesh.warnings.size(), 1u);
    EXPECT_NE(c2.mesh.warnings[0].find("images[0].bufferView of gif.glb: not a PNG, JPEG, TIFF, OpenEXR, BMP, HDR or TGA image"),
              std::string::npos)
        << c2.mesh.warnings[0];
}

// One file as --mesh and --scene: the camera, its lens and the light come from it; chunks of
// the sequence are the same bytes as the whole; the automatic choices are printed.
TEST(RenderCharacter, OneFileForCharacterAndShotChunksEqualTheWhole) {
    const fs::path dir = test::scratchDir("render_character_chunks");
    const fs::path glb = test::writeTestCharacter(dir, "kit");
    test::writeVrmCopy(glb, dir / "kit.vrm", 1);
    test::writeFileBytes(dir / "kit.json", test::testCharacterPreset("kit.vrm", 1.0));
    const std::string base = "render " + (dir / "kit.json").string() + " --scene " + (dir / "kit.vrm").string() +
                             " --size 80x60 --samples 1 --cube-size 64 --out ";
    const auto whole = runGlint(base + (dir / "whole" / "k.####.png").string() + " --frames 1-4");
    ASSERT_EQ(whole.code, 0) << whole.output;
    EXPECT_NE(whole.output.find("head: 'Head', the VRM 1.0 humanoid's head bone"), std::string::npos) << whole.output;
    EXPECT_NE(whole.output.find("hair: 'Hair'"), std::string::npos) << whole.output;
    ASSERT_EQ(runGlint(base + (dir / "chunks" / "k.####.png").string() + " --frames 1-2 -q").code, 0);
    ASSERT_EQ(runGlint(base + (dir / "chunks" / "k.####.png").string() + " --frames 3-4 -q").code, 0);
    for (int f = 1; f <= 4; ++f)
        EXPECT_EQ(test::readFileBytes(test::frameFile(dir / "whole", "k", f)), test::readFileBytes(test::frameFile(dir / "chunks", "k", f)))
            << "frame " << f;
    // The lens is the file's camera's (yfov 0.5 rad): the same picture as --fov 28.6479.
    const double fov = 0.5 * 180.0 / kPiD;
    char fovArg[64];
    std::snprintf(fovArg, sizeof fovArg, " --fov %.10f", fov);
    ASSERT_EQ(runGlint(base + (dir / "fov" / "k.####.png").string() + " --frames 2 -q" + fovArg).code, 0);
    const StoredImage a = readStoredImage(test::frameFile(dir / "whole", "k", 2));
    const StoredImage b = readStoredImage(test::frameFile(dir / "fov", "k", 2));
    ASSERT_EQ(a.width, b.width);
    int differ = 0;
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x)
            if (std::abs(a.at(x, y, 0) - b.at(x, y, 0)) > 2.5f / 255.0f) ++differ;
    EXPECT_LE(differ, 8) << "the file's lens (the clip planes differ: the file's znear/zfar against fitted ones)";
    // Without --size the picture has the camera's aspect ratio (4:3).
    const auto sized = runGlint("render " + (dir / "kit.json").string() + " --scene " + (dir / "kit.vrm").string() +
                                " --samples 1 --cube-size 32 --frame 1 -q --out " + (dir / "sized.png").string());
    ASSERT_EQ(sized.code, 0) << sized.output;
    const StoredImage s = readStoredImage(dir / "sized.png");
    EXPECT_EQ(s.width, 960);
    EXPECT_EQ(s.height, 720);
}

TEST(RenderCharacter, BadCharacterOptionsExitWith2AndWriteNothing) {
    const KitShot k = kitShot("render_character_bad", 1.0);
    const std::string base = "render " + k.preset.string() + " --size 32x24 --out " + (k.dir / "out" / "x.png").string();
    const auto head = runGlint(base + " --head Heda");
    EXPECT_EQ(head.code, 2) << head.output;
    EXPECT_NE(head.output.find("--head: no joint named 'Heda' in kit.glb; its joints are 'Hips', 'Spine'"), std::string::npos)
        << head.output;
    const auto hair = runGlint(base + " --hair 'Fur*'");
    EXPECT_EQ(hair.code, 2) << hair.output;
    EXPECT_NE(hair.output.find("its sub-meshes are 'Body' (material 'Cloth'), 'Face' (material 'Skin')"), std::string::npos)
        << hair.output;
    const auto front = runGlint(base + " --head Head --front sideways");
    EXPECT_EQ(front.code, 2) << front.output;
    const auto both = runGlint(base + " --head Head --scene " + k.glb.string() + " --scene-node Neck");
    EXPECT_EQ(both.code, 2) << both.output;
    EXPECT_FALSE(fs::exists(k.dir / "out" / "x.png"));
}
