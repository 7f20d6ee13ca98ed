// glint export --target three in the real client (docs/engines/three.md). Label engines.
//
// three.js 0.170.0 (tests/engines/web, npm ci) in headless Chromium with SwiftShader's
// WebGL2: tests/engines/three/run_page.py serves the scratch folder on localhost, opens
// tests/engines/three/shots.html once per check, and writes each frame the page rendered
// (canvas.toDataURL) as a PNG. The page renders with the package's own module
// (glint_highlight.js: loadGlintPackage, applyGlintShot, updateGlintMaterial) on the hair
// loaded by three.js's OBJLoader. Its output is sRGB-encoded in the shader
// (linearToOutputTexel, three.js's default output colour space) and compared with Glint's
// 8-bit sRGB PNGs as they are stored.
#include <cstring>

#include "engine_test_support.hpp"

namespace glint {
namespace {

using namespace engines_test;

const fs::path kHarness = fs::path(GLINT_ENGINE_SOURCE_DIR) / "three";
const fs::path kThree = fs::path(GLINT_ENGINE_SOURCE_DIR) / "web" / "node_modules" / "three";

// glint render samples masks of height 2 x its cube size (512 by default): 1024. The
// package is exported at that resolution so that both sample the same mask (at the
// export's default 256 the bilinear edge of a 4x coarser mask spreads the highlight by
// about a pixel: IoU 0.935-0.948, interior max 11-20/255 measured).
const std::string kMaskSize = "--mask-size 1024";

void requireClients() {
    requireTool("chromium");
    requireTool("python3");
    ASSERT_TRUE(fs::exists(kThree / "build" / "three.module.js"))
        << kThree << ": three.js is not installed: run scripts/setup-deps.sh (npm ci in tests/engines/web)";
}

// One Chromium run of shots.html over `root` (served at /). Pictures: out/three.NNNN.png.
bool renderInThree(const fs::path& root, const std::string& query, const fs::path& out) {
    fs::remove_all(out);
    fs::create_directories(out);
    const fs::path log = out / "run_page.log";
    const int rc = run("python3 '" + (kHarness / "run_page.py").string() + "' --root '" + root.string() + "' --three '" +
                           kThree.string() + "' --out '" + out.string() + "' --query '" + query + "'",
                       log);
    const std::string text = readText(log);
    std::printf("%s", text.c_str());
    EXPECT_EQ(rc, 0) << "the three.js page failed (" << query << "):\n" << text << "\nsee " << (out / "dom.html") << " and "
                     << (out / "chromium.log");
    return rc == 0;
}

fs::path threeShot(const fs::path& out, int frame) {
    char name[32];
    std::snprintf(name, sizeof name, "three.%04d.png", frame);
    return out / name;
}

// The check for a client picture against Glint's: Comparison::passes() except the
// interior colour's max, which is 8/255 here (2/255 in passes()), with the mean held at
// 0.25/255. Why: the highlight's zig-zag edges are sharper than a pixel at 160x120, so a
// pixel's value there depends on where exactly its centre lands. Measured: Glint against
// itself with the camera 0.5 mm further away (4.6005 instead of 4.6, 1e-4 relative) gives
// max 4-9/255 on frames 1, 3, 4, 5; three.js (SwiftShader's WebGL2) against Glint (Mesa)
// gives max 3-7/255, mean 0.03-0.10/255, IoU 0.986-0.998, centroid <= 0.0007 W on the six
// shots. A wrong mapping (du's sign flipped) gives IoU 0.00-0.59.
bool threePasses(const Comparison& c) {
    return c.iou >= 0.95 && c.centroidError <= 0.01 && c.interiorError <= 8.0 && c.interiorMean <= 0.25;
}

// Each frame of `out` against `reference(frame)`; the number of frames that pass `check`.
template <class Ref, class Check>
int compareShots(const std::string& what, const fs::path& out, Ref reference, Check check) {
    int passing = 0;
    for (int f = 1; f <= kShotFrames; ++f) {
        const fs::path got = threeShot(out, f);
        if (!fs::exists(got)) {
            ADD_FAILURE() << got << " was not written";
            continue;
        }
        const Comparison c = compareHighlightFiles(got, reference(f));
        printComparison(what + " " + std::to_string(f) + " " + kShotNames[f - 1], c);
        passing += check(c);
    }
    return passing;
}

// Top row the references, bottom row three.js: a picture for docs/engines/three.md.
void writeSideBySide(const fs::path& out, const std::vector<fs::path>& top, const std::vector<fs::path>& bottom) {
    const int n = static_cast<int>(top.size()), w = kShotWidth, h = kShotHeight, gap = 2;
    const int W = n * w + (n - 1) * gap, H = 2 * h + gap;
    std::vector<float> rgba(static_cast<std::size_t>(W) * static_cast<std::size_t>(H) * 4, 0.25f);
    for (int row = 0; row < 2; ++row)
        for (int i = 0; i < n; ++i) {
            const StoredImage im = readStoredImage(row == 0 ? top[static_cast<std::size_t>(i)] : bottom[static_cast<std::size_t>(i)]);
            for (int y = 0; y < h && y < im.height; ++y)
                for (int x = 0; x < w && x < im.width; ++x) {
                    float* p = &rgba[(static_cast<std::size_t>(row * (h + gap) + y) * static_cast<std::size_t>(W) +
                                      static_cast<std::size_t>(i * (w + gap) + x)) * 4];
                    for (int c = 0; c < 3; ++c) p[c] = im.at(x, y, std::min(c, im.channels - 1));
                    p[3] = 1.0f;
                }
        }
    ImageWriteOptions png;
    png.format = ImageFormat::Png;
    png.depth = SampleDepth::U8;
    png.encoding = ColorEncoding::Linear;   // the values are sRGB-encoded already: stored as they are
    writeImage(out, W, H, rgba.data(), png);
}

// The package's glint_highlight.js with du's sign flipped in the generated shader.
void flipDuSign(const fs::path& package) {
    const fs::path js = package / "glint_highlight.js";
    std::string text = readText(js);
    const std::string from = "float du = (w.x * ve.x + w.y * li.x)";
    const std::size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << js << " has no du line";
    text.replace(at, from.size(), "float du = -(w.x * ve.x + w.y * li.x)");
    writeText(js, text);
}

// The six shots with GlintHighlightMaterial (highlight term alone) against glint render
// --lookup direct: all pass. The side shot (camera on +X) and the behind shot (the ring
// across the u seam) pass only if three.js's frame is Glint's model-local frame (+Y up,
// +Z front, right-handed). Then the same package with du's sign flipped must fail one.
TEST(ThreeExport, DirectShotsMatchGlintInChromium) {
    requireClients();
    if (HasFatalFailure()) return;
    const fs::path dir = scratch("three_direct");
    const fs::path preset = prepareShots(dir);
    renderGlintShots(preset, dir);
    const fs::path package = exportShots(preset, "three", dir, kMaskSize);
    ASSERT_TRUE(fs::exists(package / "glint_highlight.js"));
    const std::string js = readText(package / "glint_highlight.js");
    EXPECT_NE(js.find("glslVersion: THREE.GLSL3"), std::string::npos);
    EXPECT_NE(js.find("texelFetch(glintMasks, ivec2(col, row), 0).r"), std::string::npos);
    EXPECT_NE(js.find("RULE_FN vec3 inverseOp("), std::string::npos) << "the rule is pasted in";

    const std::string query = "pkg=/package/&obj=/hair_sample.obj&view=highlight&w=160&h=120";
    ASSERT_TRUE(renderInThree(dir, query, dir / "three"));
    const int passing = compareShots("three direct", dir / "three", [&](int f) { return glintShot(dir, f); }, threePasses);
    EXPECT_EQ(passing, kShotFrames);

    std::vector<fs::path> top, bottom;
    for (int f = 1; f <= kShotFrames; ++f) top.push_back(glintShot(dir, f)), bottom.push_back(threeShot(dir / "three", f));
    writeSideBySide(dir / "three_vs_glint.png", top, bottom);

    // The wrong export: the checks see it.
    flipDuSign(package);
    if (HasFatalFailure()) return;
    ASSERT_TRUE(renderInThree(dir, query, dir / "three_flipped"));
    const int flippedPassing =
        compareShots("three du flipped", dir / "three_flipped", [&](int f) { return glintShot(dir, f); }, threePasses);
    EXPECT_LT(flippedPassing, kShotFrames) << "a package with du's sign flipped passed every shot";
}

// The default material (toon diffuse + highlight, glintShade) against glint render --view
// final --lookup direct. The region is the whole hair here; the toon's terminator is a
// step sharper than a pixel (softness 0.02), so its max is not checked (measured 50-53/255
// at a few terminator pixels), the mean is: measured 0.09-0.18/255, IoU >= 0.998.
bool shadeMatches(const Comparison& c) { return c.iou >= 0.99 && c.centroidError <= 0.01 && c.interiorMean <= 0.5; }
TEST(ThreeExport, DirectShadeRendersToonAndHighlight) {
    requireClients();
    if (HasFatalFailure()) return;
    const fs::path dir = scratch("three_shade");
    const fs::path preset = prepareShots(dir);
    const fs::path package = exportShots(preset, "three", dir, kMaskSize);
    const fs::path log = dir / "render_final.log";
    char size[32];
    std::snprintf(size, sizeof size, "%dx%d", kShotWidth, kShotHeight);
    ASSERT_EQ(run("'" + std::string(GLINT_CLI_PATH) + "' render '" + preset.string() + "' --frames 1-6 --size " + size +
                      " --view final --lookup direct --samples 1 --no-outline --background 0,0,0 -q --out '" +
                      (dir / "final.####.png").string() + "'",
                  log),
              0)
        << readText(log);
    ASSERT_TRUE(renderInThree(dir, "pkg=/package/&obj=/hair_sample.obj&view=shade&w=160&h=120", dir / "three"));
    const int passing = compareShots("three shade", dir / "three", [&](int f) {
        char name[32];
        std::snprintf(name, sizeof name, "final.%04d.png", f);
        return dir / name;
    }, shadeMatches);
    EXPECT_EQ(passing, kShotFrames);
}

}  // namespace
}  // namespace glint
