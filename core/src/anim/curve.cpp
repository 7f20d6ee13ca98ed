#include "glint/anim/curve.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace glint {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// a + s (b - a), exact at both ends and when a == b (so a flat segment is exactly flat).
double lerp(double a, double b, double s) { return s < 0.5 ? a + s * (b - a) : b - (1.0 - s) * (b - a); }

double bernstein3Second(double p0, double p1, double p2, double p3, double s) {
    return 6.0 * lerp(p2 - 2.0 * p1 + p0, p3 - 2.0 * p2 + p1, s);
}

bool finite(const Handle& h) { return std::isfinite(h.dt) && std::isfinite(h.dv); }

std::string num(double x) {
    std::ostringstream os;
    os << std::setprecision(10) << x;
    return os.str();
}

// `h` turned to point the other way, `length` long (h's own length if length is 0).
Handle opposite(const Handle& h, double length) {
    const double l = std::hypot(h.dt, h.dv);
    if (l == 0.0) return {};
    const double f = (length > 0.0 ? length : l) / l;
    return {-h.dt * f, -h.dv * f};
}

}  // namespace

// ---------------------------------------------------------------------------------------
// Names

std::string_view nameOf(Interpolation i) {
    switch (i) {
        case Interpolation::Constant: return "constant";
        case Interpolation::Linear: return "linear";
        case Interpolation::Bezier: return "bezier";
    }
    return "?";
}

std::string_view nameOf(TangentMode m) {
    switch (m) {
        case TangentMode::Auto: return "auto";
        case TangentMode::Free: return "free";
        case TangentMode::Broken: return "broken";
    }
    return "?";
}

std::string_view nameOf(Extrapolation e) {
    switch (e) {
        case Extrapolation::Constant: return "constant";
        case Extrapolation::Linear: return "linear";
        case Extrapolation::Cycle: return "cycle";
        case Extrapolation::CycleWithOffset: return "cycle_with_offset";
    }
    return "?";
}

std::optional<Interpolation> interpolationFromName(std::string_view n) {
    for (auto i : {Interpolation::Constant, Interpolation::Linear, Interpolation::Bezier})
        if (nameOf(i) == n) return i;
    return std::nullopt;
}

std::optional<TangentMode> tangentModeFromName(std::string_view n) {
    for (auto m : {TangentMode::Auto, TangentMode::Free, TangentMode::Broken})
        if (nameOf(m) == n) return m;
    return std::nullopt;
}

std::optional<Extrapolation> extrapolationFromName(std::string_view n) {
    for (auto e : {Extrapolation::Constant, Extrapolation::Linear, Extrapolation::Cycle,
                   Extrapolation::CycleWithOffset})
        if (nameOf(e) == n) return e;
    return std::nullopt;
}

// ---------------------------------------------------------------------------------------
// Maths

double bernstein3(double p0, double p1, double p2, double p3, double s) {
    const double a = lerp(p0, p1, s), b = lerp(p1, p2, s), c = lerp(p2, p3, s);
    return lerp(lerp(a, b, s), lerp(b, c, s), s);
}

double bernstein3Derivative(double p0, double p1, double p2, double p3, double s) {
    const double d0 = p1 - p0, d1 = p2 - p1, d2 = p3 - p2;
    return 3.0 * lerp(lerp(d0, d1, s), lerp(d1, d2, s), s);
}

Handle clampRightHandle(Handle h, double span) {
    span = std::max(span, 0.0);
    if (h.dt < 0.0) h.dt = 0.0;
    if (h.dt > span) return {span, h.dv * (span / h.dt)};
    return h;
}

Handle clampLeftHandle(Handle h, double span) {
    span = std::max(span, 0.0);
    if (h.dt > 0.0) h.dt = 0.0;
    if (-h.dt > span) return {-span, h.dv * (span / -h.dt)};
    return h;
}

