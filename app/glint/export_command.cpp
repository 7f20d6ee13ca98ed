// glint export: a package that lets a game engine's shader compute Glint's highlight
// itself (docs/engines.md), or looks up Glint's cube maps (--mode baked).
#include <filesystem>
#include <iostream>

#include <CLI/CLI.hpp>

#include "cli_support.hpp"
#include "commands.hpp"
#include "glint/bake/frame_range.hpp"
#include "glint/error.hpp"
#include "glint/export/engine_export.hpp"
#include "glint/graph/document.hpp"
#include "glint/graph/evaluate.hpp"
#include "glint/graph/node_type.hpp"
#include "glint/graph/preset.hpp"
#include "glint/io/asset_access.hpp"
#include "glint/io/mesh.hpp"

namespace fs = std::filesystem;

namespace glint::cli {

void addExportCommand(CLI::App& app, ExportArgs& a) {
    CLI::App* c = app.add_subcommand(
        "export", "Write a package (masks, shader, per-frame parameters) that computes the highlight in an engine's shader");
    c->add_option("preset", a.preset, "Preset file (JSON)")->required();
    c->add_option("--target", a.target, "godot, blender, three, hlsl or glsl")->required();
    c->add_option("--out", a.out, "Output folder (must be new or empty unless --force)")->required();
    c->add_option("--frames", a.frames, "Frames whose parameters are exported: 1-240, 1-240x2, 1,5,10-20 (default: the preset's frame)");
    c->add_option("--mode", a.mode, "direct (default: the engine shifts the static masks itself) or baked (Glint's cube maps per frame, a lookup-only shader)");
    c->add_option("--cube-size", a.cubeSize, "baked: cube face size N (default 256; blender: lat-long images of 4N x 2N)")->check(CLI::Range(8, 4096));
    c->add_option("--fov", a.fov, "Vertical field of view of the example scene's camera, degrees (default 30, as glint render)")
        ->check(CLI::Range(1.0, 170.0));
    c->add_option("--mask-size", a.maskSize, "Mask height H per layer (width 2H; default 256)")->check(CLI::Range(8, 4096));
    c->add_flag("--force", a.force, "Replace the output folder if it exists and is not empty");
    c->add_option("--asset-path", a.assetPaths, "More folders the preset's mesh may be in");
    c->add_flag("-q,--quiet", a.quiet, "Print nothing on success");
}

int runExport(const ExportArgs& a) {
    EngineExportOptions options;
    const std::optional<ExportTarget> target = parseExportTarget(a.target);
    if (!target) throw usage("--target", "unknown target '" + a.target + "' (known: godot, blender, three, hlsl, glsl)");
    options.target = *target;
    if (a.mode == "baked") options.mode = ExportMode::Baked;
    else if (!a.mode.empty() && a.mode != "direct") throw usage("--mode", "unknown mode '" + a.mode + "' (known: direct, baked)");
    options.cubeSize = a.cubeSize;
    options.maskHeight = a.maskSize;
    options.force = a.force;
    std::vector<int> frames;
    if (!a.frames.empty()) frames = parseFrameRange(a.frames, "--frames");
    const AssetAccess assets = assetAccessFromFolders(a.assetPaths, "--asset-path");

    const fs::path presetPath = a.preset;
    const Document doc = loadPreset(presetPath);
    options.presetName = doc.name.empty() ? presetPath.stem().string() : doc.name;
    if (frames.empty()) frames = {doc.frame};
    // The preset's mesh (the example scenes copy it) is confined like an asset's
    // references (docs/security.md); one that is not there is only missing from them.
    std::error_code ec;
    const EvalContext base = presetContext(doc, presetPath, assets);
    if (doc.mesh && (base.defaultOrigin || fs::exists(resolveMeshPath(doc, presetPath), ec)))
        options.mesh = confinedMeshPath(doc, presetPath, assets);

    options.head = exportHead(base);
    const std::vector<ExportFrame> exported = exportFrames(doc, base, frames, a.fov);
    try {
        const std::vector<fs::path> files = exportEnginePackage(exported, options, a.out);
        if (!a.quiet)
            for (const fs::path& p : files) std::cout << (fs::path(a.out) / p).string() << "\n";
    } catch (const InputError& e) {
        // Name the preset where the exporter left the file out.
        std::vector<Diagnostic> all = e.diagnostics();
        for (Diagnostic& d : all)
            if (d.file.empty()) d.file = presetPath.string();
        throw InputError(all);
    }
    return kExitOk;
}

}  // namespace glint::cli
