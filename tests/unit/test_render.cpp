// The GPU renderer against the CPU reference: the cube map of step II against the bake,
// and rendered frames at chosen pixels against the shading functions of step III, on
// the bundled sample and on real meshes from Debian's assimp-testmodels and
// libcgal-demo. Runs on a headless EGL context (Mesa's llvmpipe without a GPU).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "glint/bake/baker.hpp"
#include "glint/bake/layer_masks.hpp"
#include "glint/io/image.hpp"
#include "glint/math/texture_space.hpp"
#include "frame_reference.hpp"
#include "layer_op_builders.hpp"
#include "render_test_support.hpp"
#include "test_support.hpp"

namespace glint {
namespace {

using test::glContext;
using test::compareCubes;
using test::CubeDiff;
using test::differing;

// [SECTION] cube map parity


struct CubeCase {
    const char* name;
    std::filesystem::path preset;
    std::optional<double> frame;
    std::optional<glm::dvec3> eye;
    std::optional<Light> light;
    int size;
};

TEST(GpuCube, MatchesCpuBakeForPresetsCamerasAndLights) {
    glContext();
    render::Renderer renderer;
    Baker baker({.threads = 2, .maskHeight = 0});
    const std::filesystem::path ring = test::resourceDir() / "angel_ring.json";
    const std::filesystem::path animated = test::resourceDir() / "angel_ring_animated.json";
    const std::filesystem::path two = test::dataDir() / "presets" / "two_layers.json";
    const std::filesystem::path minimal = test::dataDir() / "presets" / "minimal.json";
    const std::vector<CubeCase> cases{
        {"ring, front", ring, std::nullopt, std::nullopt, std::nullopt, 64},
        {"ring, from the left and above", ring, std::nullopt, glm::dvec3(-3, 2.5, 1), Light::point({1, 3, 2}), 96},
        {"ring, from behind", ring, std::nullopt, glm::dvec3(0.5, 1.0, -4), std::nullopt, 64},
        {"animated, frame 1", animated, 1.0, std::nullopt, std::nullopt, 64},
        {"animated, frame 17.5", animated, 17.5, std::nullopt, std::nullopt, 64},
        {"animated, frame 40", animated, 40.0, std::nullopt, std::nullopt, 80},
        {"two layers (screen over, weights)", two, std::nullopt, std::nullopt, std::nullopt, 64},
        {"two layers, light below", two, std::nullopt, glm::dvec3(2, -1, 3), Light::directional({0.2, 1, -0.3}), 64},
        {"minimal", minimal, std::nullopt, glm::dvec3(1, 0.2, 4), std::nullopt, 48},
    };
    for (const CubeCase& c : cases) {
        SCOPED_TRACE(c.name);
        const Document doc = loadPreset(c.preset);
        EvalContext ctx;
        ctx.defaultOrigin = glm::dvec3(0.0, 1.5, 0.0);
        ctx.frame = c.frame;
        Evaluated ev = evaluate(doc, ctx);
        if (c.eye) ev.scene.eye = *c.eye;
        if (c.light) ev.scene.light = *c.light;
        const CubeMapImage cpu = baker.bakeCube(ev.sphere, ev.scene, c.size);
        const CubeMapImage gpu = renderer.bakeCubeOnGpu(ev.sphere, ev.scene, c.size);
        ASSERT_EQ(gpu.rgba.size(), cpu.rgba.size());
        const CubeDiff d = compareCubes(cpu, gpu);
        EXPECT_GT(d.covered, 0u) << "the case shows no highlight at all";
        EXPECT_LE(d.maxAwayFromEdges, 1.0 / 255.0);
        EXPECT_EQ(d.overTolerance, 0u);
        // On edges the two differ only by float vs double sampling positions.
        EXPECT_LE(d.maxAll, 0.1);
    }
}

// Shapes that stress the tile culling of the GPU rebuild: a cap over the top pole, a
// full band around u, a dot a few texels wide, a shape across the u seam, a big offset.
TEST(GpuCube, MatchesCpuBakeForShapesAtPolesSeamsAndTinyDots) {
    glContext();
    render::Renderer renderer;
    Baker baker({.threads = 2, .maskHeight = 0});
    const auto rect = [](double u0, double v0, double u1, double v1) {
        Outline o;
        o.points = {{{u0, v0}, 1.0, false}, {{u1, v0}, 1.0, false}, {{u1, v1}, 1.0, false}, {{u0, v1}, 1.0, false}};
        return o;
    };
    SphereSpec sphere;
    sphere.origin = {0.0, 0.0, 0.0};
    const auto layer = [&](Shape shape, BlendMode mode, double alphaView) {
        LayerSpec l;
        l.shape = std::move(shape);
        l.blend = mode;
        l.motion.alphaView = alphaView;
        l.motion.betaView = alphaView;
        l.color = {0.9, 0.7, 0.5};
        sphere.layers.push_back(l);
    };
    layer(Shape{{rect(0.0, 0.93, 1.0, 1.05)}}, BlendMode::Add, 0.0);           // top cap
    layer(Shape{{rect(-0.2, 0.02, 1.2, 0.06)}}, BlendMode::Screen, 0.0);       // band near the bottom pole
    layer(Shape{{rect(0.3101, 0.4801, 0.3141, 0.4851)}}, BlendMode::Over, 0.0);   // a dot
    layer(Shape{{rect(0.97, 0.55, 1.04, 0.6)}}, BlendMode::Add, 1.0);          // across the seam, follows the view
    SceneSpec scene;
    scene.eye = {-3.0, 2.0, -2.5};   // du far from 0
    for (const int n : {64, 100}) {
        SCOPED_TRACE(n);
        const CubeDiff d = compareCubes(baker.bakeCube(sphere, scene, n), renderer.bakeCubeOnGpu(sphere, scene, n));
        EXPECT_GT(d.covered, 0u);
        EXPECT_LE(d.maxAwayFromEdges, 1.0 / 255.0);
        EXPECT_EQ(d.overTolerance, 0u);
        EXPECT_LE(d.maxAll, 0.1);
    }
}

TEST(GpuCube, RebuildsOnlyWhenInputsChange) {
    glContext();
    const auto preset = test::loadPresetWithMesh(test::resourceDir() / "angel_ring.json");
    render::Renderer renderer;
    renderer.setMesh(preset.mesh);
    render::OffscreenTarget target(32, 24);
    render::FrameInputs in = render::frameInputs(evaluate(preset.doc, preset.ctx));
    render::RenderSettings s;
    s.cubeSize = 32;
    s.samples = 1;
    renderer.render(in, s, target.target());
    EXPECT_TRUE(renderer.lastFrameStats().cubeRebuilt);
    EXPECT_EQ(renderer.lastFrameStats().masksUploaded, 1);
    renderer.render(in, s, target.target());
    EXPECT_FALSE(renderer.lastFrameStats().cubeRebuilt);
    EXPECT_EQ(renderer.lastFrameStats().masksUploaded, 0);
    in.scene.eye += glm::dvec3(0.5, 0.0, 0.0);   // new offsets: new cube, same mask
    renderer.render(in, s, target.target());
    EXPECT_TRUE(renderer.lastFrameStats().cubeRebuilt);
    EXPECT_EQ(renderer.lastFrameStats().masksUploaded, 0);
    in.sphere.layers[0].shape.outlines[0].points[0].uv.y += 0.01;   // new shape: new mask
    renderer.render(in, s, target.target());
    EXPECT_EQ(renderer.lastFrameStats().masksUploaded, 1);
}

// [SECTION] incremental mask uploads


// Editing one of four layers uploads that layer's rows alone while they fit the rows the
// atlas keeps for it, lays the atlas out anew when they don't, and either way the frame
// and the cube map are exactly those of a renderer that starts from nothing.
TEST(GpuFrame, EditingOneLayerUploadsOnlyItsMask) {
    glContext();
    const auto preset = test::loadPresetWithMesh(test::resourceDir() / "angel_ring.json");
    render::FrameInputs in = render::frameInputs(evaluate(preset.doc, preset.ctx));
    ASSERT_EQ(in.sphere.layers.size(), 1u);
    const LayerSpec ring = in.sphere.layers[0];
    ASSERT_EQ(ring.shape.outlines.size(), 1u);
    ASSERT_EQ(ring.shape.outlines[0].points.size(), 28u);   // 25: the top of the arc, 10: a low zigzag point
    in.sphere.layers.clear();
    const BlendMode modes[] = {BlendMode::Add, BlendMode::Screen, BlendMode::Over, BlendMode::Add};
    for (int i = 0; i < 4; ++i) {   // four rings stacked up the sphere
        LayerSpec l = ring;
        l.name = "ring " + std::to_string(i);
        for (ControlPoint& c : l.shape.outlines[0].points) c.uv += glm::dvec2(0.02 * i, 0.07 * (i - 1));
        l.color = glm::dvec3(1.0 - 0.2 * i, 0.5 + 0.1 * i, 0.3 + 0.15 * i);
        l.blend = modes[i];
        in.sphere.layers.push_back(l);
    }
    render::RenderSettings s;
    s.cubeSize = 64;
    s.maskHeight = 512;   // rings some 50 rows tall
    s.samples = 1;
    s.outline = false;
    const int w = 128, h = 96;
    const auto rowsOf = [&](const render::FrameInputs& f) {
        LayerMaskCache cache;
        std::vector<int> rows;
        for (const PreparedLayer& l : cache.prepare(f.sphere, f.scene, s.maskHeight)) rows.push_back(l.mask->rowCount);
        return rows;
    };
    const auto sum = [](const std::vector<int>& v) {
        int n = 0;
        for (const int x : v) n += x;
        return n;
    };
    const auto freshFrame = [&](const render::FrameInputs& f) {
        render::Renderer fresh;
        fresh.setMesh(preset.mesh);
        render::OffscreenTarget t(w, h);
        fresh.render(f, s, t.target());
        EXPECT_EQ(fresh.lastFrameStats().masksUploaded, 4);
        return t.read();
    };
    for (const auto lookup : {render::HighlightLookup::Direct, render::HighlightLookup::CubeMap}) {
        SCOPED_TRACE(std::string(render::lookupName(lookup)));
        s.lookup = lookup;
        const bool cube = lookup == render::HighlightLookup::CubeMap;
        render::Renderer renderer;
        renderer.setMesh(preset.mesh);
        render::OffscreenTarget target(w, h);
        render::FrameInputs f = in;
        renderer.render(f, s, target.target());
        const std::vector<int> rows0 = rowsOf(f);
        ASSERT_EQ(rows0.size(), 4u);
        EXPECT_EQ(renderer.lastFrameStats().masksUploaded, 4);
        EXPECT_EQ(renderer.lastFrameStats().maskRowsUploaded, sum(rows0));
        const render::Rgba8Image before = target.read();

        // A drag step: layer 2's top a few rows higher; the mask grows within its slot.
        f.sphere.layers[2].shape.outlines[0].points[25].uv.y += 0.01;
        const std::vector<int> rows1 = rowsOf(f);
        ASSERT_GT(rows1[2], rows0[2]);
        renderer.render(f, s, target.target());
        EXPECT_EQ(renderer.lastFrameStats().masksUploaded, 1);
        EXPECT_EQ(renderer.lastFrameStats().maskRowsUploaded, rows1[2]);
        EXPECT_EQ(renderer.lastFrameStats().cubeRebuilt, cube);
        const render::Rgba8Image edited = target.read();
        EXPECT_GT(differing(edited.rgba, before.rgba), 0u) << "the edit does not show in the frame";
        EXPECT_EQ(differing(edited.rgba, freshFrame(f).rgba), 0u);

        // Nothing changed: nothing uploaded.
        renderer.render(f, s, target.target());
        EXPECT_EQ(renderer.lastFrameStats().masksUploaded, 0);
        EXPECT_EQ(renderer.lastFrameStats().maskRowsUploaded, 0);

        // Back down: a shorter mask in the same slot.
        f.sphere.layers[2].shape.outlines[0].points[25].uv.y -= 0.01;
        renderer.render(f, s, target.target());
        EXPECT_EQ(renderer.lastFrameStats().masksUploaded, 1);
        EXPECT_EQ(renderer.lastFrameStats().maskRowsUploaded, rows0[2]);
        EXPECT_EQ(differing(target.read().rgba, before.rgba), 0u);

        // A spike far down from layer 2's lower edge: well beyond any spare rows, so the
        // atlas is laid out anew and every mask uploaded.
        f.sphere.layers[2].shape.outlines[0].points[10].uv.y -= 0.3;
        const std::vector<int> rows2 = rowsOf(f);
        ASSERT_GT(rows2[2], 2 * rows0[2] + 64);
        renderer.render(f, s, target.target());
        EXPECT_EQ(renderer.lastFrameStats().masksUploaded, 4);
        EXPECT_EQ(renderer.lastFrameStats().maskRowsUploaded, sum(rows2));
        EXPECT_EQ(differing(target.read().rgba, freshFrame(f).rgba), 0u);

        // Then an edit of layer 1 in the new layout, and step II alone from there.
        f.sphere.layers[1].shape.outlines[0].points[25].uv.y += 0.01;
        renderer.render(f, s, target.target());
        EXPECT_EQ(renderer.lastFrameStats().masksUploaded, 1);
        EXPECT_EQ(renderer.lastFrameStats().maskRowsUploaded, rowsOf(f)[1]);
        EXPECT_EQ(differing(target.read().rgba, freshFrame(f).rgba), 0u);
        const CubeMapImage incremental = renderer.bakeCubeOnGpu(f.sphere, f.scene, s.cubeSize, s.maskHeight);
        EXPECT_EQ(renderer.lastFrameStats().masksUploaded, 0);
        render::Renderer fresh;
        const CubeMapImage fromNothing = fresh.bakeCubeOnGpu(f.sphere, f.scene, s.cubeSize, s.maskHeight);
        EXPECT_EQ(fresh.lastFrameStats().masksUploaded, 4);
        ASSERT_EQ(incremental.size, fromNothing.size);
        EXPECT_EQ(differing(incremental.rgba, fromNothing.rgba), 0u);
    }
}

// [SECTION] frames against the CPU shading functions

// The CPU reference colour at one surface point (sRGB-encoded, 0..255 per channel): the
// renderer's lookup and step III compiled as C++ (frame_reference.hpp).
glm::dvec3 referenceColor(const test::FrameReference& ref, const glm::dvec3& p, const glm::dvec3& n) {
    const glm::vec3 c = ref.shade(p, n);
    glm::dvec3 out;
    for (int k = 0; k < 3; ++k) out[k] = 255.0 * srgbEncode(std::clamp(static_cast<double>(c[k]), 0.0, 1.0));
    return out;
}

struct PixelReport {
    int compared = 0;
    int highlighted = 0;   // compared pixels with some highlight
    double maxDiff = 0.0;  // in 8-bit levels
};

// Renders a frame and compares the pixels of a grid against the reference. Pixels whose
// reference changes by more than 1.5 levels within +-0.35 px (silhouettes, shadow
// terminators, highlight edges) are left out: there the comparison would measure
// rasterization, not shading.
PixelReport comparePixels(const MeshData& mesh, const render::FrameInputs& in, render::HighlightLookup lookup, int w,
                          int h, int step) {
    render::Renderer renderer;
    renderer.setMesh(mesh);
    render::OffscreenTarget target(w, h);
    render::RenderSettings s;
    s.lookup = lookup;
    s.cubeSize = 256;
    s.samples = 1;
    s.outline = false;
    renderer.render(in, s, target.target());
    const render::Rgba8Image img = target.read();
    const glm::dmat4 view = renderer.viewMatrix(in.camera);
    const glm::dmat4 proj = renderer.projectionMatrix(in.camera, static_cast<double>(w) / h);
    const test::FrameReference ref(in.sphere, in.shading, in.scene, 2 * s.cubeSize);
    const test::PixelCaster caster(mesh, proj, view, w, h);
    PixelReport rep;
    for (int y = step / 2; y < h; y += step)
        for (int x = step / 2; x < w; x += step) {
            const auto hit = caster.cast(x, y);
            if (!hit) continue;
            const glm::dvec3 want = referenceColor(ref, hit->p, hit->n);
            bool smooth = true;
            for (const auto& [ox, oy] : {std::pair{-0.35, -0.35}, {0.35, -0.35}, {-0.35, 0.35}, {0.35, 0.35}}) {
                const auto sub = caster.cast(x + ox, y + oy);
                if (!sub) {
                    smooth = false;
                    break;
                }
                const glm::dvec3 r2 = referenceColor(ref, sub->p, sub->n);
                for (int k = 0; k < 3; ++k)
                    if (std::abs(r2[k] - want[k]) > 1.5) smooth = false;
            }
            if (!smooth) continue;
            const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x)) * 4;
            double diff = 0.0;
            for (int k = 0; k < 3; ++k) diff = std::max(diff, std::abs(img.rgba[i + static_cast<std::size_t>(k)] - want[k]));
            rep.maxDiff = std::max(rep.maxDiff, diff);
            ++rep.compared;
            if (ref.highlight(hit->p, hit->n).w > 0.5f) ++rep.highlighted;
        }
    return rep;
}

