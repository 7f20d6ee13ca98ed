// glint export --target three in the real client (docs/engines/three.md). Label engines.
//
// three.js 0.170.0 (tests/engines/web, npm ci) in headless Chromium, WebGL2 through ANGLE
// on Mesa's llvmpipe (--use-angle=gl-egl; the rasterizer glint render's EGL context gets
// here): tests/engines/three/run_page.py serves the scratch folder on localhost, opens
// tests/engines/three/shots.html once per check, and writes each frame the page rendered
// (canvas.toDataURL) as a PNG. The page renders with the package's own module
// (glint_highlight.js: loadGlintPackage, applyGlintShot, updateGlintMaterial) on the hair
// loaded by three.js's OBJLoader. Its output is sRGB-encoded in the shader
// (linearToOutputTexel, three.js's default output colour space) and compared with Glint's
// 8-bit sRGB PNGs as they are stored.
#include <cmath>
#include <cstdint>
#include <cctype>
#include <cstring>
#include <set>
#include <sstream>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "engine_matrix.hpp"
#include "engine_test_support.hpp"
#include <nlohmann/json.hpp>
#include "glint/math/cube.hpp"

namespace glint {
namespace {

using namespace engines_test;

const fs::path kHarness = fs::path(GLINT_ENGINE_SOURCE_DIR) / "three";
const fs::path kThree = fs::path(GLINT_ENGINE_SOURCE_DIR) / "web" / "node_modules" / "three";

// The package at the export's default mask height (256); the references sample masks of
// that height (glint render --cube-size 128: its masks are 2 x the cube size).
const std::string kMaskSize;

void requireClients() {
    requireTool("chromium");
    requireTool("python3");
    ASSERT_TRUE(fs::exists(kThree / "build" / "three.module.js"))
        << kThree << ": three.js is not installed: run scripts/setup-deps.sh (npm ci in tests/engines/web)";
}

// One Chromium run of shots.html over `root` (served at /). Pictures: out/three.NNNN.png.
// angle: ANGLE's backend, gl-egl (Mesa's llvmpipe through EGL, as glint render draws) or
// swiftshader (SwiftShader's Vulkan).
// importMap: a JSON import map for the page (the npm-installed packages), or empty.
bool renderInThree(const fs::path& root, const std::string& query, const fs::path& out,
                   const std::string& angle = "gl-egl", const fs::path& importMap = {}) {
    fs::remove_all(out);
    fs::create_directories(out);
    const fs::path log = out / "run_page.log";
    const std::string extra = importMap.empty() ? "" : " --budget-ms 600000 --importmap '" + importMap.string() + "'";
    const int rc = run("python3 '" + (kHarness / "run_page.py").string() + "' --root '" + root.string() + "' --three '" +
                           kThree.string() + "' --out '" + out.string() + "' --angle " + angle + extra + " --query '" + query + "'",
                       log);
    const std::string text = readText(log);
    std::printf("%s", text.c_str());
    EXPECT_EQ(rc, 0) << "the three.js page failed (" << query << "):\n" << text << "\nsee " << (out / "dom.html") << " and "
                     << (out / "chromium.log");
    // Chromium falls back to another GL when the one asked for does not start: say so.
    const std::string renderer = readText(out / "renderer.txt");
    const bool rightGl = angle == "gl-egl" ? renderer.find("llvmpipe") != std::string::npos
                                           : renderer.find("SwiftShader") != std::string::npos;
    EXPECT_TRUE(rightGl) << "asked for ANGLE " << angle << ", the page got '" << renderer
                         << "' (gl-egl needs Mesa's EGL with llvmpipe, as glint render does)";
    return rc == 0 && rightGl;
}

fs::path threeShot(const fs::path& out, int frame) {
    char name[32];
    std::snprintf(name, sizeof name, "three.%04d.png", frame);
    return out / name;
}

// The check for a client picture against Glint's: Comparison::passes() (IoU >= 0.95,
// centroid within 1% of the width, interior colour within 2/255). Measured on Mesa's
// llvmpipe (ANGLE gl-egl, as glint render draws): direct IoU 0.990-0.998, interior max
// 1/255; shade IoU 1.0000, max 1/255; baked max 1-2/255. Before glint render computed v
// with atan2 (llvmpipe's asin is ~4e-4 rad off) and sampled masks of the package's height,
// the same shots measured max 2-9/255. On SwiftShader (ANGLE's default software GL) the
// direct shots gave max 3-7/255, the baked ones up to 10/255. A wrong mapping (du's sign
// flipped) gives IoU 0.00-0.61.
bool threePasses(const Comparison& c) { return c.passes(); }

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
    const std::string from = "real du = (w.x * ve.x + w.y * li.x)", to = "real du = -(w.x * ve.x + w.y * li.x)";
    ASSERT_NE(text.find(from), std::string::npos) << js << " has no du line";
    // Every stage's copy of the lookup (the vertex stage's and the fragment's).
    for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
        text.replace(at, from.size(), to);
    writeText(js, text);
}

// The six shots with GlintHighlightMaterial (highlight term alone) against glint render
// --lookup direct: all pass. The side shot (camera on +X) and the behind shot (the ring
// across the u seam) pass only if three.js's frame is Glint's model-local frame (+Y up,
// +Z front, right-handed). The same with the whole shot moved in the world. Then the same
// package with du's sign flipped must fail one.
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
    EXPECT_NE(js.find("#define GLINT_MASK_TEXEL(layer, col, r) texelFetch(glintMasks"), std::string::npos);
    EXPECT_NE(js.find("RULE_FN vec3 inverseOp("), std::string::npos) << "the rule is pasted in";

