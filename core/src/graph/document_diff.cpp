#include "glint/graph/document_diff.hpp"

#include <algorithm>
#include <tuple>

namespace glint {

namespace {

template <class Map>
void diffKeys(const Map& a, const Map& b, const std::string& owner, std::set<std::pair<std::string, std::string>>& out) {
    for (const auto& [key, value] : a) {
        const auto it = b.find(key);
        if (it == b.end() || !(it->second == value)) out.emplace(owner, key);
    }
    for (const auto& [key, value] : b)
        if (a.find(key) == a.end()) out.emplace(owner, key);
}

// The connections grouped by input, each input's order kept (Document::operator==).
std::vector<Connection> canonicalConnections(const Document& d) {
    std::vector<Connection> v = d.connections();
    std::stable_sort(v.begin(), v.end(), [](const Connection& a, const Connection& b) {
        return std::tie(a.toNode, a.toPort) < std::tie(b.toNode, b.toPort);
    });
    return v;
}

}  // namespace

DocumentChange DocumentChange::everything() {
    DocumentChange c;
    c.structure = c.scene = c.timing = c.metadata = c.context = true;
    return c;
}

DocumentChange DocumentChange::contextOnly() {
    DocumentChange c;
    c.context = true;
    return c;
}

bool DocumentChange::onlyMoved() const {
    if (structure || scene || timing || metadata || context || !params.empty() || !curves.empty() || !poses.empty())
        return false;
    return !moved.empty() && std::all_of(nodes.begin(), nodes.end(), [&](const std::string& n) { return moved.count(n) != 0; });
}

DocumentChange diffDocuments(const Document& before, const Document& after) {
    DocumentChange c;
    c.metadata = before.name != after.name || before.mesh != after.mesh;
    c.timing = before.fps() != after.fps() || before.explicitFrameRange() != after.explicitFrameRange() ||
               before.frame != after.frame;
    if (!(before.scene == after.scene)) {
        c.scene = true;
        diffKeys(before.scene.animation, after.scene.animation, std::string(kSceneOwner), c.curves);
    }
    const auto& a = before.nodes();
    const auto& b = after.nodes();
    c.structure = before.output != after.output || a.size() != b.size() ||
                  canonicalConnections(before) != canonicalConnections(after);
    for (std::size_t i = 0; i < std::max(a.size(), b.size()); ++i) {
        if (i >= a.size() || i >= b.size() || a[i].id != b[i].id || a[i].type != b[i].type) c.structure = true;
    }
    for (const Node& n : a) {
        const Node* m = after.findNode(n.id);
        if (m == nullptr) {
            c.nodes.insert(n.id);
            continue;
        }
        if (n == *m) continue;
        c.nodes.insert(n.id);
        if (n.position != m->position) c.moved.insert(n.id);
        if (n.poses != m->poses || n.foreignPoses != m->foreignPoses) c.poses.insert(n.id);
        diffKeys(n.params, m->params, n.id, c.params);
        diffKeys(n.animation, m->animation, n.id, c.curves);
    }
    for (const Node& m : b)
        if (before.findNode(m.id) == nullptr) c.nodes.insert(m.id);
    return c;
}

}  // namespace glint
