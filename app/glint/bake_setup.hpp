#pragma once
// glint bake's options and their checked job, shared by `glint bake` and `glint farm`
// (which plans bakes with the same options: one definition of each option).

#include <string>

#include "commands.hpp"
#include "glint/graph/bake_job.hpp"
#include "glint/graph/document.hpp"
#include "glint/graph/evaluate.hpp"

namespace CLI {
class App;
}

namespace glint::cli {

// The group of the options that shape a bake's images (every option of addBakeOptions);
// glint farm forwards the ones given to each chunk's command.
inline constexpr const char* kBakeOptionGroup = "Bake options";

// --size, --out, --layout, --camera, --light(-dir), --scene*, --threads, --format,
// --depth, --color, --latlong, --preview, --node, --mask-height: all but the preset, the
// frames and how the run reports (--resume, --progress, -q, --manifest). `outRequired`:
// --out is required by the parser (glint farm plan checks it itself).
void addBakeOptions(CLI::App* command, BakeArgs& args, bool outRequired = true);

struct BakeSetup {
    Document doc;
    EvalContext ctx;
    PreparedBakeJob prepared;
};

// The preset loaded and the job checked (prepareBakeJob): throws InputError naming the
// option or the preset's place; creates the output folders, writes no image.
BakeSetup prepareBake(const BakeArgs& args);

}  // namespace glint::cli