BezierSegment bezierSegment(const Key& from, const Key& to) {
    const double span = to.time - from.time;
    const Handle r = clampRightHandle(from.right, span);
    const Handle l = clampLeftHandle(to.left, span);
    BezierSegment s;
    s.t0 = from.time;
    s.t3 = to.time;
    // The sums may round past the other key; keep t0 <= t1, t2 <= t3.
    s.t1 = std::clamp(from.time + r.dt, s.t0, s.t3);
    s.t2 = std::clamp(to.time + l.dt, s.t0, s.t3);
    s.v0 = from.value;
    s.v1 = from.value + r.dv;
    s.v2 = to.value + l.dv;
    s.v3 = to.value;
    return s;
}

double solveBezierParameter(const BezierSegment& g, double time) {
    const double span = g.t3 - g.t0;
    if (!(span > 0.0) || !(time > g.t0)) return 0.0;
    if (time >= g.t3) return 1.0;
    // t(s) is non-decreasing, so [lo, hi] always brackets the root.
    double lo = 0.0, hi = 1.0;
    double s = (time - g.t0) / span;
    for (int i = 0; i < 200; ++i) {
        const double f = bernstein3(g.t0, g.t1, g.t2, g.t3, s) - time;
        if (f == 0.0) return s;
        (f < 0.0 ? lo : hi) = s;
        const double d = bernstein3Derivative(g.t0, g.t1, g.t2, g.t3, s);
        double next = d > 0.0 ? s - f / d : kNaN;
        if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
        if (next == s || next == lo || next == hi) return next;
        s = next;
    }
    return s;
}

double evaluateBezier(const BezierSegment& g, double time) {
    if (time <= g.t0) return g.v0;
    if (time >= g.t3) return g.v3;
    return bernstein3(g.v0, g.v1, g.v2, g.v3, solveBezierParameter(g, time));
}

double bezierDerivative(const BezierSegment& g, double time) {
    const double s = solveBezierParameter(g, std::clamp(time, g.t0, g.t3));
    const double tp = bernstein3Derivative(g.t0, g.t1, g.t2, g.t3, s);
    const double vp = bernstein3Derivative(g.v0, g.v1, g.v2, g.v3, s);
    if (tp > 0.0) return vp / tp;
    if (vp != 0.0) return std::copysign(std::numeric_limits<double>::infinity(), vp);
    const double tpp = bernstein3Second(g.t0, g.t1, g.t2, g.t3, s);
    const double vpp = bernstein3Second(g.v0, g.v1, g.v2, g.v3, s);
    return tpp != 0.0 ? vpp / tpp : 0.0;
}

double evaluateSegment(const Key& from, const Key& to, double time) {
    if (time <= from.time) return from.value;
    if (time >= to.time) return to.value;
    switch (from.interpolation) {
        case Interpolation::Constant: return from.value;
        case Interpolation::Linear:
            return lerp(from.value, to.value, (time - from.time) / (to.time - from.time));
        case Interpolation::Bezier: return evaluateBezier(bezierSegment(from, to), time);
    }
    return from.value;
}

double segmentDerivative(const Key& from, const Key& to, double time) {
    switch (from.interpolation) {
        case Interpolation::Constant: return 0.0;
        case Interpolation::Linear: return (to.value - from.value) / (to.time - from.time);
        case Interpolation::Bezier: return bezierDerivative(bezierSegment(from, to), time);
    }
    return 0.0;
}

double autoSlope(double tPrev, double vPrev, double t, double v, double tNext, double vNext) {
    const double left = (v - vPrev) / (t - tPrev);
    const double right = (vNext - v) / (tNext - t);
    // Extremum, or equal to a neighbour: flat (compare signs: the product may underflow).
    if (left == 0.0 || right == 0.0 || (left > 0.0) != (right > 0.0)) return 0.0;
    const double m = (vNext - vPrev) / (tNext - tPrev);
    // Fritsch-Carlson: |m| <= 3 |secant| on both sides keeps the handles' values between
    // the segment's end values, hence each segment monotone.
    const double limit = 3.0 * std::min(std::abs(left), std::abs(right));
    return std::abs(m) > limit ? std::copysign(limit, m) : m;
}

