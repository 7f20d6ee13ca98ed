#pragma once
// The document: a small graph of typed nodes, their parameters and connections, plus
// the scene (camera, light) and the mesh it applies to. The editor, its undo commands,
// the CLI and the preset loader all edit it through the operations below, which keep
// it valid: known types, unique ids, type-checked acyclic connections, parameters
// that pass their specs.
//
// Animation (docs/animation.md): every numeric scalar of a node or of the scene is a
// *channel* with a name ("alpha_view", "color.r", "center.x", "shape#7.u" (point id 7),
// "camera.orbit.azimuth", "model.rotation.y"); an animated channel has one glint::Curve,
// stored by its owner (Node::animation, Scene::animation) under that name. Unanimated
// channels keep their static value. Channel operations take an *owner*: a node id, or
// kSceneOwner (the empty string, never a node id) for the scene tracks.
//
// Refused edits throw glint::InputError with one Diagnostic whose `where` names the node
// (or node.port / node.param); check*() variants answer the same question without
// throwing, for live feedback while dragging.

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "glint/anim/curve.hpp"
#include "glint/error.hpp"
#include "glint/graph/node_type.hpp"
#include "glint/graph/pose.hpp"
#include "glint/math/angles.hpp"

namespace glint {

struct Node {
    std::string id;     // [A-Za-z_][A-Za-z0-9_]*, unique in the document
    std::string type;   // a NodeTypeRegistry key
    // Only the parameters set explicitly; the others take their spec defaults
    // (see Document::param). Keeps saved presets as short as their authors wrote them.
    std::map<std::string, ParamValue, std::less<>> params;
    std::optional<glm::dvec2> position;   // editor canvas position; absent = auto layout
    // Curves of the animated channels, by channel name (see Document::channels).
    std::map<std::string, Curve, std::less<>> animation;
    // A highlight's poses (glint/graph/pose.hpp), in the order they were made.
    std::vector<Pose> poses;
    // A "poses" object of a later pose format than kPoseFormatVersion, as read (JSON
    // text): kept and written back while `poses` is empty; empty when there is none.
    std::string foreignPoses;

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

// An orbit around Camera::target: eye = target + distance * (cos(el) sin(az), sin(el),
// cos(el) cos(az)); azimuth 0 is in front (+Z), 90 the +X side; elevation +90 above.
struct Orbit {
    double azimuth = 0.0;     // degrees
    double elevation = 0.0;   // degrees
    double distance = 5.0;    // > 0

    bool operator==(const Orbit&) const = default;
};

struct Camera {
    glm::dvec3 eye{0.0, 0.0, 5.0};      // unused when `orbit` is set
    std::optional<glm::dvec3> target;   // absent: looks at the guide sphere's centre (required for an orbit)
    std::optional<glm::dvec3> up;       // absent: +Y
    std::optional<Orbit> orbit;         // set: the eye orbits `target`

    bool operator==(const Camera&) const = default;
};

// The model (head bone) transform, model-local -> world: M = T * R * S with
// R = Rz * Ry * Rx (Euler XYZ in degrees: about X first, then Y, then Z; Blender's "XYZ").
struct ModelTransform {
    glm::dvec3 translation{0.0};
    glm::dvec3 rotation{0.0};   // degrees
    glm::dvec3 scale{1.0};      // per axis; no component may be 0

    bool operator==(const ModelTransform&) const = default;
};

// Camera and light in WORLD space and the model transform that places the character in
// it (DESIGN.md section 1). With the identity model transform (version 1 presets) world
// and model-local are the same. evaluateScene (glint/graph/scene.hpp) gives them at a frame.
// Which axis of the head frame the character faces (docs/characters.md): θ_v and θ_l are
// measured from it. Glint's model-local frame faces +Z; frontRotation (glint/graph/scene.hpp)
// turns that frame onto the head's.
enum class FrontAxis { PlusZ, MinusZ, PlusX, MinusX, PlusY, MinusY };

struct Scene {
    Camera camera;
    Light light = Light::directional({0.0, -1.0, -1.0});
    ModelTransform model;
    // Curves of the animated scene channels ("camera.eye.x", "light.direction.y", ...).
    std::map<std::string, Curve, std::less<>> animation;
    // The character in the mesh file (version 4; docs/characters.md): the joint whose world
    // transform, animated by the file, is the model frame (instead of `model`); which of its
    // axes is the front (absent: +Z, or what the file's VRM version says); which sub-meshes
    // get the highlight (glob patterns on sub-mesh, node or material names, comma-separated;
    // absent: the automatic choice).
    std::optional<std::string> head;
    std::optional<FrontAxis> front;
    std::optional<std::string> hair;

    bool operator==(const Scene& o) const;
};

// Inclusive range of whole frames of the shot.
struct FrameRange {
    int start = 1;
    int end = 1;

    bool operator==(const FrameRange&) const = default;
};

// The owner id of the scene's channels in Document's channel operations.
inline constexpr std::string_view kSceneOwner = "";

// The name a shape point's channel is stored under: "shape#7.u" (the shape parameter,
// the point's id, field 0 u, 1 v, 2 weight); docs/animation.md, "Point ids".
std::string pointChannelName(std::string_view param, std::uint32_t id, int field);

// True when `id` matches [A-Za-z_][A-Za-z0-9_]* and is at most limits::kMaxIdLength long.
bool isValidNodeId(std::string_view id);

class Document {
public:
    explicit Document(const NodeTypeRegistry& registry = builtinNodeTypes());

