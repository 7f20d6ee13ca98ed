// Keyframe curves (core/anim) held to analytic values: constant and linear segments,
// Bezier segments equal to known Bernstein cubics, clamped auto tangents, handle modes,
// extrapolation, editing and validation.
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "glint/anim/curve.hpp"

using namespace glint;

namespace {

Key makeKey(double time, double value, Interpolation interpolation = Interpolation::Bezier,
            TangentMode mode = TangentMode::Auto, Handle left = {}, Handle right = {}) {
    Key k;
    k.time = time;
    k.value = value;
    k.interpolation = interpolation;
    k.tangentMode = mode;
    k.left = left;
    k.right = right;
    return k;
}

Curve curveOf(std::initializer_list<Key> keys) {
    Curve c;
    for (const Key& k : keys) c.insertKey(k);
    return c;
}

double bernstein(double p0, double p1, double p2, double p3, double s) {
    const double r = 1.0 - s;
    return r * r * r * p0 + 3.0 * s * r * r * p1 + 3.0 * s * s * r * p2 + s * s * s * p3;
}

double length(const Handle& h) { return std::hypot(h.dt, h.dv); }

}  // namespace

// ---------------------------------------------------------------------------------------
// Bezier maths

// Handles at 1/3 and 2/3 of the interval in time make t linear in s, so the segment's
// value at time t is the Bernstein cubic of its control values at s = (t - t0) / (t3 - t0).
TEST(CurveBezier, HandlesAtThirdsGiveTheBernsteinCubic) {
    // Control points (2, 1), (3, 5), (4, -2), (5, 3).
    const Key a = makeKey(2.0, 1.0, Interpolation::Bezier, TangentMode::Broken, {-1.0, 0.0}, {1.0, 4.0});
    const Key b = makeKey(5.0, 3.0, Interpolation::Bezier, TangentMode::Broken, {-1.0, -5.0}, {1.0, 0.0});
    const BezierSegment seg = bezierSegment(a, b);
    const Curve curve = curveOf({a, b});
    for (double t : {2.0, 2.3, 2.375, 3.0, 3.5, 4.0, 4.75, 4.999, 5.0}) {
        const double s = (t - 2.0) / 3.0;
        const double expected = bernstein(1.0, 5.0, -2.0, 3.0, s);
        EXPECT_NEAR(solveBezierParameter(seg, t), s, 1e-14) << t;
        EXPECT_NEAR(evaluateBezier(seg, t), expected, 1e-12) << t;
        EXPECT_NEAR(curve.evaluate(t), expected, 1e-12) << t;
        // dv/dt = (dv/ds) / 3
        const double r = 1.0 - s;
        const double slope = (r * r * 4.0 + 2.0 * s * r * -7.0 + s * s * 5.0);
        EXPECT_NEAR(curve.derivative(t), slope, 1e-10) << t;
    }
    EXPECT_EQ(curve.evaluate(2.0), 1.0);
    EXPECT_EQ(curve.evaluate(5.0), 3.0);
}

TEST(CurveBezier, BernsteinIsExactAtTheEndsAndWhenFlat) {
    EXPECT_EQ(bernstein3(0.1, 7.0, -3.0, 0.3, 0.0), 0.1);
    EXPECT_EQ(bernstein3(0.1, 7.0, -3.0, 0.3, 1.0), 0.3);
    for (double s = 0.0; s <= 1.0; s += 0.01) EXPECT_EQ(bernstein3(0.1, 0.1, 0.1, 0.1, s), 0.1);
    EXPECT_NEAR(bernstein3Derivative(0.0, 1.0, 2.0, 3.0, 0.37), 3.0, 1e-15);
}

