// Step I offsets, texture space, cube faces and step III shading against the design's
// reference vectors (tests/data/design-test-vectors.json) and the paper's cases.
#include <cmath>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "glint/math/angles.hpp"
#include "glint/math/cube.hpp"
#include "glint/math/shading.hpp"
#include "rule/lookup.hpp"
#include "glint/math/texture_space.hpp"
#include "test_support.hpp"

using namespace glint;
using glint::test::designVectors;
using glint::test::vec3;

namespace {
constexpr double kTol = 1e-8;

double periodicDiff(double a, double b) {
    double d = std::fmod(a - b, 1.0);
    if (d > 0.5) d -= 1.0;
    if (d < -0.5) d += 1.0;
    return d;
}
}  // namespace

TEST(Offsets, MatchDesignVectors) {
    const auto& cases = designVectors().at("offsets");
    ASSERT_GE(cases.size(), 10u);
    for (std::size_t i = 0; i < cases.size(); ++i) {
        const auto& c = cases[i];
        SCOPED_TRACE("offsets[" + std::to_string(i) + "]");
        MotionParams p;
        p.alphaView = c.at("alpha_view");
        p.alphaLight = c.at("alpha_light");
        p.betaView = c.at("beta_view");
        p.betaLight = c.at("beta_light");
        p.dvMin = c.at("dv_min");
        p.dvMax = c.at("dv_max");
        const Light light = c.contains("light_direction")
                                ? Light::directional(vec3(c.at("light_direction")))
                                : Light::point(vec3(c.at("light_position")));
        const glm::dvec3 eye = vec3(c.at("eye")), origin = vec3(c.at("origin"));
        const Offset o = computeOffset(p, eye, light, origin);
        EXPECT_NEAR(periodicDiff(o.du, c.at("du").get<double>()), 0.0, kTol);
        EXPECT_NEAR(o.dv, c.at("dv").get<double>(), kTol);
        const Angles a = anglesAround(eye, origin);
        EXPECT_NEAR(std::abs(a.theta), std::abs(c.at("theta_view").get<double>()), kTol);
        EXPECT_NEAR(a.thetaY, c.at("theta_y_view").get<double>(), kTol);
    }
}

TEST(Offsets, ZeroWeightsKeepHighlightFixed) {
    const MotionParams fixed{};   // (0, 0, 0, 0)
    for (double az = -3.0; az <= 3.0; az += 0.5)
        for (double el = -1.4; el <= 1.4; el += 0.35) {
            const glm::dvec3 eye{5 * std::cos(el) * std::sin(az), 5 * std::sin(el), 5 * std::cos(el) * std::cos(az)};
            const Offset o = computeOffset(fixed, eye, Light::point({az, 3.0, el}), {0.1, 1.5, 0.0});
            EXPECT_EQ(o.du, 0.0);
            EXPECT_EQ(o.dv, 0.0);
        }
}

// (1,0,1,0): a highlight drawn at the front (u, v) = (0.5, 0.5) lands on the direction of
// the camera, wherever the camera is around the sphere.
TEST(Offsets, FollowingTheViewFacesTheCamera) {
    const MotionParams follow{1.0, 0.0, 1.0, 0.0, -1.0, 1.0};
    const glm::dvec3 origin{0.2, 1.6, -0.1};
    for (double az = -3.1; az <= 3.1; az += 0.3)
        for (double el = -1.5; el <= 1.5; el += 0.25) {
            const glm::dvec3 dir{std::cos(el) * std::sin(az), std::sin(el), std::cos(el) * std::cos(az)};
            const Offset o = computeOffset(follow, origin + 7.0 * dir, Light::point({0, 9, 0}), origin);
            const glm::dvec3 lands = directionFromUv({0.5 + o.du, 0.5 + o.dv});
            EXPECT_NEAR(glm::dot(lands, dir), 1.0, 1e-9) << "az " << az << " el " << el;
        }
}

TEST(Offsets, FollowingTheLightFacesTheLight) {
    const MotionParams follow{0.0, 1.0, 0.0, 1.0, -1.0, 1.0};
    const glm::dvec3 origin{0.0, 1.0, 0.0};
    for (double az = -3.0; az <= 3.0; az += 0.6)
        for (double el = -1.2; el <= 1.2; el += 0.4) {
            const glm::dvec3 dir{std::cos(el) * std::sin(az), std::sin(el), std::cos(el) * std::cos(az)};
            for (const Light& light : {Light::point(origin + 4.0 * dir), Light::directional(-dir)}) {
                const Offset o = computeOffset(follow, {0, 0, 5}, light, origin);
                const glm::dvec3 lands = directionFromUv({0.5 + o.du, 0.5 + o.dv});
                EXPECT_NEAR(glm::dot(lands, dir), 1.0, 1e-9);
            }
        }
}

