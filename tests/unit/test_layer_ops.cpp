// The shape operations (translate, rotate, directional scale, split, square) held to an
// implementation of docs/operations.md written here, in double, from the document alone:
// the forward and inverse maps, the pivots travelling with the shift, the wrap in u, the
// square's rectangle. The CPU baker (lat-long and cube) is compared texel by texel with
// that evaluation; resolveOps/forwardPoint/forwardBox/inverseLookup are checked against
// it and against each other.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <optional>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "glint/bake/baker.hpp"
#include "glint/bake/direction_table.hpp"
#include "glint/bake/layer_masks.hpp"
#include "glint/bake/layer_ops.hpp"
#include "glint/bake/spec.hpp"
#include "glint/shape/mask.hpp"
#include "glint/shape/shape.hpp"
#include "layer_op_builders.hpp"

using namespace glint;
using glint::test::rotateOp;
using glint::test::scaleOp;
using glint::test::splitOp;
using glint::test::squareOp;
using glint::test::bendKind;
using glint::test::bendOp;
using glint::test::translateOp;

namespace {

constexpr double kPiD = 3.14159265358979323846;   // (glint::kPi is not used: this file keeps to itself)
constexpr double kDeg = kPiD / 180.0;

// [SECTION] the operations, from docs/operations.md

// u brought within half a turn of ref: ref + ((u - ref + 1/2) mod 1) - 1/2 ("Wrap in u").
double nearTurn(double u, double ref) {
    const double t = u - ref + 0.5;
    return ref + (t - std::floor(t)) - 0.5;
}

// How far u lies from the edge of ref's half turn (the texels where float and double may
// pick different turns).
double fromTurnEdge(double u, double ref) {
    const double t = u - ref + 0.5;
    const double f = t - std::floor(t);
    return std::min(f, 1.0 - f);
}

// One operation as it acts at one instant: pivot P = P0 + (du, dv), the square's
// rectangle (centre C, half sizes H) found from the control points as they reach it.
struct RefOp {
    LayerOpKind kind = LayerOpKind::Translate;
    glm::dvec2 t{0.0};       // translate
    glm::dvec2 pivot{0.0};   // rotate, scale, split
    double angle = 0.0;      // radians
    double s = 1.0;          // scale
    double gap = 0.0;        // split
    double k = 0.0;          // square amount, bend curvature
    glm::dvec2 c{0.0}, h{0.0};
    bool identity = false;   // a square whose rectangle has no width or height
};

// A point relative to the pivot in the isotropic frame, and back.
glm::dvec2 toFrame(const glm::dvec2& q, const glm::dvec2& p) { return {2.0 * (nearTurn(q.x, p.x) - p.x), q.y - p.y}; }
glm::dvec2 fromFrame(const glm::dvec2& d, const glm::dvec2& p) { return {p.x + 0.5 * d.x, p.y + d.y}; }

double rhoOf(const glm::dvec2& z) {
    const double inf = std::max(std::fabs(z.x), std::fabs(z.y));
    return inf > 0.0 ? std::hypot(z.x, z.y) / inf : 1.0;
}

// The forward maps ("The operations (forward maps)"). The point is taken within half a
// turn of the pivot (or of C) first, as the inverse maps take the texel.
glm::dvec2 forwardRef(const RefOp& op, const glm::dvec2& q) {
    if (op.kind == bendKind()) {   // d' = d + k (d.a)^2 n
        const glm::dvec2 d = toFrame(q, op.pivot);
        const glm::dvec2 a(std::cos(op.angle), std::sin(op.angle)), n(-a.y, a.x);
        return fromFrame(d + op.k * glm::dot(d, a) * glm::dot(d, a) * n, op.pivot);
    }
    switch (op.kind) {
        case LayerOpKind::Translate: return q + op.t;
        case LayerOpKind::Rotate: {
            const glm::dvec2 d = toFrame(q, op.pivot);
            const double c = std::cos(op.angle), s = std::sin(op.angle);
            return fromFrame({c * d.x - s * d.y, s * d.x + c * d.y}, op.pivot);
        }
        case LayerOpKind::Scale: {
            const glm::dvec2 d = toFrame(q, op.pivot);
            const glm::dvec2 a(std::cos(op.angle), std::sin(op.angle));
            return fromFrame(d + (op.s - 1.0) * glm::dot(d, a) * a, op.pivot);
        }
        case LayerOpKind::Split: {
            const glm::dvec2 d = toFrame(q, op.pivot);
            const glm::dvec2 n(-std::sin(op.angle), std::cos(op.angle));
            const double sigma = glm::dot(d, n) >= 0.0 ? 1.0 : -1.0;
            return fromFrame(d + sigma * 0.5 * op.gap * n, op.pivot);
        }
        case LayerOpKind::Square: {
            if (op.identity) return q;
            const glm::dvec2 z((nearTurn(q.x, op.c.x) - op.c.x) / op.h.x, (q.y - op.c.y) / op.h.y);
            const glm::dvec2 z2 = z * (1.0 + op.k * (rhoOf(z) - 1.0));
            return op.c + op.h * z2;
        }
    }
    return q;
}

// Where the texel q' comes from ("How they are applied: inverse maps on the lookup"):
// nothing when it lies in a split's gap, or when it would come from more than half a turn
// away from the pivot (the forward map acts on the turn around its pivot: "An operation
// cannot make a highlight wider than a whole turn around its pivot"). `ambiguous` is set
// where float arithmetic could decide otherwise (on a gap's edge, on a turn's edge).
std::optional<glm::dvec2> inverseRef(const RefOp& op, const glm::dvec2& q, bool& ambiguous) {
    constexpr double kEdge = 2e-5;
    const auto inTurn = [&](const glm::dvec2& d) {
        if (std::fabs(std::fabs(d.x) - 1.0) < 2.0 * kEdge) ambiguous = true;
        return d.x >= -1.0 && d.x < 1.0;
    };
    if (op.kind != LayerOpKind::Translate && fromTurnEdge(q.x, op.kind == LayerOpKind::Square ? op.c.x : op.pivot.x) < kEdge)
        ambiguous = true;
    if (op.kind == bendKind()) {   // e = d'.a, d = d' - k e^2 n
        const glm::dvec2 d2 = toFrame(q, op.pivot);
        const glm::dvec2 a(std::cos(op.angle), std::sin(op.angle)), n(-a.y, a.x);
        const glm::dvec2 d = d2 - op.k * glm::dot(d2, a) * glm::dot(d2, a) * n;
        if (!inTurn(d)) return std::nullopt;
        return fromFrame(d, op.pivot);
    }
    switch (op.kind) {
        case LayerOpKind::Translate: return q - op.t;
        case LayerOpKind::Rotate: {
            const glm::dvec2 d2 = toFrame(q, op.pivot);
            const double c = std::cos(op.angle), s = std::sin(op.angle);
            const glm::dvec2 d(c * d2.x + s * d2.y, -s * d2.x + c * d2.y);
            if (!inTurn(d)) return std::nullopt;
            return fromFrame(d, op.pivot);
        }
        case LayerOpKind::Scale: {
            const glm::dvec2 d2 = toFrame(q, op.pivot);
            const glm::dvec2 a(std::cos(op.angle), std::sin(op.angle));
            const glm::dvec2 d = d2 + (1.0 / op.s - 1.0) * glm::dot(d2, a) * a;
            if (!inTurn(d)) return std::nullopt;
            return fromFrame(d, op.pivot);
        }
        case LayerOpKind::Split: {
            const glm::dvec2 d2 = toFrame(q, op.pivot);
            const glm::dvec2 n(-std::sin(op.angle), std::cos(op.angle));
            const double e = glm::dot(d2, n);
            if (std::fabs(std::fabs(e) - 0.5 * op.gap) < kEdge) ambiguous = true;
            if (std::fabs(e) < 0.5 * op.gap) return std::nullopt;
            const glm::dvec2 d = d2 - (e >= 0.0 ? 1.0 : -1.0) * 0.5 * op.gap * n;
            if (!inTurn(d)) return std::nullopt;
            return fromFrame(d, op.pivot);
        }
        case LayerOpKind::Square: {
            if (op.identity) return q;
            const glm::dvec2 z2((nearTurn(q.x, op.c.x) - op.c.x) / op.h.x, (q.y - op.c.y) / op.h.y);
            return op.c + op.h * (z2 / (1.0 + op.k * (rhoOf(z2) - 1.0)));
        }
    }
    return q;
}

// The layer's operations at shift (du, dv): pivots moved by the shift, each square's
// rectangle that of the control points c_i + w_i (du, dv) carried through the operations
// before it (unwrapped around the first point, so a shape across the seam has one).
std::vector<RefOp> refOps(const LayerSpec& layer, const Offset& shift) {
    const glm::dvec2 sh(shift.du, shift.dv);
    std::vector<glm::dvec2> points;
    for (const Outline& o : layer.shape.outlines)
        for (const ControlPoint& p : o.points) points.push_back(p.uv + p.weight * sh);
    std::vector<RefOp> out;
    for (const LayerOp& op : layer.ops) {
        RefOp r;
        r.kind = op.kind;
        r.t = op.offset;
        r.pivot = op.pivot + sh;
        r.angle = op.angle * kDeg;
        r.s = op.scale;
        r.gap = op.gap;
        r.k = op.amount;
        if (op.kind == LayerOpKind::Square) {
            double lo = 1e9, hi = -1e9, vlo = 1e9, vhi = -1e9;
            for (const glm::dvec2& p : points) {
                const double u = nearTurn(p.x, points.front().x);
                lo = std::min(lo, u);
                hi = std::max(hi, u);
                vlo = std::min(vlo, p.y);
                vhi = std::max(vhi, p.y);
            }
            r.c = {0.5 * (lo + hi), 0.5 * (vlo + vhi)};
            r.h = {0.5 * (hi - lo), 0.5 * (vhi - vlo)};
            r.identity = !(r.h.x > 0.0) || !(r.h.y > 0.0);
        }
        for (glm::dvec2& p : points) p = forwardRef(r, p);
        out.push_back(r);
    }
    return out;
}

// The offset of docs/conventions.md, step I (for the clamp case; the others take
// computeOffset, which test_math checks).
double elevation(const glm::dvec3& r) { return std::atan2(r.y, std::hypot(r.x, r.z)); }

// [SECTION] the per-texel evaluation

struct RefLayer {
    MaskRaster mask;
    bool shifted = true;
    Offset offset;
    std::vector<RefOp> ops;
    glm::dvec3 color{1.0};
    BlendMode blend = BlendMode::Add;
};

std::vector<RefLayer> refLayers(const SphereSpec& sphere, const SceneSpec& scene, int maskHeight) {
    std::vector<RefLayer> out;
    for (const LayerSpec& l : sphere.layers) {
        RefLayer r;
        r.offset = computeOffset(l.motion, scene.eye, scene.light, sphere.origin);
        bool allOne = true;
        for (const Outline& o : l.shape.outlines)
            for (const ControlPoint& p : o.points) allOne = allOne && p.weight == 1.0;
        r.shifted = allOne;
        Shape drawn = l.shape;
        if (!allOne)
            for (Outline& o : drawn.outlines)
                for (ControlPoint& p : o.points) p.uv += p.weight * glm::dvec2(r.offset.du, r.offset.dv);
        MaskOptions mo;
        mo.height = maskHeight;
        mo.width = 2 * maskHeight;
        mo.softness = l.softness;
        r.mask = rasterizeMask(drawn, mo);
        r.ops = refOps(l, r.offset);
        r.color = l.color * l.intensity;
        r.blend = l.blend;
        out.push_back(std::move(r));
    }
    return out;
}

// Premultiplied RGBA after one more layer of value m (the rule's blendLayer, written
// independently here in double: this file's reference is the documented maths).
glm::dvec4 blendRef(BlendMode mode, const glm::dvec4& o, const glm::dvec3& c, double m) {
    glm::dvec3 rgb(o);
    switch (mode) {
        case BlendMode::Add: rgb += c * m; break;
        case BlendMode::Screen: rgb = glm::dvec3(1.0) - (glm::dvec3(1.0) - rgb) * (glm::dvec3(1.0) - c * m); break;
        case BlendMode::Over: rgb = rgb * (1.0 - m) + c * m; break;
    }
    return {rgb, o.w + m - o.w * m};
}

double layerValue(const RefLayer& l, glm::dvec2 q, bool withOps, bool& ambiguous) {
    if (withOps)
        for (auto it = l.ops.rbegin(); it != l.ops.rend(); ++it) {
            const auto from = inverseRef(*it, q, ambiguous);
            if (!from) return 0.0;
            q = *from;
        }
    return l.shifted ? l.mask.sample(q.x - l.offset.du, q.y - l.offset.dv) : l.mask.sample(q.x, q.y);
}

glm::dvec4 texelRef(const std::vector<RefLayer>& layers, glm::dvec2 q, bool withOps, bool& ambiguous) {
    glm::dvec4 o(0.0);
    for (const RefLayer& l : layers) o = blendRef(l.blend, o, l.color, layerValue(l, q, withOps, ambiguous));
    return o;
}

// How much the evaluation changes within 3e-5 of q (on a texel where float may take the
// other turn or the other side of a gap's edge, that is what such a choice can change).
double spread(const std::vector<RefLayer>& layers, const glm::dvec2& q, double alpha) {
    double most = 0.0;
    for (const glm::dvec2 step : {glm::dvec2(3e-5, 0.0), glm::dvec2(-3e-5, 0.0), glm::dvec2(0.0, 3e-5), glm::dvec2(0.0, -3e-5)}) {
        bool unused = false;
        const glm::dvec4 v = texelRef(layers, q + step, true, unused);
        most = std::max(most, std::fabs(v.w - alpha));   // alpha: 1 - prod(1 - m), moves with every layer's m
    }
    return most;
}

struct Comparison {
    double maxDiff = 0.0;
    int worst = -1;
    int lit = 0;        // texels with alpha > 0.5
    int moved = 0;      // texels the operations change by more than 0.25
    int ambiguous = 0;  // texels left out (see inverseRef)
    int texels = 0;
};

Comparison compareToRef(const DirectionTable& table, const std::vector<RefLayer>& layers, const std::vector<float>& rgba) {
    Comparison c;
    c.texels = table.pixelCount();
    for (int k = 0; k < table.pixelCount(); ++k) {
        const auto i = static_cast<std::size_t>(k);
        const glm::dvec2 q(static_cast<double>(table.u()[i]), static_cast<double>(table.v()[i]));
        bool ambiguous = false;
        const glm::dvec4 ref = texelRef(layers, q, true, ambiguous);
        bool unused = false;
        const glm::dvec4 plain = texelRef(layers, q, false, unused);
        if (ambiguous && spread(layers, q, ref.w) > 1e-3) {
            ++c.ambiguous;
            continue;
        }
        double diff = 0.0, change = 0.0;
        for (int ch = 0; ch < 4; ++ch) {
            diff = std::max(diff, std::fabs(static_cast<double>(rgba[i * 4 + static_cast<std::size_t>(ch)]) - ref[ch]));
            change = std::max(change, std::fabs(ref[ch] - plain[ch]));
        }
        if (diff > c.maxDiff) {
            c.maxDiff = diff;
            c.worst = k;
        }
        if (ref.w > 0.5) ++c.lit;
        if (change > 0.25) ++c.moved;
    }
    return c;
}

// [SECTION] layers

Outline ellipse(glm::dvec2 c, double ru, double rv, int n = 32, bool smooth = false, double weight = 1.0) {
    Outline o;
    for (int i = 0; i < n; ++i) {
        const double a = 2.0 * kPiD * i / n;
        o.points.push_back({{c.x + ru * std::cos(a), c.y + rv * std::sin(a)}, weight, smooth});
    }
    return o;
}

// An irregular blob (no symmetry a turn could hide), corners and smooth points.
Shape blob(glm::dvec2 c, double size = 1.0, double weight = 1.0) {
    const glm::dvec2 pts[] = {{-0.08, -0.05}, {0.0, -0.075}, {0.07, -0.06}, {0.1, 0.02}, {0.03, 0.09}, {-0.06, 0.06}};
    Outline o;
    for (int i = 0; i < 6; ++i) o.points.push_back({c + size * pts[i], i % 2 == 0 ? weight : 1.0, i % 3 != 0});
    return Shape{{o}};
}


LayerSpec layerOf(Shape shape, std::vector<LayerOp> ops, BlendMode blend = BlendMode::Add,
                  glm::dvec3 color = {0.9, 0.7, 0.5}, double intensity = 1.0, double softness = 0.0,
                  MotionParams motion = {}) {
    LayerSpec l;
    l.name = "test";
    l.shape = std::move(shape);
    l.ops = std::move(ops);
    l.blend = blend;
    l.color = color;
    l.intensity = intensity;
    l.softness = softness;
    l.motion = motion;
    return l;
}

// Layers that follow the camera: (1, 0, 1, 0).
MotionParams following() {
    MotionParams m;
    m.alphaView = 1.0;
    m.betaView = 1.0;
    return m;
}

SceneSpec cameraAt(glm::dvec3 eye) {
    SceneSpec s;
    s.eye = eye;
    return s;
}

struct BakeCase {
    std::string name;
    std::vector<LayerSpec> layers;
    SceneSpec scene;
    bool expectMoved = true;   // the operations change the picture
};

// Bakes the case as a 256 x 128 lat-long and 64-texel cube (both with masks of height
// 128) and compares every texel with the evaluation above. Tolerance 2e-3: the baker runs
// the rule in float, on float (u, v); the masks ramp over one mask texel (1/128 in v,
// 1/256 in u), so a float error of a few 1e-7 in the lookup point moves a value by ~1e-4
// at an edge, and the float blend adds ~1e-6. A wrong pivot, angle, rectangle or blend
// shows as differences of 0.1 and more.
void checkCase(const BakeCase& bc) {
    SCOPED_TRACE(bc.name);
    SphereSpec sphere;
    sphere.layers = bc.layers;
    const std::vector<RefLayer> ref = refLayers(sphere, bc.scene, 128);
    Baker baker(BakeOptions{2, 0});
    const RgbaImage ll = baker.bakeLatLong(sphere, bc.scene, 256, 128);
    const CubeMapImage cube = baker.bakeCube(sphere, bc.scene, 64);
    const auto llTable = DirectionTable::latLong(256, 128);
    const auto cubeTable = DirectionTable::cube(64);
    for (const auto& [what, table, rgba] : {std::tuple{"lat-long", llTable.get(), &ll.rgba},
                                           std::tuple{"cube", cubeTable.get(), &cube.rgba}}) {
        const Comparison c = compareToRef(*table, ref, *rgba);
        const auto w = static_cast<std::size_t>(std::max(c.worst, 0));
        EXPECT_LT(c.maxDiff, 2e-3) << what << ": worst texel " << c.worst << " at (u, v) = (" << table->u()[w] << ", "
                                  << table->v()[w] << ")";
        EXPECT_GT(c.lit, 30) << what;
        EXPECT_LT(c.ambiguous, c.texels / 200) << what;
        if (bc.expectMoved) {
            EXPECT_GT(c.moved, 20) << what;
        }
    }
}

void checkCases(const std::vector<BakeCase>& cases) {
    for (const BakeCase& c : cases) checkCase(c);
}

const glm::dvec2 kCentre{0.5, 0.5};

}  // namespace

