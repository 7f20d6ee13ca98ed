// Poses of a highlight layer and the fit of its motion weights from them
// (glint/graph/pose.hpp, glint/graph/pose_fit.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include <nlohmann/json.hpp>

#include "glint/bake/layer_ops.hpp"
#include "glint/graph/document_diff.hpp"
#include "glint/graph/evaluate.hpp"
#include "glint/graph/pose_fit.hpp"
#include "glint/graph/preset.hpp"
#include "pose_test_support.hpp"

using namespace glint;

using namespace glint::test;

// Poses made by known weights are fitted back to them, through operations, point and
// directional lights, shapes past the seam, and whatever the layer's weights were.
TEST(PoseFit, KnownWeightsAreFittedBack) {
    for (const bool ops : {false, true}) {
        for (const std::array<double, 4>& known : {std::array<double, 4>{0.7, 0.3, 0.6, 0.2}, std::array<double, 4>{0.0, 1.0, 0.35, 0.9},
                                                   std::array<double, 4>{1.0, 0.0, 1.0, 0.0}}) {
            Document d = ringDocument(ops);
            setPoses(d, fourViews(), known);
            d.setParams("a", {{"alpha_view", 0.2}, {"alpha_light", 0.9}, {"beta_view", 0.0}, {"beta_light", 0.5}});
            const PoseFit fit = fitPoses(d, "a", {});
            for (std::size_t i = 0; i < 4; ++i) EXPECT_NEAR(fit.weights[i], known[i], 1e-4) << "ops " << ops << " weight " << i;
            EXPECT_LT(fit.rms, 1e-6);
            EXPECT_GT(fit.rmsBefore, 0.01);
            ASSERT_EQ(fit.residuals.size(), 4u);
            for (const PoseResidual& r : fit.residuals) EXPECT_LT(r.distance, 1e-6);
            EXPECT_TRUE(fit.notes.empty()) << fit.notes.front();
            // Applied, the layer now puts every pose's spot where it was posed.
            applyPoseFit(d, fit);
            for (const PoseResidual& r : poseResiduals(d, "a", {})) EXPECT_LT(r.distance, 1e-6);
        }
    }
}

// Two poses are enough (four unknowns, two per axis), from two views with different lights.
TEST(PoseFit, TwoPosesFromTwoViewsAreEnough) {
    Document d = ringDocument(false);
    std::vector<View> views = fourViews();
    views.resize(2);
    setPoses(d, views, {0.4, 0.5, 0.8, 0.1});
    const PoseFit fit = fitPoses(d, "a", {});
    EXPECT_NEAR(fit.weights[0], 0.4, 1e-4);
    EXPECT_NEAR(fit.weights[1], 0.5, 1e-4);
    EXPECT_NEAR(fit.weights[2], 0.8, 1e-4);
    EXPECT_NEAR(fit.weights[3], 0.1, 1e-4);
}

// Poses that no weights satisfy: the fit is the least-squares answer (no weights in
// [0, 1]^4 on a fine grid and around it do better) and the residual is above zero.
TEST(PoseFit, ContradictoryPosesGiveTheLeastSquaresAnswer) {
    Document d = ringDocument(false);
    const std::vector<View> views = fourViews();
    std::vector<Pose> poses;
    poses.push_back(poseFrom(d, around(kO, views[0].az, views[0].el, 4.0), views[0].light, views[0].anchor, {0.9, 0.1, 0.8, 0.1}));
    poses.push_back(poseFrom(d, around(kO, views[1].az, views[1].el, 4.0), views[1].light, views[1].anchor, {0.1, 0.7, 0.2, 0.6}));
    poses.push_back(poseFrom(d, around(kO, views[2].az, views[2].el, 4.0), views[2].light, views[2].anchor, {0.5, 0.5, 0.5, 0.5}));
    d.setPoses("a", poses);
    const PoseFit fit = fitPoses(d, "a", {});
    EXPECT_GT(fit.rms, 1e-3);
    const auto objective = [&](const std::array<double, 4>& w) {
        Document t = d;
        t.setParams("a", {{"alpha_view", w[0]}, {"alpha_light", w[1]}, {"beta_view", w[2]}, {"beta_light", w[3]}});
        double sum = 0.0;
        for (const PoseResidual& r : poseResiduals(t, "a", {})) sum += r.distance * r.distance;
        return sum;
    };
    const double best = objective(fit.weights);
    EXPECT_NEAR(best, fit.rms * fit.rms * 3.0, 1e-12);
    // u and v separate: a grid over each pair with the other pair at the fit.
    for (int i = 0; i <= 20; ++i)
        for (int j = 0; j <= 20; ++j) {
            EXPECT_GE(objective({i / 20.0, j / 20.0, fit.weights[2], fit.weights[3]}) + 1e-12, best);
            EXPECT_GE(objective({fit.weights[0], fit.weights[1], i / 20.0, j / 20.0}) + 1e-12, best);
        }
    for (std::size_t k = 0; k < 4; ++k)
        for (const double step : {-1e-3, 1e-3}) {
            std::array<double, 4> w = fit.weights;
            w[k] = std::clamp(w[k] + step, 0.0, 1.0);
            EXPECT_GE(objective(w) + 1e-12, best) << k;
        }
}

