#pragma once
// A shape operation in one place (docs/operations.md, "An operation in one place"): each
// operation is one file in core/src/bake/operations/, holding its parameters (the node
// type the graph makes of it, the channels it animates), how they are packed for the
// rule's inverse map (core/src/rule/highlight_rule.glsl inverseOp, the one other place an
// operation is written), its forward map and bounds, and the gizmo the UV canvas draws for
// it. The registry below is made from that folder by the build (core/CMakeLists.txt), so a
// new operation is its file, its branch of the rule, Blender's node builder
// (core/src/export/templates/blender/glint_blender.py) and its docs.

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec2.hpp>

#include "glint/bake/layer_ops.hpp"
#include "glint/bake/spec.hpp"

namespace glint {

// One parameter of an operation: the node parameter (and animation channel) `name`, its
// default and accepted range, what editors show, and where its value goes in a LayerOp.
struct OperationParam {
    std::string name;
    double value = 0.0;
    double min = 0.0, max = 0.0;
    std::string label;
    double uiMin = 0.0, uiMax = 0.0;
    std::string unit;              // empty: none
    std::uint32_t colour = 0;      // the curve editor's colour, 0xRRGGBB; 0: the editor's own
    std::string description;
    void (*set)(LayerOp&, double) = nullptr;
};

// The gizmo's lines, in the canvas's isotropic frame (x, y) = (2u, v), y up, relative to
// the pivot as drawn; `arm` (the length of the gizmo's arm in those units at the canvas's
// zoom) sizes what is not in canvas units.
enum class GizmoStyle {
    Reference,   // faint dashes (a direction to compare with)
    Axis,        // dashes (an axis through the pivot)
    Cut,         // a dark underlay with dashes over it (a line that cuts the shape)
    Edge,        // solid, in the handle's colour (where the operation's amount puts something)
    Sweep,       // solid, faint, in the gizmo's colour (how far the angle has turned)
};

struct GizmoStroke {
    GizmoStyle style = GizmoStyle::Axis;
    std::vector<glm::dvec2> points;   // a polyline
};

// What the UV canvas shows for an operation: the pivot handle and the angle knob (the
// parameters pivot_u, pivot_v and angle), one amount handle setting `amountParam`, the
// strokes and a read-out by the knob.
struct OperationGizmo {
    bool shown = false;
    std::string amountParam;                                           // empty: no amount handle
    std::string amountHint;                                            // "Drag … to set the … of %1"
    double amountSnap = 0.0;                                           // the step with snapping on
    glm::dvec2 (*amountAt)(const LayerOp&, double arm) = nullptr;      // the handle's place
    double (*amountFrom)(const LayerOp&, glm::dvec2 at, double arm) = nullptr;   // value for a handle at `at`
    std::vector<GizmoStroke> (*strokes)(const LayerOp&, double arm) = nullptr;
    std::string (*readout)(const LayerOp&) = nullptr;                  // after the angle
};

// The parameters packed for one instant: the layer's shift and the control points as the
// operations before this one left them (the square takes its rectangle from them).
struct OperationContext {
    glm::dvec2 shift{0.0};
    const std::vector<glm::dvec2>* points = nullptr;
};

struct OperationType {
    LayerOpKind kind{};             // its constant in the rule (OP_…), as an int
    std::string name;               // the node type in presets ("rotate")
    std::string displayName;
    std::string description;
    std::vector<OperationParam> params;
    // Taken within the half turn around a.x before its maps (every operation but translate;
    // docs/operations.md, "Wrap in u").
    bool aroundPivot = true;
    // (a, b) as inverseOp reads them; false when the operation changes nothing (left out).
    bool (*resolve)(const LayerOp&, const OperationContext&, ResolvedOp&) = nullptr;
    // A packing that changes nothing: what an engine package keys for an operation at rest.
    ResolvedOp identity;
    // The forward map of a point already within the half turn (inverseOp's inverse).
    glm::dvec2 (*forward)(const ResolvedOp&, glm::dvec2) = nullptr;
    // Points whose bounding box holds the image of the box with these corners, a box
    // within the half turn (forwardBox, conservative).
    void (*bound)(const ResolvedOp&, const std::array<glm::dvec2, 4>& corners, std::vector<glm::dvec2>& out) = nullptr;
    OperationGizmo gizmo;
};

// Every operation, in the order of their kinds.
const std::vector<const OperationType*>& operationTypes();
const OperationType* findOperationType(LayerOpKind kind);
const OperationType* findOperationType(std::string_view name);
// The operation of `kind`; throws std::logic_error for a kind no file defines.
const OperationType& operationType(LayerOpKind kind);

namespace operation_detail {
double unwrapNear(double u, double ref);   // the rule's unwrapNear, in double
glm::vec4 packed(double x, double y, double z, double w);
constexpr double kDegree = 3.14159265358979323846 / 180.0;
// The isotropic offset (2 (u - Pu), v - Pv) of q from the packed pivot a.xy, and back.
glm::dvec2 isoFromPivot(const ResolvedOp& op, glm::dvec2 q);
glm::dvec2 fromIso(const ResolvedOp& op, glm::dvec2 s);
// Shared parameters: the pivot's u or v, and an angle.
OperationParam pivotParam(char axis);
OperationParam angleParam(std::string description, double uiLimit, std::uint32_t colour);
// (cos, sin) of the angle, the gizmo's arm direction.
glm::dvec2 direction(double degrees);
// A gizmo read-out: `format` (printf, one double) with `value`.
std::string readoutText(const char* format, double value);
}  // namespace operation_detail

}  // namespace glint
