// Document -> SphereSpec, ShadingSpec, SceneSpec.
#include "glint/graph/evaluate.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "graph/channels.hpp"

namespace glint {

namespace {

using namespace node_types;

using Params = std::map<std::string, ParamValue, std::less<>>;

// The extent of a shape's control points and of their motion weights.
struct PointExtent {
    double uMin = INFINITY, uMax = -INFINITY, vMin = INFINITY, vMax = -INFINITY;
    double wMin = INFINITY, wMax = -INFINITY;

    void add(const ControlPoint& p) {
        uMin = std::min(uMin, p.uv.x);
        uMax = std::max(uMax, p.uv.x);
        vMin = std::min(vMin, p.uv.y);
        vMax = std::max(vMax, p.uv.y);
        wMin = std::min(wMin, p.weight);
        wMax = std::max(wMax, p.weight);
    }
    void add(const PointExtent& o) {
        uMin = std::min(uMin, o.uMin);
        uMax = std::max(uMax, o.uMax);
        vMin = std::min(vMin, o.vMin);
        vMax = std::max(vMax, o.vMax);
        wMin = std::min(wMin, o.wMin);
        wMax = std::max(wMax, o.wMax);
    }
};

// How far the shape as drawn (each point at c + w (du, dv)) can reach, for any camera and
// light: |du| <= (|alpha_v| + |alpha_l|) / 2 (azimuths are within +-pi) and |dv| <= the
// smaller of (|beta_v| + |beta_l|) / 2 and the dv limits. Points with equal weights move
// together, so only the spread of the weights stretches the shape.
struct LayerSpan {
    double u = 0.0, v = 0.0;   // canvas units
    double du = 0.0, dv = 0.0, weightSpread = 0.0;
};

LayerSpan layerSpan(const PointExtent& e, const MotionParams& m) {
    LayerSpan s;
    if (!(e.uMin <= e.uMax)) return s;   // no points
    s.weightSpread = e.wMax - e.wMin;
    s.du = 0.5 * (std::fabs(m.alphaView) + std::fabs(m.alphaLight));
    s.dv = std::min(0.5 * (std::fabs(m.betaView) + std::fabs(m.betaLight)),
                    std::max(std::fabs(m.dvMin), std::fabs(m.dvMax)));
    s.u = e.uMax - e.uMin + (s.weightSpread > 0.0 ? s.du * s.weightSpread : 0.0);
    s.v = e.vMax - e.vMin + (s.weightSpread > 0.0 ? s.dv * s.weightSpread : 0.0);
    return s;
}

bool spanFits(const LayerSpan& s) { return s.u <= limits::kMaxLayerSpan && s.v <= limits::kMaxLayerSpan; }

struct Evaluator {
    const Document& doc;
    const EvalContext& ctx;
    double t = ctx.frame.value_or(static_cast<double>(doc.frame));

    [[noreturn]] void fail(std::string_view nodeId, const std::string& why) const {
        const Node* n = doc.findNode(nodeId);
        const auto i = doc.indexOf(nodeId);
        const std::string where = i ? "nodes[" + std::to_string(*i) + "]" : std::string();
        const std::string who = n ? n->type + " '" + n->id + "'" : "node '" + std::string(nodeId) + "'";
        throw InputError(Diagnostic{ctx.file, where, who + ": " + why});
    }

    // A problem with one animated channel of a node at the evaluated frame.
    [[noreturn]] void failChannel(const Node& n, const std::string& channel, const std::string& why) const {
        const auto i = doc.indexOf(n.id);
        const std::string where = (i ? "nodes[" + std::to_string(*i) + "]" : std::string("node")) + ".animation." + channel;
        throw InputError(Diagnostic{ctx.file, where, n.type + " '" + n.id + "': " + why});
    }

    std::string atFrame() const { return " at frame " + formatNumber(t); }