// A view of a mesh with the angel ring's layers around its bounding-box centre.
render::FrameInputs ringOn(const MeshData& mesh, const glm::dvec3& viewDir, double gamma) {
    const Document doc = loadPreset(test::resourceDir() / "angel_ring.json");
    const Aabb box = boundingBox(mesh);
    EvalContext ctx;
    ctx.defaultOrigin = box.centre();
    render::FrameInputs in = render::frameInputs(evaluate(doc, ctx));
    const double radius = 0.5 * glm::length(box.size());
    in.camera.target = box.centre();
    in.camera.eye = box.centre() + glm::normalize(viewDir) * radius * 3.2;
    in.camera.up = {0.0, 1.0, 0.0};
    in.scene.eye = in.camera.eye;
    in.shading.gamma = gamma;
    return in;
}

void expectFrameMatches(const MeshData& mesh, const render::FrameInputs& in, const char* what) {
    for (const auto lookup : {render::HighlightLookup::Direct, render::HighlightLookup::CubeMap}) {
        SCOPED_TRACE(std::string(what) + ", " + std::string(render::lookupName(lookup)));
        const PixelReport r = comparePixels(mesh, in, lookup, 160, 120, 4);
        EXPECT_GE(r.compared, 100) << "too few pixels compared";
        EXPECT_GE(r.highlighted, 5) << "the view shows too little highlight to test it";
        // Direct: float vs double and 8-bit rounding. Cube map: plus the map's filtering.
        EXPECT_LE(r.maxDiff, lookup == render::HighlightLookup::Direct ? 2.0 : 3.0);
    }
}