// Weights past [0, 1] can't be had: the fit stops at the bound, with a residual.
TEST(PoseFit, WeightsStayInTheUnitBox) {
    Document d = ringDocument(false);
    setPoses(d, fourViews(), {1.4, 0.3, 0.6, -0.3});
    const PoseFit fit = fitPoses(d, "a", {});
    for (const double w : fit.weights) {
        EXPECT_GE(w, 0.0);
        EXPECT_LE(w, 1.0);
    }
    EXPECT_NEAR(fit.weights[0], 1.0, 1e-12);
    EXPECT_NEAR(fit.weights[3], 0.0, 1e-12);
    EXPECT_GT(fit.rms, 1e-3);
}

// One view (however many poses), and fewer than two poses, are refused with why.
TEST(PoseFit, DegenerateSetsAreRefusedWithWhy) {
    Document d = ringDocument(false);
    const glm::dvec3 eye = around(kO, 30.0, 15.0, 4.0);
    const Light light = Light::directional({-0.4, -0.6, -0.7});
    d.setPoses("a", {poseFrom(d, eye, light, {0.5, 0.5}, {0.5, 0.5, 0.5, 0.5})});
    Diagnostic why = test::refusal([&] { fitPoses(d, "a", {}); });
    EXPECT_EQ(why.where, "a.poses");
    EXPECT_NE(why.message.find("has 1 pose: Fit needs at least 2"), std::string::npos) << why.message;
    // The same view twice (other anchors, another distance: the same angles around O).
    d.setPoses("a", {poseFrom(d, eye, light, {0.5, 0.5}, {0.5, 0.5, 0.5, 0.5}),
                     poseFrom(d, kO + 2.0 * (eye - kO), light, {0.2, 0.48}, {0.3, 0.2, 0.1, 0.9})});
    why = test::refusal([&] { fitPoses(d, "a", {}); });
    EXPECT_NE(why.message.find("are from one view"), std::string::npos) << why.message;
    EXPECT_NE(why.message.find("pose it from another view"), std::string::npos) << why.message;
    EXPECT_NE(test::refusal([&] { fitPoses(d, "shade", {}); }).message.find("is a toon_shading node"), std::string::npos);
    setPoses(d, fourViews(), {0.5, 0.5, 0.5, 0.5});
    FitOptions all;
    all.hold = {true, true, true, true};
    EXPECT_NE(test::refusal([&] { fitPoses(d, "a", {}, all); }).message.find("all held"), std::string::npos);
}

// A turntable at one elevation with a fixed light: the u weights are fitted; the v pair
// can't be told apart, so only their combination is, the split kept near the current one.
TEST(PoseFit, WhatThePosesCannotDecideIsKeptAndSaid) {
    Document d = ringDocument(false);
    const Light light = Light::directional({-0.4, -0.6, -0.7});
    std::vector<Pose> poses;
    for (const double az : {-70.0, 0.0, 60.0, 130.0})
        poses.push_back(poseFrom(d, around(kO, az, 12.0, 4.0), light, {0.5, 0.5}, {0.6, 0.4, 0.5, 0.5}));
    d.setPoses("a", poses);
    d.setParams("a", {{"alpha_view", 0.0}, {"alpha_light", 0.0}, {"beta_view", 0.5}, {"beta_light", 0.5}});
    const PoseFit fit = fitPoses(d, "a", {});
    EXPECT_NEAR(fit.weights[0], 0.6, 1e-4);
    EXPECT_NEAR(fit.weights[1], 0.4, 1e-4);
    EXPECT_NEAR(fit.weights[2], 0.5, 1e-4);   // kept: they were already right in combination
    EXPECT_NEAR(fit.weights[3], 0.5, 1e-4);
    EXPECT_LT(fit.rms, 1e-6);
    ASSERT_EQ(fit.notes.size(), 1u);
    EXPECT_NE(fit.notes[0].find("β_v and β_l can't be told apart"), std::string::npos) << fit.notes[0];
    // Held weights stay, the others fit around them.
    FitOptions hold;
    hold.hold = {false, true, false, false};
    d.setParams("a", {{"alpha_light", 0.4}});
    const PoseFit held = fitPoses(d, "a", {}, hold);
    EXPECT_EQ(held.weights[1], 0.4);
    EXPECT_NEAR(held.weights[0], 0.6, 1e-4);
}