    // Every parameter of the node at time t: static values (or defaults) with the node's
    // curves applied, each checked against its spec. An unset optional parameter stays
    // absent unless animated, when it starts from the caller's default origin.
    Params values(const Node& n) const {
        const NodeType* type = doc.registry().find(n.type);
        if (!type) fail(n.id, "unknown node type");
        const Shape* shape = detail::currentShape(*type, n);
        std::vector<std::pair<std::string, detail::NodeChannel>> channels;
        for (const auto& [name, curve] : n.animation) {
            std::string why;
            auto ch = detail::resolveNodeChannel(*type, n, shape, name, &why);
            if (!ch) failChannel(n, name, why);
            channels.emplace_back(name, *ch);
        }
        Params out;
        for (const auto& spec : type->params) {
            std::optional<ParamValue> v = doc.param(n.id, spec.name);
            std::vector<std::string> animated;
            for (const auto& [name, ch] : channels) {
                if (ch.spec != &spec) continue;
                if (!v) {
                    if (!ctx.defaultOrigin || spec.kind != ParamKind::Vec3) break;
                    v = ParamValue{*ctx.defaultOrigin};
                }
                double* x = detail::slot(*v, ch);
                if (!x) continue;
                *x = n.animation.find(name)->second.evaluate(t);
                animated.push_back(name);
            }
            if (!animated.empty()) {
                const auto problems = checkParamValue(spec, *v);
                if (!problems.empty()) {
                    const auto& p = problems.front();
                    // The animated channel the problem is about, else the first one of the parameter.
                    std::string channel = animated.front();
                    for (const auto& a : animated) {
                        const std::string prefix = spec.name + p.where;
                        if (spec.kind == ParamKind::Vec3 || spec.kind == ParamKind::Color) {
                            if (p.where.size() == 3 && a == spec.name + "." + std::string(1, (spec.kind == ParamKind::Color ? "rgb" : "xyz")[p.where[1] - '0'])) channel = a;
                        } else if (!p.where.empty() && a.rfind(prefix + ".", 0) == 0) {
                            channel = a;
                            break;
                        }
                    }
                    failChannel(n, channel, spec.name + p.where + atFrame() + ": " + p.message);
                }
            }
            if (v) out.emplace(spec.name, std::move(*v));
        }
        for (const auto& [lo, hi] : type->orderedParams) {
            const bool loAnimated = n.animation.contains(lo);
            if (!loAnimated && !n.animation.contains(hi)) continue;
            const double a = std::get<double>(out.at(lo));
            const double b = std::get<double>(out.at(hi));
            if (a > b) {
                failChannel(n, loAnimated ? lo : hi, lo + " (" + formatNumber(a) + ") is greater than " + hi + " (" +
                                                         formatNumber(b) + ")" + atFrame());
            }
        }
        return out;
    }

    const Node& node(std::string_view id, std::string_view expectedType) const {
        const Node* n = doc.findNode(id);
        if (!n) fail(id, "no such node");
        if (n->type != expectedType) fail(id, "expected a " + std::string(expectedType) + " node");
        return *n;
    }

    static double number(const Params& p, std::string_view name) { return std::get<double>(p.find(name)->second); }
    static glm::dvec3 vec(const Params& p, std::string_view name) { return std::get<glm::dvec3>(p.find(name)->second); }

    // A highlight whose shape as drawn could reach further than limits::kMaxLayerSpan: its
    // mask could not be rasterized (docs/security.md). Names the weight that drives it.
    [[noreturn]] void failSpan(const Node& n, const MotionParams& m, const LayerSpan& sp) const {
        const bool inU = !(sp.u <= limits::kMaxLayerSpan);
        const std::string a = inU ? "alpha_view" : "beta_view";
        const std::string b = inU ? "alpha_light" : "beta_light";
        const double va = inU ? m.alphaView : m.betaView;
        const double vb = inU ? m.alphaLight : m.betaLight;
        const std::string pick = std::fabs(va) >= std::fabs(vb) ? a : b;
        const auto i = doc.indexOf(n.id);
        const bool animated = n.animation.contains(pick);
        const std::string where = (i ? "nodes[" + std::to_string(*i) + "]" : std::string("node")) +
                                  (animated ? ".animation." : ".params.") + pick;
        const std::string axis = inU ? "u" : "v";
        throw InputError(Diagnostic{
            ctx.file, where,
            n.type + " '" + n.id + "': the shape as drawn could span " + formatNumber(inU ? sp.u : sp.v) +
                " canvas units in " + axis + (animated ? atFrame() : std::string()) + " (its points' weights differ by " +
                formatNumber(sp.weightSpread) + " and |d" + axis + "| reaches " + formatNumber(inU ? sp.du : sp.dv) +
                " with " + a + " " + formatNumber(va) + ", " + b + " " + formatNumber(vb) + "); at most " +
                formatNumber(limits::kMaxLayerSpan) + ": lower " + a + " and " + b +
                " or bring the weights closer together"});
    }

