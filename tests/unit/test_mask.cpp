// The highlight mask rasterizer: exact area coverage, wrap in u, rows off the sphere,
// feathering, bilinear sampling (DESIGN.md section 1, "Shapes and the highlight mask").

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include "glint/shape/mask.hpp"
#include "glint/shape/shape.hpp"

namespace {

using glint::MaskOptions;
using glint::MaskRaster;
using glint::Polygon;
using glm::dvec2;

constexpr double kPi = std::numbers::pi;

MaskOptions options(int w, int h, double softness = 0.0) {
    MaskOptions o;
    o.width = w;
    o.height = h;
    o.softness = softness;
    return o;
}

double rasterArea(const MaskRaster& m) {
    double sum = 0.0;
    for (float v : m.values) sum += static_cast<double>(v);
    return sum / (static_cast<double>(m.width) * static_cast<double>(m.height));
}

double distanceToSegment(const dvec2& p, const dvec2& a, const dvec2& b) {
    const dvec2 ab = b - a;
    const double len2 = glm::dot(ab, ab);
    const double t = len2 > 0.0 ? std::clamp(glm::dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
    return glm::distance(p, a + t * ab);
}

// Distance in texels from raster point (x, y) to the nearest edge of any copy u + k.
double texelDistanceToEdges(const std::vector<Polygon>& polys, const MaskRaster& m, double x,
                            double y) {
    const double w = m.width, h = m.height;
    double best = INFINITY;
    for (const Polygon& poly : polys) {
        for (std::size_t i = 0; i < poly.size(); ++i) {
            const dvec2 a = poly[i];
            const dvec2 b = poly[(i + 1) % poly.size()];
            for (int k = -3; k <= 3; ++k) {
                const dvec2 ra((a.x + k) * w, a.y * h);
                const dvec2 rb((b.x + k) * w, b.y * h);
                best = std::min(best, distanceToSegment({x, y}, ra, rb));
            }
        }
    }
    return best;
}

// Chebyshev (L-infinity) distance from p to the segment ab: the separable feather's
// reach is a square. The minimum of max(|A(t)|, |B(t)|) over t in [0, 1] lies at an end,
// at a zero of A or B, or where |A| = |B|.
double chebyshevToSegment(const dvec2& p, const dvec2& a, const dvec2& b) {
    const dvec2 d0 = a - p, e = b - a;
    auto f = [&](double t) { return std::max(std::abs(d0.x + t * e.x), std::abs(d0.y + t * e.y)); };
    double best = std::min(f(0.0), f(1.0));
    auto tryT = [&](double num, double den) {
        if (den != 0.0) {
            const double t = num / den;
            if (t > 0.0 && t < 1.0) best = std::min(best, f(t));
        }
    };
    tryT(-d0.x, e.x);
    tryT(-d0.y, e.y);
    tryT(d0.y - d0.x, e.x - e.y);    // A = B
    tryT(-d0.x - d0.y, e.x + e.y);   // A = -B
    return best;
}

double texelChebyshevToEdges(const std::vector<Polygon>& polys, const MaskRaster& m, double x,
                             double y) {
    const double w = m.width, h = m.height;
    double best = INFINITY;
    for (const Polygon& poly : polys) {
        for (std::size_t i = 0; i < poly.size(); ++i) {
            const dvec2 a = poly[i];
            const dvec2 b = poly[(i + 1) % poly.size()];
            for (int k = -1; k <= 1; ++k) {
                best = std::min(best, chebyshevToSegment({x, y}, {(a.x + k) * w, a.y * h},
                                                         {(b.x + k) * w, b.y * h}));
            }
        }
    }
    return best;
}

// Every stored texel whose centre is farther than `margin` texels from all edges is
// exactly 1 where the polygons cover it and exactly 0 elsewhere; rows outside the
// stored ones are all outside the shape.
void expectExactAwayFromEdges(const std::vector<Polygon>& polys, const MaskRaster& m,
                              double margin) {
    int checked = 0;
    for (int j = m.rowBegin - 3; j < m.rowBegin + m.rowCount + 3; ++j) {
        for (int i = 0; i < m.width; ++i) {
            const double x = i + 0.5, y = j + 0.5;
            if (texelDistanceToEdges(polys, m, x, y) <= margin) continue;
            const bool inside = glint::coversPoint(polys, {x / m.width, y / m.height});
            const float v = m.at(i, j);
            ASSERT_EQ(v, inside ? 1.0f : 0.0f) << "texel " << i << ", " << j;
            ++checked;
        }
    }
    EXPECT_GT(checked, 0);
}

// The pentagram's non-zero fill: the star-shaped 10-gon of tips and edge crossings.
double pentagramFilledArea(const Polygon& star, dvec2 centre) {
    std::vector<dvec2> pts(star.begin(), star.end());
    const std::size_t n = star.size();
    for (std::size_t i = 0; i < n; ++i) {
        for (std::size_t j = i + 2; j < n; ++j) {
            if (i == 0 && j == n - 1) continue;   // adjacent through the closing edge
            const dvec2 p = star[i], r = star[(i + 1) % n] - p;
            const dvec2 q = star[j], s = star[(j + 1) % n] - q;
            const double den = r.x * s.y - r.y * s.x;
            if (std::abs(den) < 1e-15) continue;
            const double t = ((q.x - p.x) * s.y - (q.y - p.y) * s.x) / den;
            const double u = ((q.x - p.x) * r.y - (q.y - p.y) * r.x) / den;
            if (t > 0 && t < 1 && u > 0 && u < 1) pts.push_back(p + t * r);
        }
    }
    std::sort(pts.begin(), pts.end(), [&](const dvec2& a, const dvec2& b) {
        return std::atan2(a.y - centre.y, a.x - centre.x) < std::atan2(b.y - centre.y, b.x - centre.x);
    });
    return std::abs(glint::signedArea(pts));
}

// Midpoint-grid estimate of the non-zero area over the box [lo, hi].
double gridWindingArea(const std::vector<Polygon>& polys, dvec2 lo, dvec2 hi, int n) {
    int covered = 0;
    for (int j = 0; j < n; ++j) {
        for (int i = 0; i < n; ++i) {
            const dvec2 p(lo.x + (i + 0.5) * (hi.x - lo.x) / n, lo.y + (j + 0.5) * (hi.y - lo.y) / n);
            if (glint::coversPoint(polys, p)) ++covered;
        }
    }
    return covered * (hi.x - lo.x) * (hi.y - lo.y) / (static_cast<double>(n) * n);
}

Polygon pentagram(dvec2 centre, double radius) {
    Polygon star;
    for (int i = 0; i < 5; ++i) {
        const double a = kPi / 2 + 4.0 * kPi * i / 5.0;
        star.push_back(centre + radius * dvec2(0.5 * std::cos(a), std::sin(a)));
    }
    return star;
}

const std::vector<Polygon>& testPolygons() {
    static const std::vector<Polygon> polys = {
        // triangle
        {{0.12, 0.66}, {0.3, 0.7}, {0.2, 0.95}},
        // concave arrow, clockwise
        {{0.55, 0.3}, {0.62, 0.52}, {0.7, 0.3}, {0.625, 0.38}},
        // concave "C"
        {{0.3, 0.1}, {0.5, 0.1}, {0.5, 0.16}, {0.36, 0.17}, {0.37, 0.4}, {0.51, 0.41},
         {0.5, 0.47}, {0.3, 0.46}},
        // across the u seam
        {{-0.1, 0.2}, {0.15, 0.3}, {0.05, 0.62}, {-0.03, 0.55}},
        // partly above v = 1 (off the sphere)
        {{0.71, 0.88}, {0.83, 0.9}, {0.8, 1.23}, {0.74, 1.17}},
        // partly below v = 0
        {{0.4, -0.12}, {0.6, -0.1}, {0.55, 0.07}},
    };
    return polys;
}

}  // namespace

TEST(MaskArea, MatchesShoelaceWithinATenthOfAPercent) {
    for (const Polygon& poly : testPolygons()) {
        const double exact = std::abs(glint::signedArea(poly));
        for (auto [w, h] : {std::pair{512, 256}, std::pair{300, 170}}) {
            const MaskRaster m = glint::rasterizePolygons({poly}, options(w, h));
            EXPECT_NEAR(rasterArea(m), exact, 1e-3 * exact) << w << "x" << h;
            for (float v : m.values) {
                ASSERT_GE(v, 0.0f);
                ASSERT_LE(v, 1.0f);
            }
        }
    }
}

TEST(MaskArea, SelfIntersectingStarUsesNonZero) {
    const dvec2 c(0.5, 0.5);
    const Polygon star = pentagram(c, 0.35);
    const double filled = pentagramFilledArea(star, c);
    const double grid = gridWindingArea({star}, {0.3, 0.1}, {0.7, 0.9}, 1500);
    EXPECT_NEAR(grid, filled, 2e-3 * filled);   // the two references agree
    const MaskRaster m = glint::rasterizePolygons({star}, options(512, 256));
    EXPECT_NEAR(rasterArea(m), filled, 1e-3 * filled);
    EXPECT_NEAR(rasterArea(m), grid, 2e-3 * grid);
    // The shoelace of the self-intersecting outline counts the centre twice: different.
    EXPECT_GT(std::abs(glint::signedArea(star)), 1.1 * filled);
    expectExactAwayFromEdges({star}, m, 1.5);
}

TEST(MaskArea, AllTestPolygonsTogether) {
    const MaskRaster m = glint::rasterizePolygons(testPolygons(), options(512, 256));
    double exact = 0.0;
    for (const Polygon& p : testPolygons()) exact += std::abs(glint::signedArea(p));
    EXPECT_NEAR(rasterArea(m), exact, 1e-3 * exact);
}

TEST(MaskArea, RandomStarShapedPolygons) {
    // Simple polygons (star-shaped about their centre) anywhere: across the seam, off the
    // sphere, tiny ones and ones with vertices on texel corners.
    std::mt19937 rng(20140810);
    std::uniform_real_distribution<double> uni(0.0, 1.0);
    for (int n = 0; n < 60; ++n) {
        const dvec2 c(uni(rng) * 3.0 - 1.0, uni(rng) * 1.6 - 0.3);
        const double scale = n % 10 == 0 ? 0.004 : 0.02 + 0.2 * uni(rng);
        const int count = 3 + static_cast<int>(uni(rng) * 12);
        Polygon poly;
        for (int i = 0; i < count; ++i) {
            const double a = 2.0 * kPi * (i + 0.8 * uni(rng)) / count;
            const double r = scale * (0.3 + 0.7 * uni(rng));
            dvec2 p = c + dvec2(r * std::cos(a), r * std::sin(a));
            if (n % 7 == 0) p = glm::round(p * 256.0) / 256.0;   // on texel corners (W = 256)
            poly.push_back(p);
        }
        if (n % 2 == 1) std::reverse(poly.begin(), poly.end());
        const double exact = std::abs(glint::signedArea(poly));
        const MaskRaster m = glint::rasterizePolygons({poly}, options(256, 128));
        EXPECT_NEAR(rasterArea(m), exact, 1e-3 * exact + 1e-9) << "polygon " << n;
        if (n % 6 == 0) expectExactAwayFromEdges({poly}, m, 1.5);
    }
}

TEST(MaskExact, OneInsideZeroOutsideAwayFromEdges) {
    for (const Polygon& poly : testPolygons()) {
        const MaskRaster m = glint::rasterizePolygons({poly}, options(256, 128));
        expectExactAwayFromEdges({poly}, m, 1.5);
    }
    expectExactAwayFromEdges(testPolygons(),
                             glint::rasterizePolygons(testPolygons(), options(256, 128)), 1.5);
}

TEST(MaskRows, OffSphereRowsAreKept) {
    const Polygon above = {{0.2, 0.8}, {0.4, 0.8}, {0.4, 1.3}, {0.2, 1.3}};
    const MaskRaster m = glint::rasterizePolygons({above}, options(200, 100));
    EXPECT_LE(m.rowBegin, 80);
    EXPECT_GE(m.rowBegin + m.rowCount, 130);
    EXPECT_EQ(m.at(60, 120), 1.0f);   // above the top of the canvas, still there
    EXPECT_EQ(m.at(60, 129), 1.0f);
    EXPECT_EQ(m.at(60, 131), 0.0f);
    EXPECT_NEAR(rasterArea(m), 0.1, 1e-6);

    const Polygon below = {{0.2, -0.7}, {0.4, -0.7}, {0.4, -0.2}, {0.2, -0.2}};
    const MaskRaster b = glint::rasterizePolygons({below}, options(200, 100));
    EXPECT_LT(b.rowBegin, 0);
    EXPECT_EQ(b.at(60, -50), 1.0f);
    EXPECT_EQ(b.at(60, 10), 0.0f);
    EXPECT_NEAR(rasterArea(b), 0.1, 1e-6);
    EXPECT_LE(b.vMin, -0.7);
    EXPECT_GE(b.vMax, -0.2);
}

TEST(MaskWrap, FullBandIsExactlyOneAcrossTheSeam) {
    for (double shift : {0.0, -0.37, 0.2531, 3.0}) {
        const Polygon band = {{shift, 0.3}, {shift + 1.0, 0.3}, {shift + 1.0, 0.7}, {shift, 0.7}};
        for (double soft : {0.0, 0.03}) {
            const MaskRaster m = glint::rasterizePolygons({band}, options(512, 256, soft));
            const int pad = static_cast<int>(std::ceil(soft * 256)) + 2;
            for (int j = 77 + pad; j < 179 - pad; ++j) {
                for (int i = 0; i < 512; ++i) {
                    ASSERT_EQ(m.at(i, j), 1.0f) << "shift " << shift << " soft " << soft
                                                << " texel " << i << ", " << j;
                }
            }
            EXPECT_NEAR(rasterArea(m), 0.4, 1e-4);
        }
    }
    // A band drawn as a smooth-free outline with intermediate points along the seam.
    const Polygon many = {{0.0, 0.3}, {0.5, 0.3}, {1.0, 0.3}, {1.0, 0.5}, {1.0, 0.7},
                          {0.5, 0.7}, {0.0, 0.7}, {0.0, 0.5}};
    const MaskRaster m = glint::rasterizePolygons({many}, options(64, 32));
    for (int i = 0; i < 64; ++i) {
        for (int j = 10; j < 22; ++j) ASSERT_EQ(m.at(i, j), 1.0f);
    }
}

TEST(MaskWrap, StraddlingShapeEqualsShiftedCopy) {
    const Polygon straddle = {{-0.08, 0.3}, {0.11, 0.35}, {0.06, 0.61}, {-0.05, 0.5}};
    for (double soft : {0.0, 0.02}) {
        const MaskRaster a = glint::rasterizePolygons({straddle}, options(256, 128, soft));
        for (double k : {1.0, -1.0, 5.0}) {
            Polygon moved = straddle;
            for (dvec2& p : moved) p.x += k;
            const MaskRaster b = glint::rasterizePolygons({moved}, options(256, 128, soft));
            ASSERT_EQ(a.rowBegin, b.rowBegin);
            ASSERT_EQ(a.rowCount, b.rowCount);
            for (std::size_t i = 0; i < a.values.size(); ++i) {
                ASSERT_NEAR(a.values[i], b.values[i], 1e-6) << "k " << k << " index " << i;
            }
            EXPECT_NEAR(b.uMin - k, a.uMin, 1e-9);
            EXPECT_NEAR(b.uMax - k, a.uMax, 1e-9);
        }
        // Both sides of the seam hold their part.
        EXPECT_EQ(a.at(5, 55), 1.0f);     // u ~ 0.02
        EXPECT_EQ(a.at(250, 55), 1.0f);   // u ~ 0.977
        EXPECT_EQ(a.at(128, 55), 0.0f);
    }
}

TEST(MaskWrap, ShapesWiderThanOneTurn) {
    // A parallelogram 1.8 wide whose rows are each 1.5 long: covers every u in its rows.
    const Polygon wide = {{0.0, 0.2}, {1.5, 0.2}, {1.8, 0.4}, {0.3, 0.4}};
    const MaskRaster m = glint::rasterizePolygons({wide}, options(256, 128));
    for (int j = 26; j < 51; ++j) {
        for (int i = 0; i < 256; ++i) ASSERT_EQ(m.at(i, j), 1.0f);
    }
    expectExactAwayFromEdges({wide}, m, 1.5);
    // (Its copies' top and bottom edges coincide, and partial edge texels of coincident
    // edges add up: area coverage can't tell overlapping from disjoint parts of a texel.
    // The area is checked below on a shape whose copies' edges are apart.)

    // Copies overlap, edges apart: the area is the union's, measured on a fine grid.
    const Polygon slanted = {{0.0, 0.2}, {1.5, 0.25}, {1.8, 0.45}, {0.3, 0.4}};
    const MaskRaster sl = glint::rasterizePolygons({slanted}, options(256, 128));
    const double grid = gridWindingArea({slanted}, {0.0, 0.15}, {1.0, 0.5}, 2000);
    EXPECT_NEAR(rasterArea(sl), grid, 2e-3 * grid);
    EXPECT_LT(grid, 0.26);   // less than the outline's own area: the copies overlap
    expectExactAwayFromEdges({slanted}, sl, 1.5);

    // A thin slanted stripe spanning 1.45 turns whose copies never overlap.
    const Polygon stripe = {{0.0, 0.1}, {0.05, 0.1}, {1.45, 0.9}, {1.4, 0.9}};
    const MaskRaster s = glint::rasterizePolygons({stripe}, options(512, 256));
    EXPECT_NEAR(rasterArea(s), 0.04, 1e-3 * 0.04);
    expectExactAwayFromEdges({stripe}, s, 1.5);
}

TEST(MaskSoftness, FarValuesUnchangedAreaKeptRampMonotone) {
    const Polygon square = {{0.3, 0.3}, {0.6, 0.3}, {0.6, 0.7}, {0.3, 0.7}};
    const Polygon tri = {{0.55, 0.2}, {0.9, 0.35}, {0.62, 0.8}};
    const int W = 400, H = 200;
    // softness * H = 5 texels (integer width), 6.3 and 5.2 texels (fractional widths).
    for (double soft : {0.025, 0.0315, 0.026}) {
        const double r = soft * H;
        // The feather is separable, so its reach is a square: distances are Chebyshev.
        // Each box pass of width r reaches ceil((r - 1) / 2) texels (the fractional end
        // weight), both together < r + 1, so texels farther than r + 1 from every edge
        // keep their value, except for r just above an odd integer where the end taps
        // reach up to r + 1.5.
        const double frac = r - 2.0 * std::floor((r - 1.0) / 2.0) - 1.0;
        const double margin = frac > 0.0 && frac < 0.5 ? r + 1.5 : r + 1.0;
        for (const std::vector<Polygon>& polys :
             {std::vector<Polygon>{square}, std::vector<Polygon>{tri}, std::vector<Polygon>{square, tri}}) {
            const MaskRaster hard = glint::rasterizePolygons(polys, options(W, H));
            const MaskRaster soft_ = glint::rasterizePolygons(polys, options(W, H, soft));
            // Integral preserved.
            EXPECT_NEAR(rasterArea(soft_), rasterArea(hard), 1e-3 * rasterArea(hard));
            // Far from edges: exactly the hard values (0 or 1).
            int far = 0;
            for (int j = soft_.rowBegin; j < soft_.rowBegin + soft_.rowCount; ++j) {
                for (int i = 0; i < W; ++i) {
                    if (texelChebyshevToEdges(polys, soft_, i + 0.5, j + 0.5) <= margin) continue;
                    const float expected = glint::coversPoint(polys, {(i + 0.5) / W, (j + 0.5) / H}) ? 1.0f : 0.0f;
                    ASSERT_EQ(soft_.at(i, j), expected) << "texel " << i << ", " << j;
                    ASSERT_EQ(hard.at(i, j), expected);
                    ++far;
                }
            }
            EXPECT_GT(far, 1000);
            // All values in [0, 1]; the stored rows reach the feather's full extent.
            for (float v : soft_.values) {
                ASSERT_GE(v, 0.0f);
                ASSERT_LE(v, 1.0f);
            }
            const int reach = static_cast<int>(std::ceil(r)) - 1;
            EXPECT_LE(soft_.rowBegin, hard.rowBegin - reach);
            EXPECT_GE(soft_.rowBegin + soft_.rowCount, hard.rowBegin + hard.rowCount + reach);
        }
        // Ramp across the square's left edge (x = 120 texels), along the middle row:
        // monotone increasing from 0 to 1, about one half at the edge, strictly between
        // 0 and 1 within the feather.
        const MaskRaster m = glint::rasterizePolygons({square}, options(W, H, soft));
        const int row = 100;
        for (int i = 100; i < 140; ++i) EXPECT_LE(m.at(i, row), m.at(i + 1, row)) << i;
        EXPECT_EQ(m.at(120 - static_cast<int>(std::ceil(margin)), row), 0.0f);
        EXPECT_EQ(m.at(120 + static_cast<int>(std::ceil(margin)), row), 1.0f);
        EXPECT_NEAR(0.5f * (m.at(119, row) + m.at(120, row)), 0.5f, 1e-5f);
        for (int i = 120 - static_cast<int>(r) + 1; i < 120 + static_cast<int>(r) - 1; ++i) {
            EXPECT_GT(m.at(i, row), 0.0f) << i;
            EXPECT_LT(m.at(i, row), 1.0f) << i;
        }
        // Vertically the same ramp (square texels): bottom edge at y = 60 texels.
        const int col = 180;
        for (int j = 40; j < 80; ++j) EXPECT_LE(m.at(col, j), m.at(col, j + 1)) << j;
        EXPECT_NEAR(0.5f * (m.at(col, 59) + m.at(col, 60)), 0.5f, 1e-5f);
        // The tent is symmetric: the ramp across the edge is odd about one half.
        for (int d = 0; d < 8; ++d) {
            EXPECT_NEAR(m.at(119 - d, row) + m.at(120 + d, row), 1.0f, 1e-5f) << d;
        }
    }
}

TEST(MaskSoftness, WrapsAndExtendsRows) {
    const Polygon straddle = {{-0.05, 0.5}, {0.05, 0.5}, {0.05, 0.6}, {-0.05, 0.6}};
    const MaskRaster hard = glint::rasterizePolygons({straddle}, options(400, 200));
    const MaskRaster m = glint::rasterizePolygons({straddle}, options(400, 200, 0.04));
    EXPECT_LT(m.rowBegin, hard.rowBegin - 7);
    EXPECT_GT(m.rowBegin + m.rowCount, hard.rowBegin + hard.rowCount + 7);
    EXPECT_NEAR(rasterArea(m), 0.01, 1e-5);
    // Symmetric across the seam: column i mirrors column W - 1 - i.
    for (int j = m.rowBegin; j < m.rowBegin + m.rowCount; ++j) {
        for (int i = 0; i < 40; ++i) ASSERT_NEAR(m.at(i, j), m.at(399 - i, j), 1e-6f);
    }
    EXPECT_GT(m.at(0, 95), 0.0f);   // feathered below the square, at the seam
    EXPECT_LE(m.uMin, -0.05 - 0.04 * 200 / 400.0);
    EXPECT_GE(m.uMax, 0.05 + 0.04 * 200 / 400.0);
    EXPECT_LE(m.vMin, 0.46);
    EXPECT_GE(m.vMax, 0.64);
}

TEST(MaskSoftness, ExtentCoversEveryNonZeroSample) {
    const Polygon tri = {{0.55, 0.2}, {0.9, 0.35}, {0.62, 0.8}};
    for (double soft : {0.0, 0.013, 0.05}) {
        const MaskRaster m = glint::rasterizePolygons({tri}, options(200, 100, soft));
        ASSERT_LT(m.uMin, m.uMax);
        ASSERT_LT(m.vMin, m.vMax);
        EXPECT_LE(m.uMin, 0.55 - soft / 2);
        EXPECT_GE(m.uMax, 0.9 + soft / 2);
        EXPECT_LE(m.vMin, 0.2 - soft);
        EXPECT_GE(m.vMax, 0.8 + soft);
        for (int j = -20; j <= 420; ++j) {
            for (int i = -10; i <= 410; ++i) {
                const double u = i / 400.0, v = j / 400.0;
                if (m.sample(u, v) == 0.0f) continue;
                const bool inU = (u >= m.uMin && u <= m.uMax) || (u + 1 >= m.uMin && u + 1 <= m.uMax) ||
                                 (u - 1 >= m.uMin && u - 1 <= m.uMax);
                ASSERT_TRUE(inU && v >= m.vMin && v <= m.vMax) << u << ", " << v;
            }
        }
    }
}

TEST(MaskSample, BilinearAtCentresWrapsAndZeroOutside) {
    const Polygon straddle = {{-0.08, 0.3}, {0.11, 0.35}, {0.06, 0.61}, {-0.05, 0.5}};
    const int W = 128, H = 64;
    const MaskRaster m = glint::rasterizePolygons({straddle}, options(W, H, 0.02));
    // At texel centres: exactly at().
    for (int j = m.rowBegin; j < m.rowBegin + m.rowCount; ++j) {
        for (int i = 0; i < W; ++i) {
            const double u = (i + 0.5) / W, v = (j + 0.5) / H;
            ASSERT_FLOAT_EQ(m.sample(u, v), m.at(i, j)) << i << ", " << j;
            // Periodic in u.
            ASSERT_NEAR(m.sample(u + 1.0, v), m.at(i, j), 1e-6f);
            ASSERT_NEAR(m.sample(u - 3.0, v), m.at(i, j), 1e-6f);
        }
    }
    // Between centres: bilinear.
    for (int j = m.rowBegin; j + 1 < m.rowBegin + m.rowCount; ++j) {
        for (int i = 0; i < W; ++i) {
            const double fx = 0.25, fy = 0.7;
            const double u = (i + 0.5 + fx) / W, v = (j + 0.5 + fy) / H;
            const double a00 = m.at(i, j), a10 = m.at(i + 1, j);
            const double a01 = m.at(i, j + 1), a11 = m.at(i + 1, j + 1);
            const double expected = (1 - fy) * ((1 - fx) * a00 + fx * a10) + fy * ((1 - fx) * a01 + fx * a11);
            ASSERT_NEAR(m.sample(u, v), expected, 1e-5) << i << ", " << j;
        }
    }
    // Across the seam: u = 0 lies half way between column W - 1 and column 0.
    const int row = 28;
    EXPECT_NEAR(m.sample(0.0, (row + 0.5) / H), 0.5f * (m.at(W - 1, row) + m.at(0, row)), 1e-6f);
    EXPECT_NEAR(m.sample(1.0, (row + 0.5) / H), m.sample(0.0, (row + 0.5) / H), 1e-6f);
    EXPECT_NEAR(m.sample(-1e-9, (row + 0.5) / H), m.sample(0.0, (row + 0.5) / H), 1e-5f);
    // at() wraps columns.
    EXPECT_EQ(m.at(-1, row), m.at(W - 1, row));
    EXPECT_EQ(m.at(W + 3, row), m.at(3, row));
    // Outside the stored rows: 0.
    EXPECT_EQ(m.at(0, m.rowBegin - 1), 0.0f);
    EXPECT_EQ(m.at(0, m.rowBegin + m.rowCount), 0.0f);
    EXPECT_EQ(m.sample(0.0, (m.rowBegin - 1.0) / H), 0.0f);
    EXPECT_EQ(m.sample(0.0, (m.rowBegin + m.rowCount + 0.5) / H), 0.0f);
    EXPECT_EQ(m.sample(0.0, -50.0), 0.0f);
    EXPECT_EQ(m.sample(0.0, 50.0), 0.0f);
    EXPECT_EQ(m.sample(0.0, std::nan("")), 0.0f);
    EXPECT_EQ(m.sample(std::nan(""), 0.4), 0.0f);
    EXPECT_EQ(m.sample(INFINITY, 0.4), 0.0f);
    // Far u still wraps.
    EXPECT_NEAR(m.sample(1.0e6 + 0.5 / W, (row + 0.5) / H), m.at(0, row), 1e-3f);
}

TEST(MaskShape, SmoothShapeThroughRasterizeMask) {
    glint::Shape shape;
    glint::Outline o;
    for (int i = 0; i < 8; ++i) {
        const double a = 2.0 * kPi * i / 8.0;
        o.points.push_back({{0.5 + 0.1 * std::cos(a), 0.5 + 0.2 * std::sin(a)}, 1.0, true});
    }
    shape.outlines.push_back(o);
    MaskOptions opt = options(512, 256);
    const MaskRaster m = glint::rasterizeMask(shape, opt);
    const auto polys = glint::flattenShape(shape, opt.flattenTolerance / 512.0);
    const double exact = std::abs(glint::signedArea(polys.at(0)));
    EXPECT_NEAR(rasterArea(m), exact, 1e-3 * exact);
    // An ellipse of semi-axes 0.1 x 0.2, within a couple of percent.
    EXPECT_NEAR(rasterArea(m), kPi * 0.1 * 0.2, 0.02 * kPi * 0.1 * 0.2);
    expectExactAwayFromEdges(polys, m, 1.5);
    // Displaced by a whole turn in u: the same mask.
    const MaskRaster d = glint::rasterizeMask(glint::displaceShape(shape, {1.0, 0.0}), opt);
    ASSERT_EQ(d.values.size(), m.values.size());
    for (std::size_t i = 0; i < m.values.size(); ++i) ASSERT_NEAR(d.values[i], m.values[i], 1e-6f);
}

TEST(MaskShape, EmptyShapes) {
    const MaskRaster e = glint::rasterizeMask(glint::Shape{}, options(64, 32));
    EXPECT_TRUE(e.empty());
    EXPECT_EQ(e.rowCount, 0);
    EXPECT_TRUE(e.values.empty());
    EXPECT_GT(e.uMin, e.uMax);
    EXPECT_GT(e.vMin, e.vMax);
    EXPECT_EQ(e.sample(0.5, 0.5), 0.0f);
    EXPECT_EQ(e.at(3, 3), 0.0f);
    EXPECT_EQ(e.width, 64);
    EXPECT_EQ(e.height, 32);
    EXPECT_TRUE(glint::rasterizePolygons({}, options(64, 32, 0.1)).empty());
    EXPECT_TRUE(glint::rasterizePolygons({Polygon{{0.1, 0.1}, {0.2, 0.2}}}, options(64, 32)).empty());
    EXPECT_EQ(MaskRaster{}.sample(0.5, 0.5), 0.0f);
    EXPECT_EQ(MaskRaster{}.at(0, 0), 0.0f);
}

TEST(MaskOptionsCheck, InvalidOptionsThrow) {
    const Polygon sq = {{0.3, 0.3}, {0.6, 0.3}, {0.6, 0.7}, {0.3, 0.7}};
    EXPECT_THROW(glint::rasterizePolygons({sq}, options(0, 32)), std::invalid_argument);
    EXPECT_THROW(glint::rasterizePolygons({sq}, options(64, 0)), std::invalid_argument);
    EXPECT_THROW(glint::rasterizePolygons({sq}, options(-64, 32)), std::invalid_argument);
    EXPECT_THROW(glint::rasterizePolygons({sq}, options(64, 32, -0.01)), std::invalid_argument);
    EXPECT_THROW(glint::rasterizePolygons({sq}, options(64, 32, std::nan(""))), std::invalid_argument);
    EXPECT_THROW(glint::rasterizePolygons({sq}, options(64, 32, INFINITY)), std::invalid_argument);
    // Checked even when there is nothing to draw.
    EXPECT_THROW(glint::rasterizePolygons({}, options(0, 0)), std::invalid_argument);
    EXPECT_THROW(glint::rasterizeMask(glint::Shape{}, options(64, 32, -1.0)), std::invalid_argument);
    MaskOptions badTol = options(64, 32);
    badTol.flattenTolerance = 0.0;
    EXPECT_THROW(glint::rasterizeMask(glint::Shape{}, badTol), std::invalid_argument);
    // Non-finite geometry.
    EXPECT_THROW(glint::rasterizePolygons({Polygon{{0.1, 0.1}, {std::nan(""), 0.2}, {0.3, 0.5}}},
                                          options(64, 32)),
                 std::invalid_argument);
    EXPECT_NO_THROW(glint::rasterizePolygons({sq}, options(1, 1, 0.0)));
}
