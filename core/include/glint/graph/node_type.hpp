#pragma once
// Node types of the document graph: typed ports, parameter specs and the one registry
// that loading, the CLI (`glint nodes`) and the editor's palette all read.
//
// The built-in types are the method's three steps (DESIGN.md section 1):
//   highlight     (Highlight) one layer: shape, motion weights, colour  -> layer
//   guide_sphere  (Sphere)    layers composed on the guide sphere (II)  -> cubemap
//   toon_shading  (Shading)   pseudonormal blend and cel shading (III)  -> shading
//
// Parameters are plain typed values addressed by name, so that keyframe tracks can
// later be attached to every numeric one by (node id, parameter name[, component]).

#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include <glm/vec3.hpp>

#include "glint/bake/spec.hpp"
#include "glint/shape/shape.hpp"

namespace glint {

// Hard limits, checked when loading a preset and when a parameter is set.
namespace limits {
inline constexpr std::size_t kMaxNodes = 256;
inline constexpr std::size_t kMaxConnections = 4096;
inline constexpr std::size_t kMaxIdLength = 64;
inline constexpr std::size_t kMaxStringLength = 4096;        // name, mesh path, choices
inline constexpr std::size_t kMinPointsPerOutline = 3;
inline constexpr std::size_t kMaxPointsPerOutline = 10000;
inline constexpr std::size_t kMaxOutlinesPerShape = 256;
inline constexpr double kMaxShapeCoordinate = kMaxCanvasCoordinate;   // |u|, |v| of a control point
inline constexpr double kMaxPointWeight = 100.0;             // |w| of a control point
inline constexpr std::size_t kMaxPresetFileBytes = 64u << 20; // 64 MiB
inline constexpr std::size_t kMaxJsonDepth = 32;               // nested arrays and objects
inline constexpr std::size_t kMaxKeysPerCurve = 100000;
inline constexpr std::size_t kMaxAnimatedChannels = 1024;      // curves in one document
inline constexpr int kMaxFrameRangeLength = 100000;            // frames in the shot's range
// The u and v extent a highlight's shape may have as drawn at any frame, each point moved
// by weight x (du, dv) for any camera and light: as much as a drawn shape can span.
inline constexpr double kMaxLayerSpan = 2.0 * kMaxShapeCoordinate;
// Shape operations (translate, rotate, ...) on one layer's way to the sphere.
inline constexpr std::size_t kMaxLayerOps = 16;
}  // namespace limits

// ---------------------------------------------------------------------------------------
// Ports

enum class PortType {
    Layer,     // one highlight layer (a LayerSpec)
    Cubemap,   // a guide sphere with its layers composed (step II)
    Shading,   // the step III result
};
std::string_view portTypeName(PortType type);   // "layer", "cubemap", "shading"

struct PortSpec {
    std::string name;
    PortType type = PortType::Layer;
    bool multi = false;         // inputs only: accepts several connections, in order
    std::string description;
};

// ---------------------------------------------------------------------------------------
// Parameters

enum class ParamKind {
    Number,   // double
    Vec3,     // glm::dvec3, a position
    Color,    // glm::dvec3, linear RGB
    Choice,   // std::string, one of ParamSpec::choices
    Shape,    // glint::Shape
};
std::string_view paramKindName(ParamKind kind);   // "number", "vec3", "color", "choice", "shape"

// The value of one parameter; the alternative in use follows ParamSpec::kind
// (Vec3 and Color both hold a dvec3).
using ParamValue = std::variant<double, glm::dvec3, std::string, Shape>;

struct ParamSpec {
    std::string name;
    ParamKind kind = ParamKind::Number;
    // Value used when the node doesn't set the parameter. Absent: the parameter is
    // optional and its consumer supplies a default (guide_sphere's centre).
    std::optional<ParamValue> defaultValue;
    std::optional<double> min;   // inclusive; Number and every component of Vec3/Color
    std::optional<double> max;
    std::vector<std::string> choices;   // Choice only
    std::string description;
    // How editors show it (the inspector, the curve editor, `glint nodes`): a display name
    // (empty: the name), the range of its slider where that is narrower than [min, max]
    // or where min/max are open, its unit ("deg", "v units"), and its curve's colour
    // (0xRRGGBB; absent: one derived from the channel name).
    std::string displayName;
    std::optional<double> uiMin;
    std::optional<double> uiMax;
    std::string unit;
    std::optional<std::uint32_t> curveColor;
};

// One reason a value doesn't fit its spec. `where` continues the parameter's path in
// preset terms: "" (the value), "[1]" (a component), "[0].points[3]" (a shape point).
struct ParamProblem {
    std::string where;
    std::string message;
};

// Every reason `value` isn't acceptable for `spec` (wrong alternative, non-finite, out of
// range, unknown choice, shape limits); empty when it is.
std::vector<ParamProblem> checkParamValue(const ParamSpec& spec, const ParamValue& value);

// The problem of one scalar of a parameter, if any, by the same rules as checkParamValue:
// a number or a vector/colour component, or for a shape field 0 (u), 1 (v) or 2 (weight)
// of a control point. For values that change alone (a curve's key, a frame) without
// checking the whole parameter again.
std::optional<std::string> checkParamScalar(const ParamSpec& spec, double value, int pointField = -1);

// The shortest decimal text that reads back as exactly `x`; integral values without a
// fraction ("1", not "1.0"), except -0 ("-0.0"). Not for non-finite values.
std::string formatNumber(double x);

// A short text form of a value for listings: 0.004, [1, 0.96, 0.88], add, "2 outlines".
std::string formatParamValue(const ParamValue& value);

// ---------------------------------------------------------------------------------------
// Values on the wires, and what an evaluation function sees

// A guide sphere's composed layers (a Cubemap output), with the node it came from.
struct SphereValue {
    std::string node;
    SphereSpec spec;
};

// The step III result (a Shading output): the shading parameters and the sphere they
// look up.
struct ShadingValue {
    std::string node;
    ShadingSpec spec;
    SphereValue sphere;
};

// The value of an output port; the alternative follows the port's type: Layer ->
// LayerSpec, Cubemap -> SphereValue, Shading -> ShadingValue.
using NodeValue = std::variant<LayerSpec, SphereValue, ShadingValue>;
PortType portTypeOf(const NodeValue& value);

struct Node;
class NodeEval;

// What a node type's evaluation function gets: the node's parameters at the evaluated
// time (static values with their curves applied, each checked against its spec), its
// inputs evaluated upstream, and a way to fail that names the node. Implemented by the
// evaluator (glint/graph/evaluate.hpp).
class NodeEval {
public:
    virtual ~NodeEval() = default;
    virtual const Node& node() const = 0;
    virtual double frame() const = 0;
    // A parameter's value at this time: the kinds are those of its ParamSpec.
    virtual double number(std::string_view param) const = 0;
    virtual glm::dvec3 vector(std::string_view param) const = 0;   // Vec3 and Color
    virtual const std::string& choice(std::string_view param) const = 0;
    virtual const Shape& shape(std::string_view param) const = 0;
    // A parameter without a default that the node doesn't set (and that isn't animated).
    virtual bool has(std::string_view param) const = 0;
    // The values of the nodes connected to an input, in order. input() wants exactly one
    // connection and fails naming the input otherwise.
    virtual std::vector<NodeValue> inputs(std::string_view port) const = 0;
    NodeValue input(std::string_view port) const;
    // The mesh-derived default O, if the caller gave one.
    virtual std::optional<glm::dvec3> defaultOrigin() const = 0;
    // Stops the evaluation: "type 'id': why" at nodes[i], or at the parameter's place
    // (nodes[i].params.p, or nodes[i].animation.p when that channel is animated).
    [[noreturn]] virtual void fail(const std::string& why) const = 0;
    [[noreturn]] virtual void failParam(std::string_view param, const std::string& why) const = 0;
    // Whether a channel ("alpha_view", "color.r") of the node has a curve.
    virtual bool animated(std::string_view channel) const = 0;
};

// A node type's behaviour: the value of one of its output ports.
using EvaluateFn = std::function<NodeValue(const NodeEval& node, std::string_view output)>;

// ---------------------------------------------------------------------------------------
// Node types

struct NodeType {
    std::string name;          // registry key and the "type" written in presets
    std::string displayName;
    std::string category;
    std::string description;
    std::vector<PortSpec> inputs;
    std::vector<PortSpec> outputs;
    std::vector<ParamSpec> params;
    // Pairs (a, b) of Number parameters that must satisfy a <= b (dv_min <= dv_max).
    std::vector<std::pair<std::string, std::string>> orderedParams;
    // Its behaviour (required): computes an output from the parameters and inputs.
    EvaluateFn evaluate;

