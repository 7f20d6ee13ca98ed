// The document's editing operations and their checks.
#include "glint/graph/document.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <tuple>

#include "graph/channels.hpp"

namespace glint {

namespace {

[[noreturn]] void refuse(std::string where, std::string message) {
    throw InputError(Diagnostic{{}, std::move(where), std::move(message)});
}

std::string ticked(std::string_view s) { return "'" + std::string(s) + "'"; }
std::string channelWhere(std::string_view owner, std::string_view channel) {
    return (owner.empty() ? std::string("scene") : std::string(owner)) + "." + std::string(channel);
}

std::string portList(const std::vector<PortSpec>& ports) {
    if (ports.empty()) return "none";
    std::string out;
    for (const auto& p : ports) out += (out.empty() ? "" : ", ") + p.name;
    return out;
}

}  // namespace

bool Scene::operator==(const Scene& o) const {
    if (!(camera == o.camera) || light.kind != o.light.kind || !(model == o.model) || animation != o.animation ||
        head != o.head || front != o.front || hair != o.hair) {
        return false;
    }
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
    nodes_.push_back(Node{std::move(id), std::move(type), {}, position, {}, {}, {}});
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

// --- poses -----------------------------------------------------------------------------

void Document::setPoses(std::string_view nodeId, std::vector<Pose> poses) {
    Node& node = nodeRef(nodeId);
    if (node.type != node_types::kHighlight)
        refuse(std::string(nodeId), "poses belong to highlight nodes; " + ticked(nodeId) + " is a " + node.type + " node");
    if (poses.size() > limits::kMaxPosesPerLayer)
        refuse(std::string(nodeId) + ".poses", "too many poses: " + std::to_string(poses.size()) + " (at most " +
                                                   std::to_string(limits::kMaxPosesPerLayer) + ")");
    for (std::size_t i = 0; i < poses.size(); ++i)
        if (auto why = checkPose(poses[i])) refuse(std::string(nodeId) + ".poses[" + std::to_string(i) + "]", *why);
    node.poses = std::move(poses);
}

void Document::setForeignPoses(std::string_view nodeId, std::string json) { nodeRef(nodeId).foreignPoses = std::move(json); }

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
    if (auto* shape = std::get_if<Shape>(&value)) assignPointIds(*shape);
    if (auto why = checkParam(nodeId, paramName, value)) {
        refuse(std::string(nodeId) + "." + std::string(paramName), *why);
    }
    if (std::holds_alternative<Shape>(value)) checkShapeCurves(nodeRef(nodeId), value);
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
        ParamValue v = value;
        if (auto* shape = std::get_if<Shape>(&v)) assignPointIds(*shape);
        node.params.insert_or_assign(paramName, std::move(v));
    }
    for (const auto& [paramName, given] : values) {
        const ParamValue& value = node.params.find(paramName)->second;
        if (auto why = trial.checkParam(nodeId, paramName, value)) {
            refuse(std::string(nodeId) + "." + paramName, *why);
        }
        if (std::holds_alternative<Shape>(value)) checkShapeCurves(node, value);
    }
    *this = std::move(trial);
}

bool Document::resetParam(std::string_view nodeId, std::string_view paramName) {
    auto& params = nodeRef(nodeId).params;
    auto it = params.find(paramName);
    if (it == params.end()) return false;
    if (std::holds_alternative<Shape>(it->second)) {
        const ParamSpec* spec = typeOf(nodeId) ? typeOf(nodeId)->param(paramName) : nullptr;
        if (spec && spec->defaultValue) checkShapeCurves(nodeRef(nodeId), *spec->defaultValue);
    }
    params.erase(it);
    return true;
}

void Document::checkShapeCurves(const Node& node, const ParamValue& shape) const {
    const NodeType* t = registry_->find(node.type);
    const Shape* s = std::get_if<Shape>(&shape);
    if (!t || !s) return;
    // Curves refer to points by id (docs/animation.md, "Point ids"): a point whose id is
    // gone with curves on it would lose its animation.
    // (Stored names are "shape#<id>.<field>": the point is the part before the field.)
    std::map<std::string, std::vector<std::string>> lost;
    for (const auto& [channel, c] : node.animation) {
        if (!detail::resolveNodeChannel(*t, node, s, channel, nullptr)) {
            lost[channel.substr(0, channel.rfind('.'))].push_back("'" + channel + "'");
        }
    }
    if (lost.empty()) return;
    const auto& [point, names] = *lost.begin();
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
    const auto hash = point.find('#');
    const std::string which = hash == std::string::npos ? point : "point #" + point.substr(hash + 1);
    refuse(node.id + ".shape", which + " is animated (" + list +
                                   "): deleting it would lose its animation; remove its curves first");
}