// Newton with bisection inverts t(s) for every monotone-in-time control polygon,
// including the extreme ones where t'(s) vanishes inside the segment.
TEST(CurveBezier, SolverInvertsTimeForEveryClampedPolygon) {
    const double polys[][2] = {{0.9, 0.05}, {1.0, 0.0}, {0.0, 1.0}, {0.0, 0.0}, {1.0, 1.0}, {0.5, 0.5}};
    for (const auto& p : polys) {
        BezierSegment seg;
        seg.t0 = 10.0;
        seg.t1 = 10.0 + 4.0 * p[0];
        seg.t2 = 10.0 + 4.0 * p[1];
        seg.t3 = 14.0;
        double previous = 0.0;
        for (int i = 0; i <= 400; ++i) {
            const double time = 10.0 + 4.0 * i / 400.0;
            const double s = solveBezierParameter(seg, time);
            ASSERT_GE(s, 0.0);
            ASSERT_LE(s, 1.0);
            EXPECT_NEAR(bernstein3(seg.t0, seg.t1, seg.t2, seg.t3, s), time, 1e-12)
                << p[0] << " " << p[1] << " at " << time;
            EXPECT_GE(s, previous);
            previous = s;
        }
    }
}

TEST(CurveBezier, HandlesAreClampedAlongTheirDirection) {
    EXPECT_EQ(clampRightHandle({3.0, 6.0}, 1.5), (Handle{1.5, 3.0}));
    EXPECT_EQ(clampRightHandle({1.0, 6.0}, 1.5), (Handle{1.0, 6.0}));
    EXPECT_EQ(clampRightHandle({-1.0, 6.0}, 1.5), (Handle{0.0, 6.0}));
    EXPECT_EQ(clampLeftHandle({-4.0, -2.0}, 2.0), (Handle{-2.0, -1.0}));
    EXPECT_EQ(clampLeftHandle({0.5, -2.0}, 2.0), (Handle{0.0, -2.0}));
}

// ---------------------------------------------------------------------------------------
// Constant and linear segments

TEST(CurveInterpolation, ConstantHoldsTheLeftKeysValue) {
    const Curve c = curveOf({makeKey(0.0, 1.0, Interpolation::Constant),
                             makeKey(2.0, 5.0, Interpolation::Constant), makeKey(3.0, -1.0)});
    EXPECT_EQ(c.evaluate(0.0), 1.0);
    EXPECT_EQ(c.evaluate(0.5), 1.0);
    EXPECT_EQ(c.evaluate(1.999), 1.0);
    EXPECT_EQ(c.evaluate(2.0), 5.0);
    EXPECT_EQ(c.evaluate(2.75), 5.0);
    EXPECT_EQ(c.evaluate(3.0), -1.0);
    EXPECT_EQ(c.derivative(1.25), 0.0);
}

TEST(CurveInterpolation, LinearAtFractionalTimes) {
    const Curve c = curveOf({makeKey(10.0, 2.0, Interpolation::Linear), makeKey(14.0, 10.0, Interpolation::Linear),
                             makeKey(15.0, 0.0)});
    EXPECT_DOUBLE_EQ(c.evaluate(10.5), 3.0);
    EXPECT_DOUBLE_EQ(c.evaluate(12.25), 6.5);
    EXPECT_DOUBLE_EQ(c.evaluate(13.9), 9.8);
    EXPECT_DOUBLE_EQ(c.evaluate(14.5), 5.0);
    EXPECT_EQ(c.evaluate(14.0), 10.0);
    EXPECT_DOUBLE_EQ(c.derivative(11.0), 2.0);
    EXPECT_DOUBLE_EQ(c.derivative(14.2), -10.0);
    EXPECT_DOUBLE_EQ(c.derivative(15.0), -10.0);   // the last key: the arriving segment
}

// ---------------------------------------------------------------------------------------
// Auto tangents: clamped, never overshooting

TEST(CurveAuto, FlatBetweenEqualValues) {
    const Curve c = curveOf({makeKey(0.0, 0.0), makeKey(1.0, 0.3), makeKey(3.0, 0.3), makeKey(4.0, 5.0)});
    EXPECT_EQ(c.key(1).right.dv, 0.0);
    EXPECT_EQ(c.key(2).left.dv, 0.0);
    for (int i = 0; i <= 200; ++i) EXPECT_EQ(c.evaluate(1.0 + 2.0 * i / 200.0), 0.3) << i;
}

