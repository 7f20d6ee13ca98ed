#pragma once
// Helpers shared by the glint subcommands: usage errors, option parsing, output
// folders, and stopping between images on SIGINT / SIGTERM.

#include <atomic>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec3.hpp>
#include <signal.h>

#include "glint/error.hpp"
#include "glint/graph/character_rig.hpp"
#include "glint/graph/evaluate.hpp"
#include "glint/io/mesh.hpp"

namespace CLI {
class App;
}

namespace glint::cli {

// A bad option value: InputError with `where` = the option.
InputError usage(const std::string& option, const std::string& message);

// "X,Y,Z" -> three finite numbers, else usage(option, ...).
glm::dvec3 parseVec3(const std::string& text, const std::string& option);

// The options that take the shot from a glTF file, the same for bake and render:
// --scene, --scene-camera, --scene-light, --scene-node, --scene-frame-offset and
// --asset-path, in option group `group`.
struct ShotOptionTargets {
    std::string& scene;
    std::string& camera;
    std::string& light;
    std::string& node;
    std::optional<double>& frameOffset;
    std::vector<std::string>& assetPaths;
};
void addShotOptions(CLI::App* command, const std::string& group, const ShotOptionTargets& targets);

// Where `glint` keeps mesh bounding boxes (docs/meshes.md, "The bounds cache"):
// $GLINT_CACHE_DIR (set but empty: no cache), else $XDG_CACHE_HOME/glint, else
// $HOME/.cache/glint; keyed by this build's version.
MeshBoundsCache meshBoundsCache();

// The evaluation context of a preset read from `presetPath`, the one `glint bake`, `fit` and
// `export` evaluate with (and, with the command line's --head / --hair on top, `glint
// render`: characterContext of its rig). The file named in messages, and:
//  - for a character file (glTF, VRM, FBX, Collada, PMX, ...: every format Assimp reads)
//    whose head chooses the model frame (scene.head, a VRM's humanoid) or whose O is needed,
//    the character bound to the preset as glint render binds it (CharacterRig,
//    characterContext): O is the hair's bind-pose centre in the head's frame, and the head
//    is the model frame (docs/characters.md); `rig`, when given, receives that rig;
//  - for other meshes (OBJ, OFF, PLY, STL, OM), when some guide_sphere leaves its centre
//    unset, O is the centre of the mesh's bounding box (from the bounds cache when these
//    bytes were read before); the mesh is not read otherwise.
// `sceneFrameOffset` is --scene-frame-offset (the character's clock, characterClock).
// The mesh is confined (confinedMeshPath, docs/security.md).
EvalContext presetContext(const Document& doc, const std::filesystem::path& presetPath, const AssetAccess& assets,
                          std::optional<double> sceneFrameOffset = std::nullopt,
                          std::shared_ptr<const CharacterRig>* rig = nullptr);

// Whether some guide_sphere of `doc` leaves its centre unset (the default O is needed).
bool needsDefaultOrigin(const Document& doc);

// A preset read from `from` and written to `to`: its mesh path, relative to the preset's
// folder, rewritten to name the same file from `to`'s folder.
void keepMeshPath(Document& doc, const std::filesystem::path& from, const std::filesystem::path& to);

// Set by SIGINT / SIGTERM while a StopSignals is alive; work stops before its next image.
extern std::atomic<bool> gStopRequested;

class StopSignals {
public:
    StopSignals();
    ~StopSignals();
    StopSignals(const StopSignals&) = delete;
    StopSignals& operator=(const StopSignals&) = delete;

private:
    struct sigaction oldInt_ {}, oldTerm_ {};
};

}  // namespace glint::cli
