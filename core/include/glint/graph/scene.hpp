#pragma once
// The scene tracks: camera, light and model (head-bone) transform over time, their
// evaluation at a (fractional) frame into the model-local frame, and the import of
// sampled world-space scene data (docs/animation.md, "Scene tracks").
//
// World -> model-local: the eye and a point light's position go through the inverse of
// the model matrix M (an affine map); a directional light's direction goes through the
// inverse of M's linear part and is renormalised; so is the camera's up.

#include <optional>
#include <string>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "glint/graph/document.hpp"
#include "glint/io/scene_import.hpp"
#include "glint/math/angles.hpp"

namespace glint {

// M = T * Rz * Ry * Rx * S (rotation in degrees).
glm::dmat4 modelMatrix(const ModelTransform& t);
// R = Rz * Ry * Rx for Euler angles in degrees.
glm::dmat3 eulerXyzMatrix(const glm::dvec3& degrees);

// Translation, Euler XYZ rotation (degrees; y in [-90, 90]) and per-axis scale of an
// affine matrix without shear (a mirror gives a negative x scale). Throws InputError
// (where = `where`) when the last row isn't (0, 0, 0, 1), a scale is 0, or the columns of
// the linear part are not orthogonal within `shearTolerance` (cosine of their angle).
ModelTransform decomposeModelMatrix(const glm::dmat4& m, const std::string& where = {},
                                    double shearTolerance = 1e-6);

// eye = target + distance * (cos(el) sin(az), sin(el), cos(el) cos(az)), angles in degrees.
glm::dvec3 orbitEye(const glm::dvec3& target, const Orbit& orbit);

// The scene at one frame.
struct SceneState {
    double frame = 1.0;
    Scene scene;                            // the static fields with every curve applied
    glm::dmat4 model{1.0};                  // model-local -> world
    // World space.
    glm::dvec3 worldEye{0.0, 0.0, 5.0};
    Light worldLight;
    // Model-local (what the method uses).
    glm::dvec3 eye{0.0, 0.0, 5.0};
    Light light;
    std::optional<glm::dvec3> target;       // the camera target, if the scene has one
    glm::dvec3 up{0.0, 1.0, 0.0};           // unit
};

// Applies the scene curves at `frame` and brings camera and light into the model-local
// frame. Throws InputError (file = `file`, where = "scene.animation.<channel>" or the
// static field) for values that don't work at that frame: a zero light direction, an
// orbit distance <= 0, a zero scale, a non-finite value.
SceneState evaluateScene(const Scene& scene, double frame, const std::string& file = {});

// How a shot's time maps to the document's frames, for every command that imports one
// (glint bake / render / import-scene, Studio's export): fps is the document's; without
// `frameOffset` the shot's earliest key is the document's first frame (frameRange().start),
// with it the file's time t is frame t * fps + frameOffset (0: the file's own frame
// numbering, as Blender writes key times = frame / fps). docs/scene-import.md, "Frames and time".
void setShotTiming(SceneImportOptions& options, const Document& doc, std::optional<double> frameOffset);

// Writes imported per-frame samples into the scene tracks: one Linear key per sample frame
// for every component of camera.eye / camera.target / camera.up (the camera becomes an
// eye/target/up camera), of the light (when the samples have one; its type is the first
// sample's, and all samples must agree), and of the model translation, rotation (Euler XYZ
// degrees, unwrapped between frames so no step exceeds 180) and scale decomposed from each
// sample's `model` matrix. The static fields take the first sample's values, the frame
// range becomes [first, last] sample frame and `frame` the first one. fps is left as it is
// (the caller sets it from the import options). Earlier curves of those channels are
// replaced. Throws InputError for no samples, repeated frames, a light that comes and goes
// or changes type, and a model matrix with shear (naming the frame).
void applyImportedScene(Document& doc, const ImportedScene& imported);

// How many frames applyImportedScene may sample into `doc` so that the preset still fits
// in limits::kMaxPresetFileBytes when saved (and Glint reads it back): the import writes
// 21 curves of one key per frame (camera eye, target and up, the light, the model
// translation, rotation and scale), so the bound is the room the rest of the preset
// leaves, divided by 21 keys as the preset writer prints them at their longest (a frame
// of 10 digits, a value of 17 significant digits and an exponent). At most
// limits::kMaxFrameRangeLength. `glint import-scene` refuses a longer --frames range
// before it samples the shot (docs/security.md).
int maxImportedSceneFrames(const Document& doc);

}  // namespace glint