TEST(Offsets, VerticalThresholdHolds) {
    const MotionParams p{1.0, 0.0, 1.0, 0.0, -0.1, 0.2};
    for (double el = -1.55; el <= 1.55; el += 0.05) {
        const Offset o = computeOffset(p, {0.0, 5 * std::sin(el), 5 * std::cos(el)}, Light::point({0, 1, 0}), {0, 0, 0});
        EXPECT_GE(o.dv, -0.1);
        EXPECT_LE(o.dv, 0.2);
        if (el / kPi > -0.1 && el / kPi < 0.2) {
            EXPECT_NEAR(o.dv, el / kPi, 1e-12);
        }
    }
}

TEST(TextureSpace, MatchesDesignVectors) {
    for (const auto& c : designVectors().at("texture_space")) {
        const glm::dvec2 uv = uvFromDirection(vec3(c.at("direction")));
        EXPECT_NEAR(periodicDiff(uv.x, c.at("u").get<double>()), 0.0, kTol);
        EXPECT_NEAR(uv.y, c.at("v").get<double>(), kTol);
    }
}

TEST(TextureSpace, InverseRoundTrips) {
    for (double u = 0.0; u < 1.0; u += 0.037)
        for (double v = 0.01; v < 1.0; v += 0.041) {
            const glm::dvec2 back = uvFromDirection(directionFromUv({u, v}));
            EXPECT_NEAR(periodicDiff(back.x, u), 0.0, 1e-12);
            EXPECT_NEAR(back.y, v, 1e-12);
        }
    EXPECT_NEAR(glm::length(directionFromUv({0.3, 0.7}) ), 1.0, 1e-15);
    EXPECT_EQ(wrapU(-0.25), 0.75);
    EXPECT_EQ(wrapU(1.0), 0.0);
    EXPECT_LT(wrapU(-1e-18), 1.0);
}

TEST(Cube, TexelDirectionsMatchDesignVectors) {
    for (const auto& c : designVectors().at("cube_texel_directions")) {
        const auto face = faceFromToken(c.at("face").get<std::string>());
        ASSERT_TRUE(face);
        const glm::dvec3 d = texelDirection(*face, c.at("size"), c.at("column"), c.at("row"));
        const glm::dvec3 want = vec3(c.at("direction"));
        EXPECT_NEAR(glm::length(d - want), 0.0, 1e-8) << c.dump();
    }
}

TEST(Cube, DirectionLookupsMatchDesignVectors) {
    for (const auto& c : designVectors().at("cube_direction_lookups")) {
        const CubeTexel t = texelOf(vec3(c.at("direction")), c.at("size"));
        EXPECT_EQ(faceToken(t.face), c.at("face").get<std::string>()) << c.dump();
        EXPECT_EQ(t.column, c.at("column").get<int>()) << c.dump();
        EXPECT_EQ(t.row, c.at("row").get<int>()) << c.dump();
    }
}

TEST(Cube, EveryTexelRoundTripsOnEveryFace) {
    for (const int n : {1, 2, 5, 16}) {
        for (const CubeFace f : kCubeFaces) {
            for (int r = 0; r < n; ++r)
                for (int c = 0; c < n; ++c) {
                    const CubeTexel t = texelOf(texelDirection(f, n, c, r), n);
                    EXPECT_EQ(t.face, f);
                    EXPECT_EQ(t.column, c);
                    EXPECT_EQ(t.row, r);
                }
        }
    }
    for (const CubeFace f : kCubeFaces) EXPECT_EQ(faceFromToken(faceToken(f)), f);
    EXPECT_FALSE(faceFromToken("pw"));
}

// Step III as the renderer and every package run it: the rule's functions compiled as C++
// (core/src/rule/lookup.glsl, rule/lookup.hpp), in float.
glm::dvec3 lookupDirection(const glm::dvec3& p, const glm::dvec3& n, const glm::dvec3& o, double gamma) {
    return glm::dvec3(rule::glintLookupDirection(glm::vec3(p), glm::normalize(glm::vec3(n)), glm::vec3(o), static_cast<float>(gamma)));
}

TEST(Shading, PseudonormalBlendMatchesDesignVectors) {
    for (const auto& c : designVectors().at("pseudonormal_blend")) {
        const glm::dvec3 b = lookupDirection(vec3(c.at("p")), vec3(c.at("n")), vec3(c.at("origin")), c.at("gamma"));
        EXPECT_NEAR(glm::length(b - vec3(c.at("blended"))), 0.0, 1e-6) << c.dump();
    }
}

