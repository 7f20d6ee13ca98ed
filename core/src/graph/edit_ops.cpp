#include "glint/graph/edit_ops.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "glint/graph/evaluate.hpp"
#include "graph/channels.hpp"

namespace glint {

namespace {

[[noreturn]] void refuseEdit(std::string where, std::string message) {
    throw InputError(Diagnostic{{}, std::move(where), std::move(message)});
}

std::string ticked(std::string_view s) { return "'" + std::string(s) + "'"; }

// Adds a copy of `node` (params, curves, position) to `doc` under `id`.
void addCopy(Document& doc, const Node& node, const std::string& id, std::optional<glm::dvec2> position) {
    doc.addNode(id, node.type, position);
    if (!node.params.empty()) doc.setParams(id, node.params);
    for (const auto& [channel, curve] : node.animation) doc.setCurve(id, channel, curve);
}

}  // namespace

std::optional<std::string> checkRenameNode(const Document& doc, std::string_view from, std::string_view to) {
    if (!doc.findNode(from)) return "no node " + ticked(from);
    if (from == to) return std::nullopt;
    if (!isValidNodeId(to)) {
        return "invalid node id " + ticked(to) + ": use letters, digits and '_', not starting with a digit, at most " +
               std::to_string(limits::kMaxIdLength) + " characters";
    }
    if (doc.findNode(to)) return "there already is a node " + ticked(to);
    return std::nullopt;
}

void renameNode(Document& doc, std::string_view from, std::string_view to) {
    if (auto why = checkRenameNode(doc, from, to)) refuseEdit(std::string(from), *why);
    if (from == to) return;
    const std::string newId(to);
    auto mapped = [&](const std::string& id) { return id == from ? newId : id; };

    Document out(doc.registry());
    out.name = doc.name;
    out.mesh = doc.mesh;
    out.scene = doc.scene;
    out.frame = doc.frame;
    if (doc.output) out.output = mapped(*doc.output);
    out.setFps(doc.fps());
    out.setFrameRange(doc.explicitFrameRange());
    for (const Node& n : doc.nodes()) addCopy(out, n, mapped(n.id), n.position);
    for (const Connection& c : doc.connections()) {
        out.connect({mapped(c.fromNode), c.fromPort, mapped(c.toNode), c.toPort});
    }
    doc = std::move(out);
}

Document extractNodes(const Document& doc, std::span<const std::string> ids) {
    auto wanted = [&](std::string_view id) { return std::find(ids.begin(), ids.end(), id) != ids.end(); };
    Document out(doc.registry());
    out.name = doc.name;
    out.setFps(doc.fps());
    out.setFrameRange(doc.explicitFrameRange());
    for (const Node& n : doc.nodes()) {
        if (wanted(n.id)) addCopy(out, n, n.id, n.position);
    }
    for (const Connection& c : doc.connections()) {
        if (wanted(c.fromNode) && wanted(c.toNode)) out.connect(c);
    }
    return out;
}

std::vector<std::string> mergeNodes(Document& target, const Document& source, glm::dvec2 offset) {
    Document out = target;   // all or nothing
    std::map<std::string, std::string, std::less<>> idOf;
    std::vector<std::string> added;
    for (const Node& n : source.nodes()) {
        if (!out.registry().find(n.type)) refuseEdit(n.id, "unknown node type " + ticked(n.type));
        const std::string id = out.uniqueNodeId(n.id);
        std::optional<glm::dvec2> position;
        if (n.position) position = *n.position + offset;
        addCopy(out, n, id, position);
        idOf[n.id] = id;
        added.push_back(id);
    }
    for (const Connection& c : source.connections()) {
        auto from = idOf.find(c.fromNode);
        auto to = idOf.find(c.toNode);
        if (from == idOf.end() || to == idOf.end()) continue;
        out.connect({from->second, c.fromPort, to->second, c.toPort});
    }
    target = std::move(out);
    return added;
}

bool isLayerOperation(const NodeType& type) {
    const auto hasLayer = [](const std::vector<PortSpec>& ports) {
        return std::any_of(ports.begin(), ports.end(), [](const PortSpec& p) { return p.type == PortType::Layer; });
    };
    return hasLayer(type.inputs) && hasLayer(type.outputs);
}

bool insertLayerOperation(Document& doc, std::string_view op, std::string_view after) {
    const NodeType* opType = doc.typeOf(op);
    const NodeType* afterType = doc.typeOf(after);
    if (!opType || !afterType || !isLayerOperation(*opType) || op == after) return false;
    const auto layerPort = [](const std::vector<PortSpec>& ports) -> const PortSpec* {
        for (const auto& p : ports)
            if (p.type == PortType::Layer) return &p;
        return nullptr;
    };
    const PortSpec* in = layerPort(opType->inputs);
    const PortSpec* out = layerPort(opType->outputs);
    const PortSpec* afterOut = layerPort(afterType->outputs);
    if (!afterOut || !doc.inputsOf(op, in->name).empty()) return false;
    const std::string opId(op), afterId(after);
    Document next = doc;   // all or nothing
    for (const Connection& c : doc.outputsOf(afterId)) {
        if (c.fromPort != afterOut->name) continue;
        const auto siblings = next.inputsOf(c.toNode, c.toPort);
        std::size_t index = 0;
        while (index < siblings.size() && !(siblings[index] == c)) ++index;
        next.disconnect(c);
        next.connect({opId, out->name, c.toNode, c.toPort}, index);
    }
    next.connect({afterId, afterOut->name, opId, in->name});
    if (opType->param("pivot_u") && opType->param("pivot_v")) {
        if (const auto src = layerSourceOf(next, afterId)) {
            if (const auto shape = next.param(*src, "shape"); shape && std::holds_alternative<Shape>(*shape)) {
                double uMin = kInfinity, uMax = -kInfinity, vMin = kInfinity, vMax = -kInfinity;
                for (const Outline& o : std::get<Shape>(*shape).outlines)
                    for (const ControlPoint& p : o.points) {
                        uMin = std::min(uMin, p.uv.x);
                        uMax = std::max(uMax, p.uv.x);
                        vMin = std::min(vMin, p.uv.y);
                        vMax = std::max(vMax, p.uv.y);
                    }
                if (uMin <= uMax)
                    next.setParams(opId, {{"pivot_u", 0.5 * (uMin + uMax)}, {"pivot_v", 0.5 * (vMin + vMax)}});
            }
        }
    }
    doc = std::move(next);
    return true;
}

ShapeEditAtFrame splitShapeEdit(const Document& doc, std::string_view node, const Shape& before, const Shape& edited) {
    ShapeEditAtFrame out;
    out.staticShape = edited;
    const auto param = doc.param(node, "shape");
    const Shape* stat = param ? std::get_if<Shape>(&*param) : nullptr;
    const Node* n = doc.findNode(node);
    if (!stat || !n || n->animation.empty()) return out;
    for (auto& o : out.staticShape.outlines) {
        for (auto& p : o.points) {
            const auto at = findPoint(*stat, p.id);
            if (!at) continue;   // new (or given without id): as edited
            const ControlPoint& s = stat->outlines[at->first].points[at->second];
            const auto shown = findPoint(before, p.id);
            const ControlPoint* b = shown ? &before.outlines[shown->first].points[shown->second] : nullptr;
            double* fields[] = {&p.uv.x, &p.uv.y, &p.weight};
            const double staticFields[] = {s.uv.x, s.uv.y, s.weight};
            const double shownFields[] = {b ? b->uv.x : s.uv.x, b ? b->uv.y : s.uv.y, b ? b->weight : s.weight};
            for (int f = 0; f < 3; ++f) {
                const std::string channel = pointChannelName("shape", p.id, f);
                if (!n->animation.contains(channel)) continue;
                if (*fields[f] != shownFields[f]) out.animated.emplace_back(channel, *fields[f]);
                *fields[f] = staticFields[f];
            }
        }
    }
    return out;
}

}  // namespace glint
