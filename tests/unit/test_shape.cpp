// Shape outlines: weights, displacement, flattening of centripetal Catmull-Rom segments,
// signed area and the periodic non-zero point test (DESIGN.md section 1, "Shapes").

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include <glm/geometric.hpp>

#include "glint/shape/shape.hpp"

namespace {

using glint::ControlPoint;
using glint::Outline;
using glint::Polygon;
using glint::Shape;
using glm::dvec2;

constexpr double kPi = std::numbers::pi;

Outline outlineOf(const std::vector<dvec2>& pts, bool smooth) {
    Outline o;
    for (const dvec2& p : pts) o.points.push_back(ControlPoint{p, 1.0, smooth});
    return o;
}

Shape shapeOf(const std::vector<Outline>& outlines) {
    Shape s;
    s.outlines = outlines;
    return s;
}

std::vector<dvec2> regularPolygon(dvec2 centre, double radius, int n, double phase = 0.0) {
    std::vector<dvec2> pts;
    for (int i = 0; i < n; ++i) {
        const double a = phase + 2.0 * kPi * static_cast<double>(i) / static_cast<double>(n);
        pts.push_back(centre + radius * dvec2(std::cos(a), std::sin(a)));
    }
    return pts;
}

double distanceToSegment(const dvec2& p, const dvec2& a, const dvec2& b) {
    const dvec2 ab = b - a;
    const double len2 = glm::dot(ab, ab);
    const double t = len2 > 0.0 ? std::clamp(glm::dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
    return glm::distance(p, a + t * ab);
}

// Centripetal Catmull-Rom between p1 and p2 evaluated with the Barry-Goldman pyramid
// (an evaluation independent of the Bezier conversion under test); s in [0, 1].
dvec2 centripetalCatmullRom(const dvec2& p0, const dvec2& p1, const dvec2& p2, const dvec2& p3,
                            double s) {
    const double t0 = 0.0;
    const double t1 = t0 + std::sqrt(glm::distance(p0, p1));
    const double t2 = t1 + std::sqrt(glm::distance(p1, p2));
    const double t3 = t2 + std::sqrt(glm::distance(p2, p3));
    const double t = t1 + s * (t2 - t1);
    const dvec2 a1 = ((t1 - t) * p0 + (t - t0) * p1) / (t1 - t0);
    const dvec2 a2 = ((t2 - t) * p1 + (t - t1) * p2) / (t2 - t1);
    const dvec2 a3 = ((t3 - t) * p2 + (t - t2) * p3) / (t3 - t2);
    const dvec2 b1 = ((t2 - t) * a1 + (t - t0) * a2) / (t2 - t0);
    const dvec2 b2 = ((t3 - t) * a2 + (t - t1) * a3) / (t3 - t1);
    return ((t2 - t) * b1 + (t - t1) * b2) / (t2 - t1);
}

// Index of the point in the polygon equal to p, or -1.
int indexOf(const Polygon& poly, const dvec2& p) {
    for (std::size_t i = 0; i < poly.size(); ++i) {
        if (poly[i] == p) return static_cast<int>(i);
    }
    return -1;
}

// Turning angle (radians) of the polyline at vertex i.
double turningAngle(const Polygon& poly, int i) {
    const int n = static_cast<int>(poly.size());
    const dvec2 a = poly[static_cast<std::size_t>((i + n - 1) % n)];
    const dvec2 b = poly[static_cast<std::size_t>(i)];
    const dvec2 c = poly[static_cast<std::size_t>((i + 1) % n)];
    const dvec2 d1 = glm::normalize(b - a);
    const dvec2 d2 = glm::normalize(c - b);
    return std::acos(std::clamp(glm::dot(d1, d2), -1.0, 1.0));
}

}  // namespace

TEST(ShapeWeights, AllWeightsOne) {
    Shape s = shapeOf({outlineOf({{0, 0}, {1, 0}, {0, 1}}, false)});
    EXPECT_TRUE(s.allWeightsOne());
    EXPECT_TRUE(Shape{}.allWeightsOne());
    s.outlines.push_back(outlineOf({{0, 0}, {1, 0}, {0, 1}}, true));
    s.outlines[1].points[2].weight = 0.5;
    EXPECT_FALSE(s.allWeightsOne());
    s.outlines[1].points[2].weight = 1.0;
    EXPECT_TRUE(s.allWeightsOne());
}

TEST(ShapeDisplace, MovesEachPointByItsWeight) {
    Shape s = shapeOf({outlineOf({{0.1, 0.2}, {0.4, 0.2}, {0.3, 0.6}}, true)});
    s.outlines[0].points[0].weight = 0.0;
    s.outlines[0].points[1].weight = 0.5;
    s.outlines[0].points[2].weight = -2.0;
    const Shape d = glint::displaceShape(s, {0.2, -0.1});
    ASSERT_EQ(d.outlines.size(), 1u);
    ASSERT_EQ(d.outlines[0].points.size(), 3u);
    EXPECT_EQ(d.outlines[0].points[0].uv, dvec2(0.1, 0.2));
    EXPECT_DOUBLE_EQ(d.outlines[0].points[1].uv.x, 0.5);
    EXPECT_DOUBLE_EQ(d.outlines[0].points[1].uv.y, 0.15);
    EXPECT_DOUBLE_EQ(d.outlines[0].points[2].uv.x, -0.1);
    EXPECT_DOUBLE_EQ(d.outlines[0].points[2].uv.y, 0.8);
    // Weights and corner/smooth flags travel along.
    for (std::size_t i = 0; i < 3; ++i) {
        EXPECT_EQ(d.outlines[0].points[i].weight, s.outlines[0].points[i].weight);
        EXPECT_EQ(d.outlines[0].points[i].smooth, s.outlines[0].points[i].smooth);
    }
    // All weights 1: a plain translation.
    const Shape t = glint::displaceShape(shapeOf({outlineOf({{0.1, 0.2}, {0.4, 0.2}}, false)}),
                                         {0.25, 0.5});
    EXPECT_EQ(t.outlines[0].points[0].uv, dvec2(0.35, 0.7));
    EXPECT_EQ(t.outlines[0].points[1].uv, dvec2(0.65, 0.7));
}

TEST(ShapeSignedArea, ShoelaceAndOrientation) {
    const Polygon ccw = {{0.0, 0.0}, {0.5, 0.0}, {0.5, 0.25}, {0.0, 0.25}};
    EXPECT_DOUBLE_EQ(glint::signedArea(ccw), 0.125);
    Polygon cw(ccw.rbegin(), ccw.rend());
    EXPECT_DOUBLE_EQ(glint::signedArea(cw), -0.125);
    // Far from the origin: still exact enough.
    Polygon far = ccw;
    for (dvec2& p : far) p += dvec2(1.0e6, -3.0e5);
    EXPECT_NEAR(glint::signedArea(far), 0.125, 1e-9);
    EXPECT_EQ(glint::signedArea(Polygon{{0, 0}, {1, 1}}), 0.0);
    // Concave (an L).
    const Polygon l = {{0, 0}, {3, 0}, {3, 1}, {1, 1}, {1, 2}, {0, 2}};
    EXPECT_DOUBLE_EQ(glint::signedArea(l), 4.0);
}

TEST(ShapeFlatten, CornerOutlinesComeBackUnchanged) {
    const std::vector<dvec2> pts = {{0.1, 0.1}, {0.4, 0.15}, {0.35, 0.5}, {0.2, 0.3}};
    const auto polys = glint::flattenShape(shapeOf({outlineOf(pts, false)}), 1e-4);
    ASSERT_EQ(polys.size(), 1u);
    EXPECT_EQ(polys[0], Polygon(pts.begin(), pts.end()));
}

TEST(ShapeFlatten, DuplicatesRemovedAndDegenerateOutlinesDropped) {
    // Consecutive duplicates (including last == first) collapse.
    const auto polys = glint::flattenShape(
        shapeOf({outlineOf({{0, 0}, {0, 0}, {1, 0}, {1, 0}, {0, 1}, {0, 0}}, false)}), 1e-3);
    ASSERT_EQ(polys.size(), 1u);
    EXPECT_EQ(polys[0], (Polygon{{0, 0}, {1, 0}, {0, 1}}));
    // Fewer than three distinct points: no polygon, smooth or not.
    for (bool smooth : {false, true}) {
        EXPECT_TRUE(glint::flattenShape(shapeOf({outlineOf({}, smooth)}), 1e-3).empty());
        EXPECT_TRUE(glint::flattenShape(shapeOf({outlineOf({{0.2, 0.2}}, smooth)}), 1e-3).empty());
        EXPECT_TRUE(glint::flattenShape(
                        shapeOf({outlineOf({{0.2, 0.2}, {0.5, 0.5}, {0.2, 0.2}}, smooth)}), 1e-3)
                        .empty());
    }
    // A degenerate outline next to a good one keeps only the good one.
    const auto two = glint::flattenShape(
        shapeOf({outlineOf({{0.2, 0.2}, {0.2, 0.2}}, true), outlineOf({{0, 0}, {1, 0}, {0, 1}}, true)}),
        1e-3);
    EXPECT_EQ(two.size(), 1u);
}

TEST(ShapeFlatten, RejectsBadTolerance) {
    const Shape s = shapeOf({outlineOf({{0, 0}, {1, 0}, {0, 1}}, true)});
    EXPECT_THROW(glint::flattenShape(s, 0.0), std::invalid_argument);
    EXPECT_THROW(glint::flattenShape(s, -1.0), std::invalid_argument);
    EXPECT_THROW(glint::flattenShape(s, std::nan("")), std::invalid_argument);
    EXPECT_THROW(glint::flattenShape(s, INFINITY), std::invalid_argument);
}

TEST(ShapeFlatten, SmoothOctagonIsNearlyACircle) {
    const double r = 0.2;
    const auto polys = glint::flattenShape(
        shapeOf({outlineOf(regularPolygon({0.5, 0.5}, r, 8), true)}), 1e-6);
    ASSERT_EQ(polys.size(), 1u);
    const double area = glint::signedArea(polys[0]);
    EXPECT_NEAR(area / (kPi * r * r), 1.0, 0.02);
    // Much rounder than the octagon itself (area 2 sqrt(2) r^2 = 0.9003 of the circle).
    EXPECT_GT(area / (kPi * r * r), 0.98);
    // Every vertex near the circle.
    for (const dvec2& p : polys[0]) EXPECT_NEAR(glm::distance(p, dvec2(0.5, 0.5)), r, 0.02 * r);
}

TEST(ShapeFlatten, ToleranceHonouredOnCentripetalCurve) {
    // Irregular spacing, so the centripetal knots matter.
    const std::vector<dvec2> pts = {{0.10, 0.20}, {0.45, 0.05}, {0.50, 0.12},
                                    {0.80, 0.40}, {0.40, 0.70}, {0.15, 0.55}};
    const std::size_t n = pts.size();
    for (double tol : {1e-2, 1e-3, 1e-5}) {
        const auto polys = glint::flattenShape(shapeOf({outlineOf(pts, true)}), tol);
        ASSERT_EQ(polys.size(), 1u);
        const Polygon& poly = polys[0];
        std::vector<int> at;
        for (const dvec2& p : pts) {
            at.push_back(indexOf(poly, p));
            ASSERT_GE(at.back(), 0) << "control points lie on the polyline";
        }
        for (std::size_t s = 0; s < n; ++s) {
            const dvec2& p0 = pts[(s + n - 1) % n];
            const dvec2& p1 = pts[s];
            const dvec2& p2 = pts[(s + 1) % n];
            const dvec2& p3 = pts[(s + 2) % n];
            const int first = at[s];
            int last = at[(s + 1) % n];
            if (last == 0) last = static_cast<int>(poly.size());
            ASSERT_GT(last, first);
            Polygon piece;
            for (int i = first; i <= last; ++i) {
                piece.push_back(poly[static_cast<std::size_t>(i) % poly.size()]);
            }
            // Dense samples of the true curve.
            const int samples = 4000;
            std::vector<dvec2> curve;
            for (int k = 0; k <= samples; ++k) {
                curve.push_back(centripetalCatmullRom(p0, p1, p2, p3, k / double(samples)));
            }
            double spacing = 0.0;
            for (std::size_t k = 1; k < curve.size(); ++k) {
                spacing = std::max(spacing, glm::distance(curve[k - 1], curve[k]));
            }
            // Curve -> polyline within tol.
            for (const dvec2& c : curve) {
                double d = INFINITY;
                for (std::size_t i = 0; i + 1 < piece.size(); ++i) {
                    d = std::min(d, distanceToSegment(c, piece[i], piece[i + 1]));
                }
                EXPECT_LE(d, tol * (1.0 + 1e-9)) << "segment " << s << " tol " << tol;
            }
            // Polyline vertices on the curve, polyline edge midpoints within tol of it.
            auto distToCurve = [&](const dvec2& p) {
                double d = INFINITY;
                for (const dvec2& c : curve) d = std::min(d, glm::distance(p, c));
                return d;
            };
            for (std::size_t i = 0; i < piece.size(); ++i) {
                EXPECT_LE(distToCurve(piece[i]), 1e-9 + spacing);
                if (i + 1 < piece.size()) {
                    EXPECT_LE(distToCurve(0.5 * (piece[i] + piece[i + 1])), tol + spacing);
                }
            }
        }
        // Tighter tolerance -> more points, but not absurdly many.
        EXPECT_LT(poly.size(), 20000u);
    }
    const auto coarse = glint::flattenShape(shapeOf({outlineOf(pts, true)}), 1e-2);
    const auto fine = glint::flattenShape(shapeOf({outlineOf(pts, true)}), 1e-5);
    EXPECT_LT(coarse[0].size(), fine[0].size());
}

TEST(ShapeFlatten, CornersStayCorners) {
    // An octagon of smooth points with one corner.
    std::vector<dvec2> pts = regularPolygon({0.5, 0.5}, 0.2, 8);
    Outline o = outlineOf(pts, true);
    o.points[0].smooth = false;
    const auto polys = glint::flattenShape(shapeOf({o}), 1e-6);
    ASSERT_EQ(polys.size(), 1u);
    const Polygon& poly = polys[0];
    const int corner = indexOf(poly, pts[0]);
    ASSERT_GE(corner, 0);
    EXPECT_GT(turningAngle(poly, corner), 10.0 * kPi / 180.0);
    for (std::size_t i = 1; i < pts.size(); ++i) {
        const int k = indexOf(poly, pts[i]);
        ASSERT_GE(k, 0);
        EXPECT_LT(turningAngle(poly, k), 1.0 * kPi / 180.0) << "smooth point " << i;
    }

    // Two corners in a row: the segment between them is straight.
    Outline sq = outlineOf({{0.2, 0.2}, {0.6, 0.2}, {0.6, 0.6}, {0.2, 0.6}}, true);
    sq.points[0].smooth = false;
    sq.points[1].smooth = false;
    const Polygon p2 = glint::flattenShape(shapeOf({sq}), 1e-5)[0];
    const int a = indexOf(p2, {0.2, 0.2});
    const int b = indexOf(p2, {0.6, 0.2});
    ASSERT_GE(a, 0);
    ASSERT_GE(b, 0);
    EXPECT_EQ(b, a + 1);
    // The corner at a: the curve arriving from the smooth point (0.2, 0.6) leaves the
    // straight edge at an angle, and no vertex lies below the straight edge.
    EXPECT_GT(turningAngle(p2, a), 10.0 * kPi / 180.0);
    for (const dvec2& p : p2) EXPECT_GE(p.y, 0.2 - 1e-12);
}

TEST(ShapeCoversPoint, NonZeroAndPeriodicInU) {
    // A square straddling the seam.
    const std::vector<Polygon> seam = {{{0.9, 0.4}, {1.1, 0.4}, {1.1, 0.6}, {0.9, 0.6}}};
    EXPECT_TRUE(glint::coversPoint(seam, {0.95, 0.5}));
    EXPECT_TRUE(glint::coversPoint(seam, {0.05, 0.5}));
    EXPECT_TRUE(glint::coversPoint(seam, {1.05, 0.5}));
    EXPECT_TRUE(glint::coversPoint(seam, {-0.95, 0.5}));
    EXPECT_TRUE(glint::coversPoint(seam, {7.05, 0.5}));
    EXPECT_FALSE(glint::coversPoint(seam, {0.5, 0.5}));
    EXPECT_FALSE(glint::coversPoint(seam, {0.05, 0.7}));
    EXPECT_FALSE(glint::coversPoint(seam, {0.05, 0.3}));
    // Clockwise works the same (non-zero, not positive).
    std::vector<Polygon> cw = seam;
    std::reverse(cw[0].begin(), cw[0].end());
    EXPECT_TRUE(glint::coversPoint(cw, {0.05, 0.5}));
    EXPECT_FALSE(glint::coversPoint(cw, {0.5, 0.5}));

    // Pentagram: the centre has winding 2, covered under non-zero.
    Polygon star;
    for (int i = 0; i < 5; ++i) {
        const double a = kPi / 2 + 4.0 * kPi * i / 5.0;
        star.push_back(dvec2(0.5, 0.5) + 0.3 * dvec2(std::cos(a), std::sin(a)));
    }
    EXPECT_TRUE(glint::coversPoint({star}, {0.5, 0.5}));
    EXPECT_TRUE(glint::coversPoint({star}, {0.5, 0.75}));   // in the top tip
    EXPECT_FALSE(glint::coversPoint({star}, {0.5, 0.21}));  // between the bottom tips

    // Two overlapping outlines of opposite orientation: covered where either is.
    const Polygon ccw = {{0.1, 0.1}, {0.3, 0.1}, {0.3, 0.3}, {0.1, 0.3}};
    Polygon cw2 = {{0.2, 0.2}, {0.4, 0.2}, {0.4, 0.4}, {0.2, 0.4}};
    std::reverse(cw2.begin(), cw2.end());
    EXPECT_TRUE(glint::coversPoint({ccw, cw2}, {0.15, 0.15}));
    EXPECT_TRUE(glint::coversPoint({ccw, cw2}, {0.35, 0.35}));
    // Where they overlap the windings cancel (+1 - 1): not covered by the non-zero rule.
    EXPECT_FALSE(glint::coversPoint({ccw, cw2}, {0.25, 0.25}));

    EXPECT_FALSE(glint::coversPoint({}, {0.5, 0.5}));
}
