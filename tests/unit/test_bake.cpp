// The CPU cube-map bake (step II) held to direction-by-direction evaluation of the
// formulas of DESIGN.md: C(d) = M(u(d) - du, v(d) - dv).
#include <algorithm>
#include <cmath>
#include <cstring>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "glint/bake/baker.hpp"
#include "glint/math/cube.hpp"
#include "glint/math/texture_space.hpp"
#include "glint/shape/shape.hpp"

using namespace glint;

namespace {

Outline polygon(std::initializer_list<glm::dvec2> pts) {
    Outline o;
    for (const auto& p : pts) o.points.push_back({p, 1.0, false});
    return o;
}

// A smooth, jagged-ish test shape: a band with a zigzag lower edge around the front.
Shape ringShape() {
    Shape s;
    Outline o;
    o.points.push_back({{0.30, 0.70}, 1.0, true});
    o.points.push_back({{0.50, 0.72}, 1.0, true});
    o.points.push_back({{0.70, 0.70}, 1.0, true});
    for (int i = 0; i <= 8; ++i) {
        const double u = 0.70 - 0.4 * i / 8.0;
        o.points.push_back({{u, i % 2 == 0 ? 0.62 : 0.58}, 1.0, false});
    }
    s.outlines.push_back(o);
    return s;
}

Shape discAt(glm::dvec2 c, double r, int n = 24) {
    Outline o;
    for (int i = 0; i < n; ++i) {
        const double a = 2.0 * 3.14159265358979 * i / n;
        o.points.push_back({{c.x + r * std::cos(a), c.y + 2.0 * r * std::sin(a)}, 1.0, false});
    }
    return Shape{{o}};
}

double segmentDistance(glm::dvec2 p, glm::dvec2 a, glm::dvec2 b) {
    const glm::dvec2 ab = b - a;
    const double len2 = glm::dot(ab, ab);
    const double t = len2 > 0 ? std::clamp(glm::dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
    return glm::length(p - (a + t * ab));
}

// Distance in canvas units from uv to the nearest polygon edge, periodic in u.
double edgeDistance(const std::vector<Polygon>& polys, glm::dvec2 uv) {
    double best = 1e9;
    for (int k = -2; k <= 2; ++k)
        for (const Polygon& poly : polys)
            for (std::size_t i = 0; i < poly.size(); ++i) {
                const glm::dvec2 a = poly[i] + glm::dvec2(k, 0), b = poly[(i + 1) % poly.size()] + glm::dvec2(k, 0);
                best = std::min(best, segmentDistance(uv, a, b));
            }
    return best;
}

SphereSpec sphereWith(std::vector<LayerSpec> layers, glm::dvec3 origin = {0, 1.5, 0}) {
    SphereSpec s;
    s.origin = origin;
    s.layers = std::move(layers);
    return s;
}

LayerSpec layer(Shape shape, MotionParams m, glm::dvec3 color = {1, 1, 1}, double intensity = 1.0) {
    LayerSpec l;
    l.name = "test";
    l.shape = std::move(shape);
    l.motion = m;
    l.color = color;
    l.intensity = intensity;
    return l;
}

// Checks every texel farther than `margin` from a shifted edge against the formula.
void expectMatchesFormula(const CubeMapImage& cube, const LayerSpec& l, const SphereSpec& sphere,
                          const SceneSpec& scene, double margin, int* checked = nullptr) {
    const Offset off = computeOffset(l.motion, scene.eye, scene.light, sphere.origin);
    const auto polys = flattenShape(l.shape, 1e-4);
    int n = 0, inside = 0;
    for (const CubeFace f : kCubeFaces)
        for (int r = 0; r < cube.size; ++r)
            for (int c = 0; c < cube.size; ++c) {
                const glm::dvec2 uv = uvFromDirection(texelDirection(f, cube.size, c, r));
                const glm::dvec2 src{uv.x - off.du, uv.y - off.dv};
                if (edgeDistance(polys, src) < margin) continue;
                const double want = (src.y >= 0.0 && src.y <= 1.0 && coversPoint(polys, src)) ? 1.0 : 0.0;
                const glm::vec4 got = cube.texel(f, c, r);
                ASSERT_NEAR(got.w, want, 1e-6) << faceToken(f) << " " << c << "," << r;
                ASSERT_NEAR(got.x, want * l.color.x * l.intensity, 1e-5);
                ++n;
                inside += want > 0.5;
            }
    EXPECT_GT(inside, 0);
    if (checked) *checked = n;
}

SceneSpec sceneAt(glm::dvec3 eye, glm::dvec3 lightPos = {2, 4, 3}) {
    SceneSpec s;
    s.eye = eye;
    s.light = Light::point(lightPos);
    return s;
}

}  // namespace

TEST(Bake, GoldenCubeMatchesFormulaDirectionByDirection) {
    const MotionParams follow{1, 0, 1, 0, -0.25, 0.25};
    const MotionParams mixed{0.5, 0.3, 0.4, 0.6, -1, 1};
    for (const MotionParams& m : {follow, mixed})
        for (const glm::dvec3 eye : {glm::dvec3{0, 1.8, 4}, glm::dvec3{3, 2.5, -2}, glm::dvec3{-4, 0.5, 0.3}}) {
            const LayerSpec l = layer(ringShape(), m, {1, 0.9, 0.8}, 0.75);
            const SphereSpec sphere = sphereWith({l});
            const SceneSpec scene = sceneAt(eye);
            Baker baker({2, 0});
            const CubeMapImage cube = baker.bakeCube(sphere, scene, 24);
            int checked = 0;
            // 1.5 mask texels (mask H = 2N = 48) of margin from any edge.
            expectMatchesFormula(cube, l, sphere, scene, 2.5 / 48.0, &checked);
            EXPECT_GT(checked, 6 * 24 * 24 * 3 / 4);
        }
}

TEST(Bake, OutputIsBitIdenticalWhateverTheThreadCount) {
    const SphereSpec sphere = sphereWith({layer(ringShape(), {1, 0.2, 1, 0.1, -1, 1}, {1, 0.5, 0.2}),
                                          layer(discAt({0.55, 0.4}, 0.05), {0.3, 0.7, 0, 0.5, -1, 1}, {0.2, 0.4, 1})});
    const SceneSpec scene = sceneAt({1.5, 2.2, 3.0});
    Baker one({1, 0});
    const CubeMapImage ref = one.bakeCube(sphere, scene, 40);
    for (const int t : {2, 3, 7}) {
        Baker many({t, 0});
        const CubeMapImage got = many.bakeCube(sphere, scene, 40);
        ASSERT_EQ(got.rgba.size(), ref.rgba.size());
        EXPECT_EQ(std::memcmp(got.rgba.data(), ref.rgba.data(), ref.rgba.size() * sizeof(float)), 0) << t << " threads";
    }
}

TEST(Bake, WrapsAcrossTheSeamWithoutASeam) {
    // A full band around the sphere, drawn from u = 0 to u = 1, then moved so that its
    // ends overlap the seam (du = 0.3 with alpha_view = 1, camera at azimuth 0.3 turn).
    Shape band{{polygon({{0.0, 0.45}, {1.0, 0.45}, {1.0, 0.55}, {0.0, 0.55}})}};
    const double az = 0.3 * 2 * 3.14159265358979;
    const LayerSpec l = layer(band, {1, 0, 0, 0, -1, 1});
    const SphereSpec sphere = sphereWith({l}, {0, 0, 0});
    const SceneSpec scene = sceneAt({5 * std::sin(az), 0, 5 * std::cos(az)});
    Baker baker;
    const CubeMapImage cube = baker.bakeCube(sphere, scene, 32);
    int seamTexels = 0;
    for (const CubeFace f : kCubeFaces)
        for (int r = 0; r < 32; ++r)
            for (int c = 0; c < 32; ++c) {
                const glm::dvec2 uv = uvFromDirection(texelDirection(f, 32, c, r));
                if (uv.y < 0.47 || uv.y > 0.53) continue;
                EXPECT_EQ(cube.texel(f, c, r).w, 1.0f) << faceToken(f) << " " << c << "," << r << " u " << uv.x;
                if (uv.x < 0.02 || uv.x > 0.98) ++seamTexels;
            }
    EXPECT_GT(seamTexels, 0);
    expectMatchesFormula(cube, l, sphere, scene, 1.5 / 64.0);
}

TEST(Bake, FixedWeightsKeepTheHighlightFixed) {
    const SphereSpec sphere = sphereWith({layer(ringShape(), {0, 0, 0, 0, -1, 1})});
    Baker baker;
    const CubeMapImage a = baker.bakeCube(sphere, sceneAt({0, 2, 4}, {1, 5, 1}), 16);
    const CubeMapImage b = baker.bakeCube(sphere, sceneAt({-3, -1, -2}, {-4, 0, 2}), 16);
    EXPECT_EQ(a.rgba, b.rgba);
}

TEST(Bake, FollowingTheViewPutsTheHighlightTowardsTheCamera) {
    // A small highlight drawn at the front of the canvas, (u, v) = (0.5, 0.5).
    const SphereSpec sphere = sphereWith({layer(discAt({0.5, 0.5}, 0.03), {1, 0, 1, 0, -1, 1})}, {0, 1, 0});
    Baker baker;
    for (double az = -3.0; az <= 3.0; az += 0.75)
        for (double el = -1.2; el <= 1.2; el += 0.6) {
            const glm::dvec3 dir{std::cos(el) * std::sin(az), std::sin(el), std::cos(el) * std::cos(az)};
            const CubeMapImage cube = baker.bakeCube(sphere, sceneAt(sphere.origin + 6.0 * dir), 32);
            const CubeTexel toward = texelOf(dir, 32), away = texelOf(-dir, 32);
            EXPECT_EQ(cube.texel(toward.face, toward.column, toward.row).w, 1.0f) << az << " " << el;
            EXPECT_EQ(cube.texel(away.face, away.column, away.row).w, 0.0f);
        }
}

TEST(Bake, LayersComposeInOrder) {
    const Shape big{{polygon({{0.3, 0.3}, {0.7, 0.3}, {0.7, 0.7}, {0.3, 0.7}})}};
    LayerSpec base = layer(big, {}, {0.2, 0.4, 0.6});
    LayerSpec top = layer(discAt({0.5, 0.5}, 0.05), {}, {1, 0, 0}, 0.5);
    top.blend = BlendMode::Over;
    Baker baker;
    const CubeMapImage cube = baker.bakeCube(sphereWith({base, top}, {0, 0, 0}), sceneAt({0, 0, 5}), 32);
    const CubeTexel front = texelOf({0, 0, 1}, 32);
    const glm::vec4 got = cube.texel(front.face, front.column, front.row);
    // base covers fully, then "over" with colour (0.5, 0, 0) at coverage 1.
    EXPECT_NEAR(got.x, 0.5f, 1e-6);
    EXPECT_NEAR(got.y, 0.0f, 1e-6);
    EXPECT_EQ(got.w, 1.0f);
    const CubeTexel side = texelOf(glm::normalize(glm::dvec3{0.55, 0, 1}), 32);   // in the square, outside the disc
    const glm::vec4 s = cube.texel(side.face, side.column, side.row);
    EXPECT_NEAR(s.x, 0.2f, 1e-6);
    EXPECT_NEAR(s.z, 0.6f, 1e-6);
}

TEST(Bake, MotionWeightsStretchTheShape) {
    // The right half of the outline follows the camera, the left half stays.
    Shape s{{polygon({{0.45, 0.45}, {0.55, 0.45}, {0.55, 0.55}, {0.45, 0.55}})}};
    s.outlines[0].points[0].weight = 0.0;
    s.outlines[0].points[3].weight = 0.0;
    ASSERT_FALSE(s.allWeightsOne());
    const LayerSpec l = layer(s, {1, 0, 0, 0, -1, 1});
    const SphereSpec sphere = sphereWith({l}, {0, 0, 0});
    const double az = 0.1 * 2 * 3.14159265358979;
    const SceneSpec scene = sceneAt({std::sin(az), 0, std::cos(az)});
    Baker baker;
    const CubeMapImage cube = baker.bakeCube(sphere, scene, 48);
    const auto polys = flattenShape(displaceShape(s, {0.1, 0.0}), 1e-4);
    int inside = 0;
    for (const CubeFace f : kCubeFaces)
        for (int r = 0; r < 48; ++r)
            for (int c = 0; c < 48; ++c) {
                const glm::dvec2 uv = uvFromDirection(texelDirection(f, 48, c, r));
                if (edgeDistance(polys, uv) < 1.5 / 96.0) continue;
                const float want = coversPoint(polys, uv) ? 1.0f : 0.0f;
                ASSERT_EQ(cube.texel(f, c, r).w, want);
                inside += want > 0.5f;
            }
    EXPECT_GT(inside, 10);
}

TEST(Bake, LatLongUsesOpenExrConvention) {
    const LayerSpec l = layer(discAt({0.75, 0.5}, 0.04), {});   // drawn at +X
    Baker baker;
    const RgbaImage img = baker.bakeLatLong(sphereWith({l}, {0, 0, 0}), sceneAt({0, 0, 5}), 129, 65);
    // OpenEXR lat-long: x = 0 is longitude +pi, the centre column longitude 0 (+Z),
    // longitude +pi/2 (+X) a quarter of the way from the left.
    EXPECT_EQ(img.pixel(32, 32).w, 1.0f);
    EXPECT_EQ(img.pixel(96, 32).w, 0.0f);
    EXPECT_EQ(img.pixel(64, 32).w, 0.0f);
}

TEST(Bake, MaskCacheDoesNotLeakBetweenFrames) {
    const SphereSpec sphere = sphereWith({layer(ringShape(), {1, 0, 1, 0, -1, 1})});
    Baker reused;
    (void)reused.bakeCube(sphere, sceneAt({4, 0, 1}), 16);
    const CubeMapImage second = reused.bakeCube(sphere, sceneAt({0, 2, 4}), 16);
    Baker fresh;
    EXPECT_EQ(fresh.bakeCube(sphere, sceneAt({0, 2, 4}), 16).rgba, second.rgba);
    SphereSpec changed = sphere;
    changed.layers[0].shape = discAt({0.5, 0.6}, 0.05);
    Baker fresh2;
    EXPECT_EQ(reused.bakeCube(changed, sceneAt({0, 2, 4}), 16).rgba, fresh2.bakeCube(changed, sceneAt({0, 2, 4}), 16).rgba);
}

TEST(Bake, EmptySphereIsTransparent) {
    Baker baker;
    const CubeMapImage cube = baker.bakeCube(sphereWith({}), sceneAt({0, 0, 5}), 8);
    EXPECT_TRUE(std::all_of(cube.rgba.begin(), cube.rgba.end(), [](float v) { return v == 0.0f; }));
    EXPECT_THROW(Baker({-1, 0}), std::invalid_argument);
    EXPECT_THROW((void)baker.bakeCube(sphereWith({}), sceneAt({0, 0, 5}), 0), std::invalid_argument);
}
