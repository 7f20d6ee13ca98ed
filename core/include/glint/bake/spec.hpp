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

struct LayerSpec {
    std::string name;              // the node id it came from, for messages
    Shape shape;
    MotionParams motion;
    glm::dvec3 color{1.0, 1.0, 1.0};
    double intensity = 1.0;
    double softness = 0.0;         // feather width in v units (see MaskOptions)
    BlendMode blend = BlendMode::Add;
};

// One guide sphere with the layers composed onto it, in order.
struct SphereSpec {
    glm::dvec3 origin{0.0, 0.0, 0.0};   // O, model-local
    std::vector<LayerSpec> layers;
};

// The mode the sphere's composed map is put on the surface with (applyHighlightMap).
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