TEST(Shading, GammaEndsAndMiddle) {
    const glm::dvec3 p{0, 1, 1}, n{0, 0, 1}, o{0, 0, 0};
    EXPECT_NEAR(glm::length(lookupDirection(p, n, o, 0.0) - n), 0.0, 1e-7);
    EXPECT_NEAR(glm::length(lookupDirection(p, n, o, 1.0) - glm::normalize(p)), 0.0, 1e-7);
    const glm::dvec3 mid = lookupDirection(p, n, o, 0.9);
    EXPECT_NEAR(glm::length(mid), 1.0, 1e-7);
    EXPECT_GT(glm::dot(mid, glm::normalize(p)), glm::dot(mid, n));
    // The blend (nearly) zero: the pseudonormal; p at O: +Z.
    EXPECT_NEAR(glm::length(lookupDirection({0, 0, 1}, {0, 0, -1}, o, 0.5) - glm::dvec3(0, 0, 1)), 0.0, 1e-7);
    EXPECT_NEAR(glm::length(lookupDirection({0, 1, 0}, {0, -1, 0}, o, 0.5) - glm::dvec3(0, 1, 0)), 0.0, 1e-7);
    EXPECT_NEAR(glm::length(lookupDirection(o, {1, 0, 0}, o, 1.0) - glm::dvec3(0, 0, 1)), 0.0, 1e-7);
}

TEST(Shading, ToonAndBlendModes) {
    const glm::vec4 lit{1, 1, 1, 0.0f}, shadow{0.2f, 0.2f, 0.2f, 0.1f};   // threshold 0, softness 0.1
    const glm::vec3 base{0.5f, 0.4f, 0.3f}, n{0, 0, 1};
    EXPECT_NEAR(glm::length(rule::glintToonDiffuse(n, {0, 0, 1}, lit, shadow, base) - base), 0.0, 1e-7);
    EXPECT_NEAR(glm::length(rule::glintToonDiffuse(n, {0, 0, -1}, lit, shadow, base) - base * 0.2f), 0.0, 1e-7);
    EXPECT_NEAR(rule::glintToonDiffuse(n, {1, 0, 0}, lit, shadow, base).x, 0.5 * 0.6, 1e-7);
    EXPECT_EQ(rule::glintSmoothstep(0, 1, 0.5f), 0.5f);
    EXPECT_EQ(rule::glintSmoothstep(0.3f, 0.3f, 0.2f), 0.0f);   // a step where the edges meet
    EXPECT_EQ(rule::glintSmoothstep(0.3f, 0.3f, 0.3f), 1.0f);
    // The light: a point light's direction from p, a directional light's reversed.
    EXPECT_NEAR(glm::length(rule::glintToLight({0, 0, 0}, {0, 0, 4, 1}) - glm::vec3(0, 0, 1)), 0.0, 1e-7);
    EXPECT_NEAR(glm::length(rule::glintToLight({0, 0, 0}, {0, -2, 0, 0}) - glm::vec3(0, 1, 0)), 0.0, 1e-7);

    // The layers' blend (per layer) and the map on the surface.
    const glm::vec4 below{0.2f, 0.4f, 0.6f, 0.5f};
    const glm::vec3 c{1.0f, 0.5f, 0.0f};
    EXPECT_NEAR(rule::blendLayer(below, c * 0.5f, 0.5f, rule::BLEND_ADD).x, 0.2 + 0.25, 1e-7);
    EXPECT_NEAR(rule::blendLayer(below, c, 1.0f, rule::BLEND_SCREEN).y, 1 - 0.6 * 0.5, 1e-7);
    EXPECT_NEAR(rule::blendLayer(below, c, 0.25f, rule::BLEND_OVER).z, 0.6 * 0.75, 1e-7);
    EXPECT_EQ(glm::vec3(rule::blendLayer(below, c, 0.0f, rule::BLEND_OVER)), glm::vec3(below));
    EXPECT_FLOAT_EQ(rule::blendLayer(below, c, 0.5f, rule::BLEND_ADD).w, 0.75f);
    const glm::vec3 surface{0.3f, 0.3f, 0.3f};
    const glm::vec4 map{0.2f, 0.1f, 0.0f, 0.5f};
    EXPECT_NEAR(rule::glintApplyMap(surface, map, rule::BLEND_ADD).x, 0.5, 1e-7);
    EXPECT_NEAR(rule::glintApplyMap(surface, map, rule::BLEND_SCREEN).y, 1 - 0.7 * 0.9, 1e-7);
    EXPECT_NEAR(rule::glintApplyMap(surface, map, rule::BLEND_OVER).z, 0.15, 1e-7);
    for (auto m : {BlendMode::Add, BlendMode::Screen, BlendMode::Over})
        EXPECT_EQ(blendModeFromName(blendModeName(m)), m);
    EXPECT_FALSE(blendModeFromName("multiply"));
}