    const ParamSpec* param(std::string_view n) const;
    const PortSpec* input(std::string_view n) const;
    const PortSpec* output(std::string_view n) const;
};

// String-keyed, in registration order. References returned by find() stay valid while
// the registry lives (registering more types doesn't move them). Not thread-safe for
// registration; register at start-up.
class NodeTypeRegistry {
public:
    // Adds a type; throws std::invalid_argument if the name is empty, taken, or the type
    // is malformed (duplicate port/param names, a default that fails its own spec).
    const NodeType& registerType(NodeType type);

    const NodeType* find(std::string_view name) const;
    const std::deque<NodeType>& types() const { return types_; }
    std::vector<std::string> names() const;

private:
    std::deque<NodeType> types_;
};

// The process-wide registry holding the built-in types; registerType() on it adds more.
NodeTypeRegistry& builtinNodeTypes();

// A fresh registry with only the built-in types (for tests and isolated documents).
NodeTypeRegistry makeBuiltinRegistry();

// Names of the built-in types.
namespace node_types {
inline constexpr std::string_view kHighlight = "highlight";
inline constexpr std::string_view kGuideSphere = "guide_sphere";
inline constexpr std::string_view kToonShading = "toon_shading";
// Layer -> Layer shape operations (docs/operations.md).
inline constexpr std::string_view kTranslate = "translate";
inline constexpr std::string_view kRotate = "rotate";
inline constexpr std::string_view kScale = "scale";
inline constexpr std::string_view kSplit = "split";
inline constexpr std::string_view kSquare = "square";
}  // namespace node_types

// Helpers for defining types (core/src/graph/builtin_nodes.cpp shows them in use).
ParamSpec numberParam(std::string name, double def, std::optional<double> min, std::optional<double> max,
                      std::string description);
ParamSpec colorParam(std::string name, glm::dvec3 def, std::string description);
ParamSpec choiceParam(std::string name, std::string def, std::vector<std::string> choices, std::string description);
ParamSpec shapeParam(std::string name, std::string description);
// The same spec with editor metadata set (ParamSpec::displayName, uiMin/uiMax, unit,
// curveColor); `unit` empty and the colour absent leave them unset.
ParamSpec withUi(ParamSpec spec, std::string displayName, std::optional<double> uiMin = std::nullopt,
                 std::optional<double> uiMax = std::nullopt, std::string unit = {},
                 std::optional<std::uint32_t> curveColor = std::nullopt);

// The name editors show for a parameter: its displayName, else its name.
std::string_view displayNameOf(const ParamSpec& spec);

}  // namespace glint
