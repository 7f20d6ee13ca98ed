// Stable point ids (docs/animation.md, "Point ids"): curves of shape points follow their
// point through inserts and deletes, presets keep the ids (version 3) and older presets
// load unchanged, and an edit made on the animated shape at a frame splits into the
// static shape and the animated values (splitShapeEdit).
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "glint/error.hpp"
#include "glint/graph/document.hpp"
#include "glint/graph/edit_ops.hpp"
#include "glint/graph/evaluate.hpp"
#include "glint/graph/preset.hpp"
#include "graph_test_support.hpp"

using namespace glint;
using ::testing::HasSubstr;
using ::testing::Not;

namespace {

Shape square(double u0, double v0, double size) {
    Shape s;
    s.outlines.push_back({{{{u0, v0}}, {{u0 + size, v0}}, {{u0 + size, v0 + size}}, {{u0, v0 + size}}}});
    return s;
}

Curve linear(double t0, double v0, double t1, double v1) {
    std::vector<Key> ks(2);
    ks[0].time = t0;
    ks[0].value = v0;
    ks[1].time = t1;
    ks[1].value = v1;
    for (auto& k : ks) k.interpolation = Interpolation::Linear;
    return Curve::fromKeys(ks);
}

using test::refusal;

std::vector<std::uint32_t> ids(const Shape& s) {
    std::vector<std::uint32_t> out;
    for (const auto& o : s.outlines)
        for (const auto& p : o.points) out.push_back(p.id);
    return out;
}

const Shape& shapeOf(const Document& d, const std::string& node) {
    return std::get<Shape>(d.findNode(node)->params.at("shape"));
}

// highlight "a" with a square; point 3 (id 4) animated in u over frames 1..20.
Document animatedSquare() {
    Document d = test::chainDocument();
    d.setParam("a", "shape", square(0.4, 0.6, 0.1));
    d.setCurve("a", "shape[0].points[3].u", linear(1, 0.40, 20, 0.46));
    return d;
}

std::vector<Diagnostic> problems(const std::string& text) {
    return validatePresetText(text, "test.json");
}

std::string presetWithPoints(int version, const std::string& points, const std::string& animation = "") {
    return R"({"format": "glint-preset", "version": )" + std::to_string(version) +
           R"(, "nodes": [{"id": "a", "type": "highlight", "params": {"shape": [{"points": )" + points + "}]}" +
           (animation.empty() ? "" : R"(, "animation": )" + animation) +
           R"(}, {"id": "sphere", "type": "guide_sphere", "params": {"center": [0, 1.5, 0]}, "inputs": {"layers": ["a"]}}]})";
}

}  // namespace

TEST(PointIds, ShapesWithoutIdsAreNumberedInOrderAndCurvesAreKeptById) {
    const Document d = animatedSquare();
    EXPECT_EQ(ids(shapeOf(d, "a")), (std::vector<std::uint32_t>{1, 2, 3, 4}));
    // The name by place is stored (and listed) by id; both names find the curve.
    EXPECT_TRUE(d.findNode("a")->animation.contains("shape#4.u"));
    EXPECT_FALSE(d.findNode("a")->animation.contains("shape[0].points[3].u"));
    EXPECT_EQ(d.curve("a", "shape[0].points[3].u"), d.curve("a", "shape#4.u"));
    EXPECT_EQ(d.canonicalChannel("a", "shape[0].points[3].v"), "shape#4.v");
    const auto listed = d.channels("a");
    EXPECT_NE(std::find(listed.begin(), listed.end(), "shape#4.weight"), listed.end());
    EXPECT_THAT(d.checkChannel("a", "shape#9.u").value_or(""), HasSubstr("the shape has no point with id 9"));
    EXPECT_THAT(d.checkChannel("a", "shape#x.u").value_or(""), HasSubstr("shape#<point id>.u"));
    EXPECT_THAT(d.checkChannel("a", "shape#0.u").value_or(""), HasSubstr("shape#<point id>.u"));
}

TEST(PointIds, InsertingAPointBeforeAnAnimatedPointKeepsTheCurveOnIt) {
    Document d = animatedSquare();
    Shape s = shapeOf(d, "a");
    ControlPoint fresh;
    fresh.uv = {0.45, 0.58};
    s.outlines[0].points.insert(s.outlines[0].points.begin(), fresh);   // id 0: new
    d.setParam("a", "shape", s);
    // The new point gets the next free id; the animated point is now at place 4.
    EXPECT_EQ(ids(shapeOf(d, "a")), (std::vector<std::uint32_t>{5, 1, 2, 3, 4}));
    EXPECT_EQ(d.canonicalChannel("a", "shape[0].points[4].u"), "shape#4.u");
    EXPECT_EQ(d.curve("a", "shape[0].points[0].u"), nullptr);   // the new point isn't animated
    const Curve expected = linear(1, 0.40, 20, 0.46);
    for (double t : {1.0, 7.5, 20.0}) {
        EvalContext ctx;
        ctx.frame = t;
        const Evaluated e = evaluate(d, ctx);
        const Shape& drawn = e.sphere.layers.at(0).shape;
        EXPECT_EQ(drawn.outlines[0].points[4].uv.x, expected.evaluate(t)) << t;
        EXPECT_EQ(drawn.outlines[0].points[0].uv.x, 0.45) << t;
        EXPECT_EQ(drawn.outlines[0].points[3].uv.x, 0.5) << t;   // the old place 3: not animated
        EXPECT_EQ(d.shapeAt("a", t)->outlines[0].points[4].uv.x, expected.evaluate(t));
    }
}

