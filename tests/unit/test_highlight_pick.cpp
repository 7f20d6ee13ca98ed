// Picking the highlight under a pixel (glint/render/highlight_pick.hpp): the lookup run
// backwards on the CPU, on a sphere whose answers are known.
#include <gtest/gtest.h>

#include <cmath>

#include <glm/ext/matrix_clip_space.hpp>
#include <glm/ext/matrix_transform.hpp>
#include <glm/geometric.hpp>

#include "glint/bake/layer_ops.hpp"
#include "glint/graph/evaluate.hpp"
#include "glint/math/texture_space.hpp"
#include "glint/render/highlight_pick.hpp"
#include "graph_test_support.hpp"

using namespace glint;

namespace {

const glm::dvec3 kO(0.0, 1.5, 0.0);

// A UV sphere of radius r around c with outward normals; `inward` flips the winding (its
// faces are seen from behind from outside).
MeshData sphereMesh(const glm::dvec3& c, double r, int rings, int segments, bool inward = false) {
    MeshData m;
    for (int i = 0; i <= rings; ++i)
        for (int j = 0; j <= segments; ++j) {
            const double th = kPi * i / rings, ph = kTwoPi * j / segments;
            const glm::dvec3 n(std::sin(th) * std::sin(ph), std::cos(th), std::sin(th) * std::cos(ph));
            m.positions.emplace_back(c + r * n);
            m.normals.emplace_back(n);
        }
    for (int i = 0; i < rings; ++i)
        for (int j = 0; j < segments; ++j) {
            const auto a = static_cast<unsigned>(i * (segments + 1) + j), b = a + 1,
                       d = a + static_cast<unsigned>(segments + 1), e = d + 1;
            if (inward) {
                m.triangles.emplace_back(a, b, d);
                m.triangles.emplace_back(b, e, d);
            } else {
                m.triangles.emplace_back(a, d, b);
                m.triangles.emplace_back(b, d, e);
            }
        }
    SubMesh whole;
    whole.name = "sphere";
    whole.triangleCount = m.triangles.size();
    m.subMeshes.push_back(whole);
    return m;
}

// A ring layer at v 0.6..0.7 across the front, on chainDocument's sphere (centre kO).
Document ringDocument() {
    Document d = test::chainDocument();
    Shape s;
    Outline o;
    for (const auto& [u, v] : std::vector<std::pair<double, double>>{{0.3, 0.6}, {0.7, 0.6}, {0.7, 0.7}, {0.3, 0.7}})
        o.points.push_back({{u, v}, 1.0, false});
    s.outlines.push_back(o);
    d.setParams("a", {{"shape", s}, {"alpha_view", 1.0}, {"beta_view", 1.0}, {"dv_min", -0.5}, {"dv_max", 0.5}});
    return d;
}

render::PickInputs inputsFor(const Evaluated& ev, const MeshData& mesh) {
    render::PickInputs in;
    in.mesh = &mesh;
    in.sphere = ev.sphere;
    in.scene = ev.scene;
    in.gamma = ev.shading.gamma;
    in.maskHeight = 256;
    return in;
}

}  // namespace

// The ray through the image's centre hits the sphere's near side, its normal towards the eye.
TEST(HighlightPick, RayAndSurface) {
    const MeshData mesh = sphereMesh(kO, 1.0, 48, 96);
    const glm::dvec3 eye = kO + glm::dvec3(0.0, 0.0, 5.0);
    const glm::dmat4 view = glm::lookAt(eye, kO, glm::dvec3(0.0, 1.0, 0.0));
    const glm::dmat4 proj = glm::perspective(glm::radians(30.0), 4.0 / 3.0, 0.1, 100.0);
    const render::Ray ray = render::rayThroughPixel(proj, view, {0.0, 0.0});
    EXPECT_NEAR(glm::length(ray.direction - glm::dvec3(0.0, 0.0, -1.0)), 0.0, 1e-9);
    const auto hit = render::intersectMesh(mesh, ray);
    ASSERT_TRUE(hit);
    EXPECT_NEAR(hit->distance + glm::length(ray.origin - eye), 4.0, 2e-3);   // the flat facets sit inside the sphere
    EXPECT_GT(hit->normal.z, 0.999);
    // Faces wound the other way are seen from behind: the renderer shades them with the
    // normal flipped (two-sided hair cards), and so does the pick.
    const auto back = render::intersectMesh(sphereMesh(kO, 1.0, 48, 96, true), ray);
    ASSERT_TRUE(back);
    EXPECT_LT(back->normal.z, -0.999);
    EXPECT_FALSE(render::intersectMesh(mesh, render::rayThroughPixel(proj, view, {0.95, 0.95})));
}

