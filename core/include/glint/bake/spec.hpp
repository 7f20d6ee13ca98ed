#pragma once
// What the baker needs to know about one guide sphere and its highlight layers at one
// instant. The document (glint/graph) evaluates to these plain values.

#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "glint/math/angles.hpp"
#include "glint/math/shading.hpp"
#include "glint/shape/shape.hpp"

namespace glint {

// One shape operation applied to a layer after its shift (docs/operations.md): the
// operation nodes between a highlight and the guide sphere evaluate to these, in order
// from the highlight towards the sphere. Pivots are in canvas (u, v) where the shape is
// drawn; they travel with the layer's shift (du, dv). Angles in degrees, counter-clockwise
// on the canvas, measured in its isotropic frame (2u, v). Which fields an operation reads,
// and what they mean for it, is in its own file (core/src/bake/operations/,
// glint/bake/operation.hpp).
//
// An operation's kind is its constant in the rule (core/src/rule/highlight_rule.glsl,
// OP_...); the names below are the first ones, for code that builds operations directly.
enum class LayerOpKind : int { Translate = 0, Rotate = 1, Scale = 2, Split = 3, Square = 4 };

struct LayerOp {
    LayerOpKind kind = LayerOpKind::Translate;
    glm::dvec2 offset{0.0, 0.0};   // an offset (translate's (du, dv))
    glm::dvec2 pivot{0.5, 0.5};    // the pivot, where the shape is drawn
    double angle = 0.0;            // an angle: a turn, an axis or a line's direction
    double scale = 1.0;            // a factor (scale's, along its axis; > 0)
    double gap = 0.0;              // a distance in v units (split's gap)
    double amount = 0.0;           // an amount (square's: 0 the shape, 1 its rectangle)
    std::string node;              // the node it came from, for messages

    bool operator==(const LayerOp&) const = default;
};

struct LayerSpec {
    std::string name;              // the node id it came from, for messages
    Shape shape;
    MotionParams motion;
    glm::dvec3 color{1.0, 1.0, 1.0};
    double intensity = 1.0;
    double softness = 0.0;         // feather width in v units (see MaskOptions)
    BlendMode blend = BlendMode::Add;
    std::vector<LayerOp> ops;      // applied in order after the shift
};

// One guide sphere with the layers composed onto it, in order.
struct SphereSpec {
    glm::dvec3 origin{0.0, 0.0, 0.0};   // O, model-local
    std::vector<LayerSpec> layers;
};

// The mode the sphere's composed map is put on the surface with (the rule's glintApplyMap).
inline BlendMode mapBlendMode(const SphereSpec& sphere) {
    std::vector<BlendMode> modes;
    modes.reserve(sphere.layers.size());
    for (const LayerSpec& l : sphere.layers) modes.push_back(l.blend);
    return mapBlendMode(modes);
}

// Camera eye and light in the model-local frame.
struct SceneSpec {
    glm::dvec3 eye{0.0, 0.0, 5.0};
    Light light = Light::directional({0.0, -1.0, -1.0});
};

// Shading parameters of step III.
struct ShadingSpec {
    double gamma = 1.0;
    ToonParams toon;
    glm::dvec3 baseColor{1.0, 1.0, 1.0};
};

}  // namespace glint