void computeAutoTangents(std::span<Key> keys, EndTangent first, EndTangent last) {
    const std::size_t n = keys.size();
    for (std::size_t i = 0; i < n; ++i) {
        Key& k = keys[i];
        if (k.tangentMode != TangentMode::Auto) continue;
        if (n == 1) {
            k.left = {};
            k.right = {};
            continue;
        }
        if (i == 0 || i + 1 == n) {
            const Key& a = keys[i == 0 ? 0 : n - 2];
            const Key& b = keys[i == 0 ? 1 : n - 1];
            const double span = b.time - a.time;
            const bool oneSided = (i == 0 ? first : last) == EndTangent::OneSided;
            const double m = oneSided ? (b.value - a.value) / span : 0.0;
            k.right = {span / 3.0, m * span / 3.0};
            k.left = {-span / 3.0, -m * span / 3.0};
            continue;
        }
        const Key& p = keys[i - 1];
        const Key& q = keys[i + 1];
        const double m = autoSlope(p.time, p.value, k.time, k.value, q.time, q.value);
        const double dl = k.time - p.time, dr = q.time - k.time;
        k.left = {-dl / 3.0, -m * dl / 3.0};
        k.right = {dr / 3.0, m * dr / 3.0};
    }
}

// ---------------------------------------------------------------------------------------
// Validation

std::vector<KeyProblem> validateKeys(std::span<const Key> keys) {
    std::vector<KeyProblem> out;
    for (std::size_t i = 0; i < keys.size(); ++i) {
        const Key& k = keys[i];
        if (!std::isfinite(k.time)) out.push_back({i, "time", "time is not a finite number"});
        if (!std::isfinite(k.value)) out.push_back({i, "value", "value is not a finite number"});
        if (!finite(k.left))
            out.push_back({i, "left", "left handle is not finite"});
        else if (k.left.dt > 0.0)
            out.push_back({i, "left", "left handle points forward in time (its dt must be <= 0)"});
        if (!finite(k.right))
            out.push_back({i, "right", "right handle is not finite"});
        else if (k.right.dt < 0.0)
            out.push_back({i, "right", "right handle points back in time (its dt must be >= 0)"});
        if (i == 0 || !std::isfinite(k.time) || !std::isfinite(keys[i - 1].time)) continue;
        const double prev = keys[i - 1].time;
        if (k.time == prev)
            out.push_back({i, "time", "at the same time (" + num(k.time) + ") as key " +
                                          std::to_string(i - 1)});
        else if (k.time < prev)
            out.push_back({i, "time", "time " + num(k.time) + " is before the previous key's " +
                                          num(prev) + " (keys must be sorted by time)"});
    }
    return out;
}

// ---------------------------------------------------------------------------------------
// Curve: editing

Curve::Curve(double defaultValue) : defaultValue_(defaultValue) {}

Curve Curve::fromKeys(std::vector<Key> keys, Extrapolation before, Extrapolation after,
                      double defaultValue) {
    const std::vector<KeyProblem> problems = validateKeys(keys);
    if (!problems.empty()) {
        const KeyProblem& p = problems.front();
        throw std::invalid_argument("keys[" + std::to_string(p.index) + "]" +
                                    (p.field.empty() ? "" : "." + p.field) + ": " + p.message);
    }
    Curve c(defaultValue);
    c.keys_ = std::move(keys);
    c.before_ = before;
    c.after_ = after;
    c.refreshAuto();
    return c;
}

const Key& Curve::key(std::size_t index) const {
    if (index >= keys_.size()) throw std::out_of_range("no key " + std::to_string(index));
    return keys_[index];
}

std::optional<std::size_t> Curve::findKey(double time) const {
    const auto it = std::lower_bound(keys_.begin(), keys_.end(), time,
                                     [](const Key& k, double t) { return k.time < t; });
    if (it == keys_.end() || it->time != time) return std::nullopt;
    return static_cast<std::size_t>(it - keys_.begin());
}

