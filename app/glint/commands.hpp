#pragma once
// The subcommands of the `glint` CLI: option structs, CLI11 wiring and their runners.

#include <optional>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace glint::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;   // the input was fine, the work failed
inline constexpr int kExitUsage = 2;     // bad usage or bad input

struct BakeArgs {
    std::string preset;
    int size = 256;
    std::string out;
    std::string camera;     // "X,Y,Z", model-local eye
    std::string light;      // "X,Y,Z", model-local point light position
    std::string lightDir;   // "X,Y,Z", direction a directional light travels
    std::optional<int> frame;
    int threads = 0;
    std::string format;     // png | exr | tif; default from the pattern's extension
    std::string depth;      // 8 | 16 | half | float
    std::string color;      // srgb | linear
    std::string latlong;    // optional lat-long image (data: RGBA, OpenEXR orientation)
    std::string preview;    // optional opaque lat-long picture for people
    std::string node;       // guide_sphere node to bake
    int maskHeight = 0;
    bool quiet = false;
};

struct ValidateArgs {
    std::vector<std::string> presets;
};

struct NodesArgs {
    bool json = false;
};

void addBakeCommand(CLI::App& app, BakeArgs& args);
void addValidateCommand(CLI::App& app, ValidateArgs& args);
void addNodesCommand(CLI::App& app, NodesArgs& args);

int runBake(const BakeArgs& args);
int runValidate(const ValidateArgs& args);
int runNodes(const NodesArgs& args);

}  // namespace glint::cli
