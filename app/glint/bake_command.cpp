// glint bake: the six cube faces of one frame (and optionally a lat-long preview).
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <atomic>
#include <cctype>
#include <chrono>
#include <csignal>
#include <mutex>
#include <set>
#include <thread>
#include <system_error>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <signal.h>

#include "cli_support.hpp"
#include "cli_warnings.hpp"
#include "bake_setup.hpp"
#include "farm_manifest.hpp"
#include "commands.hpp"
#include "progress.hpp"
#include "glint/graph/bake_job.hpp"
#include "glint/graph/character_rig.hpp"
#include "glint/io/character.hpp"
#include "glint/bake/frame_range.hpp"
#include "glint/bake/layout.hpp"
#include "glint/bake/pattern.hpp"
#include "glint/bake/preview.hpp"
#include "glint/error.hpp"
#include "glint/graph/evaluate.hpp"
#include "glint/graph/preset.hpp"
#include "glint/io/image.hpp"
#include "glint/io/mesh.hpp"
#include "glint/io/scene_import.hpp"
#include "glint/graph/scene.hpp"
#include "glint/graph/node_type.hpp"

namespace fs = std::filesystem;

namespace glint::cli {
namespace {

// The guide_sphere centre default and the model frame: presetContext (a character's head
// and O from its hair, as glint render binds it), with what only glint bake's options add.
EvalContext contextFor(const Document& doc, const fs::path& presetPath, BakeJob& job) {
    std::shared_ptr<const CharacterRig> rig;
    EvalContext ctx = presetContext(doc, presetPath, job.assets, job.sceneFrameOffset, &rig);
    if (!rig) return ctx;
    if (rig->headNode() && !job.sceneNode.empty())
        throw usage("--scene-node", "the character's head bone (" + rig->headChoice() + ") already chooses the model frame: leave out --scene-node");
    // One file for the character and the shot: one timeline (the character's earliest key).
    std::error_code ec;
    if (!job.scene.empty() && rig->animated() && fs::equivalent(job.scene, rig->character().file, ec))
        job.sceneStartTime = rig->clock().startTime;
    return ctx;
}

// [SECTION] sequences

}  // namespace

void addBakeOptions(CLI::App* c, BakeArgs& a, bool outRequired) {
    const auto group = [](CLI::Option* o) { o->group(kBakeOptionGroup); };
    group(c->add_option("--size", a.size, "Cube face size N in texels (N x N faces)")->check(CLI::Range(1, 8192)));
    group(c->add_option("--out", a.out,
                        "Output pattern: frame padding #### (or %04d) and, for the faces layout, a {face} token "
                        "(px nx py ny pz nz), e.g. out/hair_{face}.####.png")
              ->required(outRequired));
    group(c->add_option("--layout", a.layout, "faces (default), exr-cube, hcross, vcross, row or latlong"));
    group(c->add_option("--camera", a.camera,
                        "Camera eye X,Y,Z in the model-local frame, for every frame (overrides the preset)"));
    group(c->add_option("--light", a.light, "Point light position X,Y,Z, model-local, for every frame (overrides the preset)"));
    group(c->add_option("--light-dir", a.lightDir, "Directional light travelling along X,Y,Z (overrides the preset)")
              ->excludes("--light"));
    addShotOptions(c, kBakeOptionGroup,
                   {a.scene, a.sceneCamera, a.sceneLight, a.sceneNode, a.sceneFrameOffset, a.assetPaths});
    group(c->add_option("--threads", a.threads, "Worker threads (default: one per hardware thread)")
              ->check(CLI::Range(1, 256)));
    group(c->add_option("--format", a.format, "png, exr or tif (default: from the pattern's extension)"));
    group(c->add_option("--depth", a.depth, "8 or 16 (PNG, TIFF), half or float (EXR, TIFF)"));
    group(c->add_option("--color", a.color, "srgb (default for PNG/TIFF) or linear (EXR is always linear)"));
    group(c->add_option("--png-compression", a.pngCompression,
                        "fast, default or small: zlib effort for every PNG the bake writes (same pixels; docs/cli.md)"));
    group(c->add_option("--latlong", a.latlong,
                        "Also write each frame as a 4N x 2N lat-long image (RGBA, OpenEXR orientation); a pattern like --out"));
    group(c->add_option("--preview", a.preview,
                        "Also write an opaque 4N x 2N lat-long picture over a dark grid, for looking at; a pattern like --out"));
    group(c->add_option("--node", a.node, "The guide_sphere node to bake (default: the preset's output)"));
    group(c->add_option("--mask-height", a.maskHeight, "Mask raster height H (width 2H; default 2N)")
              ->check(CLI::Range(8, 16384)));
}

void addBakeCommand(CLI::App& app, BakeArgs& a) {
    CLI::App* c = app.add_subcommand("bake", "Bake the guide sphere's cube map for one frame or a sequence");
    c->add_option("preset", a.preset, "Preset file (JSON)")->required();
    c->add_option("--frames", a.frames, "Frames to bake: 1-240, 1001-1240x2, 1,5,10-20 (default: the preset's frame)");
    c->add_option("--frame", a.frame, "One frame to bake (same as --frames F)")->excludes("--frames");
    addBakeOptions(c, a);
    c->add_flag("--resume", a.resume, "Skip frames whose files all exist (and clear temporaries of killed runs)");
    c->add_option("--progress", a.progress, kProgressHelp);
    c->add_flag("-q,--quiet", a.quiet, "Print no file list and no progress (warnings still go to stderr)");
    c->add_option("--manifest", a.manifest,
                  "When every frame is done, write a JSON manifest: preset hash, Glint version, options, frames and "
                  "every file's SHA-256 (docs/farm.md)");
}

BakeSetup prepareBake(const BakeArgs& a) {
    // Usage problems of the option values first; the rest is checked by prepareBakeJob
    // (glint/graph/bake_job.hpp, shared with Glint Studio's export) before any file is written.
    const std::optional<CubeLayout> layout = a.layout.empty() ? CubeLayout::Faces : layoutFromName(a.layout);
    if (!layout) throw usage("--layout", "unknown layout '" + a.layout + "' (known: " + layoutNameList() + ")");

    BakeJob job;
    job.size = a.size;
    job.out = a.out;
    job.layout = *layout;
    if (!a.format.empty()) {
        job.format = formatFromName(a.format);
        if (!job.format) throw usage("--format", "unknown format '" + a.format + "' (known: png, exr, tif)");
    }
    if (!a.depth.empty()) {
        job.depth = depthFromName(a.depth);
        if (!job.depth) throw usage("--depth", "unknown depth '" + a.depth + "' (known: 8, 16, half, float)");
    }
    if (!a.color.empty()) {
        job.color = encodingFromName(a.color);
        if (!job.color) throw usage("--color", "unknown colour encoding '" + a.color + "' (known: srgb, linear)");
    }
    if (!a.pngCompression.empty()) {
        job.pngCompression = pngCompressionFromName(a.pngCompression);
        if (!job.pngCompression)
            throw usage("--png-compression", "unknown PNG compression '" + a.pngCompression + "' (known: fast, default, small)");
    }
    job.latlong = a.latlong;
    job.preview = a.preview;
    if (!a.camera.empty()) job.eye = parseVec3(a.camera, "--camera");
    if (!a.light.empty()) job.lightPosition = parseVec3(a.light, "--light");
    if (!a.lightDir.empty()) job.lightDirection = parseVec3(a.lightDir, "--light-dir");
    if (!a.frames.empty()) job.frames = parseFrameRange(a.frames, "--frames");
    else if (a.frame) job.frames = {*a.frame};
    job.node = a.node;
    job.maskHeight = a.maskHeight;
    job.threads = a.threads;
    job.resume = a.resume;
    job.scene = a.scene;
    job.sceneCamera = a.sceneCamera;
    job.sceneLight = a.sceneLight;
    job.sceneNode = a.sceneNode;
    job.sceneFrameOffset = a.sceneFrameOffset;
    job.assets = assetAccessFromFolders(a.assetPaths, "--asset-path");

    const fs::path presetPath = a.preset;
    Document doc = loadPreset(presetPath);
    EvalContext ctx = contextFor(doc, presetPath, job);
    PreparedBakeJob prepared = prepareBakeJob(doc, ctx, job);
    return {std::move(doc), std::move(ctx), std::move(prepared)};
}

int runBake(const BakeArgs& a) {
    // From the start: a SIGINT/SIGTERM while the preset, the mesh or the shot loads or the
    // frames are checked stops the bake before its first image, with the documented exit 1.
    const StopSignals signals;
    const ProgressMode progressMode = progressModeFor(a.progress, a.quiet);
    if (!a.manifest.empty()) checkManifestPath(a.manifest, "--manifest");

    const BakeSetup setup = prepareBake(a);
    const PreparedBakeJob& prepared = setup.prepared;
    printWarnings(prepared.warnings);

    ProgressReporter progress(progressMode, "baked", prepared.frames.size(), a.out, listFilesFor(progressMode, a.quiet));
    const BakeJobResult result = runBakeJob(
        setup.doc, setup.ctx, prepared,
        [&](const BakeJobProgress& p) {
            if (p.skipped) {
                progress.skipped(p.frame);
                return;
            }
            for (const std::string& why : p.redone)
                progress.note("glint: " + why + "; frame " + std::to_string(p.frame) + " baked again (--resume)");
            progress.frame(p.frame, p.files, p.seconds);
        },
        &gStopRequested);
    if (result.cancelled || gStopRequested.load())
        throw Interrupted("interrupted: finished images are in place; rerun with --resume to complete the bake");
    if (!a.manifest.empty()) writeBakeManifest(a.manifest, a, prepared);
    progress.done();
    return kExitOk;
}

void addImportSceneCommand(CLI::App& app, ImportSceneArgs& a) {
    CLI::App* c = app.add_subcommand("import-scene",
                                     "Write a preset whose camera, light and model tracks come from a glTF/GLB/VRM or FBX shot");
    c->add_option("preset", a.preset, "Preset to start from (JSON)")->required();
    c->add_option("--scene", a.scene, "glTF 2.0 / GLB / VRM or FBX file with the shot's camera, light and head node")->required();
    c->add_option("--out", a.out, "The preset to write (may be the same file)")->required();
    c->add_option("--camera", a.camera, "Camera name (default: the first)");
    c->add_option("--light", a.light, "Light name (default: the first)");
    c->add_option("--node", a.node, "Node whose transform is the model (head bone) frame (default: none)");
    c->add_option("--frames", a.frames, "Frames to sample, START-END (default: the preset's frame range)");
    c->add_option("--frame-offset", a.frameOffset,
                  "Frame numbering of the shot: the file's time t is frame t*fps+OFFSET (0: the file's own numbering); "
                  "default: the shot's first key is the preset's first frame");
    c->add_option("--asset-path", a.assetPaths, "Folder besides the asset's own whose files a mesh or shot may refer to (repeatable; docs/security.md)");
}

int runImportScene(const ImportSceneArgs& a) {
    const AssetAccess assets = assetAccessFromFolders(a.assetPaths, "--asset-path");
    Document doc = loadPreset(a.preset);
    SceneImportOptions so;
    so.assets = assets;
    so.camera = a.camera;
    so.light = a.light;
    so.node = a.node;
    setShotTiming(so, doc, a.frameOffset);
    const FrameRange range = doc.frameRange();
    so.firstFrame = range.start;
    so.lastFrame = range.end;
    if (!a.frames.empty()) {
        const std::vector<int> f = parseFrameRange(a.frames, "--frames");
        so.firstFrame = *std::min_element(f.begin(), f.end());
        so.lastFrame = *std::max_element(f.begin(), f.end());
    }
    // The preset written holds one key per frame and curve; refuse a range that would make
    // a preset Glint cannot save or read back (maxImportedSceneFrames: its frame range and
    // its file size, docs/security.md) before sampling the shot.
    const long long sampled = static_cast<long long>(so.lastFrame) - so.firstFrame + 1;
    if (const int most = maxImportedSceneFrames(doc); sampled > most)
        throw usage("--frames", "frames " + std::to_string(so.firstFrame) + "-" + std::to_string(so.lastFrame) + " (" +
                                    std::to_string(sampled) + ") are more than a preset can hold as scene tracks: at most " +
                                    std::to_string(most) + " frames (" +
                                    (most == limits::kMaxFrameRangeLength
                                         ? std::string("a preset's frame range")
                                         : "21 curves of one key per frame in the " +
                                               std::to_string(limits::kMaxPresetFileBytes >> 20) + " MiB a preset may have") +
                                    "); sample fewer frames");
    const ImportedScene imported = importScene(a.scene, so);
    printWarnings(imported.warnings);
    applyImportedScene(doc, imported);
    prepareOutputFolder(a.out, "--out");
    keepMeshPath(doc, a.preset, a.out);
    // The command-line tools read a preset's mesh only inside the preset's folder or an
    // --asset-path folder (confinedMeshPath, docs/security.md): say so when it lies elsewhere.
    if (const fs::path folder = meshFolderToAllow(doc, a.out); !folder.empty())
        printWarnings({Diagnostic{a.out, "mesh", "names " + *doc.mesh + ", outside the preset's folder: glint bake, "
                                                 "render and export read it with --asset-path " + folder.string()}});
    savePreset(doc, a.out);
    std::cout << a.out << ": camera '" << imported.cameraName << "'"
              << (imported.lightName.empty() ? "" : ", light '" + imported.lightName + "'")
              << (imported.nodeName.empty() ? "" : ", model node '" + imported.nodeName + "'") << ", frames "
              << so.firstFrame << "-" << so.lastFrame << "\n";
    return kExitOk;
}

}  // namespace glint::cli