std::size_t Curve::put(Key key, std::optional<std::size_t> replacing) {
    if (!std::isfinite(key.time)) throw std::invalid_argument("key time is not a finite number");
    if (!std::isfinite(key.value)) throw std::invalid_argument("key value is not a finite number");
    if (!finite(key.left) || !finite(key.right)) throw std::invalid_argument("key handle is not finite");
    const std::optional<std::size_t> taken = findKey(key.time);
    if (taken && taken != replacing)
        throw std::invalid_argument("a key is already at time " + num(key.time));
    key.left.dt = std::min(key.left.dt, 0.0);
    key.right.dt = std::max(key.right.dt, 0.0);
    if (replacing) keys_.erase(keys_.begin() + static_cast<std::ptrdiff_t>(*replacing));
    const auto at = std::lower_bound(keys_.begin(), keys_.end(), key.time,
                                     [](const Key& k, double t) { return k.time < t; });
    const auto it = keys_.insert(at, key);
    const auto index = static_cast<std::size_t>(it - keys_.begin());
    refreshAuto();
    return index;
}

void Curve::refreshAuto() {
    computeAutoTangents(keys_,
                        before_ == Extrapolation::Linear ? EndTangent::OneSided : EndTangent::Flat,
                        after_ == Extrapolation::Linear ? EndTangent::OneSided : EndTangent::Flat);
}

std::size_t Curve::insertKey(const Key& key) { return put(key, std::nullopt); }

std::size_t Curve::setKey(const Key& key) {
    return put(key, std::isfinite(key.time) ? findKey(key.time) : std::nullopt);
}

std::size_t Curve::replaceKey(std::size_t index, const Key& k) {
    (void)key(index);
    return put(k, index);
}

void Curve::removeKey(std::size_t index) {
    (void)key(index);
    keys_.erase(keys_.begin() + static_cast<std::ptrdiff_t>(index));
    refreshAuto();
}

std::size_t Curve::moveKey(std::size_t index, double time, double value) {
    Key k = key(index);
    k.time = time;
    k.value = value;
    return put(k, index);
}

std::size_t Curve::setKeyTime(std::size_t index, double time) { return moveKey(index, time, key(index).value); }

std::size_t Curve::setKeyValue(std::size_t index, double value) { return moveKey(index, key(index).time, value); }

std::size_t Curve::setInterpolation(std::size_t index, Interpolation interpolation) {
    (void)key(index);
    keys_[index].interpolation = interpolation;
    return index;
}

std::size_t Curve::setTangentMode(std::size_t index, TangentMode mode) {
    (void)key(index);
    Key& k = keys_[index];
    k.tangentMode = mode;
    if (mode == TangentMode::Free && std::hypot(k.right.dt, k.right.dv) > 0.0)
        k.left = opposite(k.right, std::hypot(k.left.dt, k.left.dv));
    refreshAuto();
    return index;
}

std::size_t Curve::setLeftHandle(std::size_t index, Handle handle) {
    (void)key(index);
    if (!finite(handle)) throw std::invalid_argument("handle is not finite");
    handle.dt = std::min(handle.dt, 0.0);
    Key& k = keys_[index];
    if (k.tangentMode == TangentMode::Auto) k.tangentMode = TangentMode::Free;
    k.left = handle;
    if (k.tangentMode == TangentMode::Free && std::hypot(handle.dt, handle.dv) > 0.0)
        k.right = opposite(handle, std::hypot(k.right.dt, k.right.dv));
    refreshAuto();
    return index;
}

std::size_t Curve::setRightHandle(std::size_t index, Handle handle) {
    (void)key(index);
    if (!finite(handle)) throw std::invalid_argument("handle is not finite");
    handle.dt = std::max(handle.dt, 0.0);
    Key& k = keys_[index];
    if (k.tangentMode == TangentMode::Auto) k.tangentMode = TangentMode::Free;
    k.right = handle;
    if (k.tangentMode == TangentMode::Free && std::hypot(handle.dt, handle.dv) > 0.0)
        k.left = opposite(handle, std::hypot(k.left.dt, k.left.dv));
    refreshAuto();
    return index;
}