TEST(CurveAuto, ExtremumIsFlat) {
    const Curve c = curveOf({makeKey(0.0, 0.0), makeKey(1.0, 3.0), makeKey(2.5, 1.0)});
    EXPECT_EQ(c.key(1).left, (Handle{-1.0 / 3.0, 0.0}));
    EXPECT_EQ(c.key(1).right, (Handle{0.5, 0.0}));
    for (int i = 0; i <= 500; ++i) EXPECT_LE(c.evaluate(2.5 * i / 500.0), 3.0);
}

TEST(CurveAuto, SlopeIsCatmullRomLimitedByFritschCarlson) {
    EXPECT_DOUBLE_EQ(autoSlope(0.0, 0.0, 1.0, 1.0, 3.0, 3.0), 1.0);   // (3 - 0) / 3
    EXPECT_DOUBLE_EQ(autoSlope(0.0, 0.0, 1.0, 2.0, 2.0, 2.5), 1.25);  // 2.5 / 2, under 3 * 0.5
    EXPECT_EQ(autoSlope(0.0, 0.0, 1.0, 1.0, 2.0, 1.0), 0.0);          // equal to a neighbour
    EXPECT_EQ(autoSlope(0.0, 2.0, 1.0, 1.0, 2.0, 3.0), 0.0);          // a minimum
    // Secants 10 and 0.1: Catmull-Rom (10.1 / 2) is limited to 3 * 0.1.
    EXPECT_NEAR(autoSlope(0.0, 0.0, 1.0, 10.0, 2.0, 10.1), 0.3, 1e-14);
}

// Every segment between Auto keys stays monotone and within its end values, whatever the
// key sequence (dense sampling of pseudo-random curves).
TEST(CurveAuto, NeverOvershoots) {
    std::mt19937 rng(20140810u);
    std::uniform_real_distribution<double> gap(0.05, 6.0);
    std::uniform_real_distribution<double> step(-3.0, 3.0);
    std::uniform_int_distribution<int> count(3, 9);
    for (int trial = 0; trial < 120; ++trial) {
        const bool monotone = trial % 2 == 0;
        Curve c;
        double t = gap(rng) - 3.0, v = step(rng);
        for (int i = 0, n = count(rng); i < n; ++i) {
            c.insertKey(makeKey(t, v));
            t += gap(rng);
            double dv = step(rng);
            if (monotone) dv = std::abs(dv);
            if (i % 4 == 2) dv = 0.0;   // some equal neighbours
            v += dv;
        }
        for (std::size_t i = 0; i + 1 < c.size(); ++i) {
            const Key& a = c.key(i);
            const Key& b = c.key(i + 1);
            const double lo = std::min(a.value, b.value), hi = std::max(a.value, b.value);
            const double sign = b.value >= a.value ? 1.0 : -1.0;
            double previous = a.value;
            for (int j = 0; j <= 300; ++j) {
                const double x = c.evaluate(a.time + (b.time - a.time) * j / 300.0);
                ASSERT_GE(x, lo - 1e-12) << trial << " segment " << i;
                ASSERT_LE(x, hi + 1e-12) << trial << " segment " << i;
                ASSERT_GE(sign * (x - previous), -1e-12) << trial << " segment " << i;
                previous = x;
            }
        }
        if (monotone)
            for (int j = 0; j < 1000; ++j) {
                const double t0 = c.key(0).time + (c.key(c.size() - 1).time - c.key(0).time) * j / 1000.0;
                ASSERT_GE(c.derivative(t0), -1e-9);
            }
    }
}

