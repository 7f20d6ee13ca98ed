#pragma once
// glint render's options and their checked inputs, shared by `glint render` and
// `glint farm plan render` (which plans renders with the same options: one definition of
// each option).

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "commands.hpp"
#include "glint/error.hpp"
#include "glint/graph/character_rig.hpp"
#include "glint/graph/document.hpp"
#include "glint/io/mesh.hpp"
#include "glint/render/renderer.hpp"

namespace CLI {
class App;
}

namespace glint::cli {

// The group of the options that shape a render's images (every option of
// addRenderOptions); glint farm forwards the ones given to each chunk's command.
inline constexpr const char* kRenderOptionGroup = "Render options";

// --out, --mesh, --submesh, --size, --turntable(-frames), --orbit, --camera, --fit,
// --light(-dir), --gamma, --scene*, --asset-path, --lookup, --view, --cube-size,
// --samples, --fov, --no-outline, --guide-sphere: all but the preset, the frames and how
// the run reports (--resume, --progress, -q, --manifest).
void addRenderOptions(CLI::App* command, RenderArgs& args, bool outRequired = true);

struct RenderSetup {
    Document doc;                           // the preset, with --scene's tracks applied
    std::vector<int> frames;
    std::vector<std::string> files;         // the image of each frame
    std::vector<std::filesystem::path> folders;   // their folders (created)
    int width = 0, height = 0;
    std::filesystem::path meshPath;
    std::shared_ptr<const Character> character;   // the mesh file: meshes, skins, animation
    std::shared_ptr<const CharacterRig> rig;      // its head, front, hair and clock
    const MeshData* mesh = nullptr;               // character->mesh
    std::vector<std::size_t> highlight;           // the hair sub-meshes; empty: all
    bool deform = false;                          // drawn with inputs[i].deformation
    render::HighlightLookup lookup = render::HighlightLookup::CubeMap;
    render::DebugView view = render::DebugView::Final;
    std::optional<glm::dvec3> background;   // --background
    std::vector<render::FrameInputs> inputs;   // every frame's, evaluated
    std::vector<Diagnostic> warnings;       // the shot's timing warnings
    std::vector<std::string> notes;         // the automatic choices made (head, front, hair), to print
};

// Every option checked, the preset, mesh and shot loaded and every frame evaluated:
// throws InputError naming the option or the place in the file; creates the output
// folders, writes no image and needs no GL context.
RenderSetup prepareRender(const RenderArgs& args);

}  // namespace glint::cli