TEST(GpuFrame, HairSampleMatchesShadingFunctions) {
    glContext();
    const auto preset = test::loadPresetWithMesh(test::resourceDir() / "angel_ring.json");
    const render::FrameInputs in = render::frameInputs(evaluate(preset.doc, preset.ctx));
    expectFrameMatches(preset.mesh, in, "hair sample, preset view");
    expectFrameMatches(preset.mesh, ringOn(preset.mesh, {1.0, 0.6, 0.8}, 0.6), "hair sample, gamma 0.6 from the side");
}

TEST(GpuFrame, CgalHeadMatchesShadingFunctions) {
    glContext();
    const std::filesystem::path tarball = "/usr/share/doc/libcgal-dev/data.tar.gz";
    if (!std::filesystem::exists(tarball)) GTEST_FAIL() << tarball << " missing: run scripts/setup-deps.sh (libcgal-demo)";
    const auto dir = test::scratchDir("render_cgal");
    const std::string cmd = "tar -xzf " + tarball.string() + " -C " + dir.string() + " data/meshes/head.off data/meshes/bunny00.off";
    ASSERT_EQ(std::system(cmd.c_str()), 0);
    const MeshData head = loadMesh(dir / "data/meshes/head.off");
    expectFrameMatches(head, ringOn(head, {0.3, 0.4, 1.0}, 1.0), "CGAL head.off");
    const MeshData bunny = loadMesh(dir / "data/meshes/bunny00.off");
    expectFrameMatches(bunny, ringOn(bunny, {-0.5, 0.5, 1.0}, 0.8), "CGAL bunny00.off");
}

