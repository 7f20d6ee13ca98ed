#pragma once
// Evaluating a document into the plain values the baker and renderer take
// (glint/bake/spec.hpp).
//
// Which node: the output rule (outputNodes below). Each node is evaluated by its type's
// evaluation function, its inputs first: a guide_sphere composes the layers on its
// `layers` input in order, each one a highlight passed through the operation nodes
// between it and the sphere (docs/operations.md).
//
// Time: every parameter is evaluated at EvalContext::frame (fractional frames are fine):
// its static value where it isn't animated, else with its channels' curves applied
// (docs/animation.md). A value that fails its parameter's spec at that frame (gamma
// outside [0, 1], dv_min > dv_max, a negative colour component, ...) is rejected with an
// InputError naming the node, the channel and the frame
// (where = "nodes[i].animation.<channel>"). The scene tracks are evaluated at the same
// frame and brought into the model-local frame (glint/graph/scene.hpp).

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "glint/bake/spec.hpp"
#include "glint/error.hpp"
#include "glint/graph/document.hpp"
#include "glint/graph/scene.hpp"

namespace glint {

// A model frame that moves by itself: a character's head bone (glint/graph/character_rig.hpp).
// model -> world at a (fractional) frame.
class ModelFrameSource {
public:
    virtual ~ModelFrameSource() = default;
    virtual glm::dmat4 modelAt(double frame) const = 0;
};

struct EvalContext {
    // O for a guide_sphere whose `center` isn't set: the bounding-box centre of the
    // preset's mesh, which the caller loads. Without it such a sphere can't evaluate.
    std::optional<glm::dvec3> defaultOrigin;
    // Named in diagnostics (the preset's path, as the user gave it).
    std::string file;
    // The time to evaluate at, in frames (fractional allowed); absent: the document's frame.
    std::optional<double> frame;
    // When set, the model frame at each frame (the scene's `model` transform and its curves
    // are not used): the head bone of the character the document is drawn on.
    std::shared_ptr<const ModelFrameSource> modelFrame;
};

struct Evaluated {
    std::string sphereNode;                  // id of the guide_sphere evaluated
    std::optional<std::string> shadingNode;  // id of the toon_shading, if one was used
    SphereSpec sphere;
    ShadingSpec shading;
    SceneSpec scene;          // eye and light, model-local, at `frame`
    double frame = 1.0;       // the time evaluated
    SceneState sceneState;    // the whole scene at `frame`: world and model-local
};

// The output rule, in one place for evaluate(), presets, the Studio and the CLI: the
// document's `output` if set (a node that gives a Shading or a Cubemap: toon_shading,
// guide_sphere), else its only node giving a Shading, else its only node giving a
// Cubemap. `sphere` is the guide sphere the output shows: the output itself, or the node
// connected to the shading node's cubemap input (absent while that isn't connected).
struct OutputNodes {
    std::string output;
    std::optional<std::string> shading;
    std::optional<std::string> sphere;
};
// Throws InputError (where "output", "nodes[i]" or "") when no node is the output.
OutputNodes outputNodes(const Document& doc, const std::string& file = {});
// The same without the reason.
std::optional<OutputNodes> findOutputNodes(const Document& doc);
// Whether a node of this type can be a document's output.
bool canBeOutput(const NodeType& type);

// The node a layer starts from: `id` itself, or for a node with a layer input (an
// operation) the node upstream of its first layer input, followed to a node without one
// (a highlight). Absent when the chain is unconnected or `id` is no node.
std::optional<std::string> layerSourceOf(const Document& doc, std::string_view id);

// Evaluation is generic over the registry: each node is evaluated by its type's
// NodeType::evaluate, its inputs first (glint/graph/node_type.hpp).
// Throws InputError naming the node (where = "nodes[i]", message "type 'id': why").
Evaluated evaluate(const Document& doc, const EvalContext& ctx = {});

// One guide_sphere node by id, with its layers.
SphereSpec evaluateSphere(const Document& doc, std::string_view sphereId,
                          const EvalContext& ctx = {});

// Every problem that would stop evaluate() or the evaluation of any guide_sphere node,
// each once; empty when the document evaluates.
std::vector<Diagnostic> checkEvaluable(const Document& doc, const EvalContext& ctx = {});

// Every problem evaluate() would meet at the document's frame or at any whole frame of
// [first, last], the first one of each place: checkEvaluable, then at each frame only
// what changes with time (the animated channels against their parameters' rules, the
// ordered pairs such as dv_min <= dv_max, the scene, the highlights' drawn span), at a
// cost per frame that grows with the number of curves, not with the shapes. Ranges over
// limits::kMaxFrameRangeLength frames are refused (where = "frame_range").
std::vector<Diagnostic> checkFrames(const Document& doc, const EvalContext& ctx, int first, int last);

}  // namespace glint
