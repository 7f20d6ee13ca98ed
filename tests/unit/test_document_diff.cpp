// What an edit changed (glint/graph/document_diff.hpp) and the shared mask store
// (glint/bake/layer_masks.hpp): what the Studio's panels redraw from.
#include <gtest/gtest.h>

#include "glint/bake/layer_masks.hpp"
#include "glint/graph/document_diff.hpp"
#include "glint/graph/evaluate.hpp"
#include "graph_test_support.hpp"

using namespace glint;

namespace {

Shape square(double u0, double v0, double size) {
    Outline o;
    for (const glm::dvec2 p : {glm::dvec2(u0, v0), glm::dvec2(u0 + size, v0), glm::dvec2(u0 + size, v0 + size),
                               glm::dvec2(u0, v0 + size)})
        o.points.push_back({p, 1.0, false});
    return Shape{{o}};
}

}  // namespace

TEST(DocumentDiff, SameDocumentsChangeNothing) {
    const Document d = test::chainDocument();
    const DocumentChange c = diffDocuments(d, d);
    EXPECT_TRUE(c.empty());
    EXPECT_FALSE(c.changesHighlight());
    EXPECT_FALSE(c.changesCurves());
    EXPECT_FALSE(c.onlyMoved());
}

TEST(DocumentDiff, AParameterEditNamesTheNodeAndTheParameterOnly) {
    const Document before = test::chainDocument();
    Document after = before;
    after.setParam("a", "shape", ParamValue(square(0.4, 0.5, 0.1)));
    const DocumentChange c = diffDocuments(before, after);
    EXPECT_FALSE(c.structure);
    EXPECT_FALSE(c.scene);
    EXPECT_FALSE(c.timing);
    EXPECT_EQ(c.nodes, (std::set<std::string>{"a"}));
    EXPECT_EQ(c.params, (std::set<std::pair<std::string, std::string>>{{"a", "shape"}}));
    EXPECT_TRUE(c.curves.empty());
    EXPECT_TRUE(c.moved.empty());
    EXPECT_TRUE(c.changesHighlight());
    EXPECT_FALSE(c.changesCurves());
    EXPECT_TRUE(c.touchesNode("a"));
    EXPECT_FALSE(c.touchesNode("sphere"));
    // Back to the default counts too.
    const DocumentChange back = diffDocuments(after, before);
    EXPECT_EQ(back.params, c.params);
}

TEST(DocumentDiff, KeysAndSceneCurvesAreNamedByOwnerAndChannel) {
    const Document before = test::chainDocument();
    Document after = before;
    after.setKey("a", "alpha_view", 5.0, 0.5);
    after.setKey(std::string(kSceneOwner), "camera.eye.x", 3.0, 2.0);
    const DocumentChange c = diffDocuments(before, after);
    EXPECT_FALSE(c.structure);
    EXPECT_TRUE(c.scene);
    EXPECT_EQ(c.curves, (std::set<std::pair<std::string, std::string>>{{"a", "alpha_view"}, {"", "camera.eye.x"}}));
    EXPECT_TRUE(c.changesCurves());
    EXPECT_TRUE(c.params.empty());
}

TEST(DocumentDiff, MovingANodeIsOnlyAMove) {
    const Document before = test::chainDocument();
    Document after = before;
    after.setPosition("sphere", glm::dvec2(100.0, 40.0));
    const DocumentChange c = diffDocuments(before, after);
    EXPECT_TRUE(c.onlyMoved());
    EXPECT_EQ(c.moved, (std::set<std::string>{"sphere"}));
    EXPECT_FALSE(c.changesHighlight());
    EXPECT_FALSE(c.changesCurves());
}

TEST(DocumentDiff, NodesAndConnectionsAreStructure) {
    const Document before = test::chainDocument();
    Document added = before;
    added.addNode("b", "highlight");
    DocumentChange c = diffDocuments(before, added);
    EXPECT_TRUE(c.structure);
    EXPECT_TRUE(c.nodes.count("b"));
    EXPECT_TRUE(c.changesHighlight());
    c = diffDocuments(added, before);   // removed
    EXPECT_TRUE(c.structure);
    EXPECT_TRUE(c.nodes.count("b"));

    Document wired = added;
    wired.connect({"b", "layer", "sphere", "layers"});
    c = diffDocuments(added, wired);
    EXPECT_TRUE(c.structure);
    EXPECT_TRUE(c.nodes.empty());   // no node's own content changed

    // The order of one input's connections is structure; connections of different inputs
    // listed in another interleaving are not a change (Document::operator==).
    Document reordered = before;
    reordered.addNode("b", "highlight");
    reordered.connect({"b", "layer", "sphere", "layers"}, 0);
    EXPECT_TRUE(diffDocuments(wired, reordered).structure);

    Document out = before;
    out.output = "shade";
    EXPECT_TRUE(diffDocuments(before, out).structure);
}