    LayerSpec layer(const Node& n) const {
        const Params p = values(n);
        LayerSpec l;
        l.name = n.id;
        l.shape = std::get<Shape>(p.find("shape")->second);
        l.motion.alphaView = number(p, "alpha_view");
        l.motion.alphaLight = number(p, "alpha_light");
        l.motion.betaView = number(p, "beta_view");
        l.motion.betaLight = number(p, "beta_light");
        l.motion.dvMin = number(p, "dv_min");
        l.motion.dvMax = number(p, "dv_max");
        l.color = vec(p, "color");
        l.intensity = number(p, "intensity");
        l.softness = number(p, "softness");
        const auto blend = blendModeFromName(std::get<std::string>(p.find("blend")->second));
        if (!blend) fail(n.id, "unknown blend mode");
        l.blend = *blend;
        PointExtent ext;
        for (const auto& o : l.shape.outlines)
            for (const auto& pt : o.points) ext.add(pt);
        if (const LayerSpan sp = layerSpan(ext, l.motion); !spanFits(sp)) failSpan(n, l.motion, sp);
        return l;
    }

    SphereSpec sphere(std::string_view id) const {
        const Node& n = node(id, kGuideSphere);
        SphereSpec s;
        const Params p = values(n);
        if (auto c = p.find("center"); c != p.end()) {
            s.origin = std::get<glm::dvec3>(c->second);
        } else if (ctx.defaultOrigin) {
            s.origin = *ctx.defaultOrigin;
        } else {
            fail(n.id, "center not set and no mesh to take it from");
        }
        const auto inputs = doc.inputsOf(n.id, "layers");
        if (inputs.empty()) fail(n.id, "input 'layers' is not connected (connect at least one highlight)");
        for (const auto& c : inputs) {
            const Node* src = doc.findNode(c.fromNode);
            if (!src || src->type != kHighlight) {
                fail(n.id, "input 'layers' comes from '" + c.fromNode + "', which is not a highlight node");
            }
            s.layers.push_back(layer(*src));
        }
        return s;
    }

    ShadingSpec shading(const Node& n) const {
        const Params p = values(n);
        ShadingSpec s;
        s.gamma = number(p, "gamma");
        s.toon.litColor = vec(p, "lit_color");
        s.toon.shadowColor = vec(p, "shadow_color");
        s.toon.threshold = number(p, "threshold");
        s.toon.softness = number(p, "softness");
        s.baseColor = vec(p, "base_color");
        return s;
    }

    // What can change from frame to frame in one node with curves, checked at time t
    // without evaluating the rest of it: each animated scalar against its parameter's
    // rules, the ordered pairs, and a highlight's drawn span. The same rules as values()
    // and layer(), at a cost that doesn't grow with the shape.
    struct AnimatedNode {
        const Node* node = nullptr;
        const NodeType* type = nullptr;
        std::vector<std::pair<const std::string*, detail::NodeChannel>> channels;
        const Curve* curveOf(std::string_view name) const {
            auto it = node->animation.find(name);
            return it == node->animation.end() ? nullptr : &it->second;
        }
        bool spanMatters = false;    // a highlight whose motion or points are animated
        PointExtent staticPoints;    // the points no channel moves
        std::vector<std::pair<std::size_t, std::size_t>> movedPoints;   // (outline, point)
    };

    std::optional<AnimatedNode> prepareAnimated(const Node& n) const {
        AnimatedNode a;
        a.node = &n;
        a.type = doc.registry().find(n.type);
        if (!a.type) return std::nullopt;
        const Shape* shape = detail::currentShape(*a.type, n);
        std::set<std::pair<std::size_t, std::size_t>> moved;
        for (const auto& [name, curve] : n.animation) {
            auto ch = detail::resolveNodeChannel(*a.type, n, shape, name, nullptr);
            if (!ch) return std::nullopt;   // reported by checkEvaluable
            if (ch->part == detail::NodeChannel::Part::Point) moved.insert({ch->outline, ch->point});
            a.channels.emplace_back(&name, *ch);
        }
        if (n.type == kHighlight && shape) {
            a.spanMatters = true;
            for (std::size_t i = 0; i < shape->outlines.size(); ++i)
                for (std::size_t j = 0; j < shape->outlines[i].points.size(); ++j)
                    if (!moved.contains({i, j})) a.staticPoints.add(shape->outlines[i].points[j]);
            a.movedPoints.assign(moved.begin(), moved.end());
        }
        return a;
    }