// With point weights the points the poses grab get weights of their own: a shape whose
// one end should follow the view less than the other.
TEST(PoseFit, PointWeightsChangeTheShape) {
    Document d = ringDocument(false);
    Shape s = ringShape();
    d.setParams("a", {{"shape", s}});
    const std::vector<View> views = fourViews();
    const std::array<double, 4> w{0.8, 0.2, 0.7, 0.3};
    std::vector<Pose> poses;
    // Left end (point at u -0.2) posed as if its weight were 0.5, right end (1.2) weight 1.
    for (std::size_t i = 0; i < views.size(); ++i) {
        const glm::dvec3 eye = around(kO, views[i].az, views[i].el, 4.0);
        Pose left = poseFrom(d, eye, views[i].light, {-0.2, 0.46}, {w[0] * 0.5, w[1] * 0.5, w[2] * 0.5, w[3] * 0.5});
        Pose right = poseFrom(d, eye, views[i].light, {1.2, 0.54}, w);
        poses.push_back(left);
        poses.push_back(right);
    }
    d.setPoses("a", poses);
    EXPECT_GT(fitPoses(d, "a", {}).rms, 1e-3);   // one weight for all can't do it
    FitOptions o;
    o.pointWeights = true;
    const PoseFit fit = fitPoses(d, "a", {}, o);
    EXPECT_LT(fit.rms, 1e-5);
    ASSERT_EQ(fit.pointWeights.size(), 2u);
    const std::uint32_t leftId = d.shapeAt("a", 1.0)->outlines[0].points[0].id;
    const std::uint32_t rightId = d.shapeAt("a", 1.0)->outlines[0].points[3].id;
    // The weights and α, β trade off (w α is what moves a point): their ratio is fixed.
    EXPECT_NEAR(fit.pointWeights.at(leftId) / fit.pointWeights.at(rightId), 0.5, 1e-4);
    applyPoseFit(d, fit);
    EXPECT_NEAR(d.shapeAt("a", 1.0)->outlines[0].points[0].weight, fit.pointWeights.at(leftId), 1e-12);
}

// applyPoseFit sets static values, and refuses an animated weight without changing anything.
TEST(PoseFit, ApplyRefusesAnimatedWeights) {
    Document d = ringDocument(false);
    setPoses(d, fourViews(), {0.3, 0.3, 0.3, 0.3});
    const PoseFit fit = fitPoses(d, "a", {});
    Document animated = d;
    animated.setKey("a", "alpha_view", 1.0, 0.5);
    const Document before = animated;
    const Diagnostic why = test::refusal([&] { applyPoseFit(animated, fit); });
    EXPECT_EQ(why.where, "a.alpha_view");
    EXPECT_NE(why.message.find("is animated"), std::string::npos);
    EXPECT_TRUE(animated == before);
}

// Poses are saved in the preset and read back equal; a document without poses writes none.
TEST(PosePreset, RoundTripsAndIsVersioned) {
    Document d = ringDocument(true);
    setPoses(d, fourViews(), {0.7, 0.3, 0.6, 0.2});
    std::vector<Pose> poses = d.findNode("a")->poses;
    poses[1].weight = 2.5;
    poses[2].surface = glm::dvec3(0.1, 1.7, 0.4);
    d.setPoses("a", poses);
    const std::string text = presetToJson(d);
    EXPECT_NE(text.find("\"poses\": {"), std::string::npos);
    EXPECT_NE(text.find("\"version\": 1"), std::string::npos);
    const Document back = presetFromJson(text, "p.json");
    EXPECT_EQ(back.findNode("a")->poses, poses);
    EXPECT_TRUE(back == d);
    EXPECT_EQ(presetToJson(back), text);
    EXPECT_EQ(presetToJson(ringDocument(true)).find("poses"), std::string::npos);
    // Poses change no pixel: the diff says which node's poses changed, and nothing else.
    const DocumentChange c = diffDocuments(ringDocument(true), d);
    EXPECT_EQ(c.poses, std::set<std::string>{"a"});
    EXPECT_FALSE(c.changesHighlight());
    EXPECT_FALSE(c.onlyMoved());
}

