#include "glint/graph/frame_inputs.hpp"

namespace glint {

FrameInputs frameInputs(const Evaluated& evaluated, double fovYDegrees) {
    FrameInputs f;
    f.sphere = evaluated.sphere;
    f.shading = evaluated.shading;
    f.scene = evaluated.scene;
    f.camera.eye = evaluated.sceneState.eye;
    f.camera.target = evaluated.sceneState.target.value_or(evaluated.sphere.origin);
    f.camera.up = evaluated.sceneState.up;
    f.camera.fovYDegrees = fovYDegrees;
    f.camera.model = evaluated.sceneState.model;
    return f;
}

}  // namespace glint