std::string Document::canonicalChannel(std::string_view owner, std::string_view channel) const {
    if (owner.empty()) return std::string(channel);
    const Node* n = findNode(owner);
    const NodeType* t = n ? registry_->find(n->type) : nullptr;
    if (!t) return std::string(channel);
    const auto ch = detail::resolveNodeChannel(*t, *n, detail::currentShape(*t, *n), channel, nullptr);
    return ch ? detail::canonicalName(*ch, channel) : std::string(channel);
}

std::optional<Shape> Document::shapeAt(std::string_view nodeId, double at) const {
    const Node* n = findNode(nodeId);
    const NodeType* t = n ? registry_->find(n->type) : nullptr;
    const Shape* s = t ? detail::currentShape(*t, *n) : nullptr;
    if (!s) return std::nullopt;
    ParamValue v = *s;
    for (const auto& [channel, c] : n->animation) {
        const auto ch = detail::resolveNodeChannel(*t, *n, s, channel, nullptr);
        if (!ch || ch->part != detail::NodeChannel::Part::Point) continue;
        if (double* x = detail::slot(v, *ch)) *x = c.evaluate(at);
    }
    return std::get<Shape>(std::move(v));
}

void Document::setStaticValues(std::string_view owner, const std::vector<std::pair<std::string, double>>& values,
                               const std::optional<glm::dvec3>& unsetVector) {
    if (values.empty()) return;
    if (owner.empty()) {
        Scene s = scene;
        for (const auto& [channel, value] : values) {
            double* x = detail::sceneSlot(s, channel);
            if (!x) refuse(channelWhere(owner, channel), detail::sceneChannelProblem(scene, channel));
            if (auto why = detail::checkSceneValue(channel, value)) refuse(channelWhere(owner, channel), *why);
            *x = value;
        }
        scene = std::move(s);
        return;
    }
    const Node* n = findNode(owner);
    if (!n) refuse(std::string(owner), "no node " + ticked(owner));
    const NodeType* t = registry_->find(n->type);
    if (!t) refuse(std::string(owner), "unknown node type " + ticked(n->type));
    std::map<std::string, ParamValue, std::less<>> changed;
    for (const auto& [channel, value] : values) {
        std::string why;
        const auto ch = detail::resolveNodeChannel(*t, *n, detail::currentShape(*t, *n), channel, &why);
        if (!ch) refuse(channelWhere(owner, channel), why);
        auto it = changed.find(ch->spec->name);
        if (it == changed.end()) {
            auto cur = param(owner, ch->spec->name);
            if (!cur && ch->part == detail::NodeChannel::Part::Component && unsetVector) cur = ParamValue{*unsetVector};
            if (!cur) refuse(channelWhere(owner, channel), ch->spec->name + " is not set, so it has no static value");
            it = changed.emplace(ch->spec->name, std::move(*cur)).first;
        }
        double* x = detail::slot(it->second, *ch);
        if (!x) refuse(channelWhere(owner, channel), "not a scalar of " + ch->spec->name);
        *x = value;
    }
    setParams(owner, changed);
}

// --- time ------------------------------------------------------------------------------

void Document::setFps(double value) {
    if (!std::isfinite(value) || value <= 0.0 || value > 1000.0) {
        refuse("fps", "fps must be a finite number in (0, 1000], got " +
                          (std::isfinite(value) ? formatNumber(value) : std::string("a non-finite number")));
    }
    fps_ = value;
}