TEST(CurveAuto, EndKeysFlatUnlessLinearExtrapolation) {
    Curve c = curveOf({makeKey(0.0, 0.0), makeKey(3.0, 3.0)});
    EXPECT_EQ(c.key(0).right, (Handle{1.0, 0.0}));
    EXPECT_EQ(c.key(1).left, (Handle{-1.0, 0.0}));
    EXPECT_EQ(c.derivative(0.0), 0.0);
    EXPECT_EQ(c.derivative(3.0), 0.0);
    c.setExtrapolation(Extrapolation::Linear, Extrapolation::Linear);
    EXPECT_EQ(c.key(0).right, (Handle{1.0, 1.0}));
    EXPECT_EQ(c.key(1).left, (Handle{-1.0, -1.0}));
    for (double t : {-2.0, 0.0, 0.7, 1.3, 2.9, 3.0, 5.0}) EXPECT_NEAR(c.evaluate(t), t, 1e-12) << t;
}

TEST(CurveAuto, RecomputedWhenKeysChange) {
    Curve c = curveOf({makeKey(0.0, 0.0), makeKey(1.0, 1.0), makeKey(2.0, 2.0)});
    EXPECT_DOUBLE_EQ(c.key(1).right.dv, 1.0 / 3.0);
    c.setKeyValue(2, 0.0);   // key 1 becomes a maximum
    EXPECT_EQ(c.key(1).right.dv, 0.0);
    c.setKeyTime(2, 4.0);
    EXPECT_EQ(c.key(1).right, (Handle{1.0, 0.0}));
    c.removeKey(2);
    EXPECT_EQ(c.key(1).left, (Handle{-1.0 / 3.0, 0.0}));   // now an end key: flat
}

// ---------------------------------------------------------------------------------------
// Free and broken handles

TEST(CurveHandles, FreeKeepsHandlesColinearAndLengths) {
    Curve c = curveOf({makeKey(0.0, 0.0), makeKey(4.0, 0.0), makeKey(8.0, 0.0)});
    EXPECT_EQ(c.setRightHandle(1, {1.0, 2.0}), 1u);
    EXPECT_EQ(c.key(1).tangentMode, TangentMode::Free);   // editing an auto handle frees it
    const Handle l = c.key(1).left;
    EXPECT_NEAR(length(l), 4.0 / 3.0, 1e-12);
    EXPECT_NEAR(l.dt, -4.0 / 3.0 / std::sqrt(5.0), 1e-12);
    EXPECT_NEAR(l.dv, -8.0 / 3.0 / std::sqrt(5.0), 1e-12);
    c.setLeftHandle(1, {-2.0, 1.0});
    EXPECT_NEAR(c.key(1).right.dt, 2.0, 1e-12);   // keeps its length sqrt(5)
    EXPECT_NEAR(c.key(1).right.dv, -1.0, 1e-12);
    // Smooth through the key: the slope is the same from both sides.
    EXPECT_NEAR(c.derivative(4.0), -0.5, 1e-9);
    EXPECT_NEAR(c.derivative(4.0 - 1e-7), -0.5, 1e-5);
}

TEST(CurveHandles, BrokenHandlesAreIndependent) {
    Curve c = curveOf({makeKey(0.0, 0.0), makeKey(4.0, 0.0), makeKey(8.0, 0.0)});
    c.setTangentMode(1, TangentMode::Broken);
    const Handle left = c.key(1).left;
    c.setRightHandle(1, {1.0, 2.0});
    EXPECT_EQ(c.key(1).left, left);
    EXPECT_EQ(c.key(1).right, (Handle{1.0, 2.0}));
    EXPECT_NEAR(c.derivative(4.0), 2.0, 1e-9);          // leaving along the right handle
    EXPECT_NEAR(c.derivative(4.0 - 1e-9), 0.0, 1e-6);   // arriving flat
    // Back to Free: the left handle turns to face the right one, keeping its length.
    c.setTangentMode(1, TangentMode::Free);
    EXPECT_NEAR(c.key(1).left.dt * 2.0 - c.key(1).left.dv * 1.0, 0.0, 1e-12);
    EXPECT_NEAR(length(c.key(1).left), length(left), 1e-12);
    EXPECT_LT(c.key(1).left.dt, 0.0);
    // Back to Auto: recomputed.
    c.setTangentMode(1, TangentMode::Auto);
    EXPECT_EQ(c.key(1).right, (Handle{4.0 / 3.0, 0.0}));
}

