// Document -> SphereSpec, ShadingSpec, SceneSpec.
#include "glint/graph/evaluate.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <variant>

#include "graph/channels.hpp"
#include "graph/layer_span.hpp"

namespace glint {

namespace {

// The model frame a context's source gives at `t` (none: the scene's own `model`).
std::optional<glm::dmat4> modelAt(const EvalContext& ctx, double t) {
    if (!ctx.modelFrame) return std::nullopt;
    return ctx.modelFrame->modelAt(t);
}

using namespace node_types;

using Params = std::map<std::string, ParamValue, std::less<>>;

using detail::PointExtent;

// Whether a node type can be a document's output: it gives a Shading or a Cubemap.
const PortSpec* outputPortOf(const NodeType& type, PortType kind) {
    for (const auto& p : type.outputs)
        if (p.type == kind) return &p;
    return nullptr;
}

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

    // Where a parameter's problem is: its curve if animated, else its static value.
    [[noreturn]] void failParam(const Node& n, std::string_view param, const std::string& why) const {
        const auto i = doc.indexOf(n.id);
        const bool animated = n.animation.contains(param);
        const std::string where = (i ? "nodes[" + std::to_string(*i) + "]" : std::string("node")) +
                                  (animated ? ".animation." : ".params.") + std::string(param);
        throw InputError(Diagnostic{ctx.file, where, n.type + " '" + n.id + "': " + why});
    }

    // What a node type's evaluation function sees of one node.
    struct Eval final : NodeEval {
        const Evaluator& e;
        const Node& n;
        Params p;
        int depth;
        Eval(const Evaluator& ev, const Node& nd, int d) : e(ev), n(nd), p(ev.values(nd)), depth(d) {}

        const ParamValue& value(std::string_view name) const {
            auto it = p.find(name);
            if (it == p.end()) e.fail(n.id, "parameter '" + std::string(name) + "' is not set and has no default");
            return it->second;
        }
        template <class T>
        const T& as(std::string_view name) const {
            const T* v = std::get_if<T>(&value(name));
            if (!v) e.fail(n.id, "parameter '" + std::string(name) + "' read as the wrong kind");
            return *v;
        }
        const Node& node() const override { return n; }
        double frame() const override { return e.t; }
        double number(std::string_view name) const override { return as<double>(name); }
        glm::dvec3 vector(std::string_view name) const override { return as<glm::dvec3>(name); }
        const std::string& choice(std::string_view name) const override { return as<std::string>(name); }
        const Shape& shape(std::string_view name) const override { return as<Shape>(name); }
        bool has(std::string_view name) const override { return p.contains(name); }
        std::vector<NodeValue> inputs(std::string_view port) const override {
            const NodeType* type = e.doc.registry().find(n.type);
            if (!type || !type->input(port)) e.fail(n.id, "has no input '" + std::string(port) + "'");
            std::vector<NodeValue> out;
            for (const auto& c : e.doc.inputsOf(n.id, port)) out.push_back(e.evaluateNode(c.fromNode, c.fromPort, depth + 1));
            return out;
        }
        std::optional<glm::dvec3> defaultOrigin() const override { return e.ctx.defaultOrigin; }
        [[noreturn]] void fail(const std::string& why) const override { e.fail(n.id, why); }
        [[noreturn]] void failParam(std::string_view param, const std::string& why) const override {
            e.failParam(n, param, why);
        }
        bool animated(std::string_view channel) const override { return n.animation.contains(channel); }
    };

    // The value of a node's output port, its inputs evaluated first (the graph is acyclic:
    // Document refuses cycles).
    NodeValue evaluateNode(std::string_view id, std::string_view port, int depth = 0) const {
        const Node* n = doc.findNode(id);
        if (!n) fail(id, "no such node");
        const NodeType* type = doc.registry().find(n->type);
        if (!type) fail(n->id, "unknown node type");
        const PortSpec* out = type->output(port);
        if (!out) fail(n->id, "has no output '" + std::string(port) + "'");
        if (depth > static_cast<int>(limits::kMaxNodes)) fail(n->id, "the graph above it is deeper than the nodes it has");
        const Eval node(*this, *n, depth);
        NodeValue v = type->evaluate(node, port);
        if (portTypeOf(v) != out->type) {
            fail(n->id, "its type evaluated output '" + std::string(port) + "' to a " +
                            std::string(portTypeName(portTypeOf(v))) + ", not a " + std::string(portTypeName(out->type)));
        }
        return v;
    }