// [SECTION] the baker against the document

TEST(LayerOps, RotateBakesAsDefined) {
    std::vector<BakeCase> cases;
    for (const double angle : {30.0, 90.0, -150.0})
        for (const glm::dvec2 pivot : {kCentre, glm::dvec2(0.45, 0.53)})
            cases.push_back({"rotate " + std::to_string(angle) + " about (" + std::to_string(pivot.x) + ", " +
                                 std::to_string(pivot.y) + ")",
                             {layerOf(blob(kCentre), {rotateOp(pivot, angle)})},
                             {}});
    checkCases(cases);
}

TEST(LayerOps, ScaleBakesAsDefined) {
    std::vector<BakeCase> cases;
    for (const double s : {0.5, 2.0})
        for (const double angle : {0.0, 45.0})
            cases.push_back({"scale " + std::to_string(s) + " along " + std::to_string(angle),
                             {layerOf(blob(kCentre), {scaleOp({0.52, 0.48}, angle, s)}, BlendMode::Add, {0.9, 0.7, 0.5},
                                      1.0, 0.01)},
                             {}});
    checkCases(cases);
}

TEST(LayerOps, SplitBakesAsDefined) {
    std::vector<BakeCase> cases;
    for (const double gap : {0.02, 0.08})
        for (const double angle : {0.0, 60.0})
            cases.push_back({"split " + std::to_string(gap) + " at " + std::to_string(angle),
                             {layerOf(blob(kCentre), {splitOp({0.51, 0.5}, angle, gap)})},
                             {}});
    checkCases(cases);
}