TEST(CurveHandles, HandleOnTheWrongSideIsPutOnTheKey) {
    Curve c = curveOf({makeKey(0.0, 0.0), makeKey(4.0, 0.0, Interpolation::Bezier, TangentMode::Broken)});
    c.setLeftHandle(1, {0.5, 1.0});
    EXPECT_EQ(c.key(1).left, (Handle{0.0, 1.0}));
    c.setRightHandle(0, {-0.5, 1.0});
    EXPECT_EQ(c.key(0).right, (Handle{0.0, 1.0}));
    EXPECT_TRUE(c.validate().empty());
}

// Long handles are clamped to the neighbouring key: the curve stays a function of time and
// passes through its keys exactly; the stored handle comes back when the neighbour leaves.
TEST(CurveHandles, ClampedHandlesKeepTheCurveAFunctionOfTime) {
    Curve c = curveOf({makeKey(0.0, 0.0, Interpolation::Bezier, TangentMode::Broken, {}, {10.0, 5.0}),
                       makeKey(1.0, 1.0, Interpolation::Bezier, TangentMode::Broken, {-0.5, -1.0}, {3.0, 0.0}),
                       makeKey(1.5, 0.0, Interpolation::Bezier, TangentMode::Broken, {-20.0, 4.0}, {})});
    const BezierSegment s0 = c.segment(0);
    EXPECT_EQ(s0.t1, 1.0);
    EXPECT_EQ(s0.v1, 0.5);
    EXPECT_EQ(s0.t2, 0.5);
    const BezierSegment s1 = c.segment(1);
    EXPECT_EQ(s1.t1, 1.5);
    EXPECT_EQ(s1.t2, 1.0);
    EXPECT_DOUBLE_EQ(s1.v2, 0.1);
    for (int k = 0; k < 2; ++k) {
        const BezierSegment& g = k == 0 ? s0 : s1;
        double previous = g.t0;
        for (int i = 0; i <= 1000; ++i) {
            const double s = i / 1000.0;
            const double t = bernstein3(g.t0, g.t1, g.t2, g.t3, s);
            EXPECT_GE(t, previous - 1e-15);   // sampled times map monotonically
            previous = t;
            // Single-valued: the curve at t(s) is the segment's value at s.
            if (k == 0) {
                EXPECT_NEAR(c.evaluate(t), bernstein3(g.v0, g.v1, g.v2, g.v3, s), 1e-9) << s;
            }
        }
    }
    EXPECT_EQ(c.evaluate(0.0), 0.0);
    EXPECT_EQ(c.evaluate(1.0), 1.0);
    EXPECT_EQ(c.evaluate(1.5), 0.0);
    EXPECT_EQ(c.key(0).right, (Handle{10.0, 5.0}));   // stored as given
    EXPECT_EQ(c.setKeyTime(2, 30.0), 2u);
    EXPECT_EQ(c.setKeyTime(1, 20.0), 1u);
    EXPECT_EQ(c.segment(0).t1, 10.0);
    EXPECT_EQ(c.segment(0).v1, 5.0);
}

// ---------------------------------------------------------------------------------------
// Extrapolation

TEST(CurveExtrapolation, ConstantByDefault) {
    const Curve c = curveOf({makeKey(1.0, 2.0, Interpolation::Linear), makeKey(3.0, 6.0)});
    EXPECT_EQ(c.extrapolationBefore(), Extrapolation::Constant);
    EXPECT_EQ(c.evaluate(-5.0), 2.0);
    EXPECT_EQ(c.evaluate(10.0), 6.0);
    EXPECT_EQ(c.derivative(-5.0), 0.0);
    EXPECT_EQ(c.derivative(10.0), 0.0);
}