TEST(GpuFrame, AssimpModelsMatchShadingFunctions) {
    glContext();
    for (const char* name : {"X/Testwuson.X", "Collada/duck.dae", "MD2/faerie.md2"}) {
        const std::filesystem::path file = std::filesystem::path("/usr/share/assimp/models") / name;
        ASSERT_TRUE(std::filesystem::exists(file)) << file << " missing: run scripts/setup-deps.sh (assimp-testmodels)";
        MeshData mesh = loadMesh(file);
        for (SubMesh& s : mesh.subMeshes) {
            s.baseColorTexture.clear();     // the reference has no texture sampler
            s.baseColor = glm::dvec4(1.0);  // nor the materials' colours (tests/unit/test_render_character.cpp has them)
        }
        expectFrameMatches(mesh, ringOn(mesh, {0.2, 0.5, 1.0}, 0.9), name);
    }
}

// [SECTION] modes, debug views, goldens

TEST(GpuFrame, DirectLookupEqualsCubeMapWithinFiltering) {
    glContext();
    const auto preset = test::loadPresetWithMesh(test::resourceDir() / "angel_ring.json");
    const render::FrameInputs in = render::frameInputs(evaluate(preset.doc, preset.ctx));
    render::Renderer renderer;
    renderer.setMesh(preset.mesh);
    render::OffscreenTarget target(200, 150);
    const test::LookupDiff d = test::cubeAgainstDirect(renderer, in, target);
    EXPECT_LT(d.mean, 0.05);
    // Only pixels on highlight edges differ by more than 3 levels.
    EXPECT_LT(d.over, static_cast<int>(d.channels / 4 / 200));
}