TEST(LayerOps, SquareBakesAsDefined) {
    std::vector<BakeCase> cases;
    for (const double k : {0.5, 1.0}) {
        cases.push_back({"square ellipse " + std::to_string(k),
                         {layerOf(Shape{{ellipse(kCentre, 0.06, 0.1)}}, {squareOp(k)})},
                         {}});
        cases.push_back({"square blob " + std::to_string(k), {layerOf(blob({0.3, 0.4}), {squareOp(k)})}, {}});
    }
    checkCases(cases);
}

TEST(LayerOps, BendBakesAsDefined) {
    // A band along u bent both ways about pivots on it and off it, along u and at an angle;
    // and after a rotate, so the bend acts on the turned band.
    std::vector<BakeCase> cases;
    const Shape band{{ellipse(kCentre, 0.12, 0.025, 48)}};
    for (const double k : {2.5, -4.0})
        for (const double angle : {0.0, 35.0})
            cases.push_back({"bend " + std::to_string(k) + " along " + std::to_string(angle),
                             {layerOf(band, {bendOp({0.5, 0.52}, angle, k)}, BlendMode::Add, {0.9, 0.8, 0.6}, 1.0, 0.01)},
                             {}});
    cases.push_back({"rotate then bend", {layerOf(band, {rotateOp(kCentre, 30.0), bendOp({0.48, 0.5}, 30.0, 3.0)})}, {}});
    cases.push_back({"bend across the seam", {layerOf(Shape{{ellipse({0.98, 0.5}, 0.1, 0.03, 48)}}, {bendOp({1.01, 0.5}, 0.0, 3.0)})}, {}});
    checkCases(cases);
}