    const std::string query = "pkg=/package/&obj=/hair_sample.obj&view=highlight&w=160&h=120";
    ASSERT_TRUE(renderInThree(dir, query, dir / "three"));
    const int passing = compareShots("three direct", dir / "three", [&](int f) { return glintShot(dir, f); }, threePasses);
    EXPECT_EQ(passing, kShotFrames);

    std::vector<fs::path> top, bottom;
    for (int f = 1; f <= kShotFrames; ++f) top.push_back(glintShot(dir, f)), bottom.push_back(threeShot(dir / "three", f));
    writeSideBySide(dir / "three_vs_glint.png", top, bottom);

    // The same shots with the mesh, camera and light moved, turned (0.3, 1.2, -0.2 rad) and
    // scaled (1.5) together in the world: updateGlintMaterial takes camera and light into
    // the mesh's local frame (object.matrixWorld inverse), so the pictures stay Glint's.
    ASSERT_TRUE(renderInThree(dir, query + "&world=1", dir / "three_world"));
    EXPECT_EQ(compareShots("three direct, moved", dir / "three_world", [&](int f) { return glintShot(dir, f); }, threePasses),
              kShotFrames);

    // The wrong export: the checks see it.
    flipDuSign(package);
    if (HasFatalFailure()) return;
    ASSERT_TRUE(renderInThree(dir, query, dir / "three_flipped"));
    const int flippedPassing =
        compareShots("three du flipped", dir / "three_flipped", [&](int f) { return glintShot(dir, f); }, threePasses);
    EXPECT_LT(flippedPassing, kShotFrames) << "a package with du's sign flipped passed every shot";
}

// The default material (toon diffuse + highlight, glintShade) against glint render --view
// final --lookup direct: the region is the whole hair here (its toon colour). Checked with
// threePasses: measured on llvmpipe max 2-4/255, mean <= 0.04/255, IoU 1.0000 (the toon's
// terminator is a step sharper than a pixel, softness 0.02: on SwiftShader a few pixels
// there differ by 50/255).
TEST(ThreeExport, DirectShadeRendersToonAndHighlight) {
    requireClients();
    if (HasFatalFailure()) return;
    const fs::path dir = scratch("three_shade");
    const fs::path preset = prepareShots(dir);
    const fs::path package = exportShots(preset, "three", dir, kMaskSize);
    ASSERT_EQ(renderShots(preset, dir, "final", "final", "direct", 128), 0) << readText(dir / "final.log");
    ASSERT_TRUE(renderInThree(dir, "pkg=/package/&obj=/hair_sample.obj&view=shade&w=160&h=120", dir / "three"));
    const int passing = compareShots("three shade", dir / "three", [&](int f) {
        char name[32];
        std::snprintf(name, sizeof name, "final.%04d.png", f);
        return dir / name;
    }, threePasses);
    EXPECT_EQ(passing, kShotFrames);
    std::vector<fs::path> top, bottom;
    for (int f = 1; f <= kShotFrames; ++f) {
        char name[32];
        std::snprintf(name, sizeof name, "final.%04d.png", f);
        top.push_back(dir / name), bottom.push_back(threeShot(dir / "three", f));
    }
    writeSideBySide(dir / "shade_vs_glint.png", top, bottom);
}

