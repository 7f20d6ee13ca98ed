// The document's editing operations and their checks.
#include "glint/graph/document.hpp"

#include <algorithm>
#include <tuple>

namespace glint {

namespace {

[[noreturn]] void refuse(std::string where, std::string message) {
    throw InputError(Diagnostic{{}, std::move(where), std::move(message)});
}

std::string ticked(std::string_view s) { return "'" + std::string(s) + "'"; }

std::string portList(const std::vector<PortSpec>& ports) {
    if (ports.empty()) return "none";
    std::string out;
    for (const auto& p : ports) out += (out.empty() ? "" : ", ") + p.name;
    return out;
}

}  // namespace

bool Scene::operator==(const Scene& o) const {
    if (!(camera == o.camera) || light.kind != o.light.kind) return false;
    return light.kind == Light::Kind::Point ? light.position == o.light.position
                                            : light.direction == o.light.direction;
}

bool isValidNodeId(std::string_view id) {
    if (id.empty() || id.size() > limits::kMaxIdLength) return false;
    auto alpha = [](char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_'; };
    auto digit = [](char c) { return c >= '0' && c <= '9'; };
    if (!alpha(id.front())) return false;
    return std::all_of(id.begin(), id.end(), [&](char c) { return alpha(c) || digit(c); });
}

Document::Document(const NodeTypeRegistry& registry) : registry_(&registry) {}

const Node* Document::findNode(std::string_view id) const {
    auto i = indexOf(id);
    return i ? &nodes_[*i] : nullptr;
}

std::optional<std::size_t> Document::indexOf(std::string_view id) const {
    for (std::size_t i = 0; i < nodes_.size(); ++i) {
        if (nodes_[i].id == id) return i;
    }
    return std::nullopt;
}

const NodeType* Document::typeOf(std::string_view id) const {
    const Node* n = findNode(id);
    return n ? registry_->find(n->type) : nullptr;
}

Node& Document::nodeRef(std::string_view id) {
    auto i = indexOf(id);
    if (!i) refuse(std::string(id), "no node " + ticked(id));
    return nodes_[*i];
}

std::string Document::uniqueNodeId(std::string_view base) const {
    std::string b;
    for (char c : base) {
        const bool ok = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
        b += ok ? c : '_';
    }
    if (b.empty() || (b.front() >= '0' && b.front() <= '9')) b.insert(b.begin(), 'n');
    if (b.size() > limits::kMaxIdLength - 6) b.resize(limits::kMaxIdLength - 6);
    if (!findNode(b)) return b;
    for (int k = 2;; ++k) {
        std::string candidate = b + "_" + std::to_string(k);
        if (!findNode(candidate)) return candidate;
    }
}

// --- nodes -----------------------------------------------------------------------------

std::optional<std::string> Document::checkAddNode(std::string_view id, std::string_view type) const {
    if (!isValidNodeId(id)) {
        return "invalid node id " + ticked(id) + ": use letters, digits and '_', not starting with a digit, at most " +
               std::to_string(limits::kMaxIdLength) + " characters";
    }
    if (findNode(id)) return "duplicate node id " + ticked(id);
    if (!registry_->find(type)) {
        std::string known;
        for (const auto& n : registry_->names()) known += (known.empty() ? "" : ", ") + n;
        return "unknown node type " + ticked(type) + " (known types: " + known + ")";
    }
    if (nodes_.size() >= limits::kMaxNodes) {
        return "too many nodes (at most " + std::to_string(limits::kMaxNodes) + ")";
    }
    return std::nullopt;
}

const Node& Document::addNode(std::string id, std::string type, std::optional<glm::dvec2> position) {
    if (auto why = checkAddNode(id, type)) refuse(id, *why);
    nodes_.push_back(Node{std::move(id), std::move(type), {}, position});
    return nodes_.back();
}

bool Document::removeNode(std::string_view id) {
    auto i = indexOf(id);
    if (!i) return false;
    std::erase_if(connections_, [&](const Connection& c) { return c.fromNode == id || c.toNode == id; });
    if (output && *output == id) output.reset();
    nodes_.erase(nodes_.begin() + static_cast<std::ptrdiff_t>(*i));
    return true;
}

void Document::setPosition(std::string_view id, std::optional<glm::dvec2> position) {
    nodeRef(id).position = position;
}

// --- parameters ------------------------------------------------------------------------

std::optional<ParamValue> Document::param(std::string_view nodeId, std::string_view paramName) const {
    const Node* n = findNode(nodeId);
    if (!n) refuse(std::string(nodeId), "no node " + ticked(nodeId));
    const NodeType* t = registry_->find(n->type);
    const ParamSpec* spec = t ? t->param(paramName) : nullptr;
    if (!spec) refuse(std::string(nodeId) + "." + std::string(paramName), n->type + " has no parameter " + ticked(paramName));
    if (auto it = n->params.find(paramName); it != n->params.end()) return it->second;
    return spec->defaultValue;
}

std::optional<std::string> Document::checkParam(std::string_view nodeId, std::string_view paramName,
                                                const ParamValue& value) const {
    const Node* n = findNode(nodeId);
    if (!n) return "no node " + ticked(nodeId);
    const NodeType* t = registry_->find(n->type);
    const ParamSpec* spec = t ? t->param(paramName) : nullptr;
    if (!spec) return n->type + " has no parameter " + ticked(paramName);
    auto problems = checkParamValue(*spec, value);
    if (!problems.empty()) {
        const auto& p = problems.front();
        return p.where.empty() ? p.message : p.where + ": " + p.message;
    }
    // Ordered pairs (dv_min <= dv_max) against the other value as it would be.
    for (const auto& [lo, hi] : t->orderedParams) {
        if (paramName != lo && paramName != hi) continue;
        const std::string& other = paramName == lo ? hi : lo;
        const auto otherValue = param(nodeId, other);
        if (!otherValue) continue;
        const double a = paramName == lo ? std::get<double>(value) : std::get<double>(*otherValue);
        const double b = paramName == lo ? std::get<double>(*otherValue) : std::get<double>(value);
        if (a > b) {
            return lo + " (" + formatNumber(a) + ") must not be greater than " + hi + " (" + formatNumber(b) + ")";
        }
    }
    return std::nullopt;
}

void Document::setParam(std::string_view nodeId, std::string_view paramName, ParamValue value) {
    if (auto why = checkParam(nodeId, paramName, value)) {
        refuse(std::string(nodeId) + "." + std::string(paramName), *why);
    }
    auto& params = nodeRef(nodeId).params;
    if (auto it = params.find(paramName); it != params.end()) {
        it->second = std::move(value);
    } else {
        params.emplace(std::string(paramName), std::move(value));
    }
}

void Document::setParams(std::string_view nodeId,
                         const std::map<std::string, ParamValue, std::less<>>& values) {
    Document trial = *this;   // check against the combined result; documents are small
    Node& node = trial.nodeRef(nodeId);
    for (const auto& [paramName, value] : values) {
        const NodeType* t = registry_->find(node.type);
        const ParamSpec* spec = t ? t->param(paramName) : nullptr;
        if (!spec) refuse(std::string(nodeId) + "." + paramName, node.type + " has no parameter " + ticked(paramName));
        node.params.insert_or_assign(paramName, value);
    }
    for (const auto& [paramName, value] : values) {
        if (auto why = trial.checkParam(nodeId, paramName, value)) {
            refuse(std::string(nodeId) + "." + paramName, *why);
        }
    }
    *this = std::move(trial);
}

bool Document::resetParam(std::string_view nodeId, std::string_view paramName) {
    auto& params = nodeRef(nodeId).params;
    auto it = params.find(paramName);
    if (it == params.end()) return false;
    params.erase(it);
    return true;
}

// --- connections -----------------------------------------------------------------------

bool Document::reaches(std::string_view from, std::string_view to) const {
    // Depth-first along connections: is `to` downstream of (or equal to) `from`?
    std::vector<std::string_view> stack{from};
    std::vector<std::string_view> seen;
    while (!stack.empty()) {
        const std::string_view n = stack.back();
        stack.pop_back();
        if (n == to) return true;
        if (std::find(seen.begin(), seen.end(), n) != seen.end()) continue;
        seen.push_back(n);
        for (const auto& c : connections_) {
            if (c.fromNode == n) stack.push_back(c.toNode);
        }
    }
    return false;
}

std::optional<std::string> Document::checkConnection(const Connection& c) const {
    const NodeType* from = typeOf(c.fromNode);
    const NodeType* to = typeOf(c.toNode);
    if (!findNode(c.fromNode)) return "unknown node " + ticked(c.fromNode);
    if (!findNode(c.toNode)) return "unknown node " + ticked(c.toNode);
    if (!from || !to) return "unknown node type";
    const PortSpec* out = from->output(c.fromPort);
    if (!out) {
        return "node " + ticked(c.fromNode) + " (" + from->name + ") has no output " + ticked(c.fromPort) +
               " (its outputs: " + portList(from->outputs) + ")";
    }
    const PortSpec* in = to->input(c.toPort);
    if (!in) {
        return "node " + ticked(c.toNode) + " (" + to->name + ") has no input " + ticked(c.toPort) +
               " (its inputs: " + portList(to->inputs) + ")";
    }
    if (out->type != in->type) {
        return "cannot connect " + ticked(c.fromNode + "." + c.fromPort) + " (" + std::string(portTypeName(out->type)) +
               ") to " + ticked(c.toNode + "." + c.toPort) + " (" + std::string(portTypeName(in->type)) + ")";
    }
    const auto existing = inputsOf(c.toNode, c.toPort);
    if (std::find(existing.begin(), existing.end(), c) != existing.end()) {
        return ticked(c.fromNode + "." + c.fromPort) + " is already connected to " + ticked(c.toNode + "." + c.toPort);
    }
    if (!in->multi && !existing.empty()) {
        return "input " + ticked(c.toNode + "." + c.toPort) + " takes one connection and already has one (from " +
               ticked(existing.front().fromNode + "." + existing.front().fromPort) + ")";
    }
    if (c.fromNode == c.toNode || reaches(c.toNode, c.fromNode)) {
        return "connecting " + ticked(c.fromNode) + " to " + ticked(c.toNode) + " would make a cycle";
    }
    if (connections_.size() >= limits::kMaxConnections) {
        return "too many connections (at most " + std::to_string(limits::kMaxConnections) + ")";
    }
    return std::nullopt;
}

void Document::connect(const Connection& c, std::optional<std::size_t> index) {
    if (auto why = checkConnection(c)) refuse(c.toNode + "." + c.toPort, *why);
    auto insertAt = connections_.end();
    if (index) {
        std::size_t seen = 0;
        for (auto it = connections_.begin(); it != connections_.end(); ++it) {
            if (it->toNode == c.toNode && it->toPort == c.toPort && seen++ == *index) {
                insertAt = it;
                break;
            }
        }
    }
    connections_.insert(insertAt, c);
}

bool Document::disconnect(const Connection& c) {
    auto it = std::find(connections_.begin(), connections_.end(), c);
    if (it == connections_.end()) return false;
    connections_.erase(it);
    return true;
}

std::vector<Connection> Document::inputsOf(std::string_view nodeId, std::string_view port) const {
    std::vector<Connection> out;
    for (const auto& c : connections_) {
        if (c.toNode == nodeId && c.toPort == port) out.push_back(c);
    }
    return out;
}

std::vector<Connection> Document::outputsOf(std::string_view nodeId) const {
    std::vector<Connection> out;
    for (const auto& c : connections_) {
        if (c.fromNode == nodeId) out.push_back(c);
    }
    return out;
}

bool Document::operator==(const Document& other) const {
    if (std::tie(name, mesh, scene, frame, output, nodes_) !=
        std::tie(other.name, other.mesh, other.scene, other.frame, other.output, other.nodes_)) {
        return false;
    }
    // Connections grouped by input, keeping each input's order.
    auto canonical = [](const Document& d) {
        std::vector<Connection> v = d.connections_;
        std::stable_sort(v.begin(), v.end(), [](const Connection& a, const Connection& b) {
            return std::tie(a.toNode, a.toPort) < std::tie(b.toNode, b.toPort);
        });
        return v;
    };
    return canonical(*this) == canonical(other);
}

}  // namespace glint