    std::string name;
    std::optional<std::string> mesh;     // path relative to the preset file, as written
    Scene scene;
    int frame = 1;                       // the current frame; evaluate()'s default time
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

    // --- poses (glint/graph/pose.hpp) ---------------------------------------------------
    // Replaces a highlight node's poses. Refuses another node type, more than
    // limits::kMaxPosesPerLayer and a pose checkPose refuses (where = "id.poses[i]").
    void setPoses(std::string_view nodeId, std::vector<Pose> poses);
    // Keeps a "poses" object of a later format (JSON text) to be written back (Node::foreignPoses);
    // "" drops it.
    void setForeignPoses(std::string_view nodeId, std::string json);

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

    // --- time ----------------------------------------------------------------------------
    // Frames per second; default 24. setFps refuses a non-finite value or one <= 0 (or > 1000).
    double fps() const { return fps_; }
    void setFps(double fps);
    // The range as set (absent: not set).
    const std::optional<FrameRange>& explicitFrameRange() const { return frameRange_; }
    // Refuses start > end and frames beyond +-1e9.
    void setFrameRange(std::optional<FrameRange> range);
    // The shot's frames: the explicit range if set; else the keys' extent over every curve
    // (first key time rounded down, last rounded up); else [frame, frame].
    FrameRange frameRange() const;
    // True when any node or the scene has a curve.
    bool isAnimated() const;

    // --- animation channels (owner: node id or kSceneOwner) ------------------------------
    // Every channel the owner has now, in parameter order: numbers, components of
    // vectors/colours ("color.r", "center.x"), shape points by id ("shape#7.u|v|weight",
    // for the points of the node's current shape); scene: camera, light, model channels of
    // the current camera mode and light type.
    std::vector<std::string> channels(std::string_view owner) const;
    // Why `channel` is not a channel of `owner` (unknown owner, unknown or non-numeric
    // parameter, bad component, a shape point that doesn't exist), with the closest name.
    std::optional<std::string> checkChannel(std::string_view owner, std::string_view channel) const;
    // The owner's animated channels.
    const std::map<std::string, Curve, std::less<>>& curves(std::string_view owner) const;
    // The curve of a channel; null when the channel isn't animated. Throws InputError for a
    // channel that doesn't exist.
    const Curve* curve(std::string_view owner, std::string_view channel) const;
    // Sets (replaces) a channel's curve; an empty curve removes it. Refuses a channel that
    // doesn't exist and a key value outside the parameter's range. The curve's default
    // value is not kept (set to 0): an animated channel always has keys.
    void setCurve(std::string_view owner, std::string_view channel, Curve curve);
    // Removes the curve (the static value applies again). False if it wasn't animated.
    bool removeCurve(std::string_view owner, std::string_view channel);
    // The static value (the parameter's value or default, or the scene's static field).
    // Throws InputError for a bad channel, and for the components of an unset guide_sphere
    // centre (its value comes from the mesh).
    double staticValue(std::string_view owner, std::string_view channel) const;
    // The value at `frame`: the curve's if animated, else the static value.
    double channelValue(std::string_view owner, std::string_view channel, double frame) const;
    // Adds a key (Bezier, auto tangent) at `frame` with `value`, or replaces the key there,
    // creating the curve if needed. Returns the key's index. Range-checked like setCurve.
    std::size_t setKey(std::string_view owner, std::string_view channel, double frame, double value);
    // setKey with the channel's current value at `frame` ("key this value").
    std::size_t keyAtFrame(std::string_view owner, std::string_view channel, double frame);
    // The name a channel's curve is kept under: a shape point's channels by the point's id
    // ("shape#7.u"; a name by place, "shape[0].points[3].u", names the point there now);
    // other channels as given. Every channel operation above takes either form.
    std::string canonicalChannel(std::string_view owner, std::string_view channel) const;
    // Sets the static values of channels (not their curves) as one setParams: a shape's
    // points, a vector's components, numbers, scene fields. A component of an unset vector
    // starts from `unsetVector` (the guide sphere's centre from the mesh). All or nothing.
    void setStaticValues(std::string_view owner, const std::vector<std::pair<std::string, double>>& values,
                         const std::optional<glm::dvec3>& unsetVector = std::nullopt);
    // The node's shape at `frame`: its shape parameter with the curves of its points
    // applied (what the highlight draws then). Absent for a node without a shape.
    std::optional<Shape> shapeAt(std::string_view nodeId, double frame) const;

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
    std::map<std::string, Curve, std::less<>>& curvesRef(std::string_view owner);
    void checkCurveValues(std::string_view owner, std::string_view channel, const Curve& c) const;
    // Refuses a new shape value that would leave point curves of the node without a point.
    void checkShapeCurves(const Node& node, const ParamValue& shape) const;

    const NodeTypeRegistry* registry_;
    double fps_ = 24.0;
    std::optional<FrameRange> frameRange_;
    std::vector<Node> nodes_;
    std::vector<Connection> connections_;
};

}  // namespace glint
