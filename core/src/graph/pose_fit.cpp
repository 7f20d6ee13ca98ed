// Fitting a layer's motion weights from its poses (glint/graph/pose_fit.hpp).
#include "glint/graph/pose_fit.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "glint/bake/layer_ops.hpp"
#include "glint/error.hpp"
#include "glint/math/angles.hpp"

namespace glint {

namespace {

constexpr double kDegrees = 180.0 / kPi;

[[noreturn]] void refuse(const std::string& where, const std::string& message) {
    throw InputError(Diagnostic{"", where, message});
}

std::string ticked(std::string_view s) { return "'" + std::string(s) + "'"; }

// u - ref taken into [-0.5, 0.5).
double wrapDelta(double d) { return d - std::floor(d + 0.5); }

// What the fit needs of one pose, at its frame.
struct Terms {
    double a = 0.0, b = 0.0;   // θ(e), θ(l), radians: du = (α_v a + α_l b) / 2π
    double e = 0.0, f = 0.0;   // θy(e), θy(l): dv = clamp((β_v e + β_l f) / π, ...)
    double k = 1.0;            // motion weight of the point nearest the anchor
    std::optional<std::uint32_t> point;   // that point's id
    glm::dvec2 c{0.0};         // the anchor through the operations at zero shift
    glm::dvec2 target{0.0};
    glm::dvec2 anchor{0.0};
    double weight = 1.0;
    MotionParams motion;       // the layer's, at the pose's frame
    LayerSpec spec;            // the layer at the pose's frame (for the exact residual)
    glm::dvec3 eye{0.0}, origin{0.0};
    Light light;
    Angles view, lightAngles;
};

const Node& highlightNode(const Document& doc, std::string_view layer) {
    const Node* n = doc.findNode(layer);
    if (!n) refuse(std::string(layer), "no node " + ticked(layer));
    if (n->type != node_types::kHighlight)
        refuse(std::string(layer), ticked(layer) + " is a " + n->type + " node; poses and Fit are for highlight layers");
    return *n;
}

Terms termsOf(const Document& doc, std::string_view layer, const EvalContext& ctx, const Pose& pose, std::size_t index) {
    EvalContext at = ctx;
    at.frame = pose.frame;
    const Evaluated ev = evaluate(doc, at);
    const auto it = std::find_if(ev.sphere.layers.begin(), ev.sphere.layers.end(),
                                 [&](const LayerSpec& l) { return l.name == layer; });
    if (it == ev.sphere.layers.end())
        refuse(std::string(layer) + ".poses[" + std::to_string(index) + "]",
               ticked(layer) + " is not a layer of the guide sphere " + ticked(ev.sphereNode) + " at frame " +
                   formatNumber(pose.frame) + ": connect it to the sphere the document shows");
    Terms t;
    t.spec = *it;
    t.motion = it->motion;
    t.origin = ev.sphere.origin;
    t.eye = pose.eye;
    t.light = pose.light;
    t.view = anglesAround(pose.eye, t.origin);
    t.lightAngles = anglesOf(lightVector(pose.light, t.origin));
    t.a = t.view.theta;
    t.b = t.lightAngles.theta;
    t.e = t.view.thetaY;
    t.f = t.lightAngles.thetaY;
    t.anchor = pose.anchor;
    t.target = pose.target;
    t.weight = pose.weight;
    // The point nearest the grabbed spot (in the canvas's square frame (2u, v), across the seam).
    double best = 1e300;
    for (const Outline& o : it->shape.outlines)
        for (const ControlPoint& p : o.points) {
            const double d = std::hypot(2.0 * wrapDelta(p.uv.x - pose.anchor.x), p.uv.y - pose.anchor.y);
            if (d < best) {
                best = d;
                t.k = p.weight;
                t.point = p.id;
            }
        }
    const std::vector<ResolvedOp> ops = resolveOps(*it, Offset{});
    t.c = ops.empty() ? pose.anchor : forwardPoint(ops, pose.anchor);
    return t;
}

// Where the grabbed spot of pose `t` is with weights `w` and its point's weight `k`: the
// layer's shift by step I, the spot moved by k times it, through the operations (which
// travel with the shift).
PoseResidual residualOf(const Terms& t, const std::array<double, 4>& w, double k) {
    MotionParams m = t.motion;
    m.alphaView = w[0];
    m.alphaLight = w[1];
    m.betaView = w[2];
    m.betaLight = w[3];
    const Offset s = computeOffset(m, t.eye, t.light, t.origin);
    const std::vector<ResolvedOp> ops = resolveOps(t.spec, s);
    const glm::dvec2 moved = t.anchor + k * glm::dvec2(s.du, s.dv);
    glm::dvec2 reached = ops.empty() ? moved : forwardPoint(ops, moved);
    PoseResidual r;
    r.target = t.target;
    r.du = wrapDelta(reached.x - t.target.x);
    r.dv = reached.y - t.target.y;
    reached.x = t.target.x + r.du;
    r.reached = reached;
    r.distance = std::hypot(r.du, r.dv);
    r.viewAzimuth = t.view.theta * kDegrees;
    r.viewElevation = t.view.thetaY * kDegrees;
    r.lightAzimuth = t.lightAngles.theta * kDegrees;
    r.lightElevation = t.lightAngles.thetaY * kDegrees;
    return r;
}

double weightedRms(const std::vector<PoseResidual>& r, const std::vector<Terms>& terms) {
    double sum = 0.0, wsum = 0.0;
    for (std::size_t i = 0; i < r.size(); ++i) {
        sum += terms[i].weight * r[i].distance * r[i].distance;
        wsum += terms[i].weight;
    }
    return wsum > 0.0 ? std::sqrt(sum / wsum) : 0.0;
}

// One row of a two-unknown least-squares problem: weight * (coef . x - rhs)^2.
struct Row {
    double c0 = 0.0, c1 = 0.0, rhs = 0.0, weight = 1.0;
};

// min sum rows + lambda |x - x0|^2 over x in [0, 1]^2, with x_i held at x0_i where `held`.
// Exact for the convex quadratic: the interior stationary point if it is inside, else the
// best of the edges' clamped one-dimensional minima (corners included).
std::array<double, 2> boxLeastSquares(const std::vector<Row>& rows, std::array<double, 2> x0, std::array<bool, 2> held,
                                      double lambda) {
    double h00 = lambda, h01 = 0.0, h11 = lambda, g0 = lambda * x0[0], g1 = lambda * x0[1], c = 0.0;
    for (const Row& r : rows) {
        h00 += r.weight * r.c0 * r.c0;
        h01 += r.weight * r.c0 * r.c1;
        h11 += r.weight * r.c1 * r.c1;
        g0 += r.weight * r.c0 * r.rhs;
        g1 += r.weight * r.c1 * r.rhs;
        c += r.weight * r.rhs * r.rhs;
    }
    (void)c;
    const auto f = [&](double x, double y) { return h00 * x * x + 2.0 * h01 * x * y + h11 * y * y - 2.0 * (g0 * x + g1 * y); };
    const auto clamp01 = [](double v) { return std::clamp(v, 0.0, 1.0); };
    // One unknown, the other fixed: its clamped minimum.
    const auto along0 = [&](double y) { return h00 > 0.0 ? clamp01((g0 - h01 * y) / h00) : x0[0]; };
    const auto along1 = [&](double x) { return h11 > 0.0 ? clamp01((g1 - h01 * x) / h11) : x0[1]; };
    if (held[0] && held[1]) return x0;
    if (held[0]) return {x0[0], along1(x0[0])};
    if (held[1]) return {along0(x0[1]), x0[1]};
    std::vector<std::array<double, 2>> candidates;
    const double det = h00 * h11 - h01 * h01;
    if (det > 0.0) {
        const double x = (h11 * g0 - h01 * g1) / det, y = (h00 * g1 - h01 * g0) / det;
        if (x >= 0.0 && x <= 1.0 && y >= 0.0 && y <= 1.0) return {x, y};
    }
    for (const double bound : {0.0, 1.0}) {
        candidates.push_back({bound, along1(bound)});
        candidates.push_back({along0(bound), bound});
    }
    std::array<double, 2> best = candidates.front();
    for (const auto& p : candidates)
        if (f(p[0], p[1]) < f(best[0], best[1])) best = p;
    return best;
}

// How well the rows tell the two free unknowns apart: 0 none, 1 only a combination, 2 both.
int rank(const std::vector<Row>& rows, std::array<bool, 2> held) {
    double h00 = 0.0, h01 = 0.0, h11 = 0.0;
    for (const Row& r : rows) {
        h00 += r.weight * r.c0 * r.c0;
        h01 += r.weight * r.c0 * r.c1;
        h11 += r.weight * r.c1 * r.c1;
    }
    if (held[0]) h00 = h01 = 0.0;
    if (held[1]) h11 = h01 = 0.0;
    constexpr double kTiny = 1e-12;
    const int free = (held[0] ? 0 : 1) + (held[1] ? 0 : 1);
    if (h00 + h11 < kTiny) return 0;
    if (free < 2) return 1;
    // The normalized matrix [1 r; r 1] has eigenvalues 1 +- r: both unknowns are told apart
    // unless the columns are (nearly) parallel, or one of them is (nearly) zero.
    if (h00 < kTiny * (h00 + h11) || h11 < kTiny * (h00 + h11)) return 1;
    const double corr = std::fabs(h01) / std::sqrt(h00 * h11);
    return 1.0 - corr < 1e-9 ? 1 : 2;
}

std::string weightName(int i) {
    static const char* names[] = {"α_v", "α_l", "β_v", "β_l"};
    return names[i];
}

struct AxisSolve {
    std::array<double, 2> x{};
    std::vector<std::string> notes;
};

// The u axis: α_v, α_l from du, each pose's turn taken nearest the fit.
AxisSolve solveU(const std::vector<Terms>& terms, const std::vector<double>& k, std::array<double, 2> x0,
                 std::array<bool, 2> held) {
    const std::size_t n = terms.size();
    std::vector<double> turns(n);
    std::vector<Row> rows(n);
    const auto model = [&](std::size_t i, const std::array<double, 2>& x) {
        return k[i] * (x[0] * terms[i].a + x[1] * terms[i].b) / kTwoPi;
    };
    // du is known modulo a turn: each pose's turn is taken nearest the model, the fit
    // repeated until the turns stay, from starts over the whole box (the turns a start
    // picks can lead to a local minimum); the best of them.
    AxisSolve out;
    double bestCost = 1e300;
    std::vector<std::array<double, 2>> starts{x0};
    for (int i = 0; i <= 10; ++i)
        for (int j = 0; j <= 10; ++j)
            starts.push_back({held[0] ? x0[0] : i / 10.0, held[1] ? x0[1] : j / 10.0});
    for (const auto& start : starts) {
        for (std::size_t i = 0; i < n; ++i) turns[i] = std::round(model(i, start) - (terms[i].target.x - terms[i].c.x));
        std::array<double, 2> x = start;
        for (int pass = 0; pass < 12; ++pass) {
            for (std::size_t i = 0; i < n; ++i)
                rows[i] = {k[i] * terms[i].a / kTwoPi, k[i] * terms[i].b / kTwoPi,
                           terms[i].target.x - terms[i].c.x + turns[i], terms[i].weight};
            double trace = 0.0;
            for (const Row& r : rows) trace += r.weight * (r.c0 * r.c0 + r.c1 * r.c1);
            x = boxLeastSquares(rows, x0, held, 1e-10 * trace + 1e-300);
            bool same = true;
            for (std::size_t i = 0; i < n; ++i) {
                const double t = std::round(model(i, x) - (terms[i].target.x - terms[i].c.x));
                same = same && t == turns[i];
                turns[i] = t;
            }
            if (same) break;
        }
        double cost = 0.0;
        for (std::size_t i = 0; i < n; ++i) {
            const double r = wrapDelta(model(i, x) - (terms[i].target.x - terms[i].c.x));
            cost += terms[i].weight * r * r;
        }
        // Ties (within rounding) go to the start nearest the current values: the first.
        if (cost < bestCost - 1e-15) {
            bestCost = cost;
            out.x = x;
        }
    }
    for (std::size_t i = 0; i < n; ++i) {
        turns[i] = std::round(model(i, out.x) - (terms[i].target.x - terms[i].c.x));
        rows[i] = {k[i] * terms[i].a / kTwoPi, k[i] * terms[i].b / kTwoPi, terms[i].target.x - terms[i].c.x + turns[i],
                   terms[i].weight};
    }
    const int r = rank(rows, held);
    if (r == 0) {
        out.notes.push_back("the poses don't move the layer in u (θ(e) and θ(l) are 0 in all of them): α_v and α_l kept");
    } else if (r == 1 && !held[0] && !held[1]) {
        double sa = 0.0, sb = 0.0;
        for (const Row& row : rows) {
            sa += row.weight * row.c0 * row.c0;
            sb += row.weight * row.c1 * row.c1;
        }
        if (sb < 1e-12 * (sa + sb))
            out.notes.push_back("θ(l) is 0 in every pose (the light straight in front of or behind O): α_l kept at " +
                                formatNumber(out.x[1]));
        else if (sa < 1e-12 * (sa + sb))
            out.notes.push_back("θ(e) is 0 in every pose (every view from straight in front): α_v kept at " +
                                formatNumber(out.x[0]));
        else
            out.notes.push_back("the light is at the same angle to the view in every pose (it moves with the camera): "
                                "α_v and α_l can't be told apart, their sum is fitted and the split kept near the current one");
    }
    return out;
}

// The v axis: β_v, β_l from dv, a pose past the layer's limits fitted to the limit.
AxisSolve solveV(const std::vector<Terms>& terms, const std::vector<double>& k, std::array<double, 2> x0,
                 std::array<bool, 2> held) {
    AxisSolve out;
    std::vector<Row> rows;
    for (std::size_t i = 0; i < terms.size(); ++i) {
        const Terms& t = terms[i];
        if (std::fabs(k[i]) < 1e-9) {
            out.notes.push_back("pose " + std::to_string(i + 1) + " grabs a point of weight 0: it doesn't move with α, β");
            continue;
        }
        const double want = (t.target.y - t.c.y) / k[i];
        const double raw = std::clamp(want, t.motion.dvMin, t.motion.dvMax);
        if (raw != want)
            out.notes.push_back("pose " + std::to_string(i + 1) + " asks for dv " + formatNumber(want) + ", past " +
                                (want > raw ? "dv_max " : "dv_min ") + formatNumber(raw) + ": fitted to the limit");
        rows.push_back({t.e / kPi, t.f / kPi, raw, t.weight * k[i] * k[i]});
    }
    double trace = 0.0;
    for (const Row& r : rows) trace += r.weight * (r.c0 * r.c0 + r.c1 * r.c1);
    out.x = boxLeastSquares(rows, x0, held, 1e-10 * trace + 1e-300);
    const int r = rank(rows, held);
    if (r == 0)
        out.notes.push_back("the poses don't move the layer in v (θy(e) and θy(l) are 0 in all of them): β_v and β_l kept");
    else if (r == 1 && !held[0] && !held[1])
        out.notes.push_back("the view and the light are at the same elevations in every pose: β_v and β_l can't be told "
                            "apart, β_v θy(e) + β_l θy(l) is fitted and the split kept near the current one (pose from "
                            "above or below too)");
    return out;
}

}  // namespace

std::vector<PoseResidual> poseResiduals(const Document& doc, std::string_view layer, const EvalContext& ctx) {
    const Node& node = highlightNode(doc, layer);
    std::vector<PoseResidual> out;
    for (std::size_t i = 0; i < node.poses.size(); ++i) {
        const Terms t = termsOf(doc, layer, ctx, node.poses[i], i);
        out.push_back(residualOf(t, {t.motion.alphaView, t.motion.alphaLight, t.motion.betaView, t.motion.betaLight}, t.k));
    }
    return out;
}

PoseFit fitPoses(const Document& doc, std::string_view layer, const EvalContext& ctx, const FitOptions& options) {
    const Node& node = highlightNode(doc, layer);
    const std::string where = std::string(layer) + ".poses";
    const std::size_t n = node.poses.size();
    if (!node.foreignPoses.empty() && n == 0)
        refuse(where, ticked(layer) + "'s poses were written by a later Glint (a poses format this one doesn't read)");
    if (n < 2)
        refuse(where, ticked(layer) + " has " + std::to_string(n) + (n == 1 ? " pose" : " poses") +
                          ": Fit needs at least 2, from different views (orbit the preview and drag the highlight again)");
    if (std::all_of(options.hold.begin(), options.hold.end(), [](bool h) { return h; }))
        refuse(where, "nothing to fit: α_v, α_l, β_v and β_l are all held");

    std::vector<Terms> terms;
    terms.reserve(n);
    for (std::size_t i = 0; i < n; ++i) terms.push_back(termsOf(doc, layer, ctx, node.poses[i], i));

    // One view: nothing tells any weight from the shape's place.
    const auto sameView = [&](const Terms& t) {
        constexpr double eps = 1e-9;
        return std::fabs(t.a - terms[0].a) < eps && std::fabs(t.b - terms[0].b) < eps && std::fabs(t.e - terms[0].e) < eps &&
               std::fabs(t.f - terms[0].f) < eps;
    };
    if (std::all_of(terms.begin(), terms.end(), sameView)) {
        const Terms& t = terms[0];
        refuse(where, "all " + std::to_string(n) + " poses of " + ticked(layer) + " are from one view (view at " +
                          formatNumber(std::round(t.view.theta * kDegrees * 10.0) / 10.0) + "°, " +
                          formatNumber(std::round(t.view.thetaY * kDegrees * 10.0) / 10.0) + "° and the light at " +
                          formatNumber(std::round(t.lightAngles.theta * kDegrees * 10.0) / 10.0) + "°, " +
                          formatNumber(std::round(t.lightAngles.thetaY * kDegrees * 10.0) / 10.0) +
                          "° around O): one view can't tell how the highlight should move; pose it from another view");
    }

    PoseFit fit;
    fit.layer = std::string(layer);
    const double now = ctx.frame.value_or(doc.frame);
    for (int i = 0; i < 4; ++i) fit.before[static_cast<std::size_t>(i)] = doc.channelValue(layer, kMotionWeightParams[static_cast<std::size_t>(i)], now);

    std::vector<double> k(n);
    for (std::size_t i = 0; i < n; ++i) k[i] = terms[i].k;
    for (std::size_t i = 0; i < n; ++i) fit.residualsBefore.push_back(residualOf(terms[i], fit.before, k[i]));
    fit.rmsBefore = weightedRms(fit.residualsBefore, terms);

    std::array<double, 4> w = fit.before;
    for (double& x : w) x = std::clamp(x, 0.0, 1.0);
    std::map<std::uint32_t, double> pointWeights;
    std::vector<std::string> notes;
    for (int round = 0; round < (options.pointWeights ? 50 : 1); ++round) {
        const AxisSolve u = solveU(terms, k, {w[0], w[1]}, {options.hold[0], options.hold[1]});
        const AxisSolve v = solveV(terms, k, {w[2], w[3]}, {options.hold[2], options.hold[3]});
        const std::array<double, 4> next{u.x[0], u.x[1], v.x[0], v.x[1]};
        notes = u.notes;
        notes.insert(notes.end(), v.notes.begin(), v.notes.end());
        double change = 0.0;
        for (std::size_t i = 0; i < 4; ++i) change = std::max(change, std::fabs(next[i] - w[i]));
        w = next;
        if (!options.pointWeights) break;
        // Each grabbed point's weight: the least-squares scale of its poses' shifts onto the
        // moves they ask for.
        std::map<std::uint32_t, std::pair<double, double>> sums;   // point -> (s.d, s.s)
        for (std::size_t i = 0; i < n; ++i) {
            if (!terms[i].point) continue;
            MotionParams m = terms[i].motion;
            m.alphaView = w[0];
            m.alphaLight = w[1];
            m.betaView = w[2];
            m.betaLight = w[3];
            const Offset s = computeOffset(m, terms[i].eye, terms[i].light, terms[i].origin);
            const glm::dvec2 want(terms[i].target.x - terms[i].c.x, terms[i].target.y - terms[i].c.y);
            // The turn of the wanted u nearest the point's current move.
            const double wantU = k[i] * s.du + wrapDelta(want.x - k[i] * s.du);
            auto& [sd, ss] = sums[*terms[i].point];
            sd += terms[i].weight * (s.du * wantU + s.dv * want.y);
            ss += terms[i].weight * (s.du * s.du + s.dv * s.dv);
        }
        for (const auto& [id, sum] : sums) {
            const auto& [sd, ss] = sum;
            if (ss < 1e-18) continue;
            const double pw = std::clamp(sd / ss, -limits::kMaxPointWeight, limits::kMaxPointWeight);
            const double old = pointWeights.contains(id) ? pointWeights[id] : 0.0;
            change = std::max(change, std::fabs(pw - old));
            pointWeights[id] = pw;
        }
        for (std::size_t i = 0; i < n; ++i)
            if (terms[i].point && pointWeights.contains(*terms[i].point)) k[i] = pointWeights[*terms[i].point];
        if (change < 1e-12) break;
    }
    fit.weights = w;
    for (std::size_t i = 0; i < 4; ++i)
        if (options.hold[i]) notes.push_back(weightName(static_cast<int>(i)) + " held at " + formatNumber(w[i]));
    fit.pointWeights = pointWeights;
    fit.notes = notes;
    for (std::size_t i = 0; i < n; ++i) fit.residuals.push_back(residualOf(terms[i], w, k[i]));
    fit.rms = weightedRms(fit.residuals, terms);
    return fit;
}

void applyPoseFit(Document& doc, const PoseFit& fit) {
    const Node& node = highlightNode(doc, fit.layer);
    for (const char* name : kMotionWeightParams)
        if (node.animation.contains(name))
            refuse(fit.layer + "." + name, std::string(name) + " of " + ticked(fit.layer) +
                                               " is animated: a fit gives one value (key it in the Studio, or remove the curve)");
    std::vector<std::pair<std::string, double>> values;
    for (std::size_t i = 0; i < 4; ++i) values.emplace_back(kMotionWeightParams[i], fit.weights[i]);
    if (!fit.pointWeights.empty()) {
        for (const auto& [id, w] : fit.pointWeights) {
            const std::string channel = pointChannelName("shape", id, 2);
            if (node.animation.contains(channel))
                refuse(fit.layer + "." + channel, "the weight of point " + std::to_string(id) + " of " + ticked(fit.layer) +
                                                      " is animated: a fit gives one value");
            values.emplace_back(channel, w);
        }
    }
    doc.setStaticValues(fit.layer, values);
}

}  // namespace glint