TEST(LayerOps, BendCurvesABandIntoAnArc) {
    // The bent band's centre line: at the pivot it stays; 0.1 in u from the pivot
    // it has risen k (2 * 0.1)^2 in v (docs/operations.md), its thickness kept.
    const double k = 3.0;
    const LayerSpec layer = layerOf(Shape{{ellipse(kCentre, 0.2, 0.02, 64)}}, {bendOp(kCentre, 0.0, k)});
    const std::vector<ResolvedOp> ops = resolveOps(layer, {});
    ASSERT_EQ(ops.size(), 1u);
    for (const double du : {-0.1, 0.0, 0.1}) {
        const glm::dvec2 p = forwardPoint(ops, {0.5 + du, 0.5});
        EXPECT_NEAR(p.x, 0.5 + du, 1e-6);
        EXPECT_NEAR(p.y, 0.5 + k * (2.0 * du) * (2.0 * du), 1e-6);
        glm::vec2 back(static_cast<float>(p.x), static_cast<float>(p.y + 0.015));
        ASSERT_TRUE(inverseLookup(ops, back));
        EXPECT_NEAR(back.x, 0.5 + du, 1e-5);
        EXPECT_NEAR(back.y, 0.515, 1e-5);
    }
}

TEST(LayerOps, TranslateBakesAsDefined) {
    checkCases({
        {"translate", {layerOf(blob(kCentre), {translateOp(0.1, -0.05)})}, {}},
        {"translate across the seam", {layerOf(blob({0.85, 0.5}), {translateOp(0.3, 0.04)})}, {}},
        {"translate back across the seam", {layerOf(blob({0.1, 0.6}), {translateOp(-0.9, -0.1)})}, {}},
    });
}