// Under a pixel on the ring, the pick names the layer, its canvas point is the blended
// normal's, and the anchor is the spot in the drawn shape: shifted back by (du, dv) and
// through the layer's operations it lands on that canvas point.
TEST(HighlightPick, FindsTheLayerAndWhereItWasDrawn) {
    const MeshData mesh = sphereMesh(kO, 1.0, 64, 128);
    for (const bool ops : {false, true}) {
        SCOPED_TRACE(ops ? "with rotate" : "plain");
        Document d = ringDocument();
        if (ops) {
            d.disconnect({"a", "layer", "sphere", "layers"});
            d.addNode("turn", "rotate");
            d.setParams("turn", {{"angle", 30.0}, {"pivot_u", 0.5}, {"pivot_v", 0.65}});
            d.connect({"a", "layer", "turn", "layer"});
            d.connect({"turn", "layer", "sphere", "layers"});
        }
        const glm::dvec3 eye = kO + glm::dvec3(1.5, 1.2, 4.2);
        d.scene.camera.eye = eye;
        d.scene.light = Light::directional({-0.3, -0.5, -0.8});
        const Evaluated ev = evaluate(d);
        const glm::dmat4 view = glm::lookAt(eye, kO, glm::dvec3(0.0, 1.0, 0.0));
        const glm::dmat4 proj = glm::perspective(glm::radians(30.0), 1.0, 0.1, 100.0);
        LayerMaskCache masks;
        const render::PickInputs in = inputsFor(ev, mesh);
        const Offset s = computeOffset(ev.sphere.layers[0].motion, ev.scene.eye, ev.scene.light, ev.sphere.origin);
        const std::vector<ResolvedOp> resolved = resolveOps(ev.sphere.layers[0], s);
        int picked = 0, missed = 0;
        for (int y = -20; y <= 20; ++y)
            for (int x = -20; x <= 20; ++x) {
                const glm::dvec2 ndc(x / 40.0, y / 40.0);
                const render::HighlightPick p = render::pickHighlight(in, render::rayThroughPixel(proj, view, ndc), masks);
                if (!p.hit) continue;
                // γ = 1: the direction is the pseudonormal (p − O)/|p − O| (the lookup runs it in float).
                EXPECT_NEAR(glm::length(p.uv - uvFromDirection(glm::normalize(p.hit->point - kO))), 0.0, 1e-5);
                if (!p.layer) {
                    ++missed;
                    continue;
                }
                ++picked;
                EXPECT_EQ(p.layer->name, "a");
                EXPECT_GE(p.layer->coverage, 0.1f);
                EXPECT_NEAR(p.layer->offset.du, s.du, 1e-12);
                const glm::dvec2 moved = p.layer->anchor + glm::dvec2(s.du, s.dv);
                const glm::dvec2 back = resolved.empty() ? moved : forwardPoint(resolved, moved);
                EXPECT_NEAR(back.x - std::floor(back.x - p.uv.x + 0.5) - p.uv.x, 0.0, 1e-4);
                EXPECT_NEAR(back.y, p.uv.y, 1e-4);
                // The anchor lies in (or at the soft edge of) the drawn ring.
                EXPECT_GT(p.layer->anchor.x, 0.25);
                EXPECT_LT(p.layer->anchor.x, 0.75);
            }
        EXPECT_GT(picked, 30);
        EXPECT_GT(missed, 300);
    }
}

// Off the mesh the canvas point still follows the cursor (towards the ray's closest
// approach to O), and a hit on a sub-mesh that doesn't carry the highlight (not the one
// chosen, not in a character's hair list) picks nothing.
TEST(HighlightPick, OffTheHairAndOtherSubMeshes) {
    MeshData mesh = sphereMesh(kO, 1.0, 32, 64);
    const Evaluated ev = evaluate(ringDocument());
    const glm::dvec3 eye = kO + glm::dvec3(0.0, 0.0, 5.0);
    const glm::dmat4 view = glm::lookAt(eye, kO, glm::dvec3(0.0, 1.0, 0.0));
    const glm::dmat4 proj = glm::perspective(glm::radians(30.0), 1.0, 0.1, 100.0);
    render::PickInputs in = inputsFor(ev, mesh);
    const render::HighlightPick off = render::lookupUnderRay(in, render::rayThroughPixel(proj, view, {0.9, 0.0}));
    EXPECT_FALSE(off.hit);
    EXPECT_NEAR(off.uv.y, 0.5, 1e-9);
    EXPECT_GT(off.uv.x, 0.5);   // to the viewer's right: +X, u towards 0.75
    EXPECT_LT(off.uv.x, 0.75);
    in.highlightSubMesh = 1;   // not this one
    LayerMaskCache masks;
    const render::HighlightPick other = render::pickHighlight(in, render::rayThroughPixel(proj, view, {0.0, 0.05}), masks);
    ASSERT_TRUE(other.hit);
    EXPECT_FALSE(other.onHighlightSurface);
    EXPECT_FALSE(other.layer);
    // A character's hair list chooses as the frame does (carriesHighlight): a sub-mesh off
    // the list is not the highlight's surface, one on it is.
    in.highlightSubMesh.reset();
    in.highlightSubMeshes = {1, 2};
    EXPECT_FALSE(render::lookupUnderRay(in, render::rayThroughPixel(proj, view, {0.0, 0.05})).onHighlightSurface);
    in.highlightSubMeshes = {2, 0};
    EXPECT_TRUE(render::lookupUnderRay(in, render::rayThroughPixel(proj, view, {0.0, 0.05})).onHighlightSurface);
}
