#include "glint/ui/document/document_helpers.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <glm/geometric.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec4.hpp>

#include "glint/error.hpp"
#include "glint/graph/evaluate.hpp"
#include "glint/graph/scene.hpp"

namespace glint::ui {

std::vector<std::string> highlightLayers(const Document& doc) {
    std::vector<std::string> out;
    for (const Node& n : doc.nodes())
        if (n.type == node_types::kHighlight) out.push_back(n.id);
    return out;
}

std::string editedLayer(const Document& doc, const std::string& current) {
    if (!current.empty()) {
        // A highlight, or an operation: the highlight its layer starts from.
        if (const auto src = layerSourceOf(doc, current)) {
            const Node* n = doc.findNode(*src);
            if (n && n->type == node_types::kHighlight) return *src;
        }
    }
    const auto layers = highlightLayers(doc);
    return layers.empty() ? std::string() : layers.front();
}

std::optional<std::string> outputShading(const Document& doc) {
    const auto out = findOutputNodes(doc);
    return out ? out->shading : std::nullopt;
}

std::optional<std::string> outputSphere(const Document& doc) {
    const auto out = findOutputNodes(doc);
    return out ? out->sphere : std::nullopt;
}

std::string initNewHighlight(Document& doc, const std::string& id, const std::string& from) {
    static const char* const kMotion[] = {"alpha_view", "alpha_light", "beta_view", "beta_light", "dv_min", "dv_max"};
    const Node* source = from.empty() ? nullptr : doc.findNode(from);
    if (source && source->type == node_types::kHighlight && source->id != id) {
        const std::string sourceId = source->id;   // setParams may move the nodes
        std::map<std::string, ParamValue, std::less<>> values;
        for (const char* p : kMotion)
            if (const auto v = doc.param(sourceId, p)) values[p] = *v;
        doc.setParams(id, values);
        return "α, β and dv limits from the layer '" + sourceId + "'";
    }
    doc.setParams(id, {{"alpha_view", 1.0}, {"alpha_light", 0.0}, {"beta_view", 1.0}, {"beta_light", 0.0},
                       {"dv_min", -0.25}, {"dv_max", 0.25}});
    return "follows the view: (α_v, α_l, β_v, β_l) = (1, 0, 1, 0), dv limits ±0.25";
}

std::string addHighlightLayer(Document& doc, const std::string& base, const std::string& from, std::string* origin) {
    const auto sphere = outputSphere(doc);
    if (!sphere) throw InputError(Diagnostic{"", "", "there is no guide sphere to add a highlight layer to"});
    const std::string id = doc.uniqueNodeId(base);
    std::optional<glm::dvec2> pos;
    if (const Node* s = doc.findNode(*sphere); s && s->position) {
        const auto count = static_cast<double>(highlightLayers(doc).size());
        pos = *s->position + glm::dvec2(-260.0, 120.0 * count);
    }
    doc.addNode(id, std::string(node_types::kHighlight), pos);
    const std::string how = initNewHighlight(doc, id, from);
    if (origin) *origin = how;
    doc.connect({id, "layer", *sphere, "layers"});
    return id;
}

std::string meshPathFor(const std::string& meshFile, const std::string& presetPath) {
    namespace fs = std::filesystem;
    const fs::path mesh = fs::absolute(meshFile);
    if (presetPath.empty()) return mesh.string();
    std::error_code ec;
    const fs::path rel = fs::relative(mesh, fs::absolute(presetPath).parent_path(), ec);
    return (ec || rel.empty() ? mesh : rel).string();
}

std::vector<std::string> writeViewIntoScene(Document& doc, double frame, const glm::dvec3& eye,
                                            const glm::dvec3& target, bool key) {
    const SceneState st = evaluateScene(doc.scene, frame);
    const auto world = [&](const glm::dvec3& p) { return glm::dvec3(st.model * glm::dvec4(p, 1.0)); };
    const glm::dvec3 worldEye = world(eye), worldTarget = world(target);
    std::vector<std::pair<std::string, double>> values;
    Camera& cam = doc.scene.camera;
    if (cam.orbit) {
        // The orbit keeps its (possibly animated) target; the eye becomes angles around it.
        const glm::dvec3 t = st.scene.camera.target.value_or(glm::dvec3(0.0));
        const glm::dvec3 d = worldEye - t;
        const double dist = glm::length(d);
        if (!(dist > 0.0)) throw InputError(Diagnostic{"", "scene.camera.orbit", "the view's eye is at the orbit's target"});
        constexpr double kDeg = 180.0 / kPi;
        double az = std::atan2(d.x, d.z) * kDeg;
        const double was = st.scene.camera.orbit->azimuth;   // unwrapped next to the value there
        az += 360.0 * std::round((was - az) / 360.0);
        values = {{"camera.orbit.azimuth", az},
                  {"camera.orbit.elevation", std::asin(std::clamp(d.y / dist, -1.0, 1.0)) * kDeg},
                  {"camera.orbit.distance", dist}};
    } else {
        for (int i = 0; i < 3; ++i) values.emplace_back(std::string("camera.eye.") + "xyz"[i], worldEye[i]);
        if (cam.target)
            for (int i = 0; i < 3; ++i) values.emplace_back(std::string("camera.target.") + "xyz"[i], worldTarget[i]);
    }
    std::vector<std::string> keyed;
    for (const auto& [channel, v] : values) {
        if (key || doc.curve(kSceneOwner, channel) != nullptr) {
            doc.setKey(kSceneOwner, channel, frame, v);
            keyed.push_back(channel);
            continue;
        }
        const char axis = channel.back();
        const int i = axis == 'x' ? 0 : axis == 'y' ? 1 : 2;
        if (channel.starts_with("camera.eye.")) cam.eye[i] = v;
        else if (channel.starts_with("camera.target.")) (*cam.target)[i] = v;
        else if (channel == "camera.orbit.azimuth") cam.orbit->azimuth = v;
        else if (channel == "camera.orbit.elevation") cam.orbit->elevation = v;
        else cam.orbit->distance = v;
    }
    return keyed;
}

}  // namespace glint::ui
