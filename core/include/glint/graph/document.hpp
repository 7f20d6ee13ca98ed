#pragma once
// The document: a small graph of typed nodes, their parameters and connections, plus
// the scene (camera, light) and the mesh it applies to. The editor, its undo commands,
// the CLI and the preset loader all edit it through the operations below, which keep
// it valid: known types, unique ids, type-checked acyclic connections, parameters
// that pass their specs.
//
// Refused edits throw glint::InputError with one Diagnostic whose `where` names the node
// (or node.port / node.param); check*() variants answer the same question without
// throwing, for live feedback while dragging.

#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "glint/error.hpp"
#include "glint/graph/node_type.hpp"
#include "glint/math/angles.hpp"

namespace glint {

struct Node {
    std::string id;     // [A-Za-z_][A-Za-z0-9_]*, unique in the document
    std::string type;   // a NodeTypeRegistry key
    // Only the parameters set explicitly; the others take their spec defaults
    // (see Document::param). Keeps saved presets as short as their authors wrote them.
    std::map<std::string, ParamValue, std::less<>> params;
    std::optional<glm::dvec2> position;   // editor canvas position; absent = auto layout

    bool operator==(const Node&) const = default;
};

// An edge from an output port to an input port. For a multi input, the order of its
// connections in Document::connections() is the order of the inputs.
struct Connection {
    std::string fromNode;
    std::string fromPort;
    std::string toNode;
    std::string toPort;

    bool operator==(const Connection&) const = default;
};

struct Camera {
    glm::dvec3 eye{0.0, 0.0, 5.0};
    std::optional<glm::dvec3> target;   // absent: looks at the guide sphere's centre
    std::optional<glm::dvec3> up;       // absent: +Y

    bool operator==(const Camera&) const = default;
};

// Camera and light in the model-local frame (DESIGN.md section 1).
struct Scene {
    Camera camera;
    Light light = Light::directional({0.0, -1.0, -1.0});

    bool operator==(const Scene& o) const;
};

// True when `id` matches [A-Za-z_][A-Za-z0-9_]* and is at most limits::kMaxIdLength long.
bool isValidNodeId(std::string_view id);

class Document {
public:
    explicit Document(const NodeTypeRegistry& registry = builtinNodeTypes());

    std::string name;
    std::optional<std::string> mesh;     // path relative to the preset file, as written
    Scene scene;
    int frame = 1;
    std::optional<std::string> output;   // the node evaluate() starts from; see evaluate()

    const NodeTypeRegistry& registry() const { return *registry_; }
    const std::vector<Node>& nodes() const { return nodes_; }
    const std::vector<Connection>& connections() const { return connections_; }

    const Node* findNode(std::string_view id) const;
    std::optional<std::size_t> indexOf(std::string_view id) const;
    const NodeType* typeOf(std::string_view id) const;   // null if no such node

    // A free id: `base` if unused, else base_2, base_3, ... (base sanitised to an id).
    std::string uniqueNodeId(std::string_view base) const;

    // --- nodes -------------------------------------------------------------------------
    std::optional<std::string> checkAddNode(std::string_view id, std::string_view type) const;
    const Node& addNode(std::string id, std::string type,
                        std::optional<glm::dvec2> position = std::nullopt);
    // Removes the node and every connection to or from it; clears `output` if it was it.
    // Returns false if there is no such node.
    bool removeNode(std::string_view id);
    void setPosition(std::string_view id, std::optional<glm::dvec2> position);

    // --- parameters --------------------------------------------------------------------
    // The node's value, else the spec default; nothing for an unset optional parameter.
    // Throws InputError for an unknown node or parameter name.
    std::optional<ParamValue> param(std::string_view nodeId, std::string_view paramName) const;
    std::optional<std::string> checkParam(std::string_view nodeId, std::string_view paramName,
                                          const ParamValue& value) const;
    void setParam(std::string_view nodeId, std::string_view paramName, ParamValue value);
    // Several at once, checked together (so dv_min and dv_max can move past each other);
    // all or nothing.
    void setParams(std::string_view nodeId, const std::map<std::string, ParamValue, std::less<>>& values);
    // Back to the default (removes the explicit value). False if it wasn't set.
    bool resetParam(std::string_view nodeId, std::string_view paramName);

    // --- connections -------------------------------------------------------------------
    // Refuses unknown nodes or ports, an output-to-output or type-mismatched pair, a
    // second connection into a non-multi input, a duplicate, and cycles.
    std::optional<std::string> checkConnection(const Connection& c) const;
    // Appends, or inserts at position `index` among the connections of the same input.
    void connect(const Connection& c, std::optional<std::size_t> index = std::nullopt);
    bool disconnect(const Connection& c);
    // The connections into one input, in order.
    std::vector<Connection> inputsOf(std::string_view nodeId, std::string_view port) const;
    // The connections out of one node (any port).
    std::vector<Connection> outputsOf(std::string_view nodeId) const;

    // Same content: metadata, nodes in order, and for every input the same sources in
    // the same order (the interleaving of different inputs' connections doesn't matter).
    bool operator==(const Document& other) const;

private:
    Node& nodeRef(std::string_view id);
    bool reaches(std::string_view from, std::string_view to) const;

    const NodeTypeRegistry* registry_;
    std::vector<Node> nodes_;
    std::vector<Connection> connections_;
};

}  // namespace glint