TEST(LayerOps, SeamShapesAndPivots) {
    // A shape spanning u 0.98 .. 1.05 (drawn across the back seam), pivots on both sides
    // of the seam.
    const Shape seam{{ellipse({1.015, 0.5}, 0.035, 0.08, 24, true)}};
    checkCases({
        {"rotate about u 1.01", {layerOf(seam, {rotateOp({1.01, 0.5}, 40.0)})}, {}},
        {"rotate about u 0.005", {layerOf(seam, {rotateOp({0.005, 0.52}, -70.0)})}, {}},
        {"scale about u 0.99", {layerOf(seam, {scaleOp({0.99, 0.5}, 20.0, 1.8)})}, {}},
        {"split about u 1.02", {layerOf(seam, {splitOp({1.02, 0.5}, 100.0, 0.03)})}, {}},
        {"square across the seam", {layerOf(seam, {squareOp(1.0)})}, {}},
        {"blob across the seam, rotate then split",
         {layerOf(blob({0.99, 0.45}), {rotateOp({1.0, 0.45}, 120.0), splitOp({-0.01, 0.45}, 30.0, 0.05)})},
         {}},
    });
}

TEST(LayerOps, NearThePoles) {
    // Parts moved past v = 1 are cut off there.
    checkCases({
        {"rotate near the top pole", {layerOf(blob({0.3, 0.9}), {rotateOp({0.3, 0.9}, 70.0)})}, {}},
        {"translate over the top pole", {layerOf(blob({0.6, 0.88}), {translateOp(0.05, 0.08)})}, {}},
        {"scale at the bottom pole", {layerOf(blob({0.7, 0.1}), {scaleOp({0.7, 0.08}, 90.0, 2.5)})}, {}},
    });
}

TEST(LayerOps, ClampedShift) {
    // dv clamped by dv_max: the pivot moves with the clamped dv; translate's dv is not
    // clamped.
    MotionParams m = following();
    m.dvMax = 0.05;
    const SceneSpec scene = cameraAt({1.0, 4.0, 3.0});
    const double dv = std::clamp(elevation(scene.eye) / kPiD, m.dvMin, m.dvMax);
    ASSERT_EQ(dv, 0.05);
    const Offset o = computeOffset(m, scene.eye, scene.light, {0.0, 0.0, 0.0});
    EXPECT_NEAR(o.dv, 0.05, 1e-12);
    EXPECT_NEAR(o.du, std::atan2(1.0, 3.0) / (2.0 * kPiD), 1e-12);
    checkCases({
        {"clamped dv, rotate",
         {layerOf(blob(kCentre), {rotateOp({0.5, 0.5}, 50.0)}, BlendMode::Add, {1, 1, 1}, 1.0, 0.0, m)},
         scene},
        {"clamped dv, translate then split",
         {layerOf(blob(kCentre), {translateOp(0.0, 0.12), splitOp({0.5, 0.62}, 0.0, 0.04)}, BlendMode::Add,
                  {1, 1, 1}, 1.0, 0.0, m)},
         scene},
    });
}

TEST(LayerOps, Chains) {
    checkCases({
        {"rotate then split", {layerOf(blob(kCentre), {rotateOp(kCentre, 35.0), splitOp({0.5, 0.5}, 80.0, 0.04)})}, {}},
        {"square then rotate", {layerOf(blob(kCentre), {squareOp(0.9), rotateOp({0.48, 0.5}, 45.0)})}, {}},
        {"split then square", {layerOf(blob(kCentre), {splitOp({0.5, 0.49}, 10.0, 0.05), squareOp(1.0)})}, {}},
        {"scale, translate, rotate",
         {layerOf(blob(kCentre), {scaleOp(kCentre, 30.0, 1.6), translateOp(0.2, 0.05), rotateOp({0.5, 0.5}, -60.0)})},
         {}},
    });
}

TEST(LayerOps, BlendModes) {
    // Two overlapping layers, each with operations, in each mode and mixed.
    const auto pair = [](BlendMode a, BlendMode b) {
        return std::vector<LayerSpec>{
            layerOf(blob(kCentre), {rotateOp(kCentre, 25.0)}, a, {0.9, 0.6, 0.3}, 0.8, 0.01),
            layerOf(Shape{{ellipse({0.53, 0.52}, 0.05, 0.09)}}, {splitOp({0.53, 0.52}, 45.0, 0.03), squareOp(0.7)}, b,
                    {0.3, 0.7, 1.0}, 0.9),
        };
    };
    checkCases({
        {"add", pair(BlendMode::Add, BlendMode::Add), {}},
        {"screen", pair(BlendMode::Screen, BlendMode::Screen), {}},
        {"over", pair(BlendMode::Over, BlendMode::Over), {}},
        {"add then over", pair(BlendMode::Add, BlendMode::Over), {}},
        {"over then screen", pair(BlendMode::Over, BlendMode::Screen), {}},
    });
}

TEST(LayerOps, ShiftedAndDisplacedLayers) {
    // A shifted layer (weights 1: its mask moved by (du, dv)) and a displaced one (weights
    // 0.5 and 1: its mask drawn at c_i + w_i (du, dv)); the pivots move by the whole shift,
    // the square's rectangle is the displaced points'.
    const SceneSpec scene = cameraAt({3.0, 2.0, 4.0});
    const MotionParams m = following();
    const Offset o = computeOffset(m, scene.eye, scene.light, {0.0, 0.0, 0.0});
    ASSERT_GT(std::fabs(o.du), 0.05);
    ASSERT_GT(std::fabs(o.dv), 0.05);
    checkCases({
        {"shifted, rotate",
         {layerOf(blob(kCentre), {rotateOp(kCentre, 60.0)}, BlendMode::Add, {1, 1, 1}, 1.0, 0.0, m)},
         scene},
        {"shifted, square then split",
         {layerOf(blob(kCentre), {squareOp(1.0), splitOp(kCentre, 20.0, 0.03)}, BlendMode::Over, {1, 0.8, 0.6}, 1.0,
                  0.005, m)},
         scene},
        {"displaced, rotate",
         {layerOf(blob(kCentre, 1.0, 0.5), {rotateOp(kCentre, -40.0)}, BlendMode::Add, {1, 1, 1}, 1.0, 0.0, m)},
         scene},
        {"displaced, square then scale",
         {layerOf(blob(kCentre, 1.2, 0.5), {squareOp(1.0), scaleOp({0.5, 0.45}, 70.0, 0.6)}, BlendMode::Screen,
                  {0.8, 0.9, 1.0}, 1.0, 0.0, m)},
         scene},
        {"shifted and displaced, overlapping",
         {layerOf(blob(kCentre), {translateOp(0.02, 0.0), rotateOp(kCentre, 15.0)}, BlendMode::Add, {0.7, 0.5, 0.3},
                  1.0, 0.0, m),
          layerOf(blob({0.52, 0.5}, 0.8, 0.5), {splitOp(kCentre, 90.0, 0.04)}, BlendMode::Over, {0.2, 0.4, 0.9}, 1.0,
                  0.0, m)},
         scene},
    });
}