// A poses object of a later format is kept as read and written back; the preset loads.
TEST(PosePreset, LaterPoseFormatsAreKeptUnread) {
    Document d = ringDocument(false);
    std::string text = presetToJson(d);
    const std::string later = R"("poses": {"version": 7, "anything": {"new": [1, 2, 3]}},)";
    const std::size_t at = text.find("\"params\"");
    ASSERT_NE(at, std::string::npos);
    text.insert(at, later + "\n      ");
    const Document back = presetFromJson(text, "later.json");
    EXPECT_TRUE(back.findNode("a")->poses.empty());
    EXPECT_NE(back.findNode("a")->foreignPoses.find("\"version\":7"), std::string::npos);
    const std::string again = presetToJson(back);
    EXPECT_NE(again.find("\"anything\""), std::string::npos);
    EXPECT_EQ(presetFromJson(again, "again.json").findNode("a")->foreignPoses, back.findNode("a")->foreignPoses);
    EXPECT_NE(test::refusal([&] { fitPoses(back, "a", {}); }).message.find("later Glint"), std::string::npos);
}

// Bad poses name the JSON path of the problem.
TEST(PosePreset, BadPosesNameTheirPlace) {
    const std::string good = presetToJson(ringDocument(false));
    const auto withPoses = [&](const std::string& poses) {
        std::string t = good;
        t.insert(t.find("\"params\""), "\"poses\": " + poses + ",\n      ");
        return t;
    };
    const auto problem = [&](const std::string& poses) {
        try {
            presetFromJson(withPoses(poses), "p.json");
        } catch (const InputError& e) {
            return e.diagnostics().front().where + ": " + e.diagnostics().front().message;
        }
        return std::string("(loaded)");
    };
    const std::string pose = R"({"frame": 1, "eye": [0, 1.5, 4], "light": {"type": "directional", "direction": [0, -1, -1]},
                                 "anchor": [0.5, 0.5], "target": [0.5, 0.52]})";
    EXPECT_EQ(problem(R"({"version": 1, "list": [)" + pose + "]}"), "(loaded)");
    EXPECT_EQ(problem(R"({"list": []})"), "nodes[0].poses: missing field 'version' (the poses' format, 1)");
    EXPECT_EQ(problem(R"({"version": 1, "list": [{"frame": 1}]})").substr(0, 30), "nodes[0].poses.list[0]: missin");
    EXPECT_EQ(problem(R"({"version": 1, "list": [)" + pose.substr(0, pose.size() - 1) + R"(, "weight": -1}]})"),
              "nodes[0].poses.list[0]: weight must be > 0 and at most 1000");
    EXPECT_EQ(problem(R"({"version": 1, "list": [)" + pose.substr(0, pose.size() - 1) + R"(, "tagret": 1}]})").substr(0, 47),
              "nodes[0].poses.list[0].tagret: unknown field 't");
    EXPECT_EQ(problem(R"({"version": 1, "lsit": []})").substr(0, 35), "nodes[0].poses.lsit: unknown field ");
    EXPECT_EQ(problem(R"({"version": 0, "list": []})"), "nodes[0].poses.version: unsupported poses version 0");
    // Poses on a node that is not a highlight.
    std::string t = good;
    t.insert(t.find("\"type\": \"guide_sphere\"") + std::string("\"type\": \"guide_sphere\"").size(),
             R"(, "poses": {"version": 1, "list": []})");
    EXPECT_NE(test::refusal([&] { presetFromJson(t, "p.json"); }).message.find("poses belong to highlight nodes"),
              std::string::npos);
}

// docs/preset.schema.json lists the fields the loader reads in a pose, and its limits.
TEST(PosePreset, SchemaListsThePoseFields) {
    std::ifstream in(std::filesystem::path(GLINT_SOURCE_RESOURCE_DIR).parent_path() / "docs" / "preset.schema.json");
    const nlohmann::json schema = nlohmann::json::parse(in);
    const auto& defs = schema.at("$defs");
    std::set<std::string> listed, read;
    for (const auto& [k, v] : defs.at("pose").at("properties").items()) listed.insert(k);
    for (const auto f : presetPoseFields()) read.insert(std::string(f));
    EXPECT_EQ(listed, read);
    EXPECT_EQ(defs.at("poses").at("then").at("properties").at("list").at("maxItems"), limits::kMaxPosesPerLayer);
    EXPECT_EQ(defs.at("poses").at("then").at("properties").at("version").at("const"), kPoseFormatVersion);
    EXPECT_EQ(defs.at("pose").at("properties").at("weight").at("maximum").get<double>(), limits::kMaxPoseWeight);
}