    SphereValue sphere(std::string_view id) const {
        const Node* n = doc.findNode(id);
        if (!n) fail(id, "no such node");
        const NodeType* type = doc.registry().find(n->type);
        const PortSpec* port = type ? outputPortOf(*type, PortType::Cubemap) : nullptr;
        if (!port) fail(id, "expected a guide_sphere node (or another with a cubemap output)");
        return std::get<SphereValue>(evaluateNode(id, port->name));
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

    static constexpr const char* kMotionParams[] = {"alpha_view", "alpha_light", "beta_view",
                                                     "beta_light", "dv_min",      "dv_max"};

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
        // The drawn span (detail::spanProblem) is checked for a node that draws a shape
        // with the paper's motion parameters, whatever its type is called.
        const bool moves = std::all_of(std::begin(kMotionParams), std::end(kMotionParams),
                                       [&](const char* p) { return a.type->param(p) != nullptr; });
        if (moves && shape) {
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
            if (const Curve* c = a.curveOf(pointChannelName("shape", p.id, 0))) p.uv.x = c->evaluate(t);
            if (const Curve* c = a.curveOf(pointChannelName("shape", p.id, 1))) p.uv.y = c->evaluate(t);
            if (const Curve* c = a.curveOf(pointChannelName("shape", p.id, 2))) p.weight = c->evaluate(t);
            ext.add(p);
        }
        const auto animated = [&](std::string_view ch) { return n.animation.contains(ch); };
        if (auto p = detail::spanProblem(ext, m, animated, atFrame())) failParam(n, p->param, p->message);
    }

    void checkTime() const {
        if (!std::isfinite(t)) throw InputError(Diagnostic{ctx.file, "frame", "the frame to evaluate is not finite"});
    }