// ---- Baked mode -------------------------------------------------------------------

constexpr int kCubeSize = 256;

fs::path faceFile(const fs::path& dir, const std::string& pattern, int frame, CubeFace face) {
    char name[128];
    std::snprintf(name, sizeof name, pattern.c_str(), frame, std::string(faceToken(face)).c_str());
    return dir / name;
}

// Glint's cube of one frame (glint bake --layout faces, EXR: premultiplied linear), sampled
// as a GPU samples a cube map: bilinear on the face, texels beyond its edge taken from the
// neighbouring face (WebGL2's cube maps are seamless).
struct GlintCube {
    int size = 0;
    std::vector<StoredImage> faces;  // OpenGL order and orientation

    glm::dvec3 texel(CubeFace face, int column, int row) const {
        if (column < 0 || row < 0 || column >= size || row >= size) {
            const glm::dvec3 d = directionOf({face, (column + 0.5) / size, (row + 0.5) / size});
            const CubeTexel t = texelOf(d, size);
            face = t.face, column = t.column, row = t.row;
        }
        const StoredImage& im = faces[static_cast<std::size_t>(face)];
        return {im.at(column, row, 0), im.at(column, row, 1), im.at(column, row, 2)};
    }
    glm::dvec3 sample(const glm::dvec3& d) const {
        const FaceCoord fc = faceCoordOf(d);
        const double x = fc.s * size - 0.5, y = fc.t * size - 0.5;
        const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
        const double fx = x - x0, fy = y - y0;
        const glm::dvec3 a = glm::mix(texel(fc.face, x0, y0), texel(fc.face, x0 + 1, y0), fx);
        const glm::dvec3 b = glm::mix(texel(fc.face, x0, y0 + 1), texel(fc.face, x0 + 1, y0 + 1), fx);
        return glm::mix(a, b, fy);
    }
};

GlintCube readGlintCube(const fs::path& dir, int frame) {
    GlintCube c;
    for (const CubeFace f : kCubeFaces) c.faces.push_back(readStoredImage(faceFile(dir, "hair_%2$s.%1$04d.exr", frame, f)));
    c.size = c.faces.front().width;
    return c;
}

// The fixed background camera of the test: at the origin, looking along kLook, +Y up,
// vertical field of view kBackgroundFov, the shot's 160 x 120. Oblique, so that the view
// crosses the +X, +Y and +Z faces; the ring's teeth are where du puts them.
const glm::dvec3 kLook{1.0, 0.6, 0.4};
constexpr double kBackgroundFov = 40.0;

// What three.js's scene.background should show from that camera: Glint's cube looked up
// along each pixel's view ray (three.js's camera: looking down its -Z, rows from the top),
// sRGB-encoded 8-bit like the canvas.
void writeBackgroundReference(const GlintCube& cube, const fs::path& out) {
    const int w = kShotWidth, h = kShotHeight;
    const glm::dvec3 forward = glm::normalize(kLook);
    const glm::dvec3 right = glm::normalize(glm::cross(forward, glm::dvec3(0.0, 1.0, 0.0)));
    const glm::dvec3 up = glm::cross(right, forward);
    const double ty = std::tan(kBackgroundFov * 0.5 * 3.14159265358979323846 / 180.0), tx = ty * w / h;
    std::vector<std::uint8_t> px(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const double nx = 2.0 * (x + 0.5) / w - 1.0, ny = 1.0 - 2.0 * (y + 0.5) / h;
            const glm::dvec3 c = cube.sample(glm::normalize(forward + nx * tx * right + ny * ty * up));
            std::uint8_t* q = &px[(static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x)) * 4];
            for (int k = 0; k < 3; ++k)
                q[k] = static_cast<std::uint8_t>(std::lround(std::clamp(srgbEncode(c[k]), 0.0, 1.0) * 255.0));
            q[3] = 255;
        }
    writeDisplayImage(out, w, h, px.data());
}