TEST(CurveExtrapolation, LinearContinuesTheEndSlope) {
    Curve c = curveOf({makeKey(1.0, 2.0, Interpolation::Linear), makeKey(3.0, 6.0, Interpolation::Linear),
                       makeKey(4.0, 5.0)});
    c.setExtrapolation(Extrapolation::Linear, Extrapolation::Linear);
    EXPECT_DOUBLE_EQ(c.evaluate(0.0), 0.0);
    EXPECT_DOUBLE_EQ(c.evaluate(-1.5), -3.0);
    EXPECT_DOUBLE_EQ(c.evaluate(6.0), 3.0);
    EXPECT_DOUBLE_EQ(c.derivative(-1.0), 2.0);
    EXPECT_DOUBLE_EQ(c.derivative(9.0), -1.0);
    // A free end handle: continue along it.
    Curve b = curveOf({makeKey(0.0, 0.0, Interpolation::Bezier, TangentMode::Free, {-1.0, 0.5}, {1.0, -0.5}),
                       makeKey(2.0, 1.0)});
    b.setExtrapolation(Extrapolation::Linear, Extrapolation::Constant);
    EXPECT_NEAR(b.evaluate(-4.0), 2.0, 1e-12);
}

TEST(CurveExtrapolation, CycleRepeatsTheKeyRange) {
    Curve c = curveOf({makeKey(0.0, 0.0, Interpolation::Linear), makeKey(1.0, 1.0, Interpolation::Linear),
                       makeKey(2.0, 0.0)});
    c.setExtrapolation(Extrapolation::Cycle, Extrapolation::Cycle);
    EXPECT_DOUBLE_EQ(c.evaluate(2.5), 0.5);
    EXPECT_DOUBLE_EQ(c.evaluate(3.25), 0.75);
    EXPECT_DOUBLE_EQ(c.evaluate(4.0), 0.0);
    EXPECT_DOUBLE_EQ(c.evaluate(101.5), 0.5);
    EXPECT_DOUBLE_EQ(c.evaluate(-0.5), 0.5);
    EXPECT_DOUBLE_EQ(c.evaluate(-1.75), 0.25);
    EXPECT_DOUBLE_EQ(c.derivative(2.5), 1.0);
    EXPECT_DOUBLE_EQ(c.derivative(-0.25), -1.0);
}

TEST(CurveExtrapolation, CycleWithOffsetStacksTheRepeats) {
    Curve c = curveOf({makeKey(0.0, 0.0, Interpolation::Linear), makeKey(1.0, 2.0)});
    c.setExtrapolation(Extrapolation::CycleWithOffset, Extrapolation::CycleWithOffset);
    for (double t : {-3.25, -0.5, 1.5, 2.25, 7.75}) EXPECT_NEAR(c.evaluate(t), 2.0 * t, 1e-12) << t;
    EXPECT_DOUBLE_EQ(c.derivative(5.5), 2.0);
}

TEST(CurveExtrapolation, EmptyAndSingleKeyCurves) {
    Curve c(7.5);
    EXPECT_EQ(c.evaluate(3.0), 7.5);
    EXPECT_EQ(Curve().evaluate(3.0), 0.0);
    c.insertKey(makeKey(2.0, -1.0));
    c.setExtrapolation(Extrapolation::Linear, Extrapolation::Cycle);
    for (double t : {-10.0, 2.0, 2.5, 40.0}) EXPECT_EQ(c.evaluate(t), -1.0);
    EXPECT_EQ(c.derivative(5.0), 0.0);
    EXPECT_TRUE(std::isnan(c.evaluate(std::numeric_limits<double>::quiet_NaN())));
}

// ---------------------------------------------------------------------------------------
// Editing