TEST(PointIds, DeletingAnAnimatedPointIsRefusedAndOtherDeletesKeepTheCurve) {
    Document d = animatedSquare();
    Shape withoutAnimated = shapeOf(d, "a");
    withoutAnimated.outlines[0].points.erase(withoutAnimated.outlines[0].points.begin() + 3);
    const Diagnostic r = refusal([&] { d.setParam("a", "shape", withoutAnimated); });
    EXPECT_EQ(r.where, "a.shape");
    EXPECT_THAT(r.message, HasSubstr("point #4 is animated ('shape#4.u')"));
    EXPECT_THAT(r.message, HasSubstr("remove its curves first"));
    EXPECT_EQ(ids(shapeOf(d, "a")), (std::vector<std::uint32_t>{1, 2, 3, 4}));   // unchanged

    // A pentagon: delete its first point; the curve stays on #4, now at place 2.
    Shape five = shapeOf(d, "a");
    ControlPoint extra;
    extra.uv = {0.45, 0.75};
    five.outlines[0].points.push_back(extra);
    d.setParam("a", "shape", five);
    five = shapeOf(d, "a");
    five.outlines[0].points.erase(five.outlines[0].points.begin());
    d.setParam("a", "shape", five);
    EXPECT_EQ(ids(shapeOf(d, "a")), (std::vector<std::uint32_t>{2, 3, 4, 5}));
    EXPECT_EQ(d.canonicalChannel("a", "shape[0].points[2].u"), "shape#4.u");
    EXPECT_NE(d.curve("a", "shape#4.u"), nullptr);
}