// The package's faces put back into Glint's own orientation (+X in px, not mirrored): what
// an export that did not write them for three.js would hold.
void unmirrorFaces(const fs::path& package) {
    for (int f = 1; f <= kShotFrames; ++f) {
        std::vector<StoredImage> faces;
        for (const CubeFace face : kCubeFaces)
            faces.push_back(readStoredImage(faceFile(package, "cubes/frame_%04d_%s.exr", f, face)));
        for (const CubeFace face : kCubeFaces) {
            const CubeFace from = face == CubeFace::PX ? CubeFace::NX : face == CubeFace::NX ? CubeFace::PX : face;
            const StoredImage& im = faces[static_cast<std::size_t>(from)];
            std::vector<float> px(static_cast<std::size_t>(im.width) * static_cast<std::size_t>(im.height) * 4);
            for (int y = 0; y < im.height; ++y)
                for (int x = 0; x < im.width; ++x)
                    for (int c = 0; c < 4; ++c)
                        px[(static_cast<std::size_t>(y) * static_cast<std::size_t>(im.width) + static_cast<std::size_t>(x)) * 4 +
                           static_cast<std::size_t>(c)] = im.at(im.width - 1 - x, y, std::min(c, im.channels - 1));
            ImageWriteOptions exr;
            exr.format = ImageFormat::Exr;
            exr.depth = SampleDepth::Half;
            exr.encoding = ColorEncoding::Linear;
            writeImage(faceFile(package, "cubes/frame_%04d_%s.exr", f, face), im.width, im.height, px.data(), exr);
        }
    }
}

// (a) The baked faces in three.js's own scene.background, from a fixed camera, against
// Glint's cube map (glint bake --layout faces of the same frames) looked up along each
// pixel's view ray: all six frames pass, so three.js shows the faces unmirrored (its
// CubeTexture lookup negates x; the export writes them for that). The same faces in
// Glint's orientation (not mirrored) fail on the frames where du moves the ring off the
// front meridian (its shape is symmetric about u = 0.5, so frames 1 and 3 cannot tell).
// This check needs Mesa's llvmpipe (ANGLE gl-egl, the default): SwiftShader draws three.js's
// background box wrongly where a box face crosses the camera plane (the +Y face seen
// obliquely comes out a flat grey, 0.55; the same box with a plain ShaderMaterial too,
// while a finely tessellated sphere samples the same cube right), so its picture says
// nothing about the faces.
TEST(ThreeExport, BakedFacesShowUnmirroredAsSceneBackground) {
    requireClients();
    if (HasFatalFailure()) return;
    const fs::path dir = scratch("three_background");
    const fs::path preset = prepareShots(dir);
    const fs::path package = exportShots(preset, "three", dir, "--mode baked --cube-size " + std::to_string(kCubeSize));
    for (int f = 1; f <= kShotFrames; ++f)
        for (const CubeFace face : kCubeFaces) ASSERT_TRUE(fs::exists(faceFile(package, "cubes/frame_%04d_%s.exr", f, face)));
    const fs::path log = dir / "bake.log";
    ASSERT_EQ(run("'" + std::string(GLINT_CLI_PATH) + "' bake '" + preset.string() + "' --frames 1-6 --size " +
                      std::to_string(kCubeSize) + " --layout faces --format exr -q --out '" +
                      (dir / "bake" / "hair_{face}.####.exr").string() + "'",
                  log),
              0)
        << readText(log);
    for (int f = 1; f <= kShotFrames; ++f) {
        char name[32];
        std::snprintf(name, sizeof name, "background.%04d.png", f);
        writeBackgroundReference(readGlintCube(dir / "bake", f), dir / name);
    }
    const auto reference = [&](int f) {
        char name[32];
        std::snprintf(name, sizeof name, "background.%04d.png", f);
        return dir / name;
    };
    char look[96];
    std::snprintf(look, sizeof look, "look=%g,%g,%g&fov=%g", kLook.x, kLook.y, kLook.z, kBackgroundFov);
    const std::string query = "pkg=/package/&view=background&w=160&h=120&" + std::string(look);
    ASSERT_TRUE(renderInThree(dir, query, dir / "three"));
    EXPECT_EQ(compareShots("three background", dir / "three", reference, [](const Comparison& c) { return c.passes(); }), kShotFrames);

    std::vector<fs::path> top, bottom;
    for (int f = 1; f <= kShotFrames; ++f) top.push_back(reference(f)), bottom.push_back(threeShot(dir / "three", f));
    writeSideBySide(dir / "background_vs_glint.png", top, bottom);

    unmirrorFaces(package);
    ASSERT_TRUE(renderInThree(dir, query, dir / "three_unmirrored"));
    const int unmirrored = compareShots("three bg not mirrored", dir / "three_unmirrored", reference,
                                        [](const Comparison& c) { return c.passes(); });
    EXPECT_LT(unmirrored, kShotFrames) << "faces in Glint's orientation showed as they should in scene.background";
    std::vector<fs::path> wrong;
    for (int f = 1; f <= kShotFrames; ++f) wrong.push_back(threeShot(dir / "three_unmirrored", f));
    writeSideBySide(dir / "background_unmirrored_vs_glint.png", top, wrong);
}