void Document::setFrameRange(std::optional<FrameRange> range) {
    if (range) {
        if (range->start > range->end) {
            refuse("frame_range", "the start (" + std::to_string(range->start) + ") is after the end (" +
                                      std::to_string(range->end) + ")");
        }
        if (range->start < -1000000000 || range->end > 1000000000) refuse("frame_range", "frame out of range (+-1e9)");
        const long long length = static_cast<long long>(range->end) - range->start + 1;
        if (length > limits::kMaxFrameRangeLength) {
            refuse("frame_range", "a shot has at most " + std::to_string(limits::kMaxFrameRangeLength) + " frames, got " +
                                      std::to_string(length));
        }
    }
    frameRange_ = range;
}

bool Document::isAnimated() const {
    if (!scene.animation.empty()) return true;
    return std::any_of(nodes_.begin(), nodes_.end(), [](const Node& n) { return !n.animation.empty(); });
}

FrameRange Document::frameRange() const {
    if (frameRange_) return *frameRange_;
    double lo = std::numeric_limits<double>::infinity();
    double hi = -lo;
    auto extend = [&](const std::map<std::string, Curve, std::less<>>& curves) {
        for (const auto& [channel, c] : curves) {
            if (c.empty()) continue;
            lo = std::min(lo, c.keys().front().time);
            hi = std::max(hi, c.keys().back().time);
        }
    };
    extend(scene.animation);
    for (const auto& n : nodes_) extend(n.animation);
    if (!(lo <= hi)) return {frame, frame};
    auto toInt = [](double x) { return static_cast<int>(std::clamp(x, -1e9, 1e9)); };
    return {toInt(std::floor(lo)), toInt(std::ceil(hi))};
}

// --- animation channels ----------------------------------------------------------------


std::vector<std::string> Document::channels(std::string_view owner) const {
    if (owner.empty()) return detail::sceneChannelNames(scene);
    const Node* n = findNode(owner);
    if (!n) refuse(std::string(owner), "no node " + ticked(owner));
    const NodeType* t = registry_->find(n->type);
    return t ? detail::nodeChannelNames(*t, detail::currentShape(*t, *n)) : std::vector<std::string>{};
}

std::optional<std::string> Document::checkChannel(std::string_view owner, std::string_view channel) const {
    if (owner.empty()) {
        Scene copy = scene;
        if (!detail::sceneSlot(copy, channel)) return detail::sceneChannelProblem(scene, channel);
        return std::nullopt;
    }
    const Node* n = findNode(owner);
    if (!n) return "no node " + ticked(owner);
    const NodeType* t = registry_->find(n->type);
    if (!t) return "unknown node type " + ticked(n->type);
    std::string why;
    if (!detail::resolveNodeChannel(*t, *n, detail::currentShape(*t, *n), channel, &why)) return why;
    return std::nullopt;
}

const std::map<std::string, Curve, std::less<>>& Document::curves(std::string_view owner) const {
    if (owner.empty()) return scene.animation;
    const Node* n = findNode(owner);
    if (!n) refuse(std::string(owner), "no node " + ticked(owner));
    return n->animation;
}

std::map<std::string, Curve, std::less<>>& Document::curvesRef(std::string_view owner) {
    return owner.empty() ? scene.animation : nodeRef(owner).animation;
}

const Curve* Document::curve(std::string_view owner, std::string_view channel) const {
    if (auto why = checkChannel(owner, channel)) refuse(channelWhere(owner, channel), *why);
    const auto& all = curves(owner);
    auto it = all.find(canonicalChannel(owner, channel));
    return it == all.end() ? nullptr : &it->second;
}

std::optional<std::string> detail::checkChannelValue(const Document& doc, std::string_view owner,
                                                     std::string_view channel, double value) {
    if (owner.empty()) return checkSceneValue(channel, value);
    const Node* n = doc.findNode(owner);
    const NodeType* t = n ? doc.registry().find(n->type) : nullptr;
    if (!t) return std::nullopt;
    const auto ch = resolveNodeChannel(*t, *n, currentShape(*t, *n), channel, nullptr);
    if (!ch) return std::nullopt;
    // The scalar alone: the rest of the parameter was checked when it was set (and a
    // shape's other points don't need checking again for every key).
    const bool point = ch->part == NodeChannel::Part::Point;
    const auto why = checkParamScalar(*ch->spec, value, point ? ch->index : -1);
    if (!why) return std::nullopt;
    std::string where = ch->spec->name;
    if (point) where += "[" + std::to_string(ch->outline) + "].points[" + std::to_string(ch->point) + "]";
    else if (ch->part == NodeChannel::Part::Component) where += "[" + std::to_string(ch->index) + "]";
    return where + ": " + *why;
}

