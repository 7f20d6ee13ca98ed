#pragma once
// Poses of a highlight layer (docs/studio.md, "Poses and Fit"; docs/presets.md, "Poses"):
// "from this camera, with this light, the spot of the ring I grabbed sits here on the
// hair". The Studio records one per drag of its Pose tool; fitPoses
// (glint/graph/pose_fit.hpp) solves the layer's α_v, α_l, β_v, β_l from them, and
// `glint fit` does the same from the saved preset.
//
// A pose is kept in the terms the method's step I uses, model-local like the evaluated
// scene: the eye and the light of that view, the frame it was posed at (for the guide
// sphere's centre O and the layer's operations then), the grabbed spot in the layer's
// drawn shape (`anchor`: canvas (u, v) where the shape is drawn, at zero shift) and
// where on the guide sphere's canvas it should be (`target`). So a pose says the layer's
// shift there should be (du, dv) = target - anchor (u modulo one turn).

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "glint/math/angles.hpp"

namespace glint {

namespace limits {
inline constexpr std::size_t kMaxPosesPerLayer = 256;
inline constexpr double kMaxPoseWeight = 1000.0;
}  // namespace limits

// The version of the "poses" object this Glint reads and writes. A preset's poses carry
// their own version, apart from the preset's: a reader meets a later one, keeps it as it
// was read (Node::foreignPoses) and writes it back unchanged, so the preset still loads.
inline constexpr int kPoseFormatVersion = 1;

struct Pose {
    double frame = 1.0;                  // when it was posed
    glm::dvec3 eye{0.0, 0.0, 5.0};       // the view's eye, model-local
    Light light = Light::directional({0.0, -1.0, -1.0});   // model-local
    glm::dvec2 anchor{0.5, 0.5};         // the grabbed spot in the drawn shape
    glm::dvec2 target{0.5, 0.5};         // where it should be on the canvas
    double weight = 1.0;                 // how much it counts in the fit, > 0
    // The point on the mesh (model-local) the target was set on, for drawing the pose on
    // the hair from other views; absent when the drag ended off the mesh.
    std::optional<glm::dvec3> surface;

    // The light compares by what its kind uses (position or direction), as Scene does.
    bool operator==(const Pose& o) const;
};

// Why a pose can't be kept (a non-finite or out-of-range value, a zero light direction,
// an eye at the same place as O is not checked here: it depends on O), else nothing.
std::optional<std::string> checkPose(const Pose& pose);

}  // namespace glint