// The model pass is a program per shading model and lookup (core/src/render/shaders/model.frag):
// each compiles and draws its own model, one renderer switches between them, and the
// baselines share the Glint frame's toon exactly.
TEST(GpuFrame, EveryShadingModelAndLookupDrawsItsOwnProgram) {
    glContext();
    const auto preset = test::loadPresetWithMesh(test::resourceDir() / "angel_ring.json");
    const render::FrameInputs in = render::frameInputs(evaluate(preset.doc, preset.ctx));
    render::Renderer renderer;
    renderer.setMesh(preset.mesh);
    render::OffscreenTarget target(160, 120);
    const auto frame = [&](render::ShadingModel model, render::HighlightLookup lookup, render::DebugView view) {
        render::RenderSettings s;
        s.samples = 1;
        s.outline = false;
        s.cubeSize = 128;
        s.shading = model;
        s.lookup = lookup;
        s.view = view;
        renderer.render(in, s, target.target());
        return target.read().rgba;
    };
    using render::DebugView;
    using render::HighlightLookup;
    using render::ShadingModel;
    const auto direct = frame(ShadingModel::Glint, HighlightLookup::Direct, DebugView::Final);
    const auto cube = frame(ShadingModel::Glint, HighlightLookup::CubeMap, DebugView::Final);
    const auto toonView = frame(ShadingModel::Glint, HighlightLookup::Direct, DebugView::DiffuseOnly);
    const auto plain = frame(ShadingModel::PlainToon, HighlightLookup::Direct, DebugView::Final);
    const auto matcap = frame(ShadingModel::Matcap, HighlightLookup::CubeMap, DebugView::Final);
    EXPECT_EQ(differing(plain, toonView), 0u) << "the plain toon is the Glint frame's toon";
    EXPECT_GT(differing(direct, plain), 100u) << "the direct frame shows its highlight";
    EXPECT_GT(differing(cube, plain), 100u) << "the cube-map frame shows its highlight";
    EXPECT_GT(differing(matcap, plain), 100u) << "the matcap frame shows its matcap";
    std::size_t darker = 0;
    for (std::size_t i = 0; i < matcap.size(); ++i) darker += matcap[i] < plain[i] ? 1u : 0u;
    EXPECT_EQ(darker, 0u) << "the matcap adds to the toon";
    // Back to the first program: the same frame.
    EXPECT_EQ(differing(frame(ShadingModel::Glint, HighlightLookup::Direct, DebugView::Final), direct), 0u);
}