TEST(CurveEdit, KeysStaySortedAndSettersReturnTheNewIndex) {
    Curve c;
    EXPECT_EQ(c.insertKey(makeKey(3.0, 30.0)), 0u);
    EXPECT_EQ(c.insertKey(makeKey(1.0, 10.0)), 0u);
    EXPECT_EQ(c.insertKey(makeKey(2.0, 20.0)), 1u);
    EXPECT_EQ(c.insertKey(makeKey(0.0, 0.0)), 0u);
    EXPECT_EQ(c.moveKey(0, 2.5, 99.0), 2u);
    std::vector<double> times;
    for (const Key& k : c.keys()) times.push_back(k.time);
    EXPECT_EQ(times, (std::vector<double>{1.0, 2.0, 2.5, 3.0}));
    EXPECT_EQ(c.key(2).value, 99.0);
    EXPECT_EQ(c.setKeyTime(3, -1.0), 0u);
    EXPECT_EQ(c.key(0).value, 30.0);
    EXPECT_EQ(c.setKeyTime(0, 2.25), 2u);
    EXPECT_EQ(c.moveKey(2, 2.25, 5.0), 2u);   // its own time is fine
    EXPECT_EQ(c.findKey(2.25), std::optional<std::size_t>(2u));
    EXPECT_EQ(c.findKey(2.26), std::nullopt);
    EXPECT_TRUE(c.validate().empty());
}

TEST(CurveEdit, RefusesTwoKeysAtTheSameTime) {
    Curve c = curveOf({makeKey(0.0, 0.0), makeKey(1.0, 1.0), makeKey(2.0, 0.0)});
    const Curve before = c;
    EXPECT_THROW(c.insertKey(makeKey(1.0, 5.0)), std::invalid_argument);
    EXPECT_THROW(c.moveKey(0, 2.0, 0.0), std::invalid_argument);
    EXPECT_THROW(c.setKeyTime(2, 1.0), std::invalid_argument);
    EXPECT_THROW(c.replaceKey(0, makeKey(1.0, 3.0)), std::invalid_argument);
    EXPECT_EQ(c, before);   // unchanged
    // setKey replaces the key already there.
    EXPECT_EQ(c.setKey(makeKey(1.0, 5.0, Interpolation::Linear)), 1u);
    EXPECT_EQ(c.size(), 3u);
    EXPECT_EQ(c.key(1).value, 5.0);
    EXPECT_EQ(c.key(1).interpolation, Interpolation::Linear);
    EXPECT_EQ(c.setKey(makeKey(1.5, 2.0)), 2u);
    EXPECT_EQ(c.size(), 4u);
}

TEST(CurveEdit, RefusesNonFiniteNumbersAndBadIndices) {
    Curve c = curveOf({makeKey(0.0, 0.0), makeKey(1.0, 1.0)});
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    EXPECT_THROW(c.insertKey(makeKey(nan, 0.0)), std::invalid_argument);
    EXPECT_THROW(c.setKey(makeKey(nan, 0.0)), std::invalid_argument);
    EXPECT_THROW(c.insertKey(makeKey(3.0, inf)), std::invalid_argument);
    EXPECT_THROW(c.moveKey(0, inf, 0.0), std::invalid_argument);
    EXPECT_THROW(c.setRightHandle(0, {1.0, nan}), std::invalid_argument);
    EXPECT_THROW(c.key(2), std::out_of_range);
    EXPECT_THROW(c.removeKey(5), std::out_of_range);
    EXPECT_THROW(c.segment(1), std::out_of_range);
    EXPECT_EQ(c.size(), 2u);
    c.removeKey(0);
    EXPECT_EQ(c.key(0).time, 1.0);
}

// ---------------------------------------------------------------------------------------
// Validation of raw key lists (what a preset loader reads)

TEST(CurveValidate, ReportsNonFiniteNumbers) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    std::vector<Key> keys = {makeKey(0.0, 0.0), makeKey(1.0, nan), makeKey(inf, 2.0), makeKey(3.0, 3.0),
                             makeKey(4.0, 4.0)};
    keys[3].right.dv = nan;
    keys[4].left.dt = -inf;
    const std::vector<KeyProblem> problems = validateKeys(keys);
    ASSERT_EQ(problems.size(), 4u);
    EXPECT_EQ(problems[0].index, 1u);
    EXPECT_EQ(problems[0].field, "value");
    EXPECT_EQ(problems[1].index, 2u);
    EXPECT_EQ(problems[1].field, "time");
    EXPECT_EQ(problems[2].index, 3u);
    EXPECT_EQ(problems[2].field, "right");
    EXPECT_EQ(problems[3].index, 4u);
    EXPECT_EQ(problems[3].field, "left");
    for (const KeyProblem& p : problems) EXPECT_NE(p.message.find("finite"), std::string::npos);
    EXPECT_THROW(Curve::fromKeys(keys), std::invalid_argument);
}

