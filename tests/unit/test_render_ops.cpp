// The layer operations (translate, rotate, directional scale, split, square;
// docs/operations.md) on the GPU: the cube map of step II against the CPU bake for every
// operation, blend mode, the u seam, dv at its limits, chains and displaced layers; the
// direct lookup against the cube map; and an edited operation re-rendered without
// uploading a mask. Runs on a headless EGL context (Mesa's llvmpipe without a GPU).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "glint/bake/baker.hpp"
#include "glint/bake/layer_masks.hpp"
#include "glint/bake/layer_ops.hpp"
#include "glint/math/cube.hpp"
#include "glint/math/texture_space.hpp"
#include "layer_op_builders.hpp"
#include "render_test_support.hpp"
#include "test_support.hpp"

namespace glint {
namespace {

using test::glContext;
using test::compareCubes;
using test::CubeDiff;
using test::differing;
using glint::test::bendOp;
using glint::test::rotateOp;
using glint::test::scaleOp;
using glint::test::splitOp;
using glint::test::squareOp;
using glint::test::translateOp;

// [SECTION] cube map parity (as tests/unit/test_render.cpp)


// A split cuts a layer with a hard edge: a texel whose direction lies within float error
// of the gap's edge may fall on either side on the GPU and on the CPU (their (u, v) of a
// texel differ by a few 1e-5 on llvmpipe, whose asin is approximate), and then the two
// differ by the whole mask value there. Such texels are marked: those for which, for some
// layer with a split, a point kAmbiguity away in u or v is taken back through the
// operations to the other side of a gap (inverseLookup) and the layer's mask is not 0
// beside the gap.
constexpr float kAmbiguity = 1e-4f;

std::vector<bool> splitEdgeTexels(const SphereSpec& sphere, const SceneSpec& scene, int n) {
    std::vector<bool> marked(static_cast<std::size_t>(6 * n * n), false);
    LayerMaskCache cache;
    std::vector<const PreparedLayer*> cut;
    const std::vector<PreparedLayer> layers = cache.prepare(sphere, scene, 2 * n);
    for (const PreparedLayer& l : layers)
        if (std::any_of(l.ops.begin(), l.ops.end(), [](const ResolvedOp& op) { return op.kind == static_cast<int>(LayerOpKind::Split); }))
            cut.push_back(&l);
    if (cut.empty()) return marked;
    for (int f = 0; f < 6; ++f)
        for (int r = 0; r < n; ++r)
            for (int c = 0; c < n; ++c) {
                const glm::vec2 uv(uvFromDirection(texelDirection(static_cast<CubeFace>(f), n, c, r)));
                for (const PreparedLayer* l : cut) {
                    bool keptAny = false, cutAny = false;
                    float mMax = 0.0f;
                    for (const glm::vec2 e : {glm::vec2(0.0f), glm::vec2(kAmbiguity, 0.0f), glm::vec2(-kAmbiguity, 0.0f),
                                              glm::vec2(0.0f, kAmbiguity), glm::vec2(0.0f, -kAmbiguity)}) {
                        glm::vec2 q = uv + e;
                        if (!inverseLookup(l->ops, q)) {
                            cutAny = true;
                            continue;
                        }
                        keptAny = true;
                        mMax = std::max(mMax, sampleLayer(*l->mask, l->shifted, glm::dvec2(q), l->offset));
                    }
                    // On a gap's edge, and with some of the layer beside it.
                    if (keptAny && cutAny && mMax > 1.0f / 255.0f) {
                        marked[static_cast<std::size_t>((f * n + r) * n + c)] = true;
                        break;
                    }
                }
            }
    return marked;
}

// Texels whose colour or alpha differ by more than 1/255 between two cube maps.
std::size_t texelsChanged(const CubeMapImage& a, const CubeMapImage& b) {
    std::size_t n = 0;
    for (std::size_t i = 0; i + 3 < a.rgba.size(); i += 4) {
        double diff = 0.0;
        for (std::size_t k = 0; k < 4; ++k) diff = std::max(diff, static_cast<double>(std::abs(a.rgba[i + k] - b.rgba[i + k])));
        if (diff > 1.0 / 255.0) ++n;
    }
    return n;
}


// [SECTION] shapes and operations

// A smooth closed outline of `count` points on an ellipse (u radius ru, v radius rv).
Outline ellipse(glm::dvec2 centre, double ru, double rv, int count = 10) {
    Outline o;
    for (int i = 0; i < count; ++i) {
        const double t = 2.0 * std::numbers::pi * i / count;
        o.points.push_back({centre + glm::dvec2(ru * std::cos(t), rv * std::sin(t)), 1.0, true});
    }
    return o;
}


LayerSpec layerOf(Shape shape, std::vector<LayerOp> ops, glm::dvec3 color = {0.9, 0.75, 0.55},
                  BlendMode blend = BlendMode::Add, double softness = 0.004) {
    LayerSpec l;
    l.name = "layer";
    l.shape = std::move(shape);
    l.ops = std::move(ops);
    l.color = color;
    l.blend = blend;
    l.softness = softness;
    l.motion.alphaView = 0.4;   // the eyes below move it: pivots travel with (du, dv)
    l.motion.betaView = 0.4;
    return l;
}

struct OpsCase {
    std::string name;
    SphereSpec sphere;
    SceneSpec scene;
};

SceneSpec offAxis() {
    SceneSpec s;
    s.eye = {1.2, 0.9, 4.5};
    return s;
}

// Bakes every case on the CPU and on the GPU and holds them together within the
// tolerances of GpuCube; each case must show a highlight, and its operations must change
// the map (against the same layers without operations).
void expectCasesMatchCpu(const std::vector<OpsCase>& cases, int size) {
    render::Renderer renderer;
    Baker baker({.threads = 2, .maskHeight = 0});
    double worstAway = 0.0, worstAll = 0.0;
    std::size_t skippedAll = 0;
    for (const OpsCase& c : cases) {
        SCOPED_TRACE(c.name);
        const CubeMapImage cpu = baker.bakeCube(c.sphere, c.scene, size);
        const CubeMapImage gpu = renderer.bakeCubeOnGpu(c.sphere, c.scene, size);
        ASSERT_EQ(gpu.rgba.size(), cpu.rgba.size());
        const std::vector<bool> skip = splitEdgeTexels(c.sphere, c.scene, size);
        const auto skipped = static_cast<std::size_t>(std::count(skip.begin(), skip.end(), true));
        const CubeDiff d = compareCubes(cpu, gpu, skip);
        EXPECT_GT(d.covered, 0u) << "the case shows no highlight at all";
        EXPECT_LE(skipped, d.covered / 50) << "too many texels on a split's edge to compare";
        EXPECT_LE(d.maxAwayFromEdges, 1.0 / 255.0);
        EXPECT_EQ(d.overTolerance, 0u);
        EXPECT_LE(d.maxAll, 0.1);
        worstAway = std::max(worstAway, d.maxAwayFromEdges);
        worstAll = std::max(worstAll, d.maxAll);
        skippedAll += skipped;
        SphereSpec plain = c.sphere;
        for (LayerSpec& l : plain.layers) l.ops.clear();
        EXPECT_GT(texelsChanged(renderer.bakeCubeOnGpu(plain, c.scene, size), gpu), 20u)
            << "the operations do not show in the map";
    }
    ::testing::Test::RecordProperty("max_away_from_edges", std::to_string(worstAway));
    ::testing::Test::RecordProperty("max_all", std::to_string(worstAll));
    ::testing::Test::RecordProperty("split_edge_texels", std::to_string(skippedAll));
}

// [SECTION] GPU cube map against the CPU bake

TEST(GpuOps, EveryOperationMatchesCpuBake) {
    glContext();
    const Shape blob{{ellipse({0.5, 0.55}, 0.07, 0.09)}};
    const glm::dvec2 p{0.52, 0.57};   // off the centre, so rotate and scale also move it
    std::vector<OpsCase> cases;
    const auto add = [&](std::string name, std::vector<LayerOp> ops) {
        OpsCase c;
        c.name = std::move(name);
        c.sphere.layers.push_back(layerOf(blob, std::move(ops)));
        c.scene = offAxis();
        cases.push_back(std::move(c));
    };
    add("translate (0.11, -0.07)", {translateOp(0.11, -0.07)});
    add("translate (-0.37, 0.2)", {translateOp(-0.37, 0.2)});
    add("rotate 30", {rotateOp(p, 30.0)});
    add("rotate -75", {rotateOp(p, -75.0)});
    add("scale 1.8 at 20", {scaleOp(p, 20.0, 1.8)});
    add("scale 0.45 at 100", {scaleOp(p, 100.0, 0.45)});
    add("split 0.05 at 10", {splitOp(p, 10.0, 0.05)});
    add("split 0.12 at 80", {splitOp(p, 80.0, 0.12)});
    add("square 1", {squareOp(1.0)});
    add("square 0.5", {squareOp(0.5)});
    add("bend 3 along u", {bendOp(p, 0.0, 3.0)});
    add("bend -4 at 60", {bendOp(p, 60.0, -4.0)});
    expectCasesMatchCpu(cases, 64);
}

TEST(GpuOps, BlendModesOfOverlappingLayersMatchCpuBake) {
    glContext();
    // Where the second layer's soft edge lies inside the first's solid part the alpha is 1
    // all round, so compareCubes does not see an edge there; the edges are soft enough
    // (0.02) that the GPU's slightly different texel directions stay within 1/255 on them.
    std::vector<OpsCase> cases;
    for (const BlendMode mode : {BlendMode::Add, BlendMode::Screen, BlendMode::Over}) {
        OpsCase c;
        c.name = "second layer " + std::string(blendModeName(mode));
        c.sphere.layers.push_back(layerOf(Shape{{ellipse({0.48, 0.52}, 0.08, 0.07)}}, {rotateOp({0.48, 0.52}, 25.0)},
                                          {0.9, 0.5, 0.2}, BlendMode::Add, 0.02));
        c.sphere.layers.push_back(layerOf(Shape{{ellipse({0.53, 0.55}, 0.06, 0.1)}},
                                          {translateOp(-0.02, 0.01), splitOp({0.53, 0.55}, 60.0, 0.04)}, {0.3, 0.6, 1.0}, mode, 0.02));
        c.scene = offAxis();
        cases.push_back(std::move(c));
    }
    expectCasesMatchCpu(cases, 64);
}

// A shape across the back seam (u = 0 = 1) with pivots on and near it.
TEST(GpuOps, ShapeAndPivotAcrossTheSeamMatchCpuBake) {
    glContext();
    const Shape seam{{ellipse({1.0, 0.5}, 0.06, 0.08)}};
    std::vector<OpsCase> cases;
    const auto add = [&](std::string name, std::vector<LayerOp> ops) {
        OpsCase c;
        c.name = std::move(name);
        c.sphere.layers.push_back(layerOf(seam, std::move(ops)));
        c.scene.eye = {-1.0, 0.6, -4.5};   // from behind: du about half a turn
        cases.push_back(std::move(c));
    };
    add("rotate 40 about u = 0.99", {rotateOp({0.99, 0.52}, 40.0)});
    add("scale 1.7 along u about u = 0", {scaleOp({0.0, 0.5}, 0.0, 1.7)});
    add("split across the seam", {splitOp({1.0, 0.5}, 90.0, 0.05)});
    add("bend about u = 0.99", {bendOp({0.99, 0.5}, 0.0, 3.0)});
    add("square 1", {squareOp(1.0)});
    add("rotate about u = 0.02, then square", {rotateOp({0.02, 0.48}, -30.0), squareOp(0.8)});
    expectCasesMatchCpu(cases, 64);
}

// dv held at dv_max and at dv_min: the operations still follow the clamped shift.
TEST(GpuOps, DvAtItsLimitsMatchesCpuBake) {
    glContext();
    std::vector<OpsCase> cases;
    for (const bool top : {true, false}) {
        OpsCase c;
        c.name = top ? "dv at dv_max" : "dv at dv_min";
        LayerSpec l = layerOf(Shape{{ellipse({0.5, 0.5}, 0.07, 0.06)}}, {rotateOp({0.5, 0.5}, 35.0), squareOp(0.7)});
        l.motion.betaView = 1.5;
        l.motion.dvMin = -0.08;
        l.motion.dvMax = 0.06;
        c.sphere.layers.push_back(l);
        c.scene.eye = top ? glm::dvec3(0.4, 3.5, 2.0) : glm::dvec3(0.4, -3.5, 2.0);
        const Offset off = computeOffset(l.motion, c.scene.eye, c.scene.light, c.sphere.origin);
        EXPECT_EQ(off.dv, top ? l.motion.dvMax : l.motion.dvMin) << c.name;
        cases.push_back(std::move(c));
    }
    expectCasesMatchCpu(cases, 64);
}

TEST(GpuOps, ChainsMatchCpuBake) {
    glContext();
    std::vector<OpsCase> cases;
    {
        OpsCase c;
        c.name = "rotate then split";
        c.sphere.layers.push_back(
            layerOf(Shape{{ellipse({0.5, 0.6}, 0.1, 0.05)}}, {rotateOp({0.5, 0.6}, 35.0), splitOp({0.5, 0.6}, 35.0 + 90.0, 0.04)}));
        c.scene = offAxis();
        cases.push_back(std::move(c));
    }
    {
        OpsCase c;
        c.name = "all five";
        c.sphere.layers.push_back(layerOf(Shape{{ellipse({0.45, 0.5}, 0.06, 0.08)}},
                                          {translateOp(0.05, 0.02), rotateOp({0.5, 0.52}, -20.0), scaleOp({0.5, 0.52}, 30.0, 1.6),
                                           splitOp({0.5, 0.52}, 0.0, 0.03), squareOp(0.6)}));
        c.scene = offAxis();
        cases.push_back(std::move(c));
    }
    expectCasesMatchCpu(cases, 64);
}

// Weights other than 1: the mask is rasterized displaced and sampled unshifted; the
// operations' pivots and the square's rectangle still move with the shift.
TEST(GpuOps, DisplacedLayerMatchesCpuBake) {
    glContext();
    Outline o = ellipse({0.5, 0.55}, 0.08, 0.07);
    o.points[0].weight = 0.3;
    o.points[3].weight = 1.6;
    std::vector<OpsCase> cases;
    for (const auto& [name, ops] : {std::pair<std::string, std::vector<LayerOp>>{"rotate, square", {rotateOp({0.5, 0.55}, 50.0), squareOp(0.9)}},
                                    {"scale, split", {scaleOp({0.5, 0.55}, 60.0, 1.5), splitOp({0.5, 0.55}, 0.0, 0.03)}}}) {
        OpsCase c;
        c.name = name;
        c.sphere.layers.push_back(layerOf(Shape{{o}}, ops));
        c.scene.eye = {2.0, 1.4, 3.5};
        LayerMaskCache cache;
        const std::vector<PreparedLayer> prepared = cache.prepare(c.sphere, c.scene, 128);
        EXPECT_FALSE(prepared.at(0).shifted);
        EXPECT_NE(prepared.at(0).offset.du, 0.0);
        cases.push_back(std::move(c));
    }
    expectCasesMatchCpu(cases, 64);
}

// Sixteen layers of sixteen operations each, all different: each layer reads its own.
TEST(GpuOps, SixteenLayersOfSixteenOperationsMatchCpuBake) {
    glContext();
    OpsCase c;
    c.name = "16 x 16";
    for (int i = 0; i < 16; ++i) {
        const glm::dvec2 centre{0.1 + 0.05 * i, 0.3 + 0.025 * i};
        std::vector<LayerOp> ops;
        for (int k = 0; k < 16; ++k) {
            switch ((i + k) % 5) {
                case 0: ops.push_back(translateOp(0.002 * (1 + i % 3), 0.001 * (k % 4))); break;
                case 1: ops.push_back(rotateOp(centre, 2.0 + i + k)); break;
                case 2: ops.push_back(scaleOp(centre, 10.0 * k, 1.0 + 0.01 * (i + 1))); break;
                case 3: ops.push_back(splitOp(centre, 15.0 * i, 0.001 * (1 + k % 3))); break;
                default: ops.push_back(squareOp(0.05 * (1 + i % 4))); break;
            }
        }
        c.sphere.layers.push_back(layerOf(Shape{{ellipse(centre, 0.025, 0.03, 8)}}, std::move(ops),
                                          {0.2 + 0.05 * i, 0.9 - 0.04 * i, 0.5}, static_cast<BlendMode>(i % 3)));
    }
    c.scene = offAxis();
    LayerMaskCache cache;
    for (const PreparedLayer& l : cache.prepare(c.sphere, c.scene, 128)) EXPECT_EQ(l.ops.size(), 16u);
    expectCasesMatchCpu({c}, 64);
}

// [SECTION] frames

render::FrameInputs ringWith(const test::LoadedPreset& preset, std::vector<LayerOp> ops) {
    render::FrameInputs in = render::frameInputs(evaluate(preset.doc, preset.ctx));
    in.sphere.layers.at(0).ops = std::move(ops);
    return in;
}

// As GpuFrame.DirectLookupEqualsCubeMapWithinFiltering, with operations on the ring.
TEST(GpuOps, DirectLookupEqualsCubeMapWithinFiltering) {
    glContext();
    const auto preset = test::loadPresetWithMesh(test::resourceDir() / "angel_ring.json");
    const std::vector<std::pair<std::string, std::vector<LayerOp>>> cases{
        {"rotate then split", {rotateOp({0.5, 0.64}, 12.0), splitOp({0.5, 0.64}, 100.0, 0.04)}},
        {"scale, square, translate", {scaleOp({0.5, 0.64}, 90.0, 2.2), squareOp(0.7), translateOp(0.03, -0.02)}},
    };
    render::Renderer renderer;
    renderer.setMesh(preset.mesh);
    render::OffscreenTarget target(200, 150);
    for (const auto& [name, ops] : cases) {
        SCOPED_TRACE(name);
        const render::FrameInputs in = ringWith(preset, ops);
        const test::LookupDiff d = test::cubeAgainstDirect(renderer, in, target);
        EXPECT_LT(d.mean, 0.05);
        EXPECT_LT(d.over, static_cast<int>(d.channels / 4 / 200));
        ::testing::Test::RecordProperty(name + ": mean", std::to_string(d.mean));
        ::testing::Test::RecordProperty(name + ": over 3", d.over);
        render::RenderSettings s;
        s.cubeSize = 512;
        s.lookup = render::HighlightLookup::Direct;
        const render::Rgba8Image direct = target.read();
        // The operations show in the frame.
        renderer.render(ringWith(preset, {}), s, target.target());
        EXPECT_GT(differing(target.read().rgba, direct.rgba), 50u);
    }
}

// Editing an operation's parameter changes a few numbers: no mask is rasterized or
// uploaded, the frame changes, and it is the frame of a renderer that starts from nothing.
TEST(GpuOps, EditingAnOperationUploadsNoMaskRows) {
    glContext();
    const auto preset = test::loadPresetWithMesh(test::resourceDir() / "angel_ring.json");
    render::RenderSettings s;
    s.cubeSize = 64;
    s.samples = 1;
    s.outline = false;
    const int w = 128, h = 96;
    const auto freshFrame = [&](const render::FrameInputs& f) {
        render::Renderer fresh;
        fresh.setMesh(preset.mesh);
        render::OffscreenTarget t(w, h);
        fresh.render(f, s, t.target());
        return t.read();
    };
    for (const auto lookup : {render::HighlightLookup::Direct, render::HighlightLookup::CubeMap}) {
        SCOPED_TRACE(std::string(render::lookupName(lookup)));
        s.lookup = lookup;
        const bool cube = lookup == render::HighlightLookup::CubeMap;
        render::Renderer renderer;
        renderer.setMesh(preset.mesh);
        render::OffscreenTarget target(w, h);
        render::FrameInputs f = ringWith(preset, {rotateOp({0.5, 0.64}, 10.0), splitOp({0.5, 0.64}, 90.0, 0.03)});
        renderer.render(f, s, target.target());
        EXPECT_EQ(renderer.lastFrameStats().masksUploaded, 1);
        render::Rgba8Image before = target.read();

        const auto expectEdit = [&](const char* what) {
            SCOPED_TRACE(what);
            renderer.render(f, s, target.target());
            EXPECT_EQ(renderer.lastFrameStats().masksUploaded, 0);
            EXPECT_EQ(renderer.lastFrameStats().maskRowsUploaded, 0);
            EXPECT_EQ(renderer.lastFrameStats().cubeRebuilt, cube);
            const render::Rgba8Image edited = target.read();
            EXPECT_GT(differing(edited.rgba, before.rgba), 0u) << "the edit does not show in the frame";
            EXPECT_EQ(differing(edited.rgba, freshFrame(f).rgba), 0u);
            before = edited;
        };
        f.sphere.layers[0].ops[0].angle = 25.0;
        expectEdit("the turn");
        f.sphere.layers[0].ops[1].gap = 0.06;
        expectEdit("the gap");
        f.sphere.layers[0].ops.push_back(squareOp(0.8));
        expectEdit("an operation added");
        f.sphere.layers[0].ops.erase(f.sphere.layers[0].ops.begin());
        expectEdit("an operation removed");

        // Nothing changed: nothing uploaded, no rebuild.
        renderer.render(f, s, target.target());
        EXPECT_EQ(renderer.lastFrameStats().maskRowsUploaded, 0);
        EXPECT_FALSE(renderer.lastFrameStats().cubeRebuilt);
        EXPECT_EQ(differing(target.read().rgba, before.rgba), 0u);

        // Every operation gone: the frame of the layer as drawn.
        f.sphere.layers[0].ops.clear();
        expectEdit("all operations removed");
        EXPECT_EQ(differing(before.rgba, freshFrame(ringWith(preset, {})).rgba), 0u);
    }
}

}  // namespace
}  // namespace glint
