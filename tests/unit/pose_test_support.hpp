#pragma once
// Documents with posed layers for the pose and fit tests (test_pose_fit.cpp, test_cli.cpp):
// poses made from known weights by the method's step I, through the layer's operations.

#include <array>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "glint/bake/layer_ops.hpp"
#include "glint/graph/evaluate.hpp"
#include "glint/graph/pose.hpp"
#include "glint/math/texture_space.hpp"
#include "graph_test_support.hpp"

namespace glint::test {

inline constexpr double kDeg = kPi / 180.0;

inline glm::dvec3 around(const glm::dvec3& o, double azimuth, double elevation, double distance) {
    const double az = azimuth * kDeg, el = elevation * kDeg;
    return o + distance * glm::dvec3(std::cos(el) * std::sin(az), std::sin(el), std::cos(el) * std::cos(az));
}

inline const glm::dvec3 kO(0.0, 1.5, 0.0);

// The ring of a highlight: a band around v = 0.5 (wider than the unit square in u: past the seam).
inline Shape ringShape() {
    Shape s;
    Outline o;
    for (const auto& [u, v] : std::vector<std::pair<double, double>>{{-0.2, 0.46}, {0.5, 0.44}, {1.2, 0.46}, {1.2, 0.54}, {0.5, 0.56}, {-0.2, 0.54}})
        o.points.push_back({{u, v}, 1.0, false});
    s.outlines.push_back(o);
    return s;
}

// chainDocument's layer "a" with the ring, dv limits wide enough for the test's poses.
inline Document ringDocument(bool withOps) {
    Document d = chainDocument();
    d.setParams("a", {{"shape", ringShape()}, {"dv_min", -0.5}, {"dv_max", 0.5}, {"alpha_view", 1.0}, {"beta_view", 1.0}});
    if (withOps) {
        // rotate and scale between the layer and the sphere: the fit goes through them.
        d.disconnect({"a", "layer", "sphere", "layers"});
        d.addNode("turn", "rotate");
        d.addNode("stretch", "scale");
        d.setParams("turn", {{"angle", 20.0}, {"pivot_u", 0.45}, {"pivot_v", 0.5}});
        d.setParams("stretch", {{"scale", 1.4}, {"angle", 10.0}, {"pivot_u", 0.5}, {"pivot_v", 0.5}});
        d.connect({"a", "layer", "turn", "layer"});
        d.connect({"turn", "layer", "stretch", "layer"});
        d.connect({"stretch", "layer", "sphere", "layers"});
    }
    return d;
}

// A pose of layer `layer` as weights `w` would put the spot `anchor` from this eye and light
// (the document evaluated in `ctx`: its O): the layer's shift by step I, through its operations.
inline Pose poseFrom(const Document& doc, const glm::dvec3& eye, const Light& light, glm::dvec2 anchor,
              const std::array<double, 4>& w, const EvalContext& ctx = {}, const std::string& layer = "a") {
    const Evaluated ev = evaluate(doc, ctx);
    LayerSpec spec;
    for (const LayerSpec& l : ev.sphere.layers)
        if (l.name == layer) spec = l;
    MotionParams m = spec.motion;
    m.alphaView = w[0];
    m.alphaLight = w[1];
    m.betaView = w[2];
    m.betaLight = w[3];
    const Offset s = computeOffset(m, eye, light, ev.sphere.origin);
    const std::vector<ResolvedOp> ops = resolveOps(spec, s);
    const glm::dvec2 moved = anchor + glm::dvec2(s.du, s.dv);
    glm::dvec2 target = ops.empty() ? moved : forwardPoint(ops, moved);
    target.x = wrapU(target.x);   // as the Studio records it: on the canvas
    Pose p;
    p.eye = eye;
    p.light = light;
    p.anchor = anchor;
    p.target = target;
    return p;
}

struct View {
    double az, el;
    Light light;
    glm::dvec2 anchor;
};

// Four views around O, each with its own light (a point light, then directional ones).
inline std::vector<View> fourViews() {
    return {{-60.0, 20.0, Light::point(kO + glm::dvec3(2.0, 3.0, 2.5)), {0.5, 0.5}},
            {10.0, -10.0, Light::directional({-0.4, -0.6, -0.7}), {0.35, 0.52}},
            {80.0, 35.0, Light::directional({0.6, -0.3, 0.4}), {0.65, 0.48}},
            {150.0, 5.0, Light::point(kO + glm::dvec3(-3.0, 1.0, -1.0)), {1.05, 0.5}}};
}

inline void setPoses(Document& d, const std::vector<View>& views, const std::array<double, 4>& w) {
    std::vector<Pose> poses;
    for (const View& v : views) poses.push_back(poseFrom(d, around(kO, v.az, v.el, 4.0), v.light, v.anchor, w));
    d.setPoses("a", poses);
}

}  // namespace glint::test