void Document::checkCurveValues(std::string_view owner, std::string_view channel, const Curve& c) const {
    for (std::size_t i = 0; i < c.size(); ++i) {
        if (auto why = detail::checkChannelValue(*this, owner, channel, c.key(i).value)) {
            refuse(channelWhere(owner, channel),
                   "key " + std::to_string(i) + " (frame " + formatNumber(c.key(i).time) + "): " + *why);
        }
    }
}

void Document::setCurve(std::string_view owner, std::string_view channel, Curve c) {
    if (auto why = checkChannel(owner, channel)) refuse(channelWhere(owner, channel), *why);
    if (c.empty()) {
        (void)removeCurve(owner, channel);
        return;
    }
    checkCurveValues(owner, channel, c);
    c.setDefaultValue(0.0);
    curvesRef(owner).insert_or_assign(canonicalChannel(owner, channel), std::move(c));
}

bool Document::removeCurve(std::string_view owner, std::string_view channel) {
    const std::string stored = canonicalChannel(owner, channel);
    auto& all = curvesRef(owner);
    auto it = all.find(stored);
    if (it == all.end()) return false;
    all.erase(it);
    return true;
}

double Document::staticValue(std::string_view owner, std::string_view channel) const {
    const std::string where = channelWhere(owner, channel);
    if (auto why = checkChannel(owner, channel)) refuse(where, *why);
    if (owner.empty()) {
        Scene copy = scene;
        return *detail::sceneSlot(copy, channel);
    }
    const Node& n = *findNode(owner);
    const NodeType& t = *registry_->find(n.type);
    const auto ch = detail::resolveNodeChannel(t, n, detail::currentShape(t, n), channel, nullptr);
    auto value = param(owner, ch->spec->name);
    if (!value) refuse(where, ch->spec->name + " is not set, so it has no static value (it comes from the mesh)");
    return *detail::slot(*value, *ch);
}

double Document::channelValue(std::string_view owner, std::string_view channel, double at) const {
    if (const Curve* c = curve(owner, channel)) return c->evaluate(at);
    return staticValue(owner, channel);
}

std::size_t Document::setKey(std::string_view owner, std::string_view channel, double at, double value) {
    const std::string where = channelWhere(owner, channel);
    if (auto why = checkChannel(owner, channel)) refuse(where, *why);
    if (!std::isfinite(at) || !std::isfinite(value)) refuse(where, "a key needs a finite frame and value");
    const Curve* existing = curve(owner, channel);
    Curve c = existing ? *existing : Curve();
    std::size_t index = 0;
    try {
        if (auto k = c.findKey(at)) {
            index = c.setKeyValue(*k, value);
        } else {
            Key key;
            key.time = at;
            key.value = value;
            index = c.insertKey(key);
        }
    } catch (const std::exception& e) {
        refuse(where, e.what());
    }
    checkCurveValues(owner, channel, c);
    c.setDefaultValue(0.0);
    curvesRef(owner).insert_or_assign(canonicalChannel(owner, channel), std::move(c));
    return index;
}

std::size_t Document::keyAtFrame(std::string_view owner, std::string_view channel, double at) {
    return setKey(owner, channel, at, channelValue(owner, channel, at));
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
    if (std::tie(name, mesh, scene, frame, output, nodes_, fps_, frameRange_) !=
        std::tie(other.name, other.mesh, other.scene, other.frame, other.output, other.nodes_, other.fps_,
                 other.frameRange_)) {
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
    if (canonical(*this) != canonical(other)) return false;
    // Shapes compare by geometry; the points' ids are part of the document too.
    for (std::size_t i = 0; i < nodes_.size(); ++i) {
        for (const auto& [param, v] : nodes_[i].params) {
            const auto* a = std::get_if<Shape>(&v);
            const auto* b = a ? std::get_if<Shape>(&other.nodes_[i].params.find(param)->second) : nullptr;
            if (a && b && !sameIds(*a, *b)) return false;
        }
    }
    return true;
}

}  // namespace glint