TEST(GpuFrame, DebugViewsShowTheirVectors) {
    glContext();
    const auto preset = test::loadPresetWithMesh(test::resourceDir() / "angel_ring.json");
    const render::FrameInputs in = render::frameInputs(evaluate(preset.doc, preset.ctx));
    render::Renderer renderer;
    renderer.setMesh(preset.mesh);
    const int w = 96, h = 72;
    render::OffscreenTarget target(w, h);
    render::RenderSettings s;
    s.samples = 1;
    s.outline = false;
    s.cubeSize = 64;
    const glm::dmat4 view = renderer.viewMatrix(in.camera);
    const glm::dmat4 proj = renderer.projectionMatrix(in.camera, static_cast<double>(w) / h);
    const test::PixelCaster caster(preset.mesh, proj, view, w, h);
    for (const render::DebugView v : {render::DebugView::TrueNormals, render::DebugView::PseudoNormals, render::DebugView::BlendedNormals}) {
        SCOPED_TRACE(std::string(render::debugViewName(v)));
        s.view = v;
        renderer.render(in, s, target.target());
        const render::Rgba8Image img = target.read();
        int compared = 0;
        for (int y = 4; y < h; y += 8)
            for (int x = 4; x < w; x += 8) {
                const auto hit = caster.cast(x, y);
                if (!hit) continue;
                glm::dvec3 vec = hit->n;
                if (v == render::DebugView::PseudoNormals) vec = glm::normalize(hit->p - in.sphere.origin);
                if (v == render::DebugView::BlendedNormals)
                    vec = glm::dvec3(rule::glintLookupDirection(glm::vec3(hit->p), glm::vec3(hit->n), glm::vec3(in.sphere.origin),
                                                                static_cast<float>(in.shading.gamma)));
                const auto sub = caster.cast(x + 0.3, y + 0.3);
                if (!sub || glm::dot(sub->n, hit->n) < 0.99) continue;   // near a crease or silhouette
                const std::size_t i = (static_cast<std::size_t>(y) * w + static_cast<std::size_t>(x)) * 4;
                for (int k = 0; k < 3; ++k) {
                    const double want = 255.0 * srgbEncode(vec[k] * 0.5 + 0.5);
                    EXPECT_NEAR(img.rgba[i + static_cast<std::size_t>(k)], want, 6.0) << "pixel " << x << "," << y;
                }
                ++compared;
            }
        EXPECT_GT(compared, 20);
    }
}