// (b) GlintBakedMaterial on the hair (highlight term alone) against glint render --lookup
// cube of the same frames and cube size: the baked lookup, with its x flip, finds Glint's
// texels. Checked with threePasses (see there).
TEST(ThreeExport, BakedMaterialMatchesGlintCubeLookup) {
    requireClients();
    if (HasFatalFailure()) return;
    const fs::path dir = scratch("three_baked");
    const fs::path preset = prepareShots(dir);
    const fs::path package = exportShots(preset, "three", dir, "--mode baked --cube-size " + std::to_string(kCubeSize));
    ASSERT_EQ(renderShots(preset, dir, "cube", "highlight", "cube", kCubeSize), 0) << readText(dir / "cube.log");
    const auto reference = [&](int f) {
        char name[32];
        std::snprintf(name, sizeof name, "cube.%04d.png", f);
        return dir / name;
    };
    ASSERT_TRUE(renderInThree(dir, "pkg=/package/&obj=/hair_sample.obj&view=baked-highlight&w=160&h=120", dir / "three"));
    EXPECT_EQ(compareShots("three baked", dir / "three", reference, threePasses), kShotFrames);
    std::vector<fs::path> top, bottom;
    for (int f = 1; f <= kShotFrames; ++f) top.push_back(reference(f)), bottom.push_back(threeShot(dir / "three", f));
    writeSideBySide(dir / "baked_vs_glint.png", top, bottom);
}

// ---- The shot matrix (engine_matrix.hpp) ---------------------------------------------

// The npm names of the three.js packages of the matrix, from their package.json.
std::string npmName(const fs::path& package) {
    return nlohmann::json::parse(readText(package / "package.json"))["name"].get<std::string>();
}

