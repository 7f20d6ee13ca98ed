// Document -> SphereSpec, ShadingSpec, SceneSpec.
#include "glint/graph/evaluate.hpp"

#include <algorithm>

namespace glint {

namespace {

using namespace node_types;

struct Evaluator {
    const Document& doc;
    const EvalContext& ctx;

    [[noreturn]] void fail(std::string_view nodeId, const std::string& why) const {
        const Node* n = doc.findNode(nodeId);
        const auto i = doc.indexOf(nodeId);
        const std::string where = i ? "nodes[" + std::to_string(*i) + "]" : std::string();
        const std::string who = n ? n->type + " '" + n->id + "'" : "node '" + std::string(nodeId) + "'";
        throw InputError(Diagnostic{ctx.file, where, who + ": " + why});
    }

    const Node& node(std::string_view id, std::string_view expectedType) const {
        const Node* n = doc.findNode(id);
        if (!n) fail(id, "no such node");
        if (n->type != expectedType) fail(id, "expected a " + std::string(expectedType) + " node");
        return *n;
    }

    double number(const Node& n, std::string_view name) const {
        return std::get<double>(*doc.param(n.id, name));
    }
    glm::dvec3 vec(const Node& n, std::string_view name) const {
        return std::get<glm::dvec3>(*doc.param(n.id, name));
    }

    LayerSpec layer(const Node& n) const {
        LayerSpec l;
        l.name = n.id;
        l.shape = std::get<Shape>(*doc.param(n.id, "shape"));
        l.motion.alphaView = number(n, "alpha_view");
        l.motion.alphaLight = number(n, "alpha_light");
        l.motion.betaView = number(n, "beta_view");
        l.motion.betaLight = number(n, "beta_light");
        l.motion.dvMin = number(n, "dv_min");
        l.motion.dvMax = number(n, "dv_max");
        l.color = vec(n, "color");
        l.intensity = number(n, "intensity");
        l.softness = number(n, "softness");
        const auto blend = blendModeFromName(std::get<std::string>(*doc.param(n.id, "blend")));
        if (!blend) fail(n.id, "unknown blend mode");
        l.blend = *blend;
        return l;
    }

    SphereSpec sphere(std::string_view id) const {
        const Node& n = node(id, kGuideSphere);
        SphereSpec s;
        if (auto c = doc.param(n.id, "center")) {
            s.origin = std::get<glm::dvec3>(*c);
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
        ShadingSpec s;
        s.gamma = number(n, "gamma");
        s.toon.litColor = vec(n, "lit_color");
        s.toon.shadowColor = vec(n, "shadow_color");
        s.toon.threshold = number(n, "threshold");
        s.toon.softness = number(n, "softness");
        s.baseColor = vec(n, "base_color");
        return s;
    }

    SceneSpec scene() const {
        SceneSpec s;
        s.eye = doc.scene.camera.eye;
        s.light = doc.scene.light;
        return s;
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
        const Node& out = outputNode();
        Evaluated e;
        e.scene = scene();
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
    return Evaluator{doc, ctx}.sphere(sphereId);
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