// [SECTION] the maps

namespace {

// A random chain of one to three operations about points near `around`.
std::vector<LayerOp> randomOps(std::mt19937& rng, glm::dvec2 around, double reach) {
    std::uniform_int_distribution<int> count(1, 3), kind(0, 5);
    std::uniform_real_distribution<double> off(-reach, reach), angle(-180.0, 180.0), lg(-1.0, 1.0), gap(0.0, 0.1),
        amount(0.0, 1.0);
    std::vector<LayerOp> ops;
    const int n = count(rng);
    for (int i = 0; i < n; ++i) {
        const glm::dvec2 pivot = around + glm::dvec2(off(rng), off(rng));
        switch (kind(rng)) {
            case 0: ops.push_back(translateOp(0.5 * off(rng), 0.5 * off(rng))); break;
            case 1: ops.push_back(rotateOp(pivot, angle(rng))); break;
            case 2: ops.push_back(scaleOp(pivot, angle(rng), std::pow(3.0, lg(rng)))); break;
            case 3: ops.push_back(splitOp(pivot, angle(rng), gap(rng))); break;
            case 4: ops.push_back(bendOp(pivot, angle(rng), 6.0 * (amount(rng) - 0.5))); break;
            default: ops.push_back(squareOp(amount(rng))); break;
        }
    }
    return ops;
}

double uDistance(double a, double b) {
    const double d = a - b;
    return std::fabs(d - std::round(d));
}

}  // namespace

TEST(LayerOps, ForwardThenInverseReturnsThePoint) {
    std::mt19937 rng(20261216);
    std::uniform_real_distribution<double> shiftU(-0.3, 0.3), shiftV(-0.1, 0.1), near(-0.08, 0.08);
    int checked = 0, skipped = 0;
    for (int trial = 0; trial < 300; ++trial) {
        const glm::dvec2 centre(0.2 + 0.6 * (trial % 7) / 6.0 + (trial % 3 == 0 ? 0.7 : 0.0), 0.3 + 0.05 * (trial % 9));
        LayerSpec layer = layerOf(blob(centre), randomOps(rng, centre, 0.05));
        const Offset shift{shiftU(rng), shiftV(rng)};
        const std::vector<ResolvedOp> ops = resolveOps(layer, shift);
        const std::vector<RefOp> ref = refOps(layer, shift);
        for (int i = 0; i < 40; ++i) {
            const glm::dvec2 p = centre + glm::dvec2(shift.du, shift.dv) + glm::dvec2(near(rng), near(rng));
            // The forward map here, step by step, noting points on a cut line (they may go
            // either way in float).
            glm::dvec2 q = p;
            bool onCut = false;
            for (const RefOp& r : ref) {
                if (r.kind == LayerOpKind::Split) {
                    const glm::dvec2 n(-std::sin(r.angle), std::cos(r.angle));
                    if (std::fabs(glm::dot(toFrame(q, r.pivot), n)) < 1e-4) onCut = true;
                }
                q = forwardRef(r, q);
                // An image more than half a turn from the pivot is not where the texel
                // there comes from (the texel's turn is another one).
                if (r.kind != LayerOpKind::Translate &&
                    std::fabs(q.x - (r.kind == LayerOpKind::Square ? r.c.x : r.pivot.x)) > 0.5 - 1e-4)
                    onCut = true;
            }
            if (onCut) {
                ++skipped;
                continue;
            }
            const glm::dvec2 f = forwardPoint(ops, p);
            ASSERT_LT(uDistance(f.x, q.x), 1e-5) << "trial " << trial;
            ASSERT_NEAR(f.y, q.y, 1e-5) << "trial " << trial;
            glm::vec2 back(static_cast<float>(f.x), static_cast<float>(f.y));
            ASSERT_TRUE(inverseLookup(ops, back)) << "trial " << trial;
            ASSERT_LT(uDistance(static_cast<double>(back.x), p.x), 1e-4) << "trial " << trial;
            ASSERT_NEAR(static_cast<double>(back.y), p.y, 1e-4) << "trial " << trial;
            ++checked;
        }
    }
    EXPECT_GT(checked, 11000);
    EXPECT_LT(skipped, 300);
}