    Evaluated run() const {
        checkTime();
        const OutputNodes out = outputNodes(doc, ctx.file);
        const NodeType* type = doc.registry().find(doc.findNode(out.output)->type);
        const PortSpec* shadingPort = outputPortOf(*type, PortType::Shading);
        const PortSpec* port = shadingPort ? shadingPort : outputPortOf(*type, PortType::Cubemap);
        Evaluated e;
        e.frame = t;
        e.sceneState = evaluateScene(doc.scene, t, ctx.file, modelAt(ctx, t));
        e.scene.eye = e.sceneState.eye;
        e.scene.light = e.sceneState.light;
        NodeValue v = evaluateNode(out.output, port->name);
        if (auto* sh = std::get_if<ShadingValue>(&v)) {
            e.shadingNode = sh->node;
            e.shading = sh->spec;
            e.sphereNode = sh->sphere.node;
            e.sphere = std::move(sh->sphere.spec);
        } else {
            auto& sp = std::get<SphereValue>(v);
            e.sphereNode = sp.node;
            e.sphere = std::move(sp.spec);
        }
        return e;
    }
};

// The nodes of the document whose type has an output of this kind.
std::vector<const Node*> nodesGiving(const Document& doc, PortType kind) {
    std::vector<const Node*> out;
    for (const auto& n : doc.nodes()) {
        const NodeType* t = doc.registry().find(n.type);
        if (t && outputPortOf(*t, kind)) out.push_back(&n);
    }
    return out;
}

// The output rule, with its reasons (docs/architecture.md, "The output rule").
std::variant<OutputNodes, Diagnostic> resolveOutput(const Document& doc, const std::string& file) {
    const auto nodeWhere = [&](const Node& n) {
        const auto i = doc.indexOf(n.id);
        return i ? "nodes[" + std::to_string(*i) + "]" : std::string();
    };
    const Node* chosen = nullptr;
    if (doc.output) {
        chosen = doc.findNode(*doc.output);
        if (!chosen) return Diagnostic{file, "output", "no node '" + *doc.output + "'"};
        const NodeType* t = doc.registry().find(chosen->type);
        if (!t || !canBeOutput(*t)) {
            return Diagnostic{file, nodeWhere(*chosen),
                              chosen->type + " '" + chosen->id +
                                  "': can't be the output: expected a toon_shading or guide_sphere node"};
        }
    } else {
        for (PortType kind : {PortType::Shading, PortType::Cubemap}) {
            const auto found = nodesGiving(doc, kind);
            if (found.size() == 1) {
                chosen = found.front();
                break;
            }
            if (found.size() > 1) {
                std::string ids;
                bool oneType = true;
                for (const Node* n : found) {
                    ids += (ids.empty() ? "'" : ", '") + n->id + "'";
                    oneType = oneType && n->type == found.front()->type;
                }
                const std::string what = oneType ? found.front()->type : std::string(portTypeName(kind));
                return Diagnostic{file, "",
                                  std::to_string(found.size()) + " " + what + " nodes (" + ids +
                                      ") and no \"output\": set \"output\" to the one to evaluate"};
            }
        }
        if (!chosen) return Diagnostic{file, "", "nothing to evaluate: no toon_shading or guide_sphere node"};
    }
    OutputNodes out;
    out.output = chosen->id;
    const NodeType& type = *doc.registry().find(chosen->type);
    if (outputPortOf(type, PortType::Shading)) {
        out.shading = chosen->id;
        for (const auto& in : type.inputs) {
            if (in.type != PortType::Cubemap) continue;
            const auto c = doc.inputsOf(chosen->id, in.name);
            if (!c.empty()) out.sphere = c.front().fromNode;
            break;
        }
    } else {
        out.sphere = chosen->id;
    }
    return out;
}

}  // namespace

Evaluated evaluate(const Document& doc, const EvalContext& ctx) { return Evaluator{doc, ctx}.run(); }

SphereSpec evaluateSphere(const Document& doc, std::string_view sphereId, const EvalContext& ctx) {
    const Evaluator e{doc, ctx};
    e.checkTime();
    return e.sphere(sphereId).spec;
}

bool canBeOutput(const NodeType& type) {
    return outputPortOf(type, PortType::Shading) || outputPortOf(type, PortType::Cubemap);
}

std::optional<std::string> layerSourceOf(const Document& doc, std::string_view id) {
    std::string at(id);
    for (std::size_t steps = 0; steps <= doc.nodes().size(); ++steps) {
        const Node* n = doc.findNode(at);
        if (!n) return std::nullopt;
        const NodeType* t = doc.registry().find(n->type);
        const PortSpec* in = nullptr;
        if (t)
            for (const auto& p : t->inputs)
                if (p.type == PortType::Layer) {
                    in = &p;
                    break;
                }
        if (!in) return at;
        const auto c = doc.inputsOf(at, in->name);
        if (c.empty()) return std::nullopt;
        at = c.front().fromNode;
    }
    return std::nullopt;
}

OutputNodes outputNodes(const Document& doc, const std::string& file) {
    auto r = resolveOutput(doc, file);
    if (auto* d = std::get_if<Diagnostic>(&r)) throw InputError(std::move(*d));
    return std::get<OutputNodes>(std::move(r));
}

std::optional<OutputNodes> findOutputNodes(const Document& doc) {
    auto r = resolveOutput(doc, {});
    if (auto* o = std::get_if<OutputNodes>(&r)) return std::move(*o);
    return std::nullopt;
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
                (void)evaluateScene(doc.scene, e.t, ctx.file, modelAt(ctx, e.t));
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
        const NodeType* t = doc.registry().find(n.type);
        if (t && outputPortOf(*t, PortType::Cubemap)) collect([&] { (void)evaluateSphere(doc, n.id, ctx); });
    }
    return out;
}

}  // namespace glint
