// Animation in the document: channels and their curves, evaluation at (fractional) frames,
// scene tracks (orbit camera, model transform, world -> model-local), imported scenes, and
// preset version 2 (loading, round trips, every bad-input class on its JSON path).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <glm/gtc/matrix_transform.hpp>

#include "glint/graph/document.hpp"
#include "glint/graph/evaluate.hpp"
#include "glint/graph/preset.hpp"
#include "glint/graph/scene.hpp"
#include "graph_test_support.hpp"
#include "test_support.hpp"

using namespace glint;
using ::testing::HasSubstr;
using Json = nlohmann::ordered_json;
namespace fs = std::filesystem;

namespace {

constexpr double kEps = 1e-12;

std::string readText(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

fs::path animatedSample() { return test::sourceResourceDir() / "presets" / "angel_ring_animated.json"; }

// The minimal preset as version 2.
Json minimalV2() {
    Json j = Json::parse(readText(test::dataDir() / "presets" / "minimal.json"));
    j["version"] = 2;
    return j;
}

std::vector<Diagnostic> problemsOf(const Json& j) {
    try {
        (void)presetFromJson(j.dump(2), "test.json");
    } catch (const InputError& e) {
        return e.diagnostics();
    }
    return {};
}

std::string describe(const std::vector<Diagnostic>& ds) {
    std::string s;
    for (const auto& d : ds) s += "\n  " + d.format();
    return s.empty() ? "\n  (no diagnostics)" : s;
}

// The only diagnostic is at exactly `where` and contains `text`, and names the file.
::testing::AssertionResult only(const std::vector<Diagnostic>& ds, const std::string& where, const std::string& text) {
    if (ds.size() != 1) return ::testing::AssertionFailure() << "expected one diagnostic, got:" << describe(ds);
    if (ds[0].file != "test.json" || ds[0].where != where || ds[0].message.find(text) == std::string::npos) {
        return ::testing::AssertionFailure() << "expected '" << where << "' with '" << text << "', got:" << describe(ds);
    }
    return ::testing::AssertionSuccess();
}

using test::refusal;

Shape square(double u0, double v0, double size) {
    Shape s;
    s.outlines.push_back({{{{u0, v0}}, {{u0 + size, v0}}, {{u0 + size, v0 + size}}, {{u0, v0 + size}}}});
    return s;
}

Curve curveOf(std::initializer_list<std::pair<double, double>> keys, Interpolation interp = Interpolation::Bezier,
              Extrapolation before = Extrapolation::Constant, Extrapolation after = Extrapolation::Constant) {
    std::vector<Key> ks;
    for (const auto& [t, v] : keys) {
        Key k;
        k.time = t;
        k.value = v;
        k.interpolation = interp;
        ks.push_back(k);
    }
    return Curve::fromKeys(ks, before, after);
}

// highlight "a" -> guide_sphere "sphere" -> toon_shading "shade".
Document chain() {
    Document d = test::chainDocument();
    d.setParam("a", "shape", square(0.4, 0.6, 0.1));
    return d;
}

EvalContext at(double frame) {
    EvalContext ctx;
    ctx.frame = frame;
    return ctx;
}

void expectNear(const glm::dvec3& a, const glm::dvec3& b, double eps = 1e-9) {
    EXPECT_NEAR(a.x, b.x, eps);
    EXPECT_NEAR(a.y, b.y, eps);
    EXPECT_NEAR(a.z, b.z, eps);
}

}  // namespace

// --- channels ---------------------------------------------------------------------------

TEST(AnimationChannels, ListsEveryNumericScalar) {
    const Document d = chain();
    const auto hl = d.channels("a");
    for (const char* c : {"alpha_view", "alpha_light", "beta_view", "beta_light", "dv_min", "dv_max", "intensity",
                          "softness", "color.r", "color.g", "color.b", "shape#1.u", "shape#4.v",   // points by id
                          "shape#4.weight"}) {
        EXPECT_NE(std::find(hl.begin(), hl.end(), c), hl.end()) << c;
    }
    EXPECT_EQ(std::find(hl.begin(), hl.end(), "blend"), hl.end());
    EXPECT_EQ(hl.size(), 8u + 3u + 4u * 3u);
    EXPECT_EQ(d.channels("sphere"), (std::vector<std::string>{"center.x", "center.y", "center.z"}));
    const auto shade = d.channels("shade");
    EXPECT_EQ(shade.front(), "gamma");
    EXPECT_NE(std::find(shade.begin(), shade.end(), "lit_color.g"), shade.end());
    const auto scene = d.channels(kSceneOwner);
    for (const char* c : {"camera.eye.x", "light.direction.y", "model.translation.z", "model.rotation.y", "model.scale.x"}) {
        EXPECT_NE(std::find(scene.begin(), scene.end(), c), scene.end()) << c;
    }
}

TEST(AnimationChannels, CheckNamesTheProblem) {
    Document d = chain();
    EXPECT_FALSE(d.checkChannel("a", "shape[0].points[3].u").has_value());
    EXPECT_THAT(d.checkChannel("a", "alpha_veiw").value_or(""), HasSubstr("did you mean 'alpha_view'?"));
    EXPECT_THAT(d.checkChannel("a", "blend").value_or(""), HasSubstr("can't be animated"));
    EXPECT_THAT(d.checkChannel("a", "color.x").value_or(""), HasSubstr("color.r, .g or .b"));
    EXPECT_THAT(d.checkChannel("a", "color").value_or(""), HasSubstr("per component"));
    EXPECT_THAT(d.checkChannel("a", "alpha_view.x").value_or(""), HasSubstr("no channel"));
    EXPECT_THAT(d.checkChannel("a", "shape[0].points[4].u").value_or(""), HasSubstr("outline 0 has no point 4 (it has 4)"));
    EXPECT_THAT(d.checkChannel("a", "shape[1].points[0].u").value_or(""), HasSubstr("no outline 1"));
    EXPECT_THAT(d.checkChannel("a", "shape[0].points[0].w").value_or(""), HasSubstr(".u, .v or .weight"));
    EXPECT_THAT(d.checkChannel("nope", "gamma").value_or(""), HasSubstr("no node 'nope'"));
    EXPECT_THAT(d.checkChannel(kSceneOwner, "camera.orbit.azimuth").value_or(""), HasSubstr("no \"orbit\""));
    EXPECT_THAT(d.checkChannel(kSceneOwner, "light.position.x").value_or(""), HasSubstr("the light is directional"));
    EXPECT_THAT(d.checkChannel(kSceneOwner, "camera.target.x").value_or(""), HasSubstr("static camera target"));
    EXPECT_THAT(d.checkChannel(kSceneOwner, "model.rotatoin.y").value_or(""), HasSubstr("did you mean 'model.rotation.y'?"));
}

TEST(AnimationChannels, SetGetKeyAndRemoveCurves) {
    Document d = chain();
    EXPECT_EQ(d.curve("a", "alpha_view"), nullptr);
    EXPECT_EQ(d.channelValue("a", "alpha_view", 7.0), 0.0);   // the static default
    d.setParam("a", "alpha_view", 0.25);
    EXPECT_EQ(d.keyAtFrame("a", "alpha_view", 1.0), 0u);      // keys the current (static) value
    EXPECT_EQ(d.setKey("a", "alpha_view", 11.0, 1.0), 1u);
    ASSERT_NE(d.curve("a", "alpha_view"), nullptr);
    EXPECT_EQ(d.curve("a", "alpha_view")->size(), 2u);
    EXPECT_EQ(d.channelValue("a", "alpha_view", 1.0), 0.25);
    EXPECT_EQ(d.channelValue("a", "alpha_view", 11.0), 1.0);
    EXPECT_EQ(d.setKey("a", "alpha_view", 11.0, 0.5), 1u);    // replaces the key at 11
    EXPECT_EQ(d.curve("a", "alpha_view")->key(1).value, 0.5);
    EXPECT_EQ(d.staticValue("a", "alpha_view"), 0.25);
    EXPECT_EQ(d.frameRange(), (FrameRange{1, 11}));           // the keys' extent
    EXPECT_TRUE(d.isAnimated());
    EXPECT_TRUE(d.removeCurve("a", "alpha_view"));
    EXPECT_FALSE(d.removeCurve("a", "alpha_view"));
    EXPECT_FALSE(d.isAnimated());
    EXPECT_EQ(d.frameRange(), (FrameRange{1, 1}));

    // Values are range-checked per key; unknown channels refused.
    Diagnostic r = refusal([&] { d.setKey("shade", "gamma", 5.0, 1.5); });
    EXPECT_EQ(r.where, "shade.gamma");
    EXPECT_THAT(r.message, HasSubstr("must be in [0, 1], got 1.5"));
    r = refusal([&] { d.setCurve("a", "color.g", curveOf({{1, 0.5}, {5, -1}})); });
    EXPECT_THAT(r.message, HasSubstr("key 1 (frame 5): color[1]: must be >= 0"));
    r = refusal([&] { d.setCurve("a", "shape[0].points[9].u", curveOf({{1, 0.5}})); });
    EXPECT_THAT(r.message, HasSubstr("has no point 9"));
    r = refusal([&] { d.setKey(kSceneOwner, "model.scale.x", 1.0, 0.0); });
    EXPECT_THAT(r.message, HasSubstr("must not be 0"));
    d.setCurve("a", "shape[0].points[3].u", curveOf({{1, 0.4}, {9, 0.45}}));
    d.setCurve("a", "color.g", Curve());   // an empty curve: not animated
    EXPECT_EQ(d.curve("a", "color.g"), nullptr);

    // A shape that drops an animated point is refused until its curve goes.
    r = refusal([&] {
        Shape tri = square(0.4, 0.6, 0.1);
        tri.outlines[0].points.pop_back();
        d.setParam("a", "shape", tri);
    });
    EXPECT_EQ(r.where, "a.shape");
    EXPECT_THAT(r.message, HasSubstr("point #4 is animated ('shape#4.u')"));
    EXPECT_THAT(refusal([&] { d.resetParam("a", "shape"); }).message, HasSubstr("remove its curves first"));
    d.setFps(30);
    EXPECT_EQ(d.fps(), 30.0);
    EXPECT_THAT(refusal([&] { d.setFps(0.0); }).message, HasSubstr("fps must be"));
    EXPECT_THAT(refusal([&] { d.setFps(std::nan("")); }).message, HasSubstr("fps must be"));
    EXPECT_THAT(refusal([&] { d.setFrameRange(FrameRange{10, 2}); }).message, HasSubstr("after the end"));
    d.setFrameRange(FrameRange{1, 48});
    EXPECT_EQ(d.frameRange(), (FrameRange{1, 48}));
}

// --- evaluation -------------------------------------------------------------------------

TEST(AnimationEvaluate, GivesTheCurvesValuesAtIntegerAndFractionalFrames) {
    Document d = chain();
    d.setParam("a", "alpha_light", 0.125);   // static: stays as it is
    const Curve alpha = curveOf({{1, 0.0}, {10, 1.0}, {20, 0.5}});
    const Curve gamma = curveOf({{1, 1.0}, {20, 0.25}}, Interpolation::Linear);
    const Curve green = curveOf({{1, 0.2}, {20, 0.8}});
    const Curve pointU = curveOf({{1, 0.4}, {20, 0.45}});
    const Curve centreX = curveOf({{1, -0.1}, {20, 0.1}});
    d.setCurve("a", "alpha_view", alpha);
    d.setCurve("shade", "gamma", gamma);
    d.setCurve("a", "color.g", green);
    d.setCurve("a", "shape[0].points[2].u", pointU);
    d.setCurve("sphere", "center.x", centreX);
    for (double t : {1.0, 7.0, 10.0, 12.5, 19.75, 20.0, 30.0}) {
        SCOPED_TRACE(t);
        const Evaluated e = evaluate(d, at(t));
        EXPECT_EQ(e.frame, t);
        const LayerSpec& l = e.sphere.layers.at(0);
        EXPECT_EQ(l.motion.alphaView, alpha.evaluate(t));
        EXPECT_EQ(l.motion.alphaLight, 0.125);
        EXPECT_EQ(e.shading.gamma, gamma.evaluate(t));
        EXPECT_EQ(l.color, glm::dvec3(1.0, green.evaluate(t), 1.0));
        EXPECT_EQ(l.shape.outlines[0].points[2].uv.x, pointU.evaluate(t));
        EXPECT_EQ(l.shape.outlines[0].points[2].uv.y, 0.7);   // v stays static
        EXPECT_EQ(l.shape.outlines[0].points[1].uv.x, 0.5);
        EXPECT_EQ(e.sphere.origin, glm::dvec3(centreX.evaluate(t), 1.5, 0.0));
    }
    EXPECT_NEAR(evaluate(d, at(12.5)).shading.gamma, 1.0 - 0.75 * 11.5 / 19.0, kEps);
    // Without a frame: the document's frame.
    d.frame = 10;
    EXPECT_EQ(evaluate(d).sphere.layers[0].motion.alphaView, 1.0);
    EXPECT_EQ(evaluate(d).frame, 10.0);
    // An animated component of an unset centre starts from the mesh's bbox centre.
    d.resetParam("sphere", "center");
    EvalContext ctx = at(20.0);
    ctx.defaultOrigin = glm::dvec3(5, 6, 7);
    EXPECT_EQ(evaluate(d, ctx).sphere.origin, glm::dvec3(0.1, 6, 7));
}

TEST(AnimationEvaluate, NothingAnimatedGivesTheStaticValues) {
    Document d = chain();
    d.setParam("a", "alpha_view", 0.75);
    d.scene.camera.eye = {1, 2, 3};
    const Evaluated e1 = evaluate(d, at(1.0));
    const Evaluated e2 = evaluate(d, at(99.5));
    EXPECT_EQ(e1.sphere.layers[0].motion.alphaView, 0.75);
    EXPECT_EQ(e2.sphere.layers[0].motion.alphaView, 0.75);
    EXPECT_EQ(e2.scene.eye, glm::dvec3(1, 2, 3));
    EXPECT_EQ(e2.scene.light.direction, glm::dvec3(0, -1, -1));   // passed through, not renormalised
}

TEST(AnimationEvaluate, RejectsValuesOutOfRangeAtAFrame) {
    Document d = chain();
    d.setParam("shade", "gamma", 0.5);
    // Linear extrapolation carries gamma past 1 after frame 20.
    d.setCurve("shade", "gamma", curveOf({{10, 0.5}, {20, 1.0}}, Interpolation::Linear, Extrapolation::Constant,
                                         Extrapolation::Linear));
    EXPECT_NO_THROW((void)evaluate(d, at(20.0)));
    EvalContext ctx = at(30.0);
    ctx.file = "shot.json";
    const Diagnostic g = refusal([&] { (void)evaluate(d, ctx); });
    EXPECT_EQ(g.file, "shot.json");
    EXPECT_EQ(g.where, "nodes[2].animation.gamma");
    EXPECT_EQ(g.message, "toon_shading 'shade': gamma at frame 30: must be in [0, 1], got 1.5");
    d.removeCurve("shade", "gamma");

    d.setParams("a", {{"dv_min", -0.2}, {"dv_max", 0.2}});
    d.setCurve("a", "dv_min", curveOf({{1, -0.2}, {10, 0.4}}, Interpolation::Linear));
    EXPECT_NO_THROW((void)evaluate(d, at(5.5)));
    const Diagnostic dv = refusal([&] { (void)evaluate(d, at(9.5)); });
    EXPECT_EQ(dv.where, "nodes[0].animation.dv_min");
    EXPECT_THAT(dv.message, HasSubstr("highlight 'a': dv_min ("));
    EXPECT_THAT(dv.message, HasSubstr("is greater than dv_max (0.2) at frame 9.5"));
    d.removeCurve("a", "dv_min");

    d.setCurve("a", "color.b", curveOf({{1, 0.5}, {2, 0.0}}, Interpolation::Linear, Extrapolation::Constant,
                                       Extrapolation::Linear));
    const Diagnostic c = refusal([&] { (void)evaluate(d, at(3.0)); });
    EXPECT_EQ(c.where, "nodes[0].animation.color.b");
    EXPECT_THAT(c.message, HasSubstr("color[2] at frame 3: must be >= 0, got -0.5"));
    EXPECT_EQ(refusal([&] { (void)evaluate(d, at(std::nan(""))); }).where, "frame");
}

// --- scene tracks -----------------------------------------------------------------------

TEST(AnimationScene, OrbitCameraPositionAtFrames) {
    Document d = chain();
    d.scene.camera.target = glm::dvec3(0, 1.6, 0);
    d.scene.camera.orbit = Orbit{0.0, 0.0, 4.5};
    d.setCurve(kSceneOwner, "camera.orbit.azimuth", curveOf({{1, 0.0}, {11, 90.0}}, Interpolation::Linear));
    expectNear(evaluate(d, at(1.0)).sceneState.worldEye, {0, 1.6, 4.5});
    expectNear(evaluate(d, at(6.0)).scene.eye, {4.5 * std::sqrt(0.5), 1.6, 4.5 * std::sqrt(0.5)});
    expectNear(evaluate(d, at(11.0)).scene.eye, {4.5, 1.6, 0.0});   // azimuth 90: the +X side
    d.setCurve(kSceneOwner, "camera.orbit.elevation", curveOf({{1, 90.0}}));
    expectNear(evaluate(d, at(3.0)).scene.eye, {0, 6.1, 0});          // straight above
    EXPECT_EQ(orbitEye({0, 0, 0}, Orbit{-90.0, 0.0, 2.0}).x, -2.0);
    EXPECT_THAT(refusal([&] { d.setKey(kSceneOwner, "camera.orbit.distance", 2.0, 0.0); }).message,
                HasSubstr("key 0 (frame 2): the orbit distance must be > 0"));
    d.setCurve(kSceneOwner, "camera.orbit.distance", curveOf({{1, 1.0}, {2, 0.5}}, Interpolation::Linear,
                                                             Extrapolation::Constant, Extrapolation::Linear));
    EXPECT_NO_THROW((void)evaluate(d, at(2.5)));
    const Diagnostic r = refusal([&] { (void)evaluate(d, at(3.0)); });
    EXPECT_EQ(r.where, "scene.animation.camera.orbit.distance");
    EXPECT_THAT(r.message, HasSubstr("at frame 3: the orbit distance must be > 0, got 0"));
}

TEST(AnimationScene, HeadTurnedLeftSeesTheFrontCameraOnItsRightSide) {
    // The head turns by +90 degrees about Y: its front (+Z) now faces world +X. A camera in
    // front of the world origin (+Z) then sees the head's -X side (the character's right),
    // so in the model-local frame the eye is on -X, at azimuth -90 degrees.
    Document d = chain();
    d.scene.camera.eye = {0, 0, 5};
    d.scene.light = Light::directional({0, 0, -1});   // travelling from the front, world
    d.setCurve(kSceneOwner, "model.rotation.y", curveOf({{1, 0.0}, {11, 90.0}}, Interpolation::Linear));
    Evaluated e = evaluate(d, at(1.0));
    expectNear(e.scene.eye, {0, 0, 5});
    e = evaluate(d, at(11.0));
    expectNear(e.sceneState.worldEye, {0, 0, 5});
    expectNear(e.scene.eye, {-5, 0, 0});
    EXPECT_NEAR(std::atan2(e.scene.eye.x, e.scene.eye.z), -std::numbers::pi / 2, 1e-12);
    // The light turns the other way round the head too: inverse rotation of its direction.
    EXPECT_EQ(e.scene.light.kind, Light::Kind::Directional);
    expectNear(e.scene.light.direction, {1, 0, 0});
    expectNear(glm::dvec3(e.sceneState.model * glm::dvec4(0, 0, 1, 0)), {1, 0, 0});   // local front -> world +X
    // Half way: 45 degrees.
    expectNear(evaluate(d, at(6.0)).scene.eye, {-5 * std::sqrt(0.5), 0, 5 * std::sqrt(0.5)});

    // Translation and scale: the eye goes through the whole inverse affine map, a
    // directional light only through the inverse linear part (renormalised).
    d.scene.model.translation = {0, 1.5, 0};
    d.scene.model.scale = {2, 2, 2};
    d.scene.light = Light::directional({0, 0, -2});
    e = evaluate(d, at(11.0));
    expectNear(e.scene.eye, {-2.5, -0.75, 0});
    expectNear(e.scene.light.direction, {2, 0, 0});
    d.scene.light = Light::point({0, 1.5, 4});
    expectNear(evaluate(d, at(11.0)).scene.light.position, {-2, 0, 0});
}

TEST(AnimationScene, ModelMatricesComposeAndDecompose) {
    const ModelTransform t{{1, 2, 3}, {10, -35, 170}, {2, 0.5, 1.5}};
    const glm::dmat4 m = modelMatrix(t);
    const ModelTransform back = decomposeModelMatrix(m);
    expectNear(back.translation, t.translation);
    expectNear(back.rotation, t.rotation, 1e-9);
    expectNear(back.scale, t.scale);
    // Euler XYZ: about X first, then Y, then Z.
    const glm::dmat3 r = eulerXyzMatrix({90, 90, 0});
    expectNear(r * glm::dvec3(0, 1, 0), {1, 0, 0}, 1e-12);   // Y -> (X by 90) Z -> (Y by 90) X
    glm::dmat4 sheared(1.0);
    sheared[1][0] = 0.3;
    const Diagnostic s = refusal([&] { (void)decomposeModelMatrix(sheared, "frame 3"); });
    EXPECT_EQ(s.where, "frame 3");
    EXPECT_THAT(s.message, HasSubstr("shear"));
    const ModelTransform mirrored = decomposeModelMatrix(glm::scale(glm::dmat4(1.0), glm::dvec3(-1, 1, 1)));
    expectNear(mirrored.scale, {-1, 1, 1});
    expectNear(mirrored.rotation, {0, 0, 0});
}

TEST(AnimationScene, ApplyImportedSceneKeysEverySample) {
    ImportedScene in;
    auto modelAt = [](int f) {
        glm::dmat4 m = glm::translate(glm::dmat4(1.0), glm::dvec3(0, 1, 0.1 * f));
        m = glm::rotate(m, glm::radians(170.0 + 10.0 * (f - 5)), glm::dvec3(0, 0, 1));   // crosses 180 degrees
        return glm::scale(m, glm::dvec3(2.0));
    };
    for (int f = 5; f <= 8; ++f) {
        SceneSample s;
        s.frame = f;
        s.eye = {0.5 * f, 1.6, 5};
        s.target = {0, 1.6, 0};
        s.up = {0, 1, 0};
        s.light = Light::directional({-0.1 * f, -1, -1});
        s.model = modelAt(f);
        in.samples.push_back(s);
    }
    Document d = chain();
    d.scene.camera.orbit = Orbit{};   // replaced by eye/target/up
    d.scene.camera.target = glm::dvec3(0);
    d.setCurve(kSceneOwner, "camera.orbit.azimuth", curveOf({{1, 0.0}}));
    applyImportedScene(d, in);
    EXPECT_EQ(d.frameRange(), (FrameRange{5, 8}));
    EXPECT_EQ(d.frame, 5);
    EXPECT_FALSE(d.scene.camera.orbit.has_value());
    EXPECT_FALSE(d.scene.animation.contains("camera.orbit.azimuth"));
    const Curve* ex = d.curve(kSceneOwner, "camera.eye.x");
    ASSERT_NE(ex, nullptr);
    ASSERT_EQ(ex->size(), 4u);
    for (const Key& k : ex->keys()) EXPECT_EQ(k.interpolation, Interpolation::Linear);
    EXPECT_EQ(ex->evaluate(6.5), 3.25);
    // Rotation unwrapped across 180: 170, 180, 190, 200 (not -170 ...).
    const Curve* ry = d.curve(kSceneOwner, "model.rotation.z");
    ASSERT_NE(ry, nullptr);
    EXPECT_NEAR(ry->key(0).value, 170.0, 1e-9);
    EXPECT_NEAR(ry->key(3).value, 200.0, 1e-9);
    EXPECT_NEAR(ry->evaluate(6.5), 185.0, 1e-9);
    EXPECT_NEAR(d.curve(kSceneOwner, "model.scale.z")->evaluate(7.0), 2.0, 1e-12);
    // At a sample frame the local eye and light are those of the sample's inverse matrix.
    for (int f = 5; f <= 8; ++f) {
        const SceneSample& s = in.samples[static_cast<std::size_t>(f - 5)];
        const Evaluated e = evaluate(d, at(f));
        expectNear(e.sceneState.worldEye, s.eye);
        expectNear(e.scene.eye, glm::dvec3(glm::inverse(s.model) * glm::dvec4(s.eye, 1.0)), 1e-9);
        const glm::dvec3 local = glm::inverse(glm::dmat3(s.model)) * s.light->direction;
        expectNear(e.scene.light.direction, glm::normalize(local) * glm::length(s.light->direction), 1e-9);
        expectNear(*e.sceneState.target, glm::dvec3(glm::inverse(s.model) * glm::dvec4(s.target, 1.0)), 1e-9);
    }
    // A preset round trip keeps the imported tracks.
    EXPECT_EQ(presetFromJson(presetToJson(d), "memory"), d);

    // Shear in one sample: refused, naming the frame.
    ImportedScene bad = in;
    bad.samples[2].model[1][0] += 0.2;
    Document d2 = chain();
    const Diagnostic r = refusal([&] { applyImportedScene(d2, bad); });
    EXPECT_EQ(r.where, "frame 7");
    EXPECT_THAT(r.message, HasSubstr("shear"));
    EXPECT_THAT(refusal([&] { applyImportedScene(d2, ImportedScene{}); }).message, HasSubstr("no samples"));
    bad = in;
    bad.samples[1].light.reset();
    EXPECT_THAT(refusal([&] { applyImportedScene(d2, bad); }).message, HasSubstr("in some samples"));
}

// --- presets, version 2 -----------------------------------------------------------------

TEST(AnimationPreset, AnimatedSampleLoadsAndEvaluates) {
    const fs::path path = animatedSample();
    const Document doc = loadPreset(path);
    EXPECT_EQ(doc.fps(), 24.0);
    EXPECT_EQ(doc.frameRange(), (FrameRange{1, 48}));
    EXPECT_EQ(doc.mesh, "hair_sample.obj");
    EXPECT_FALSE(doc.findNode("sphere")->params.contains("center"));
    EXPECT_TRUE(validatePreset(path).empty()) << describe(validatePreset(path));
    EvalContext ctx;
    ctx.defaultOrigin = glm::dvec3(0, 1.6, 0);   // stands in for the mesh's bbox centre
    ctx.file = path.string();
    const glm::dvec3 target(0, 1.6, 0);
    const double el = 8.0 * std::numbers::pi / 180.0;
    struct Expect {
        double frame, alpha, gamma, azimuth;
    };
    for (const Expect& x : {Expect{1.0, 1.0, 1.0, -90.0}, Expect{24.5, 0.5, 0.6, 0.0}, Expect{48.0, 1.0, 1.0, 90.0}}) {
        SCOPED_TRACE(x.frame);
        ctx.frame = x.frame;
        const Evaluated e = evaluate(doc, ctx);
        EXPECT_EQ(e.sphere.layers.at(0).motion.alphaView, x.alpha);
        EXPECT_EQ(e.shading.gamma, x.gamma);
        EXPECT_EQ(e.sphere.layers[0].motion.dvMax, 0.25);   // static values as in angel_ring.json
        const double az = x.azimuth * std::numbers::pi / 180.0;
        expectNear(e.scene.eye, target + 4.5 * glm::dvec3(std::cos(el) * std::sin(az), std::sin(el), std::cos(el) * std::cos(az)));
        EXPECT_GT(e.scene.eye.y, 1.6);   // slightly above the head
    }
    // The light swings from front-left to front-right (seen from the front).
    ctx.frame = 1.0;
    const glm::dvec3 l1 = -evaluate(doc, ctx).scene.light.direction;
    ctx.frame = 48.0;
    const glm::dvec3 l48 = -evaluate(doc, ctx).scene.light.direction;
    EXPECT_LT(l1.x, 0.0);
    EXPECT_GT(l48.x, 0.0);
    EXPECT_GT(l1.z, 0.0);
    EXPECT_GT(l48.z, 0.0);
    // The shape is the angel ring's.
    const Document ring = loadPreset(test::sourceResourceDir() / "presets" / "angel_ring.json");
    EXPECT_EQ(doc.findNode("ring")->params, ring.findNode("ring")->params);
    // Canonical form: saving gives the file back byte for byte.
    EXPECT_EQ(presetToJson(doc), readText(path));
}

TEST(AnimationPreset, VersionOneFilesLoadUnchanged) {
    const Document d = loadPreset(test::dataDir() / "presets" / "minimal.json");
    EXPECT_EQ(d.fps(), 24.0);
    EXPECT_FALSE(d.isAnimated());
    EXPECT_FALSE(d.explicitFrameRange().has_value());
    EXPECT_EQ(d.frameRange(), (FrameRange{1, 1}));
    EXPECT_EQ(d.scene.model, ModelTransform{});
    EXPECT_EQ(presetVersionFor(d), 1);
    EXPECT_THAT(presetToJson(d), HasSubstr("\"version\": 1,"));
    // The same document written as version 2 (it uses nothing new) is equal.
    EXPECT_EQ(presetFromJson(minimalV2().dump(), "m"), d);
    // Version 2 fields are refused in a version 1 file.
    Json j = minimalV2();
    j["version"] = 1;
    j["fps"] = 30;
    EXPECT_TRUE(only(problemsOf(j), "fps", "new in version 2"));
    j.erase("fps");
    j["nodes"][0]["animation"] = Json::object();
    EXPECT_TRUE(only(problemsOf(j), "nodes[0].animation", "new in version 2"));
}

TEST(AnimationPreset, VersionTwoRoundTrips) {
    Document d = chain();
    d.name = "round trip";
    d.setFps(29.97);
    d.setFrameRange(FrameRange{-5, 100});
    d.scene.camera.target = glm::dvec3(0, 1.6, 0);
    d.scene.camera.up = glm::dvec3(0, 1, 0.1);
    d.scene.camera.orbit = Orbit{-30, 12.5, 4.5};
    d.scene.model = ModelTransform{{0, 0.1, 0}, {0, 15, 0}, {1, 1, 1}};
    d.scene.light = Light::point({1, 2, 3});
    std::vector<Key> keys(4);
    keys[0] = {1, 0.1, Interpolation::Constant, TangentMode::Auto, {}, {}};
    keys[1] = {10, 0.7, Interpolation::Bezier, TangentMode::Free, {-2, -0.1}, {3, 0.15}};
    keys[2] = {12.5, 0.2, Interpolation::Bezier, TangentMode::Broken, {-1, 0.3}, {0.5, 0}};
    keys[3] = {30, 1.0 / 3.0, Interpolation::Linear, TangentMode::Auto, {}, {}};
    d.setCurve("a", "alpha_view", Curve::fromKeys(keys, Extrapolation::Cycle, Extrapolation::CycleWithOffset));
    d.setCurve("a", "shape[0].points[3].weight", curveOf({{1, 1.0}, {20, 0.5}}));
    d.setCurve("a", "color.r", curveOf({{1, 1.0}, {20, 0.5}}, Interpolation::Linear));
    d.setCurve("sphere", "center.y", curveOf({{1, 1.5}, {20, 1.6}}));
    d.setCurve(kSceneOwner, "camera.orbit.azimuth", curveOf({{1, -30.0}, {48, 330.0}}, Interpolation::Linear));
    d.setCurve(kSceneOwner, "light.position.x", curveOf({{1, 1.0}, {48, -1.0}}));
    d.setCurve(kSceneOwner, "model.rotation.y", curveOf({{1, 15.0}, {48, -15.0}}));
    const std::string text = presetToJson(d);
    EXPECT_THAT(text, HasSubstr("\"version\": 2,"));
    EXPECT_THAT(text, HasSubstr("\"fps\": 29.97,"));
    EXPECT_THAT(text, HasSubstr("\"frame_range\": [-5, 100],"));
    EXPECT_THAT(text, HasSubstr("[20, 0.5]"));
    EXPECT_THAT(text, HasSubstr(R"({"time": 1, "value": 0.1, "interpolation": "constant"})"));
    EXPECT_THAT(text, HasSubstr(R"("before": "cycle")"));
    EXPECT_THAT(text, HasSubstr(R"("shape[0].points[3].weight": {)"));
    const Document back = presetFromJson(text, "memory");
    EXPECT_EQ(back, d);
    EXPECT_EQ(presetToJson(back), text);
    const fs::path dir = test::scratchDir("animation_round_trip");
    savePreset(d, dir / "shot.json");
    EXPECT_EQ(loadPreset(dir / "shot.json"), d);
    for (double t : {-3.0, 1.0, 11.0, 12.75, 47.5, 60.0}) {
        EXPECT_EQ(back.channelValue("a", "alpha_view", t), d.channelValue("a", "alpha_view", t)) << t;
    }
}

TEST(AnimationPreset, BadInputHasTheExactJsonPath) {
    auto withCurve = [](const std::string& node, const std::string& channel, const Json& curve) {
        Json j = minimalV2();
        const int i = node == "spot" ? 0 : node == "sphere" ? 1 : 2;
        j["nodes"][static_cast<std::size_t>(i)]["animation"][channel] = curve;
        return j;
    };
    auto keysOf = [](Json keys) { return Json{{"keys", std::move(keys)}}; };
    const std::string av = "nodes[0].animation.alpha_view";

    EXPECT_TRUE(only(problemsOf(withCurve("spot", "alpha_view", keysOf(Json::parse("[[1, 0], [5, 1], [5, 2]]")))),
                     av + ".keys[2]", "two keys at time 5 (keys[1] and keys[2])"));
    EXPECT_TRUE(only(problemsOf(withCurve("spot", "alpha_view", keysOf(Json::parse("[[1, 0], [0, 1]]")))),
                     av + ".keys[1][0]", "is before the previous key's 1"));
    EXPECT_TRUE(only(problemsOf(withCurve("spot", "alpha_veiw", keysOf(Json::parse("[[1, 0]]")))),
                     "nodes[0].animation.alpha_veiw", "did you mean 'alpha_view'?"));
    EXPECT_TRUE(only(problemsOf(withCurve("spot", "shape[0].points[4].u", keysOf(Json::parse("[[1, 0.5]]")))),
                     "nodes[0].animation.shape[0].points[4].u", "outline 0 has no point 4 (it has 4)"));
    EXPECT_TRUE(only(problemsOf(withCurve("spot", "blend", keysOf(Json::parse("[[1, 0]]")))),
                     "nodes[0].animation.blend", "can't be animated"));
    EXPECT_TRUE(only(problemsOf(withCurve("shade", "gamma", keysOf(Json::parse("[[1, 1], [10, 1.5]]")))),
                     "nodes[2].animation.gamma.keys[1][1]", "gamma: must be in [0, 1], got 1.5"));
    EXPECT_TRUE(only(problemsOf(withCurve("spot", "alpha_view", keysOf(Json::parse(R"([{"time": 1, "value": 0, "interpolation": "linaer"}])")))),
                     av + ".keys[0].interpolation", "unknown interpolation 'linaer' (did you mean 'linear'?)"));
    EXPECT_TRUE(only(problemsOf(withCurve("spot", "alpha_view", keysOf(Json::parse(R"([{"time": 1, "value": 0, "tangent": "brokne"}])")))),
                     av + ".keys[0].tangent", "unknown tangent 'brokne' (did you mean 'broken'?)"));
    Json c = keysOf(Json::parse("[[1, 0]]"));
    c["after"] = "cycel";
    EXPECT_TRUE(only(problemsOf(withCurve("spot", "alpha_view", c)), av + ".after",
                     "unknown extrapolation 'cycel' (did you mean 'cycle'?)"));
    c = keysOf(Json::parse("[[1, 0]]"));
    c["befor"] = "cycle";
    EXPECT_TRUE(only(problemsOf(withCurve("spot", "alpha_view", c)), av + ".befor", "did you mean 'before'?"));
    EXPECT_TRUE(only(problemsOf(withCurve("spot", "alpha_view", keysOf(Json::parse(R"([{"time": 1, "value": 0, "tangent": "free", "left": [1, 0]}])")))),
                     av + ".keys[0].left", "left handle points forward in time"));
    EXPECT_TRUE(only(problemsOf(withCurve("spot", "alpha_view", keysOf(Json::parse(R"([{"time": 1, "value": 0, "tangent": "broken", "right": [-1, 0]}])")))),
                     av + ".keys[0].right", "right handle points back in time"));
    EXPECT_TRUE(only(problemsOf(withCurve("spot", "alpha_view", keysOf(Json::parse(R"([{"time": 1, "value": 0, "right": [1, 0]}])")))),
                     av + ".keys[0].right", "an auto key's handles are computed"));
    EXPECT_TRUE(only(problemsOf(withCurve("spot", "alpha_view", keysOf(Json::parse(R"([{"time": 1}])")))),
                     av + ".keys[0]", "missing field 'value'"));
    EXPECT_TRUE(only(problemsOf(withCurve("spot", "alpha_view", keysOf(Json::parse("[[1, 0, 2]]")))),
                     av + ".keys[0]", "expected [time, value]"));
    EXPECT_TRUE(only(problemsOf(withCurve("spot", "alpha_view", keysOf(Json::array()))), av + ".keys",
                     "at least one key"));
    EXPECT_TRUE(only(problemsOf(withCurve("spot", "alpha_view", Json::object())), av, "missing field 'keys'"));
    // Non-finite numbers: the parser's path.
    std::string text = withCurve("spot", "alpha_view", keysOf(Json::parse("[[1, 0], [2, 7]]"))).dump();
    text.replace(text.find("[2,7]"), 5, "[2,1e999]");
    try {
        (void)presetFromJson(text, "test.json");
        ADD_FAILURE() << "expected an InputError";
    } catch (const InputError& e) {
        EXPECT_TRUE(only(e.diagnostics(), av + ".keys[1][1]", "out of range (not a finite double)"));
    }

    Json j = minimalV2();
    j["fps"] = 0;
    EXPECT_TRUE(only(problemsOf(j), "fps", "fps must be > 0"));
    j["fps"] = -24;
    EXPECT_TRUE(only(problemsOf(j), "fps", "fps must be > 0"));
    j = minimalV2();
    j["frame_range"] = Json::array({48, 1});
    EXPECT_TRUE(only(problemsOf(j), "frame_range", "reversed: start 48 is after end 1"));
    j["frame_range"] = Json::array({1, 2.5});
    EXPECT_TRUE(only(problemsOf(j), "frame_range[1]", "expected an integer"));
    j["frame_range"] = Json::array({1});
    EXPECT_TRUE(only(problemsOf(j), "frame_range", "expected [start, end]"));

    // Scene.
    j = minimalV2();
    j["scene"]["animation"]["camera.eye.q"] = keysOf(Json::parse("[[1, 0]]"));
    EXPECT_TRUE(only(problemsOf(j), "scene.animation.camera.eye.q", "did you mean 'camera.eye.x'?"));
    j = minimalV2();
    j["scene"]["animation"]["light.position.x"] = keysOf(Json::parse("[[1, 0]]"));
    EXPECT_TRUE(only(problemsOf(j), "scene.animation.light.position.x", "the light is directional"));
    j = minimalV2();
    j["scene"]["animation"]["model.scale.y"] = keysOf(Json::parse("[[1, 1], [2, 0]]"));
    EXPECT_TRUE(only(problemsOf(j), "scene.animation.model.scale.y.keys[1][1]", "must not be 0"));
    j = minimalV2();
    j["scene"]["camera"] = Json{{"orbit", Json{{"azimuth", 10}}}};
    EXPECT_TRUE(only(problemsOf(j), "scene.camera", "missing field 'target'"));
    j["scene"]["camera"] = Json{{"eye", Json::array({0, 0, 1})}, {"target", Json::array({0, 0, 0})},
                                {"orbit", Json{{"distance", -1}}}};
    const auto ds = problemsOf(j);
    EXPECT_EQ(ds.size(), 2u) << describe(ds);
    EXPECT_TRUE(std::any_of(ds.begin(), ds.end(), [](const Diagnostic& d) { return d.where == "scene.camera.eye"; }));
    EXPECT_TRUE(std::any_of(ds.begin(), ds.end(), [](const Diagnostic& d) {
        return d.where == "scene.camera.orbit.distance" && d.message.find("> 0") != std::string::npos;
    }));
    j = minimalV2();
    j["scene"]["model"] = Json{{"scale", Json::array({1, 0, 1})}};
    EXPECT_TRUE(only(problemsOf(j), "scene.model.scale[1]", "must not be 0"));
    j["scene"]["model"] = Json{{"rotatoin", Json::array({0, 0, 0})}};
    EXPECT_TRUE(only(problemsOf(j), "scene.model.rotatoin", "did you mean 'rotation'?"));

    // Loads, but dv_min passes dv_max at some frame of the range: validate names the frame.
    j = withCurve("spot", "dv_min", keysOf(Json::parse(R"([{"time": 1, "value": -0.25, "interpolation": "linear"}, [20, 0.5]])")));
    j["frame_range"] = Json::array({1, 20});
    const fs::path dir = test::scratchDir("animation_validate");
    std::ofstream(dir / "dv.json") << j.dump(2);
    const auto vs = validatePreset(dir / "dv.json");
    ASSERT_EQ(vs.size(), 1u) << describe(vs);
    EXPECT_EQ(vs[0].where, "nodes[0].animation.dv_min");
    EXPECT_THAT(vs[0].message, HasSubstr("is greater than dv_max (0.25) at frame 14"));
}