TEST(GpuFrame, HighlightOnlyOnTheChosenSubMesh) {
    glContext();
    // Two sub-meshes of the sample: the same mesh twice, side by side.
    const auto preset = test::loadPresetWithMesh(test::resourceDir() / "angel_ring.json");
    MeshData two = preset.mesh;
    const std::size_t n = two.positions.size(), t = two.triangles.size();
    for (std::size_t i = 0; i < n; ++i) {
        two.positions.push_back(preset.mesh.positions[i] + glm::vec3(3.0f, 0.0f, 0.0f));
        two.normals.push_back(preset.mesh.normals[i]);
    }
    if (two.hasUvs() || !preset.mesh.uvs.empty()) two.uvs.insert(two.uvs.end(), preset.mesh.uvs.begin(), preset.mesh.uvs.end());
    for (std::size_t i = 0; i < t; ++i) two.triangles.push_back(preset.mesh.triangles[i] + glm::uvec3(static_cast<unsigned>(n)));
    two.subMeshes = {SubMesh{"left", 0, t, {}, {}, {}, glm::dvec4(1.0), {}}, SubMesh{"right", t, t, {}, {}, {}, glm::dvec4(1.0), {}}};
    render::FrameInputs in = render::frameInputs(evaluate(preset.doc, preset.ctx));
    in.camera.target = boundingBox(two).centre();
    in.camera.eye = in.camera.target + glm::dvec3(0.0, 1.5, 9.0);
    in.scene.eye = in.camera.eye;
    in.sphere.origin = boundingBox(two, 1).centre();   // the default O of a highlight on "right"
    render::Renderer renderer;
    renderer.setMesh(two);
    render::OffscreenTarget target(160, 80);
    render::RenderSettings s;
    s.view = render::DebugView::HighlightOnly;
    s.highlightSubMesh = 1;
    s.cubeSize = 64;
    renderer.render(in, s, target.target());
    const render::Rgba8Image img = target.read();
    int left = 0, right = 0;
    for (int y = 0; y < 80; ++y)
        for (int x = 0; x < 160; ++x)
            if (img.rgba[(static_cast<std::size_t>(y) * 160 + static_cast<std::size_t>(x)) * 4] > 128u) (x < 80 ? left : right)++;
    EXPECT_EQ(left, 0);
    EXPECT_GT(right, 20);
}