TEST(LayerOps, ForwardBoxHoldsTheImages) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u0(-0.5, 1.5), v0(0.05, 0.8), size(0.005, 0.35), unit(0.0, 1.0),
        pu(-0.2, 1.2), pv(0.1, 0.9);
    int points = 0;
    for (int trial = 0; trial < 400; ++trial) {
        const double uMin = u0(rng), vMin = v0(rng);
        const UvBox box{uMin, uMin + size(rng), vMin, vMin + size(rng)};
        // Pivots anywhere, also across the seam and half a turn away from the box.
        const glm::dvec2 centre(0.5 * (box.uMin + box.uMax), 0.5 * (box.vMin + box.vMax));
        LayerSpec layer = layerOf(blob(centre), randomOps(rng, {pu(rng), pv(rng)}, 0.3));
        const Offset shift{0.2 * unit(rng) - 0.1, 0.1 * unit(rng) - 0.05};
        const std::vector<ResolvedOp> ops = resolveOps(layer, shift);
        const UvBox out = forwardBox(ops, box);
        const bool allU = out.uMax - out.uMin >= 1.0;
        for (int i = 0; i < 60; ++i) {
            const glm::dvec2 p(box.uMin + unit(rng) * (box.uMax - box.uMin), box.vMin + unit(rng) * (box.vMax - box.vMin));
            const glm::dvec2 f = forwardPoint(ops, p);
            constexpr double eps = 1e-6;
            if (!allU) {
                const double u = out.uMin + (f.x - out.uMin - std::floor(f.x - out.uMin));   // f.x's turn from uMin
                EXPECT_LE(u, out.uMax + eps) << "trial " << trial << " point " << i;
            }
            EXPECT_GE(f.y, out.vMin - eps) << "trial " << trial;
            EXPECT_LE(f.y, out.vMax + eps) << "trial " << trial;
            ++points;
        }
    }
    EXPECT_EQ(points, 400 * 60);
}

namespace {

// Every texel of a 256 x 128 lat-long that the rule lights for the layer, evaluated
// without the baker's skipping (sampleLayer: as the GPU passes evaluate every texel):
// equal to the evaluation here, and inside forwardBox of the mask's extent (with the
// baker's margin of one mask texel). Returns the number of lit texels.
int checkEveryTexel(const LayerSpec& layer, const SceneSpec& scene, const std::string& what) {
    SphereSpec sphere;
    sphere.layers = {layer};
    const std::vector<RefLayer> ref = refLayers(sphere, scene, 128);
    LayerMaskCache cache;
    const std::vector<PreparedLayer> prepared = cache.prepare(sphere, scene, 128);
    if (prepared.empty()) return 0;
    const PreparedLayer& pl = prepared.front();
    const MaskRaster& mask = *pl.mask;
    const double du = pl.shifted ? pl.offset.du : 0.0, dv = pl.shifted ? pl.offset.dv : 0.0;
    const UvBox box = forwardBox(pl.ops, {mask.uMin + du - 1.0 / mask.width, mask.uMax + du + 1.0 / mask.width,
                                          mask.vMin + dv - 1.0 / mask.height, mask.vMax + dv + 1.0 / mask.height});
    const auto table = DirectionTable::latLong(256, 128);
    int lit = 0, outside = 0, differ = 0;
    for (int k = 0; k < table->pixelCount(); ++k) {
        const auto i = static_cast<std::size_t>(k);
        const glm::dvec2 q(static_cast<double>(table->u()[i]), static_cast<double>(table->v()[i]));
        const double got = static_cast<double>(sampleLayer(pl, q));
        bool ambiguous = false;
        const double want = layerValue(ref[0], q, true, ambiguous);
        if (ambiguous && spread(ref, q, want) > 1e-3) continue;
        if (std::fabs(got - want) > 2e-3) {
            if (differ++ == 0)
                ADD_FAILURE() << what << ": at (" << q.x << ", " << q.y << ") the rule gives " << got << ", the document "
                              << want;
        }
        if (!(got > 0.0)) continue;
        ++lit;
        const bool inU = box.uMax - box.uMin >= 1.0 || box.uMin + (q.x - box.uMin - std::floor(q.x - box.uMin)) <= box.uMax;
        if (!inU || q.y < box.vMin || q.y > box.vMax) {
            if (outside++ == 0)
                ADD_FAILURE() << what << ": lit texel (" << q.x << ", " << q.y << ") outside the box u " << box.uMin << " .. "
                              << box.uMax << ", v " << box.vMin << " .. " << box.vMax;
        }
    }
    EXPECT_EQ(differ, 0) << what;
    EXPECT_EQ(outside, 0) << what;
    return lit;
}

}  // namespace

TEST(LayerOps, EveryLitTexelIsInTheForwardBox) {
    std::mt19937 rng(99);
    std::uniform_real_distribution<double> pu(-0.2, 1.2), pv(0.2, 0.8);
    const SceneSpec scene = cameraAt({3.0, 2.0, 4.0});
    int lit = 0;
    for (int trial = 0; trial < 40; ++trial) {
        const glm::dvec2 c(0.1 + 0.8 * (trial % 5) / 4.0, 0.35 + 0.3 * (trial % 3) / 2.0);
        const LayerSpec layer = layerOf(blob(c, 1.5, trial % 4 == 0 ? 0.5 : 1.0), randomOps(rng, {pu(rng), pv(rng)}, 0.2),
                                        BlendMode::Add, {1, 1, 1}, 1.0, 0.0, trial % 2 == 0 ? following() : MotionParams{});
        lit += checkEveryTexel(layer, scene, "trial " + std::to_string(trial));
    }
    EXPECT_GT(lit, 10000);
}

TEST(LayerOps, SqueezedShapeAppearsOnce) {
    // Squeezed along u about its pivot, the shape is drawn once, near the pivot: the
    // texels half a turn away do not take it from the turn beyond (u - 1).
    for (const double s : {0.5, 0.3}) {
        const LayerSpec layer = layerOf(blob(kCentre), {scaleOp(kCentre, 0.0, s)});
        SCOPED_TRACE(s);
        EXPECT_GT(checkEveryTexel(layer, {}, "squeeze " + std::to_string(s)), 100);
        LayerMaskCache cache;
        SphereSpec sphere;
        sphere.layers = {layer};
        const std::vector<PreparedLayer> p = cache.prepare(sphere, {}, 256);
        ASSERT_EQ(p.size(), 1u);
        EXPECT_GT(sampleLayer(p[0], {0.5 + 0.02 * s, 0.5}), 0.99f);
        // Where the point 0.02 right of the pivot one turn beyond (u - 1) would go.
        EXPECT_EQ(sampleLayer(p[0], {0.5 + s * (0.02 - 1.0), 0.5}), 0.0f);
    }
}

// [SECTION] operations at rest, the square across the seam

