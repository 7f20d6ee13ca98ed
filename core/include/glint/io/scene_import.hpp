#pragma once
// The shot's 3D scene data, imported from a glTF 2.0 / GLB file (Blender, Maya) with
// Assimp and sampled per frame: a camera, a light, and the world transform of one node
// (the character's root or head bone), all in WORLD space. The document turns these
// into its scene tracks; evaluation brings camera and light into the model-local frame
// through the inverse of the node's transform (DESIGN.md section 1).

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "glint/error.hpp"
#include "glint/io/asset_access.hpp"
#include "glint/math/angles.hpp"

namespace glint {

// Frame f is sampled at
//     t(f) = startTime + (f - startFrame) / fps          seconds of the file's timeline
// whatever frames are asked for, so a frame maps to the same time in every chunk of a
// sequence (docs/scene-import.md, "Frames and time").
struct SceneImportOptions {
    std::string camera;      // camera name; empty = the first camera in the file
    std::string light;       // light name; empty = the first light (none is fine)
    std::string node;        // node whose world transform is the model frame; empty = identity
    int firstFrame = 1;      // frames to sample, inclusive
    int lastFrame = 1;
    double fps = 24.0;       // the document's frame rate
    double startFrame = 1.0; // the frame that startTime maps to
    std::optional<double> startTime;  // seconds in the file's timeline that startFrame maps
                                      // to; unset = the start of the animation (its earliest
                                      // key among the channels used)
    std::string animation;   // only this glTF animation; empty = for each node, the first
                             // animation in the file that animates it
    // Also sample every frame of the shot's keyed range (shotFirstFrame..shotLastFrame), so
    // that what is derived from neighbouring samples (the unwrapped Euler angles of the
    // model transform) is the same whatever range was asked for: chunks of a bake then
    // equal the whole bake byte for byte.
    bool wholeShot = false;
    AssetAccess assets;      // folders besides the file's own that its buffers may be in
};

struct SceneSample {
    int frame = 1;
    glm::dvec3 eye{0.0, 0.0, 5.0};      // camera position, world
    glm::dvec3 target{0.0, 0.0, 0.0};   // a point the camera looks at (eye + view direction), world
    glm::dvec3 up{0.0, 1.0, 0.0};       // camera up, world
    std::optional<Light> light;         // world; absent when the file has none
    glm::dmat4 model{1.0};              // the chosen node's world transform (model-local -> world)
};

// The lens and clip planes of the shot's camera: glTF "perspective" (yfov, aspectRatio,
// znear, zfar), or for other formats what Assimp gives (FBX: the field of view from the
// focal length and film size).
struct CameraLens {
    double fovYDegrees = 30.0;         // vertical field of view
    std::optional<double> aspect;      // width / height, when the file gives it
    std::optional<double> nearPlane;   // when the file gives them
    std::optional<double> farPlane;
};

struct ImportedScene {
    std::string cameraName, lightName, nodeName;   // what was picked (names as in the file)
    std::optional<CameraLens> lens;                // the camera's lens; absent for an orthographic camera
    std::vector<SceneSample> samples;              // one per frame, firstFrame..lastFrame
                                                   // (widened to the shot's with wholeShot)
    std::vector<std::string> animations;           // the animations whose channels were used
    double animationStart = 0.0;                   // seconds: earliest / latest key of the
    double animationEnd = 0.0;                     // channels used (0, 0 when static)
    double startTime = 0.0;                        // seconds that startFrame was sampled at
    int shotFirstFrame = 1, shotLastFrame = 1;     // the frames of the earliest and latest
                                                   // key (rounded out); startFrame when static
    double keySpacing = 0.0;                       // seconds: the smallest gap between two
                                                   // keys of a channel (0 when static)
    // Problems that do not stop the import: keys that fall between frames (the shot's
    // frame rate differs from `fps`), frames asked for outside the shot's keyed range.
    std::vector<Diagnostic> warnings;
};

// Throws InputError naming the file and what is wrong (unreadable file, no camera,
// unknown camera/light/node name — listing the names the file has). The file is checked
// before Assimp reads it (docs/security.md): size, content, the glTF pre-scan with its
// JSON path on error, and buffers only from files the asset rules allow.
ImportedScene importScene(const std::filesystem::path& file, const SceneImportOptions& options);

}  // namespace glint