    double numberAt(const AnimatedNode& a, const std::string& param) const {
        if (const Curve* c = a.curveOf(param)) return c->evaluate(t);
        const auto v = doc.param(a.node->id, param);
        return v ? std::get<double>(*v) : 0.0;
    }

    void checkAnimated(const AnimatedNode& a) const {
        const Node& n = *a.node;
        for (const auto& [name, ch] : a.channels) {
            const double x = n.animation.find(*name)->second.evaluate(t);
            const bool point = ch.part == detail::NodeChannel::Part::Point;
            if (auto why = checkParamScalar(*ch.spec, x, point ? ch.index : -1)) {
                std::string at = ch.spec->name;
                if (point) at += "[" + std::to_string(ch.outline) + "].points[" + std::to_string(ch.point) + "]";
                else if (ch.part == detail::NodeChannel::Part::Component) at += "[" + std::to_string(ch.index) + "]";
                failChannel(n, *name, at + atFrame() + ": " + *why);
            }
        }
        for (const auto& [lo, hi] : a.type->orderedParams) {
            const bool loAnimated = n.animation.contains(lo);
            if (!loAnimated && !n.animation.contains(hi)) continue;
            const double x = numberAt(a, lo), y = numberAt(a, hi);
            if (x > y) {
                failChannel(n, loAnimated ? lo : hi, lo + " (" + formatNumber(x) + ") is greater than " + hi + " (" +
                                                         formatNumber(y) + ")" + atFrame());
            }
        }
        if (!a.spanMatters) return;
        MotionParams m;
        m.alphaView = numberAt(a, "alpha_view");
        m.alphaLight = numberAt(a, "alpha_light");
        m.betaView = numberAt(a, "beta_view");
        m.betaLight = numberAt(a, "beta_light");
        m.dvMin = numberAt(a, "dv_min");
        m.dvMax = numberAt(a, "dv_max");
        PointExtent ext = a.staticPoints;
        const Shape* shape = detail::currentShape(*a.type, n);
        for (const auto& [i, j] : a.movedPoints) {
            ControlPoint p = shape->outlines[i].points[j];
            const std::string prefix = "shape[" + std::to_string(i) + "].points[" + std::to_string(j) + "].";
            if (const Curve* c = a.curveOf(prefix + "u")) p.uv.x = c->evaluate(t);
            if (const Curve* c = a.curveOf(prefix + "v")) p.uv.y = c->evaluate(t);
            if (const Curve* c = a.curveOf(prefix + "weight")) p.weight = c->evaluate(t);
            ext.add(p);
        }
        if (const LayerSpan sp = layerSpan(ext, m); !spanFits(sp)) failSpan(n, m, sp);
    }

    void checkTime() const {
        if (!std::isfinite(t)) throw InputError(Diagnostic{ctx.file, "frame", "the frame to evaluate is not finite"});
    }

    std::vector<const Node*> ofType(std::string_view type) const {
        std::vector<const Node*> out;
        for (const auto& n : doc.nodes()) {
            if (n.type == type) out.push_back(&n);
        }
        return out;
    }

    [[noreturn]] void failDocument(const std::string& why) const {
        throw InputError(Diagnostic{ctx.file, "", why});
    }

    // The node evaluate() starts from.
    const Node& outputNode() const {
        if (doc.output) {
            const Node* n = doc.findNode(*doc.output);
            if (!n) {
                throw InputError(Diagnostic{ctx.file, "output", "no node '" + *doc.output + "'"});
            }
            if (n->type != kToonShading && n->type != kGuideSphere) {
                fail(n->id, "can't be the output: expected a toon_shading or guide_sphere node");
            }
            return *n;
        }
        for (std::string_view type : {kToonShading, kGuideSphere}) {
            const auto found = ofType(type);
            if (found.size() == 1) return *found.front();
            if (found.size() > 1) {
                std::string ids;
                for (const Node* n : found) ids += (ids.empty() ? "'" : ", '") + n->id + "'";
                failDocument(std::to_string(found.size()) + " " + std::string(type) + " nodes (" + ids +
                             ") and no \"output\": set \"output\" to the one to evaluate");
            }
        }
        failDocument("nothing to evaluate: no toon_shading or guide_sphere node");
    }