TEST(PointIds, PresetsKeepIdsFromVersionThreeAndStayAtVersionTwoWithoutThem) {
    Document d = animatedSquare();
    // Ids 1..n in order: nothing to store, the file is the version 2 one.
    std::string text = presetToJson(d);
    EXPECT_THAT(text, HasSubstr(R"("version": 2)"));
    EXPECT_THAT(text, HasSubstr(R"("shape[0].points[3].u")"));
    EXPECT_THAT(text, Not(HasSubstr(R"("id": 1)")));
    EXPECT_EQ(presetFromJson(text), d);

    // After an insert before the animated point the ids are stored, and the curves by id.
    Shape s = shapeOf(d, "a");
    ControlPoint fresh;
    fresh.uv = {0.45, 0.58};
    s.outlines[0].points.insert(s.outlines[0].points.begin(), fresh);
    d.setParam("a", "shape", s);
    text = presetToJson(d);
    EXPECT_THAT(text, HasSubstr(R"("version": 3)"));
    EXPECT_THAT(text, HasSubstr(R"({"id": 5, "u": 0.45, "v": 0.58})"));
    EXPECT_THAT(text, HasSubstr(R"("shape#4.u")"));
    const Document back = presetFromJson(text);
    EXPECT_EQ(back, d);   // geometry, curves and ids
    EXPECT_EQ(ids(shapeOf(back, "a")), (std::vector<std::uint32_t>{5, 1, 2, 3, 4}));
    EXPECT_EQ(presetToJson(back), text);
    for (double t : {1.0, 10.0, 20.0}) {
        EvalContext ctx;
        ctx.frame = t;
        EXPECT_EQ(evaluate(back, ctx).sphere.layers.at(0).shape, evaluate(d, ctx).sphere.layers.at(0).shape) << t;
    }
    // Documents differing only in ids are different documents.
    Document renumbered = d;
    Shape plain = square(0.4, 0.6, 0.1);
    plain.outlines[0].points.insert(plain.outlines[0].points.begin(), fresh);
    renumbered.removeCurve("a", "shape#4.u");
    Document same = renumbered;
    renumbered.setParam("a", "shape", plain);   // ids 1..5 now
    EXPECT_EQ(shapeOf(renumbered, "a"), shapeOf(same, "a"));
    EXPECT_FALSE(renumbered == same);
}

TEST(PointIds, PresetErrorsNameThePlace) {
    // One diagnostic, at `where`, saying `text`.
    const auto expectOne = [](const std::string& preset, const std::string& where, const std::string& text) {
        const auto p = problems(preset);
        ASSERT_EQ(p.size(), 1u) << preset;
        EXPECT_EQ(p[0].where, where);
        EXPECT_THAT(p[0].message, HasSubstr(text));
    };
    const std::string triangle = "[[0.4, 0.6], [0.5, 0.6], [0.5, 0.7]]";
    // A point id in a version 2 file, and a channel named by id there.
    expectOne(presetWithPoints(2, R"([{"id": 1, "u": 0.4, "v": 0.6}, [0.5, 0.6], [0.5, 0.7]])"),
              "nodes[0].params.shape[0].points[0].id", "new in version 3");
    expectOne(presetWithPoints(2, triangle, R"({"shape#1.u": {"keys": [[1, 0.4]]}})"), "nodes[0].animation.shape#1.u",
              "new in version 3");
    // Version 3: a duplicate id, an id out of range, a missing id, the same channel twice.
    expectOne(presetWithPoints(3, R"([{"id": 2, "u": 0.4, "v": 0.6}, [0.5, 0.6], {"id": 2, "u": 0.5, "v": 0.7}])"),
              "nodes[0].params.shape[0].points[2]", "point id 2 is used twice (first at [0].points[0])");
    expectOne(presetWithPoints(3, R"([{"id": 0, "u": 0.4, "v": 0.6}, [0.5, 0.6], [0.5, 0.7]])"),
              "nodes[0].params.shape[0].points[0].id", "[1, 1000000000]");
    expectOne(presetWithPoints(3, triangle, R"({"shape#9.u": {"keys": [[1, 0.4]]}})"), "nodes[0].animation.shape#9.u",
              "no point with id 9");
    expectOne(presetWithPoints(3, triangle, R"({"shape#2.u": {"keys": [[1, 0.5]]}, "shape[0].points[1].u": {"keys": [[1, 0.5]]}})"),
              "nodes[0].animation.shape[0].points[1].u", "the same channel as 'shape#2.u'");
    // Points without an id in a version 3 file take the next free ids, in order.
    const Document d = presetFromJson(presetWithPoints(3, R"([{"id": 7, "u": 0.4, "v": 0.6}, [0.5, 0.6], [0.5, 0.7]])"));
    EXPECT_EQ(ids(shapeOf(d, "a")), (std::vector<std::uint32_t>{7, 8, 9}));
}

TEST(PointIds, AnEditOfTheAnimatedShapeSplitsIntoStaticShapeAndAnimatedValues) {
    Document d = animatedSquare();
    const double frame = 10.0;
    const Shape before = *d.shapeAt("a", frame);
    ASSERT_NE(before.outlines[0].points[3].uv.x, 0.40);   // animated: not the static value
    Shape edited = before;
    for (auto& p : edited.outlines[0].points) p.uv += glm::dvec2(0.01, 0.02);   // move everything
    ControlPoint fresh;
    fresh.uv = {0.45, 0.58};
    edited.outlines[0].points.insert(edited.outlines[0].points.begin(), fresh);
    const ShapeEditAtFrame split = splitShapeEdit(d, "a", before, edited);
    // Point #4's u is animated: it keeps its static value, the moved value is for its curve.
    ASSERT_EQ(split.animated.size(), 1u);
    EXPECT_EQ(split.animated[0].first, "shape#4.u");
    EXPECT_DOUBLE_EQ(split.animated[0].second, before.outlines[0].points[3].uv.x + 0.01);
    const auto& pts = split.staticShape.outlines[0].points;
    ASSERT_EQ(pts.size(), 5u);
    EXPECT_EQ(pts[0].id, 0u);                       // new
    EXPECT_EQ(pts[4].uv.x, 0.40);                   // animated u: static value kept
    EXPECT_DOUBLE_EQ(pts[4].uv.y, 0.7 + 0.02);      // its v isn't animated: moved
    EXPECT_DOUBLE_EQ(pts[1].uv.x, 0.4 + 0.01);
    // An edit that leaves the animated value as shown changes no curve.
    Shape vOnly = before;
    vOnly.outlines[0].points[3].uv.y += 0.01;
    EXPECT_TRUE(splitShapeEdit(d, "a", before, vOnly).animated.empty());

    // setStaticValues: points, numbers and components at once; refuses a bad value whole.
    d.setStaticValues("a", {{"shape#2.v", 0.65}, {"alpha_view", 0.25}, {"color.g", 0.5}});
    EXPECT_EQ(shapeOf(d, "a").outlines[0].points[1].uv.y, 0.65);
    EXPECT_EQ(std::get<double>(*d.param("a", "alpha_view")), 0.25);
    EXPECT_EQ(std::get<glm::dvec3>(*d.param("a", "color")).y, 0.5);
    const Document kept = d;
    EXPECT_THROW(d.setStaticValues("a", {{"alpha_view", 0.5}, {"shape#2.u", 1e9}}), InputError);
    EXPECT_EQ(d, kept);
}
