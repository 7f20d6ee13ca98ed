#pragma once
// What a frame of an evaluated document gives the programs that draw it (the renderer,
// glint render, glint export's shot): the sphere, the shading, the scene that drives the
// shift and the light, and the camera drawn. Everything model-local.

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "glint/bake/spec.hpp"
#include "glint/graph/evaluate.hpp"

namespace glint {

// A pinhole camera in the model-local frame, and the model transform the mesh is drawn
// through (docs/conventions.md, "The model transform"): the mesh is drawn at model * p and
// seen by the camera put into the world, (model * eye, model * target, model's linear part
// * up). A non-uniform scale stretches the mesh; the highlight stays model-local.
struct ViewCamera {
    glm::dvec3 eye{0.0, 0.0, 5.0};
    glm::dvec3 target{0.0, 0.0, 0.0};
    glm::dvec3 up{0.0, 1.0, 0.0};
    double fovYDegrees = 30.0;
    double nearPlane = 0.0;   // 0: fitted to the mesh's bounds (placed by `model`)
    double farPlane = 0.0;    // 0: fitted to the mesh's bounds (placed by `model`)
    glm::dmat4 model{1.0};    // model-local -> world (the scene's model transform)
};

// What changes from frame to frame. Everything model-local.
struct FrameInputs {
    SphereSpec sphere;      // O and the highlight layers
    ShadingSpec shading;    // gamma, toon colours, base colour
    SceneSpec scene;        // eye and light that drive du, dv and the diffuse light
    ViewCamera camera;      // the view drawn (usually its eye is scene.eye)
};

// The inputs of an evaluated document: the camera looks from the scene's eye at its
// target (or at O when the scene has none), with the scene's up vector; the mesh is drawn
// through the scene's model transform (ViewCamera::model).
FrameInputs frameInputs(const Evaluated& evaluated, double fovYDegrees = 30.0);

}  // namespace glint
