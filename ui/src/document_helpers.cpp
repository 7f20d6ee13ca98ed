#include "glint/ui/document_helpers.hpp"

#include "glint/error.hpp"

namespace glint::ui {

std::vector<std::string> highlightLayers(const Document& doc) {
    std::vector<std::string> out;
    for (const Node& n : doc.nodes())
        if (n.type == node_types::kHighlight) out.push_back(n.id);
    return out;
}

std::optional<std::string> outputShading(const Document& doc) {
    if (doc.output) {
        const Node* n = doc.findNode(*doc.output);
        if (n && n->type == node_types::kToonShading) return n->id;
        if (n) return std::nullopt;
    }
    std::optional<std::string> found;
    for (const Node& n : doc.nodes())
        if (n.type == node_types::kToonShading) {
            if (found) return std::nullopt;
            found = n.id;
        }
    return found;
}

std::optional<std::string> outputSphere(const Document& doc) {
    const auto sphereOfShading = [&](const std::string& id) -> std::optional<std::string> {
        const auto in = doc.inputsOf(id, "environment");
        if (in.empty()) return std::nullopt;
        return in.front().fromNode;
    };
    if (doc.output) {
        const Node* n = doc.findNode(*doc.output);
        if (n && n->type == node_types::kGuideSphere) return n->id;
        if (n && n->type == node_types::kToonShading) return sphereOfShading(n->id);
    }
    if (const auto shading = outputShading(doc))
        if (auto s = sphereOfShading(*shading)) return s;
    std::optional<std::string> found;
    for (const Node& n : doc.nodes())
        if (n.type == node_types::kGuideSphere) {
            if (found) return std::nullopt;
            found = n.id;
        }
    return found;
}

std::string addHighlightLayer(Document& doc, const std::string& base) {
    const auto sphere = outputSphere(doc);
    if (!sphere) throw InputError(Diagnostic{"", "", "there is no guide sphere to add a highlight layer to"});
    const std::string id = doc.uniqueNodeId(base);
    std::optional<glm::dvec2> pos;
    if (const Node* s = doc.findNode(*sphere); s && s->position) {
        const auto count = static_cast<double>(highlightLayers(doc).size());
        pos = *s->position + glm::dvec2(-260.0, 120.0 * count);
    }
    doc.addNode(id, std::string(node_types::kHighlight), pos);
    doc.connect({id, "layer", *sphere, "layers"});
    return id;
}

}  // namespace glint::ui
