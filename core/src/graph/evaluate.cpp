// Document -> SphereSpec, ShadingSpec, SceneSpec.
#include "glint/graph/evaluate.hpp"

#include <algorithm>
#include <cmath>

#include "graph/channels.hpp"

namespace glint {

namespace {

using namespace node_types;

using Params = std::map<std::string, ParamValue, std::less<>>;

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
