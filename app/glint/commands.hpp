#pragma once
// The subcommands of the `glint` CLI: option structs, CLI11 wiring and their runners.

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace glint::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;   // the input was fine, the work failed
inline constexpr int kExitUsage = 2;     // bad usage or bad input

// Ctrl-C or SIGTERM stopped a bake between two images.
struct Interrupted : std::runtime_error {
    using std::runtime_error::runtime_error;
};

struct BakeArgs {
    std::string preset;
    int size = 256;
    std::string out;
    std::string camera;     // "X,Y,Z", model-local eye
    std::string light;      // "X,Y,Z", model-local point light position
    std::string lightDir;   // "X,Y,Z", direction a directional light travels
    std::optional<int> frame;
    std::string frames;     // OIIO-style range: 1-240, 1-240x2, 1,5,10-20
    std::string layout;     // faces | exr-cube | hcross | vcross | row | latlong
    bool resume = false;    // skip frames whose files all exist
    std::string progress = "auto";   // auto | line | text | json | none (progress.hpp)
    std::string scene;      // glTF/GLB with the shot's camera, light and head node
    std::string sceneCamera, sceneLight, sceneNode;
    std::optional<double> sceneFrameOffset;   // file time t is frame t * fps + offset
    std::vector<std::string> assetPaths;   // --asset-path: more folders the shot's and mesh's files may be in
    int threads = 0;
    std::string format;     // png | exr | tif; default from the pattern's extension
    std::string depth;      // 8 | 16 | half | float
    std::string color;      // srgb | linear
    std::string pngCompression;   // fast | default | small
    std::string latlong;    // optional lat-long image (data: RGBA, OpenEXR orientation)
    std::string preview;    // optional opaque lat-long picture for people
    std::string node;       // guide_sphere node to bake
    int maskHeight = 0;
    bool quiet = false;
    std::string manifest;   // JSON manifest written when the bake is complete
};

struct RenderArgs {
    std::string preset;
    std::string out;
    std::string mesh;       // default: the preset's mesh
    std::string submesh;    // highlight on this sub-mesh only
    std::string head;       // the head joint (default: the preset's scene.head, a VRM's humanoid head)
    std::string hair;       // glob patterns of the hair sub-meshes (default: scene.hair, names containing "hair")
    std::string front;      // the head frame's front axis (default: scene.front, +Z, -Z for VRM 0.x)
    std::string animation;  // the mesh file's animation to play (default: each node's first)
    std::string size;       // WxH
    std::optional<int> frame;
    std::string frames;
    bool turntable = false;
    std::string turntableFrames;   // the frames one turn spans (default: those rendered)
    bool fit = false;       // frame the whole mesh
    std::string orbit;      // AZ,EL[,DIST]
    std::string camera, light, lightDir;
    std::optional<double> gamma;
    std::string scene, sceneCamera, sceneLight, sceneNode;
    std::optional<double> sceneFrameOffset;
    std::vector<std::string> assetPaths;   // --asset-path
    std::string lookup;     // cube | direct
    std::string view;       // final | highlight | diffuse | normals | pseudonormals | blended
    int cubeSize = 512;
    int samples = 4;
    std::optional<double> fov;   // default: the shot camera's lens, else 30
    std::string background;   // R,G,B linear (default: RenderSettings::background)
    bool noOutline = false;
    bool guideSphere = false;
    bool resume = false;
    std::string progress = "auto";
    bool quiet = false;
    std::string manifest;   // write a manifest (docs/farm.md) when every frame is done
};

struct ImportSceneArgs {
    std::string preset;
    std::string scene;
    std::string out;
    std::string camera, light, node;
    std::string frames;    // default: the preset's frame range
    std::optional<double> frameOffset;   // file time t is frame t * fps + offset
    std::vector<std::string> assetPaths;   // --asset-path
};

// glint farm plan | submit | verify (docs/farm.md).
struct FarmArgs {
    std::string action;       // plan, plan-render, submit or verify (the subcommand given)
    // plan
    BakeArgs bake;            // the bake of the whole shot: PRESET, --frames and bake options
    RenderArgs render;        // plan render: the render of the whole shot
    int chunk = 0;            // frames per chunk
    std::string name;         // job name; default: the preset's file stem
    std::string planOut;      // --plan FILE: write the plan (JSON) there
    bool json = false;        // print the plan (or the verify report) as JSON on stdout
    std::vector<std::string> optionArgv;   // the bake or render options as given (argv, paths absolute)
    // submit / verify
    std::string plan;         // the plan file
    std::string scheduler;    // slurm | opencue | flamenco
    std::string frames;       // submit only the chunks holding these frames
    std::string partition, timeLimit, dependency, logDir, script;
    int cpusPerTask = 0;
    int maxRunning = 0;       // array tasks at once (%N); 0: no limit
    bool dryRun = false, hold = false, wait = false;
    std::string maxPending;   // --max-pending: with --wait, the longest a task may stay pending (90s, 10m, 2h)
    bool deleteBad = false;   // verify: remove present but bad files so a resubmit rebakes them
};

// glint fit (docs/cli.md).
struct FitArgs {
    std::string preset;
    std::string layer;
    std::string write;                 // the preset with the fitted weights
    bool pointWeights = false;
    std::vector<std::string> hold;     // weights kept: alpha_view, ...
    std::optional<double> frame;
    bool json = false;
    std::vector<std::string> assetPaths;
};

struct ValidateArgs {
    std::vector<std::string> presets;
};

struct NodesArgs {
    bool json = false;
};

// glint export (docs/engines.md).
struct ExportArgs {
    std::string preset;
    std::string target;     // godot | blender | three | hlsl | glsl
    std::string out;        // the package folder
    std::string frames;     // default: the preset's frame
    std::string mode;       // direct (default) | baked
    int cubeSize = 256;     // baked: face size
    int maskSize = 256;     // mask height H (W = 2H)
    double fov = 30.0;      // the example scene's vertical field of view
    bool force = false;
    std::vector<std::string> assetPaths;
    bool quiet = false;
};

void addBakeCommand(CLI::App& app, BakeArgs& args);
void addFarmCommand(CLI::App& app, FarmArgs& args);
void addValidateCommand(CLI::App& app, ValidateArgs& args);
void addRenderCommand(CLI::App& app, RenderArgs& args);
void addImportSceneCommand(CLI::App& app, ImportSceneArgs& args);
void addNodesCommand(CLI::App& app, NodesArgs& args);
void addExportCommand(CLI::App& app, ExportArgs& args);
void addFitCommand(CLI::App& app, FitArgs& args);

int runBake(const BakeArgs& args);
int runFarm(const FarmArgs& args);
int runValidate(const ValidateArgs& args);
int runRender(const RenderArgs& args);
int runImportScene(const ImportSceneArgs& args);
int runNodes(const NodesArgs& args);
int runExport(const ExportArgs& args);
int runFit(const FitArgs& args);

}  // namespace glint::cli