// A mesh with a base colour texture (glTF BoxTextured: the Cesium logo) is drawn with it.
TEST(GpuFrame, BaseColourTextureIsSampled) {
    glContext();
    const std::filesystem::path file = "/usr/share/assimp/models/glTF2/BoxTextured-glTF/BoxTextured.gltf";
    ASSERT_TRUE(std::filesystem::exists(file)) << file << " missing: run scripts/setup-deps.sh (assimp-testmodels)";
    const MeshData mesh = loadMesh(file);
    ASSERT_FALSE(mesh.subMeshes.at(0).baseColorTexture.empty());
    MeshData plain = mesh;
    plain.subMeshes[0].baseColorTexture.clear();
    render::FrameInputs in = ringOn(mesh, {0.6, 0.7, 1.0}, 1.0);
    render::RenderSettings s;
    s.view = render::DebugView::DiffuseOnly;
    s.samples = 1;
    s.outline = false;
    const auto draw = [&](const MeshData& m, std::vector<std::string>* warnings) {
        render::Renderer renderer;
        renderer.setMesh(m);
        if (warnings) *warnings = renderer.warnings();
        render::OffscreenTarget target(96, 96);
        renderer.render(in, s, target.target());
        return target.read();
    };
    std::vector<std::string> warnings;
    const render::Rgba8Image textured = draw(mesh, &warnings);
    EXPECT_TRUE(warnings.empty()) << (warnings.empty() ? "" : warnings.front());
    const render::Rgba8Image untextured = draw(plain, nullptr);
    int changed = 0;
    for (std::size_t i = 0; i < textured.rgba.size(); i += 4)
        if (std::abs(int(textured.rgba[i]) - int(untextured.rgba[i])) > 20 ||
            std::abs(int(textured.rgba[i + 2]) - int(untextured.rgba[i + 2])) > 20)
            ++changed;
    EXPECT_GT(changed, 200);   // the logo's colours, not the flat base colour
}

// Golden image of the bundled sample (cube map, MSAA, outline) against a PNG rendered
// by this renderer on Mesa llvmpipe. GLINT_UPDATE_GOLDEN=1 rewrites it.
TEST(GpuFrame, HairSampleGoldenImage) {
    glContext();
    const auto preset = test::loadPresetWithMesh(test::resourceDir() / "angel_ring.json");
    const render::FrameInputs in = render::frameInputs(evaluate(preset.doc, preset.ctx));
    render::Renderer renderer;
    renderer.setMesh(preset.mesh);
    render::OffscreenTarget target(240, 180);
    render::RenderSettings s;
    s.cubeSize = 256;
    renderer.render(in, s, target.target());
    const render::Rgba8Image img = target.read();
    const std::filesystem::path golden = test::dataDir() / "golden" / "hair_sample_front.png";
    if (std::getenv("GLINT_UPDATE_GOLDEN")) {
        std::filesystem::create_directories(golden.parent_path());
        writeDisplayImage(golden, img.width, img.height, img.rgba.data());
    }
    const StoredImage want = readStoredImage(golden);
    ASSERT_EQ(want.width, img.width);
    ASSERT_EQ(want.height, img.height);
    int off = 0;
    double sum = 0.0;
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x)
            for (int c = 0; c < 3; ++c) {
                const double a = img.rgba[(static_cast<std::size_t>(y) * static_cast<std::size_t>(img.width) + static_cast<std::size_t>(x)) * 4 + static_cast<std::size_t>(c)];
                const double d = std::abs(a - 255.0 * static_cast<double>(want.at(x, y, c)));
                sum += d;
                if (d > 12.0) ++off;
            }
    EXPECT_LT(sum / (img.width * img.height * 3), 1.0);
    EXPECT_LT(off, img.width * img.height / 100);   // anti-aliased edges may move on another GL
}

}  // namespace
}  // namespace glint