TEST(DocumentDiff, TimingAndMetadata) {
    const Document before = test::chainDocument();
    Document after = before;
    after.setFps(30.0);
    DocumentChange c = diffDocuments(before, after);
    EXPECT_TRUE(c.timing);
    EXPECT_TRUE(c.changesCurves());   // the ruler's range and frame rate
    after = before;
    after.name = "renamed";
    c = diffDocuments(before, after);
    EXPECT_TRUE(c.metadata);
    EXPECT_FALSE(c.changesHighlight());
    EXPECT_FALSE(c.empty());
    EXPECT_TRUE(DocumentChange::everything().changesHighlight());
    EXPECT_TRUE(DocumentChange::everything().touchesNode("anything"));
}

TEST(MaskStore, OneRasterizationPerShapeSoftnessAndHeight) {
    MaskStore store(std::size_t{64} << 20);
    const Shape a = square(0.2, 0.4, 0.1);
    const MaskStore::Held first = store.get(a, 0.01, 256);
    const MaskStore::Held again = store.get(a, 0.01, 256);
    EXPECT_EQ(store.rasterizations(), 1u);
    EXPECT_EQ(first.mask.get(), again.mask.get());
    EXPECT_EQ(first.revision, again.revision);
    EXPECT_EQ(first.mask->width, 512);
    EXPECT_EQ(first.mask->height, 256);
    // Each of softness, height and shape is part of the key.
    EXPECT_NE(store.get(a, 0.02, 256).revision, first.revision);
    EXPECT_NE(store.get(a, 0.01, 512).revision, first.revision);
    EXPECT_NE(store.get(square(0.21, 0.4, 0.1), 0.01, 256).revision, first.revision);
    EXPECT_EQ(store.rasterizations(), 4u);
    // The same mask as rasterizeMask gives.
    MaskOptions mo;
    mo.width = 512;
    mo.height = 256;
    mo.softness = 0.01;
    const MaskRaster direct = rasterizeMask(a, mo);
    EXPECT_EQ(first.mask->rowBegin, direct.rowBegin);
    EXPECT_EQ(first.mask->values, direct.values);
}

TEST(MaskStore, KeepsHeldMasksAndDropsTheLeastRecentlyUsedOverItsBudget) {
    MaskStore none;   // budget 0: only what someone holds
    {
        const MaskStore::Held held = none.get(square(0.1, 0.4, 0.1), 0.0, 128);
        none.get(square(0.3, 0.4, 0.1), 0.0, 128);   // not held: dropped at the next insertion
        none.get(square(0.5, 0.4, 0.1), 0.0, 128);
        EXPECT_LE(none.size(), 2u);
        EXPECT_EQ(none.get(square(0.1, 0.4, 0.1), 0.0, 128).revision, held.revision);   // held: kept
    }
    const MaskStore::Held one = none.get(square(0.1, 0.4, 0.1), 0.0, 128);
    const std::size_t bytes = one.mask->values.size() * sizeof(float);
    MaskStore small(3 * bytes);
    const std::uint64_t r1 = small.get(square(0.1, 0.4, 0.1), 0.0, 128).revision;
    small.get(square(0.2, 0.4, 0.1), 0.0, 128);
    small.get(square(0.3, 0.4, 0.1), 0.0, 128);
    small.get(square(0.1, 0.4, 0.1), 0.0, 128);   // used again: now the most recent
    small.get(square(0.4, 0.4, 0.1), 0.0, 128);   // over budget: 0.2 goes
    EXPECT_LE(small.bytesHeld(), 3 * bytes);
    EXPECT_EQ(small.get(square(0.1, 0.4, 0.1), 0.0, 128).revision, r1);
    const std::uint64_t before = small.rasterizations();
    small.get(square(0.2, 0.4, 0.1), 0.0, 128);
    EXPECT_EQ(small.rasterizations(), before + 1);
}

TEST(MaskStore, LayerCachesSharingAStoreRasterizeOnce) {
    // Two users (the Studio's UV canvas and preview) of one store.
    auto store = std::make_shared<MaskStore>(std::size_t{64} << 20);
    LayerMaskCache preview(store), other(store);
    SphereSpec sphere;
    LayerSpec layer;
    layer.name = "ring";
    layer.shape = square(0.4, 0.6, 0.2);
    layer.softness = 0.005;
    sphere.layers.push_back(layer);
    const SceneSpec scene;
    const auto p1 = preview.prepare(sphere, scene, 256);
    EXPECT_EQ(preview.rasterizedLastCall(), 1);
    const auto p2 = other.prepare(sphere, scene, 256);
    EXPECT_EQ(other.rasterizedLastCall(), 0);
    ASSERT_EQ(p1.size(), 1u);
    ASSERT_EQ(p2.size(), 1u);
    EXPECT_EQ(p1[0].mask, p2[0].mask);
    EXPECT_EQ(p1[0].revision, p2[0].revision);
    EXPECT_EQ(store->get(layer.shape, layer.softness, 256).revision, p1[0].revision);
    EXPECT_EQ(store->rasterizations(), 1u);
    // A private cache's masks are its own.
    LayerMaskCache own;
    own.prepare(sphere, scene, 256);
    EXPECT_EQ(own.rasterizedLastCall(), 1);
    EXPECT_EQ(store->rasterizations(), 1u);
}