    Evaluated run() const {
        checkTime();
        const Node& out = outputNode();
        Evaluated e;
        e.frame = t;
        e.sceneState = evaluateScene(doc.scene, t, ctx.file);
        e.scene.eye = e.sceneState.eye;
        e.scene.light = e.sceneState.light;
        if (out.type == kToonShading) {
            e.shadingNode = out.id;
            e.shading = shading(out);
            const auto env = doc.inputsOf(out.id, "environment");
            if (env.empty()) fail(out.id, "input 'environment' is not connected (connect a guide_sphere)");
            const Node* src = doc.findNode(env.front().fromNode);
            if (!src || src->type != kGuideSphere) {
                fail(out.id, "input 'environment' comes from '" + env.front().fromNode +
                                 "', which is not a guide_sphere node");
            }
            e.sphereNode = src->id;
        } else {
            e.sphereNode = out.id;
        }
        e.sphere = sphere(e.sphereNode);
        return e;
    }
};

}  // namespace

Evaluated evaluate(const Document& doc, const EvalContext& ctx) { return Evaluator{doc, ctx}.run(); }

SphereSpec evaluateSphere(const Document& doc, std::string_view sphereId, const EvalContext& ctx) {
    const Evaluator e{doc, ctx};
    e.checkTime();
    return e.sphere(sphereId);
}

std::vector<Diagnostic> checkFrames(const Document& doc, const EvalContext& ctx, int first, int last) {
    std::vector<Diagnostic> out = checkEvaluable(doc, ctx);
    if (!doc.isAnimated() || first > last) return out;
    std::set<std::string> seen;
    for (const auto& d : out) seen.insert(d.where);
    const long long length = static_cast<long long>(last) - first + 1;
    if (length > limits::kMaxFrameRangeLength) {
        out.push_back({ctx.file, "frame_range",
                       "the shot's frames " + std::to_string(first) + " to " + std::to_string(last) + " are " +
                           std::to_string(length) + " frames, more than the " +
                           std::to_string(limits::kMaxFrameRangeLength) +
                           " a shot may have (set \"frame_range\", or move the keys closer)"});
        return out;
    }
    std::vector<Evaluator::AnimatedNode> animated;
    {
        const Evaluator e{doc, ctx};
        for (const auto& n : doc.nodes()) {
            if (n.animation.empty()) continue;
            if (auto a = e.prepareAnimated(n)) animated.push_back(std::move(*a));
        }
    }
    auto add = [&](const InputError& err) {
        for (const auto& d : err.diagnostics())
            if (seen.insert(d.where).second) out.push_back(d);
    };
    for (long long f = first; f <= last; ++f) {
        EvalContext at = ctx;
        at.frame = static_cast<double>(f);
        const Evaluator e{doc, at};
        if (!doc.scene.animation.empty()) {
            try {
                (void)evaluateScene(doc.scene, e.t, ctx.file);
            } catch (const InputError& err) {
                add(err);
            }
        }
        for (const auto& a : animated) {
            try {
                e.checkAnimated(a);
            } catch (const InputError& err) {
                add(err);
            }
        }
    }
    capProblems(out);
    return out;
}

std::vector<Diagnostic> checkEvaluable(const Document& doc, const EvalContext& ctx) {
    std::vector<Diagnostic> out;
    auto collect = [&](auto&& fn) {
        try {
            fn();
        } catch (const InputError& e) {
            for (const auto& d : e.diagnostics()) {
                const bool seen = std::any_of(out.begin(), out.end(), [&](const Diagnostic& o) {
                    return o.where == d.where && o.message == d.message;
                });
                if (!seen) out.push_back(d);
            }
        }
    };
    collect([&] { (void)evaluate(doc, ctx); });
    for (const auto& n : doc.nodes()) {
        if (n.type == kGuideSphere) collect([&] { (void)evaluateSphere(doc, n.id, ctx); });
    }
    return out;
}

}  // namespace glint