void Curve::setExtrapolation(Extrapolation before, Extrapolation after) {
    before_ = before;
    after_ = after;
    refreshAuto();
}

// ---------------------------------------------------------------------------------------
// Curve: evaluation

BezierSegment Curve::segment(std::size_t index) const {
    if (index + 1 >= keys_.size()) throw std::out_of_range("no segment " + std::to_string(index));
    return bezierSegment(keys_[index], keys_[index + 1]);
}

double Curve::cycleTime(double time, bool withOffset, double& offset) const {
    const Key& a = keys_.front();
    const Key& b = keys_.back();
    const double period = b.time - a.time;
    const double n = std::floor((time - a.time) / period);
    offset = withOffset ? n * (b.value - a.value) : 0.0;
    return std::clamp(time - n * period, a.time, b.time);
}

double Curve::evaluateInside(double time) const {
    const auto it = std::upper_bound(keys_.begin(), keys_.end(), time,
                                     [](double t, const Key& k) { return t < k.time; });
    const auto i = static_cast<std::size_t>(it - keys_.begin()) - 1;   // keys_[i].time <= time
    if (keys_[i].time == time || i + 1 == keys_.size()) return keys_[i].value;
    return evaluateSegment(keys_[i], keys_[i + 1], time);
}

double Curve::derivativeInside(double time) const {
    const auto it = std::upper_bound(keys_.begin(), keys_.end(), time,
                                     [](double t, const Key& k) { return t < k.time; });
    auto i = static_cast<std::size_t>(it - keys_.begin()) - 1;
    if (i + 1 == keys_.size()) --i;   // the last key: the arriving segment
    return segmentDerivative(keys_[i], keys_[i + 1], time);
}

double Curve::endSlope(bool atStart) const {
    const std::size_t n = keys_.size();
    const double m = atStart ? segmentDerivative(keys_[0], keys_[1], keys_[0].time)
                             : segmentDerivative(keys_[n - 2], keys_[n - 1], keys_[n - 1].time);
    return std::isfinite(m) ? m : 0.0;   // a vertical end handle extrapolates flat
}

double Curve::evaluate(double time) const {
    if (std::isnan(time)) return kNaN;
    if (keys_.empty()) return defaultValue_;
    if (keys_.size() == 1) return keys_.front().value;
    const Key& first = keys_.front();
    const Key& last = keys_.back();
    const bool before = time < first.time;
    if (!before && !(time > last.time)) return evaluateInside(time);
    const Key& end = before ? first : last;
    switch (before ? before_ : after_) {
        case Extrapolation::Constant: return end.value;
        case Extrapolation::Linear: return end.value + endSlope(before) * (time - end.time);
        case Extrapolation::Cycle:
        case Extrapolation::CycleWithOffset: {
            double offset = 0.0;
            const bool withOffset = (before ? before_ : after_) == Extrapolation::CycleWithOffset;
            const double t = cycleTime(time, withOffset, offset);
            return evaluateInside(t) + offset;
        }
    }
    return end.value;
}

double Curve::derivative(double time) const {
    if (std::isnan(time)) return kNaN;
    if (keys_.size() < 2) return 0.0;
    const bool before = time < keys_.front().time;
    if (!before && !(time > keys_.back().time)) return derivativeInside(time);
    switch (before ? before_ : after_) {
        case Extrapolation::Constant: return 0.0;
        case Extrapolation::Linear: return endSlope(before);
        case Extrapolation::Cycle:
        case Extrapolation::CycleWithOffset: {
            double offset = 0.0;
            return derivativeInside(cycleTime(time, false, offset));
        }
    }
    return 0.0;
}

}  // namespace glint