// Every package of the matrix, installed into a fresh app with npm (three.js beside them,
// both from local folders: no network), imported by name through an import map built from
// each package.json's "exports" (as a bundler or an app's own map resolves them), in one
// Chromium page, every shot against glint render. And defect 1 of issue 27: a point-light
// shot given a DirectionalLight is refused by applyGlintShot with a message, and the old
// behaviour (a DirectionalLight standing at the point light's place) fails the shots.
TEST(ThreeMatrix, NpmInstalledPackagesMatchGlint) {
    requireClients();
    requireTool("npm");
    if (HasFatalFailure()) return;
    const fs::path app = scratch("three_matrix");
    fs::create_directories(app / "meshes");
    writeText(app / "package.json", "{\n  \"name\": \"glint-matrix-app\",\n  \"private\": true,\n  \"type\": \"module\"\n}\n");
    std::string install = "cd '" + app.string() + "' && npm install --offline --no-audit --no-fund --no-package-lock '" + kThree.string() + "'";
    std::vector<std::string> names, objs;
    for (const MatrixPackage& p : matrixPackages()) {
        install += " '" + p.package("three").string() + "'";
        names.push_back(npmName(p.package("three")));
        objs.push_back("/meshes/" + p.mesh + ".obj");
        fs::copy_file(p.meshFile(), app / "meshes" / (p.mesh + ".obj"), fs::copy_options::overwrite_existing);
    }
    ASSERT_EQ(run(install, app / "npm.log"), 0) << "npm install of the packages failed:\n" << readText(app / "npm.log");
    // The import map: "three" and "three/addons/" from three's package.json, each Glint
    // package's name to the file its "exports" name for ".".
    const nlohmann::json threeManifest = nlohmann::json::parse(readText(app / "node_modules" / "three" / "package.json"));
    std::string addons = threeManifest["exports"]["./addons/*"].get<std::string>();   // "./examples/jsm/*"
    addons = addons.substr(2, addons.size() - 3);
    nlohmann::json imports = {{"three", "/node_modules/three/" + threeManifest["exports"]["."]["import"].get<std::string>().substr(2)},
                              {"three/addons/", "/node_modules/three/" + addons}};
    for (const std::string& name : names) {
        const fs::path installed = app / "node_modules" / name;
        // index.d.ts declares what the module exports, and only that.
        const auto exported = [](const std::string& text, const std::string& prefix) {
            std::set<std::string> out;
            std::istringstream in(text);
            for (std::string line; std::getline(in, line);)
                for (const char* kind : {"function ", "class ", "const ", "async function "}) {
                    const std::string head = prefix + kind;
                    if (line.rfind(head, 0) != 0) continue;
                    const std::size_t a = head.size();
                    std::size_t b = a;
                    while (b < line.size() && (std::isalnum(static_cast<unsigned char>(line[b])) || line[b] == '_')) ++b;
                    out.insert(line.substr(a, b - a));
                }
            return out;
        };
        EXPECT_EQ(exported(readText(installed / "index.d.ts"), "export declare "), exported(readText(installed / "glint_highlight.js"), "export "))
            << name << ": index.d.ts and glint_highlight.js differ in what they export";
        const nlohmann::json m = nlohmann::json::parse(readText(installed / "package.json"));
        ASSERT_EQ(m["type"], "module");
        ASSERT_EQ(m["types"], "./index.d.ts");
        EXPECT_TRUE(fs::exists(app / "node_modules" / name / "index.d.ts"));
        EXPECT_TRUE(fs::exists(app / "node_modules" / name / "README.md"));
        imports[name] = "/node_modules/" + name + "/" + m["exports"]["."]["default"].get<std::string>().substr(2);
    }
    writeText(app / "importmap.json", nlohmann::json({{"imports", imports}}).dump(1));
    std::string pkgs, meshes;
    for (std::size_t i = 0; i < names.size(); ++i) pkgs += (i ? "," : "") + names[i], meshes += (i ? "," : "") + objs[i];
    const fs::path out = app / "out";
    ASSERT_TRUE(renderInThree(app, "pkgs=" + pkgs + "&objs=" + meshes + "&w=" + std::to_string(kMatrixWidth) + "&h=" +
                                       std::to_string(kMatrixHeight),
                              out, "gl-egl", app / "importmap.json"));
    const auto shot = [&](const MatrixPackage& p, int f, const std::string& suffix) {
        char name[128];
        std::snprintf(name, sizeof name, "three.%s%s.%04d.png", npmName(p.package("three")).c_str(), suffix.c_str(), f);
        return out / name;
    };
    expectMatrixMatches("three.js", [&](const MatrixPackage& p, int f) { return shot(p, f, ""); }, matrixPackages());

    for (const MatrixPackage& p : matrixPackages()) {
        if (p.kind != "point") continue;
        const std::string note = readText(out / ("note." + npmName(p.package("three")) + ".txt"));
        EXPECT_NE(note.find("is a point light: pass a THREE.PointLight"), std::string::npos) << p.name << ": " << note;
        int failed = 0;
        for (int f = 1; f <= kMatrixFrames; ++f) {
            const Comparison c = compareHighlightFiles(shot(p, f, "-old"), p.reference(f));
            printComparison("three.js, old DirectionalLight " + p.name + " " + std::to_string(f), c);
            failed += !matrixPasses(c);
        }
        EXPECT_GE(failed, 1) << p.name << ": a DirectionalLight at the point light's place passed every shot";
    }
}

}  // namespace
}  // namespace glint
