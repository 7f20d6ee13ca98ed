#pragma once
// Keyframe curves: one curve per animated scalar (docs/animation.md, "Curves").
//
// A key is a plain value (time, value, interpolation of the segment leaving it, tangent
// mode, two handles); a Curve keeps its keys sorted by time, at most one per time, and
// its setters return the key's new index because a time change can reorder keys.
// Times are in frames and may be fractional; values have the unit of the parameter.
//
// Sections: [Types] keys and modes, [Maths] free functions for the interpolation
// (tested alone), [Validation] problems of a raw key list, [Curve] the class.

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace glint {

// ---------------------------------------------------------------------------------------
// [Types]

// How the segment from a key to the next one is drawn.
enum class Interpolation {
    Constant,   // holds the key's value until the next key
    Linear,     // straight line to the next key
    Bezier,     // cubic in time and value through this key's right handle and the
                // next key's left handle
};

// Who owns a key's handles.
enum class TangentMode {
    Auto,     // computed from the neighbours, clamped so it never overshoots
    Free,     // the user's; left and right stay colinear (setting one turns the other)
    Broken,   // the user's; left and right are independent
};

// What the curve does before its first key and after its last one.
enum class Extrapolation {
    Constant,          // holds the end key's value
    Linear,            // continues the end segment's slope at the end key
    Cycle,             // repeats the key range
    CycleWithOffset,   // repeats the key range, each repeat shifted by (last - first value)
};

// A handle as an offset (dt in frames, dv in value units) from its key.
struct Handle {
    double dt = 0.0;
    double dv = 0.0;

    bool operator==(const Handle&) const = default;
};

struct Key {
    double time = 0.0;
    double value = 0.0;
    Interpolation interpolation = Interpolation::Bezier;   // of the segment leaving this key
    TangentMode tangentMode = TangentMode::Auto;
    Handle left;    // dt <= 0; for Auto keys computed by the curve
    Handle right;   // dt >= 0; for Auto keys computed by the curve

    bool operator==(const Key&) const = default;
};

// Lower-case names as written in presets: "constant", "linear", "bezier"; "auto", "free",
// "broken"; "constant", "linear", "cycle", "cycle_with_offset".
std::string_view nameOf(Interpolation interpolation);
std::string_view nameOf(TangentMode mode);
std::string_view nameOf(Extrapolation extrapolation);
std::optional<Interpolation> interpolationFromName(std::string_view name);
std::optional<TangentMode> tangentModeFromName(std::string_view name);
std::optional<Extrapolation> extrapolationFromName(std::string_view name);

// ---------------------------------------------------------------------------------------
// [Maths]

// The four control points of one cubic segment in (time, value): (t0, v0) and (t3, v3)
// are the keys, (t1, v1) and (t2, v2) their handles. With t0 <= t1, t2 <= t3 the time
// t(s) is non-decreasing in s on [0, 1], so the segment is a function of time.
struct BezierSegment {
    double t0 = 0.0, t1 = 0.0, t2 = 0.0, t3 = 0.0;
    double v0 = 0.0, v1 = 0.0, v2 = 0.0, v3 = 0.0;
};

// The cubic Bernstein polynomial of p0..p3 at s in [0, 1] (de Casteljau, so that it is
// exactly p0 at s = 0, p3 at s = 1 and p0 everywhere when all four are equal), and its
// first derivative d/ds.
double bernstein3(double p0, double p1, double p2, double p3, double s);
double bernstein3Derivative(double p0, double p1, double p2, double p3, double s);

// Handles limited to a segment of length `span` frames: the time offset of a right handle
// to [0, span], of a left handle to [-span, 0]. A handle reaching past the span is scaled
// down along its own direction (its slope is kept); one on the wrong side of its key is
// moved onto the key in time (dt = 0, dv kept: a vertical tangent).
Handle clampRightHandle(Handle h, double span);
Handle clampLeftHandle(Handle h, double span);

// The segment from `from` to `to` (from.time < to.time) with both handles clamped.
BezierSegment bezierSegment(const Key& from, const Key& to);

// The s in [0, 1] with t(s) = time (time clamped to [t0, t3]): Newton's method kept
// inside a shrinking bracket, bisecting whenever a step leaves it or t'(s) vanishes.
double solveBezierParameter(const BezierSegment& segment, double time);

// The segment's value and slope dv/dt at `time` in [t0, t3]. Where t'(s) = 0 (a handle
// with dt = 0) the slope is the limit v''/t'' if v'(s) = 0 too, else +-infinity.
double evaluateBezier(const BezierSegment& segment, double time);
double bezierDerivative(const BezierSegment& segment, double time);

// Value and slope of the segment leaving `from` at `time` in [from.time, to.time],
// following from.interpolation (a Constant segment has slope 0).
double evaluateSegment(const Key& from, const Key& to, double time);
double segmentDerivative(const Key& from, const Key& to, double time);

// The clamped automatic slope at a key with neighbours on both sides (times strictly
// increasing): 0 at a local extremum or where the key equals a neighbour; otherwise the
// Catmull-Rom slope (vNext - vPrev) / (tNext - tPrev) limited to three times the smaller
// neighbouring secant slope (Fritsch-Carlson), so that with handles one third of each
// interval long both segments stay monotone and within their end values.
double autoSlope(double tPrev, double vPrev, double t, double v, double tNext, double vNext);

// How an end key's automatic tangent is chosen.
enum class EndTangent {
    Flat,       // slope 0 (the default: eases in and out, meets a held value smoothly)
    OneSided,   // the secant slope of its only segment (used next to Linear extrapolation)
};

// Recomputes the handles of every Auto key of `keys` (sorted, distinct times): slope from
// autoSlope, end keys per `first` / `last`, each handle one third of its interval long
// (an end key's outer handle mirrors its inner one; a lone key gets zero handles).
// Free and Broken keys are left alone.
void computeAutoTangents(std::span<Key> keys, EndTangent first = EndTangent::Flat,
                         EndTangent last = EndTangent::Flat);

// ---------------------------------------------------------------------------------------
// [Validation]

// One problem of a key list; a preset loader makes a JSON path of it, e.g.
// `...keys[index].field`.
struct KeyProblem {
    std::size_t index = 0;   // the key at fault
    std::string field;       // "time", "value", "left", "right"; empty for the whole key
    std::string message;
};

// Every problem of a raw key list (as read from a file): non-finite time, value or handle,
// a left handle with dt > 0 or a right one with dt < 0, two keys at the same time, keys
// out of time order. Empty when a Curve would accept the list as it is.
std::vector<KeyProblem> validateKeys(std::span<const Key> keys);

// ---------------------------------------------------------------------------------------
// [Curve]

class Curve {
public:
    Curve() = default;
    // The value of a curve without keys.
    explicit Curve(double defaultValue);

    // A curve from a list that validateKeys accepts; throws std::invalid_argument with the
    // first problem otherwise. Auto tangents are computed.
    static Curve fromKeys(std::vector<Key> keys, Extrapolation before = Extrapolation::Constant,
                          Extrapolation after = Extrapolation::Constant, double defaultValue = 0.0);

    const std::vector<Key>& keys() const { return keys_; }
    std::size_t size() const { return keys_.size(); }
    bool empty() const { return keys_.empty(); }
    const Key& key(std::size_t index) const;   // throws std::out_of_range
    // The index of the key exactly at `time`, if any.
    std::optional<std::size_t> findKey(double time) const;

    // --- Editing. Every setter keeps the keys sorted, recomputes Auto tangents and returns
    // the key's index after the change. Non-finite numbers and a time already taken by
    // another key throw std::invalid_argument; a bad index throws std::out_of_range.

    // Adds a key; refuses a time that already has one.
    std::size_t insertKey(const Key& key);
    // Adds a key, or replaces the key already at key.time (an editor's "set key").
    std::size_t setKey(const Key& key);
    // Replaces the key at `index` by `key`, whose time may differ.
    std::size_t replaceKey(std::size_t index, const Key& key);
    void removeKey(std::size_t index);
    void clear() { keys_.clear(); }

    std::size_t moveKey(std::size_t index, double time, double value);
    std::size_t setKeyTime(std::size_t index, double time);
    std::size_t setKeyValue(std::size_t index, double value);
    std::size_t setInterpolation(std::size_t index, Interpolation interpolation);
    // To Auto: handles are recomputed. To Free: the left handle turns to point opposite the
    // right one (keeping its length). To Broken: handles stay as they are.
    std::size_t setTangentMode(std::size_t index, TangentMode mode);
    // Sets one handle (a dt on the wrong side of the key is taken as 0). An Auto key
    // becomes Free. On a Free key the other handle turns to the opposite direction and
    // keeps its length, the length in (frames, value) units (a zero-length one takes the
    // new handle's length); on a Broken key it is untouched. Handles are stored as given
    // and clamped to the neighbouring keys only when evaluated, so moving a neighbour
    // away gives a shortened handle its length back.
    std::size_t setLeftHandle(std::size_t index, Handle handle);
    std::size_t setRightHandle(std::size_t index, Handle handle);

    Extrapolation extrapolationBefore() const { return before_; }
    Extrapolation extrapolationAfter() const { return after_; }
    // An Auto end key next to Linear extrapolation gets a one-sided tangent, else a flat one.
    void setExtrapolation(Extrapolation before, Extrapolation after);

    double defaultValue() const { return defaultValue_; }
    void setDefaultValue(double value) { defaultValue_ = value; }

    // --- Evaluation at any (fractional) time. At a key's time the key's value exactly.
    // No keys: the default value; one key: its value. NaN gives NaN.
    double evaluate(double time) const;
    // dv/dt; at a key the slope of the segment leaving it (the arriving one at the last
    // key); 0 on Constant segments and for curves with fewer than two keys.
    double derivative(double time) const;
    // The control points of the segment from key `index` to key `index + 1` as drawn
    // (handles clamped) — what a curve editor shows for Bezier segments.
    BezierSegment segment(std::size_t index) const;

    // Problems of the curve's own keys (see validateKeys); empty unless an invariant broke.
    std::vector<KeyProblem> validate() const { return validateKeys(keys_); }

    bool operator==(const Curve&) const = default;

private:
    // Puts `key` in its sorted place, replacing the key at `replacing` if given.
    std::size_t put(Key key, std::optional<std::size_t> replacing);
    void refreshAuto();
    // Maps a time outside the key range into it; `offset` gets the value shift of
    // CycleWithOffset (or 0).
    double cycleTime(double time, bool withOffset, double& offset) const;
    double evaluateInside(double time) const;
    double derivativeInside(double time) const;
    double endSlope(bool atStart) const;

    std::vector<Key> keys_;
    Extrapolation before_ = Extrapolation::Constant;
    Extrapolation after_ = Extrapolation::Constant;
    double defaultValue_ = 0.0;
};

}  // namespace glint