TEST(CurveValidate, ReportsSameTimesUnsortedKeysAndWrongSideHandles) {
    std::vector<Key> keys = {makeKey(0.0, 0.0), makeKey(2.0, 1.0), makeKey(2.0, 3.0), makeKey(1.0, 0.0)};
    keys[0].right.dt = -1.0;
    const std::vector<KeyProblem> problems = validateKeys(keys);
    ASSERT_EQ(problems.size(), 3u);
    EXPECT_EQ(problems[0].index, 0u);
    EXPECT_EQ(problems[0].field, "right");
    EXPECT_EQ(problems[1].index, 2u);
    EXPECT_NE(problems[1].message.find("same time"), std::string::npos);
    EXPECT_EQ(problems[2].index, 3u);
    EXPECT_NE(problems[2].message.find("sorted"), std::string::npos);
    try {
        (void)Curve::fromKeys(keys);
        FAIL() << "fromKeys accepted bad keys";
    } catch (const std::invalid_argument& e) {
        EXPECT_EQ(std::string(e.what()).rfind("keys[0].right: ", 0), 0u) << e.what();
    }
    const Curve ok = Curve::fromKeys({makeKey(0.0, 0.0), makeKey(1.0, 1.0), makeKey(2.0, 0.0)},
                                     Extrapolation::Cycle, Extrapolation::Linear, 4.0);
    EXPECT_TRUE(ok.validate().empty());
    EXPECT_EQ(ok.key(1).right.dv, 0.0);   // auto tangents computed
    EXPECT_EQ(ok.extrapolationAfter(), Extrapolation::Linear);
    EXPECT_DOUBLE_EQ(ok.key(2).left.dv, 1.0 / 3.0);   // one-sided next to Linear
}

// ---------------------------------------------------------------------------------------
// Derivative and names

TEST(CurveDerivative, MatchesCentralDifferences) {
    Curve c = curveOf({makeKey(0.0, 1.0), makeKey(1.5, 4.0), makeKey(2.0, 2.0),
                       makeKey(4.0, 2.5, Interpolation::Linear), makeKey(5.0, 0.0),
                       makeKey(7.0, 3.0, Interpolation::Bezier, TangentMode::Broken, {-0.5, 1.0}, {0.2, -3.0}),
                       makeKey(8.0, 1.0)});
    const double h = 1e-6;
    for (int i = 1; i < 800; ++i) {
        const double t = 8.0 * i / 800.0;
        if (std::abs(t - std::round(t * 2.0) / 2.0) < 1e-3) continue;
        const double fd = (c.evaluate(t + h) - c.evaluate(t - h)) / (2.0 * h);
        EXPECT_NEAR(c.derivative(t), fd, 1e-5 * std::max(1.0, std::abs(fd))) << t;
    }
}

TEST(CurveNames, RoundTrip) {
    for (auto i : {Interpolation::Constant, Interpolation::Linear, Interpolation::Bezier})
        EXPECT_EQ(interpolationFromName(nameOf(i)), i);
    for (auto m : {TangentMode::Auto, TangentMode::Free, TangentMode::Broken})
        EXPECT_EQ(tangentModeFromName(nameOf(m)), m);
    for (auto e : {Extrapolation::Constant, Extrapolation::Linear, Extrapolation::Cycle,
                   Extrapolation::CycleWithOffset})
        EXPECT_EQ(extrapolationFromName(nameOf(e)), e);
    EXPECT_EQ(nameOf(Extrapolation::CycleWithOffset), "cycle_with_offset");
    EXPECT_EQ(interpolationFromName("Bezier"), std::nullopt);
}