TEST(LayerOps, OperationsAtRestChangeNothing) {
    const std::vector<LayerOp> rest{rotateOp({0.3, 0.7}, 0.0), scaleOp({0.4, 0.4}, 30.0, 1.0),
                                    splitOp({0.5, 0.5}, 45.0, 0.0), squareOp(0.0), translateOp(0.0, 0.0),
                                    bendOp({0.5, 0.5}, 20.0, 0.0)};
    const SceneSpec scene = cameraAt({3.0, 2.0, 4.0});
    for (const bool displaced : {false, true}) {
        SCOPED_TRACE(displaced ? "displaced" : "shifted");
        LayerSpec with = layerOf(blob(kCentre, 1.0, displaced ? 0.5 : 1.0), rest, BlendMode::Screen, {0.9, 0.8, 0.7},
                                 0.9, 0.01, following());
        LayerSpec without = with;
        without.ops.clear();
        EXPECT_TRUE(resolveOps(with, computeOffset(with.motion, scene.eye, scene.light, {})).empty());
        SphereSpec a, b;
        a.layers = {with, layerOf(blob({0.55, 0.5}), {}, BlendMode::Over)};
        b.layers = {without, layerOf(blob({0.55, 0.5}), {}, BlendMode::Over)};
        Baker baker;
        const RgbaImage la = baker.bakeLatLong(a, scene, 256, 128), lb = baker.bakeLatLong(b, scene, 256, 128);
        ASSERT_EQ(la.rgba.size(), lb.rgba.size());
        EXPECT_EQ(std::memcmp(la.rgba.data(), lb.rgba.data(), la.rgba.size() * sizeof(float)), 0);
        const CubeMapImage ca = baker.bakeCube(a, scene, 64), cb = baker.bakeCube(b, scene, 64);
        ASSERT_EQ(ca.rgba.size(), cb.rgba.size());
        EXPECT_EQ(std::memcmp(ca.rgba.data(), cb.rgba.data(), ca.rgba.size() * sizeof(float)), 0);
        float sum = 0.0f;
        for (const float x : la.rgba) sum += x;
        EXPECT_GT(sum, 10.0f);
    }
    // A square of a shape that is a line (no height) is at rest too.
    Outline line;
    line.points = {{{0.4, 0.5}, 1.0, false}, {{0.6, 0.5}, 1.0, false}};
    EXPECT_TRUE(resolveOps(layerOf(Shape{{line}}, {squareOp(1.0)}), {}).empty());
    // A turn, a scale, a gap or an amount that is not at rest stays.
    EXPECT_EQ(resolveOps(layerOf(blob(kCentre), {rotateOp(kCentre, 1e-3), scaleOp(kCentre, 0.0, 1.001),
                                                 splitOp(kCentre, 0.0, 1e-4), squareOp(0.01), translateOp(0.0, 1e-4),
                                                 bendOp(kCentre, 0.0, 1e-3)}),
                         {})
                  .size(),
              6u);
}

TEST(LayerOps, SquareAcrossTheSeamIsOneRectangle) {
    // A round ellipse over u 0.95 .. 1.05 (drawn across the seam); at amount 1 it fills its
    // rectangle, corners included, on both sides of the seam.
    const LayerSpec layer = layerOf(Shape{{ellipse({1.0, 0.5}, 0.05, 0.05, 32)}}, {squareOp(1.0)});
    const std::vector<ResolvedOp> ops = resolveOps(layer, {});
    ASSERT_EQ(ops.size(), 1u);
    EXPECT_LT(uDistance(static_cast<double>(ops[0].a.x), 0.0), 1e-6);
    EXPECT_NEAR(ops[0].a.y, 0.5f, 1e-6f);
    EXPECT_NEAR(ops[0].a.z, 0.05f, 1e-6f);
    EXPECT_NEAR(ops[0].a.w, 0.05f, 1e-6f);

    SphereSpec sphere;
    sphere.layers = {layer};
    LayerMaskCache cache;
    const std::vector<PreparedLayer> prepared = cache.prepare(sphere, {}, 512);
    ASSERT_EQ(prepared.size(), 1u);
    LayerSpec plainLayer = layer;
    plainLayer.ops.clear();
    SphereSpec plainSphere;
    plainSphere.layers = {plainLayer};
    LayerMaskCache plainCache;
    const std::vector<PreparedLayer> plain = plainCache.prepare(plainSphere, {}, 512);
    for (const glm::dvec2 z : {glm::dvec2(0.9, 0.9), glm::dvec2(-0.9, 0.9), glm::dvec2(0.9, -0.9), glm::dvec2(-0.9, -0.9)}) {
        const glm::dvec2 corner(1.0 + 0.05 * z.x - (z.x > 0 ? 1.0 : 0.0), 0.5 + 0.05 * z.y);   // u in [0, 1)
        EXPECT_GT(sampleLayer(prepared[0], corner), 0.99f) << corner.x << ", " << corner.y;
        EXPECT_LT(sampleLayer(plain[0], corner), 0.01f) << corner.x << ", " << corner.y;
        // The same through the baker's lookup form.
        EXPECT_EQ(sampleLayer(*prepared[0].mask, prepared[0].shifted, corner, prepared[0].offset, prepared[0].ops),
                  sampleLayer(prepared[0], corner));
    }
    // And the bake agrees with the evaluation above.
    checkCase({"square across the seam", {layer}, {}});

    // The same with the shape drawn as two outlines on either side of the seam (u 0.95 ..
    // 0.99 and 0.01 .. 0.05): still one rectangle, u 0.95 .. 1.05, not one around the
    // whole canvas.
    const LayerSpec two = layerOf(Shape{{ellipse({0.97, 0.5}, 0.02, 0.05, 16), ellipse({0.03, 0.5}, 0.02, 0.05, 16)}},
                                  {squareOp(1.0)});
    const std::vector<ResolvedOp> twoOps = resolveOps(two, {});
    ASSERT_EQ(twoOps.size(), 1u);
    EXPECT_LT(uDistance(static_cast<double>(twoOps[0].a.x), 0.0), 1e-6);
    EXPECT_NEAR(twoOps[0].a.z, 0.05f, 1e-6f);
    EXPECT_NEAR(twoOps[0].a.w, 0.05f, 1e-6f);
    checkCase({"square of two outlines across the seam", {two}, {}});
}
