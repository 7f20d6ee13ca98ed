// glint bake: the six cube faces of one frame (and optionally a lat-long preview).
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <atomic>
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
#include "commands.hpp"
#include "glint/bake/baker.hpp"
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

namespace fs = std::filesystem;

namespace glint::cli {
namespace {

ImageWriteOptions writeOptionsFor(const fs::path& file, const BakeArgs& a, const std::string& option,
                                  bool fromArgs) {
    std::optional<ImageFormat> fmt = formatFromExtension(file);
    if (fromArgs && !a.format.empty()) {
        const auto named = formatFromName(a.format);
        if (!named) throw usage("--format", "unknown format '" + a.format + "' (known: png, exr, tif)");
        if (fmt && *fmt != *named)
            throw usage("--format", "--format " + a.format + " does not match the extension of " + option + " '" +
                                        file.string() + "'");
        fmt = named;
    }
    if (!fmt)
        throw usage(option, "cannot tell the image format of '" + file.string() +
                                "': end it in .png, .exr or .tif (or pass --format)");
    ImageWriteOptions o = ImageWriteOptions::defaultsFor(*fmt);
    if (fromArgs && !a.depth.empty()) {
        const auto d = depthFromName(a.depth);
        if (!d) throw usage("--depth", "unknown depth '" + a.depth + "' (known: 8, 16, half, float)");
        o.depth = *d;
    }
    if (fromArgs && !a.color.empty()) {
        const auto c = encodingFromName(a.color);
        if (!c) throw usage("--color", "unknown colour encoding '" + a.color + "' (known: srgb, linear)");
        o.encoding = *c;
    }
    if (const std::string p = o.problem(); !p.empty()) throw usage(fromArgs ? "--depth/--color" : option, p);
    return o;
}

// The guide_sphere centre default: the bounding-box centre of the preset's mesh, loaded
// only when some guide_sphere leaves its centre unset.
EvalContext contextFor(const Document& doc, const fs::path& presetPath) {
    EvalContext ctx;
    ctx.file = presetPath.string();
    bool needsMesh = false;
    for (const Node& n : doc.nodes())
        if (n.type == node_types::kGuideSphere && !n.params.contains("center")) needsMesh = true;
    if (needsMesh && doc.mesh) {
        const MeshData mesh = loadMesh(resolveMeshPath(doc, presetPath));
        ctx.defaultOrigin = boundingBox(mesh).centre();
    }
    return ctx;
}

// [SECTION] sequences

// Hidden temporaries (".NAME.tmp-PID-N.ext") left by a killed bake: their process is gone.
void removeStaleTemporaries(const std::set<fs::path>& folders) {
    for (const fs::path& dir : folders) {
        std::error_code ec;
        for (const auto& e : fs::directory_iterator(dir.empty() ? fs::path(".") : dir, ec)) {
            const std::string name = e.path().filename().string();
            const std::size_t at = name.find(".tmp-");
            if (name.empty() || name[0] != '.' || at == std::string::npos) continue;
            const long pid = std::strtol(name.c_str() + at + 5, nullptr, 10);
            if (pid <= 0 || (::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH)) fs::remove(e.path(), ec);
        }
    }
}

enum class ProgressMode { Text, Json, None };

// Progress on stderr: a line per frame ("frame 1003 (3/10) 0.41 s, ETA 3 s"), or one
// JSON object per line with --progress json.
class Progress {
public:
    Progress(ProgressMode mode, std::size_t count) : mode_(mode), count_(count), start_(Clock::now()) {}

    void skipped(int frame) {
        const std::lock_guard lock(mutex_);
        ++skipped_;
        if (mode_ == ProgressMode::Json)
            std::cerr << nlohmann::json{{"event", "skip"}, {"frame", frame}, {"reason", "complete"}}.dump() << std::endl;
        else if (mode_ == ProgressMode::Text)
            std::cerr << "frame " << frame << ": already complete, skipped (--resume)" << std::endl;
    }

    void frame(int frame, const std::vector<std::string>& files, double seconds) {
        const std::lock_guard lock(mutex_);
        ++done_;
        const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
        const std::size_t finished = done_ + skipped_;
        const double eta = done_ > 0 ? elapsed / static_cast<double>(done_) * static_cast<double>(count_ - finished) : 0.0;
        if (mode_ == ProgressMode::Json) {
            std::cerr << nlohmann::json{{"event", "frame"}, {"frame", frame}, {"index", finished}, {"count", count_},
                                        {"files", files}, {"seconds", seconds}, {"eta_s", eta}}
                             .dump()
                      << std::endl;
        } else if (mode_ == ProgressMode::Text) {
            char buf[160];
            std::snprintf(buf, sizeof buf, "frame %d (%zu/%zu) %.2f s, ETA %.0f s", frame, finished, count_, seconds, eta);
            std::cerr << buf << std::endl;
        }
    }

    void done() {
        const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
        if (mode_ == ProgressMode::Json)
            std::cerr << nlohmann::json{{"event", "done"}, {"frames", done_}, {"skipped", skipped_}, {"seconds", elapsed}}.dump()
                      << std::endl;
        else if (mode_ == ProgressMode::Text && count_ > 1)
            std::cerr << "baked " << done_ << " frame" << (done_ == 1 ? "" : "s") << " (" << skipped_ << " skipped) in "
                      << elapsed << " s" << std::endl;
    }

private:
    using Clock = std::chrono::steady_clock;
    ProgressMode mode_;
    std::size_t count_, done_ = 0, skipped_ = 0;
    Clock::time_point start_;
    std::mutex mutex_;
};

// The files of one frame, in the order they are written.
struct FrameOutput {
    std::string file;
    std::optional<CubeFace> face;   // faces layout
    enum class Kind { Layout, LatLong, Preview } kind = Kind::Layout;
};

}  // namespace

void addBakeCommand(CLI::App& app, BakeArgs& a) {
    CLI::App* c = app.add_subcommand("bake", "Bake the guide sphere's cube map for one frame or a sequence");
    c->add_option("preset", a.preset, "Preset file (JSON)")->required();
    c->add_option("--size", a.size, "Cube face size N in texels (N x N faces)")->check(CLI::Range(1, 8192));
    c->add_option("--out", a.out,
                  "Output pattern: frame padding #### (or %04d) and, for the faces layout, a {face} token "
                  "(px nx py ny pz nz), e.g. out/hair_{face}.####.png")
        ->required();
    c->add_option("--frames", a.frames, "Frames to bake: 1-240, 1001-1240x2, 1,5,10-20 (default: the preset's frame)");
    c->add_option("--frame", a.frame, "One frame to bake (same as --frames F)")->excludes("--frames");
    c->add_option("--layout", a.layout, "faces (default), exr-cube, hcross, vcross, row or latlong");
    c->add_option("--camera", a.camera, "Camera eye X,Y,Z in the model-local frame, for every frame (overrides the preset)");
    c->add_option("--light", a.light, "Point light position X,Y,Z, model-local, for every frame (overrides the preset)");
    c->add_option("--light-dir", a.lightDir, "Directional light travelling along X,Y,Z (overrides the preset)")
        ->excludes("--light");
    c->add_option("--scene", a.scene, "glTF/GLB file with the shot's camera, light and head node (overrides the preset's scene)");
    c->add_option("--scene-camera", a.sceneCamera, "Camera to use from --scene (default: the first)");
    c->add_option("--scene-light", a.sceneLight, "Light to use from --scene (default: the first)");
    c->add_option("--scene-node", a.sceneNode, "Node of --scene whose transform is the model frame (default: none)");
    c->add_option("--threads", a.threads, "Worker threads (default: one per hardware thread)")
        ->check(CLI::Range(1, 256));
    c->add_option("--format", a.format, "png, exr or tif (default: from the pattern's extension)");
    c->add_option("--depth", a.depth, "8 or 16 (PNG, TIFF), half or float (EXR, TIFF)");
    c->add_option("--color", a.color, "srgb (default for PNG/TIFF) or linear (EXR is always linear)");
    c->add_option("--latlong", a.latlong,
                  "Also write each frame as a 4N x 2N lat-long image (RGBA, OpenEXR orientation); a pattern like --out");
    c->add_option("--preview", a.preview,
                  "Also write an opaque 4N x 2N lat-long picture over a dark grid, for looking at; a pattern like --out");
    c->add_option("--node", a.node, "The guide_sphere node to bake (default: the preset's output)");
    c->add_option("--mask-height", a.maskHeight, "Mask raster height H (width 2H; default 2N)")
        ->check(CLI::Range(8, 16384));
    c->add_flag("--resume", a.resume, "Skip frames whose files all exist (and clear temporaries of killed runs)");
    c->add_option("--progress", a.progress, "text (default), json (one object per line) or none; on stderr");
    c->add_flag("-q,--quiet", a.quiet, "Print nothing on success (no file list, no progress)");
}

int runBake(const BakeArgs& a) {
    // Usage problems first, before any file is read or written.
    const std::optional<CubeLayout> layout = a.layout.empty() ? CubeLayout::Faces : layoutFromName(a.layout);
    if (!layout) throw usage("--layout", "unknown layout '" + a.layout + "' (known: " + layoutNameList() + ")");
    ProgressMode progressMode = ProgressMode::Text;
    if (a.progress == "json") progressMode = ProgressMode::Json;
    else if (a.progress == "none" || a.quiet) progressMode = ProgressMode::None;
    else if (a.progress != "text") throw usage("--progress", "unknown progress mode '" + a.progress + "' (known: text, json, none)");

    const OutputPattern pattern = OutputPattern::parse(a.out, "--out");
    if (layoutNeedsFaceToken(*layout) && !pattern.hasFace())
        throw usage("--out", "the faces layout writes six files: the pattern needs a {face} token, e.g. out/hair_{face}.####.png");
    if (!layoutNeedsFaceToken(*layout) && pattern.hasFace())
        throw usage("--out", "the " + std::string(layoutName(*layout)) + " layout writes one file per frame: remove {face} from the pattern");
    const ImageWriteOptions layoutOptions = writeOptionsFor(pattern.expand(1, CubeFace::PX), a, "--out", true);
    std::optional<OutputPattern> latPattern, previewPattern;
    std::optional<ImageWriteOptions> latOptions, previewOptions;
    if (!a.latlong.empty()) {
        latPattern = OutputPattern::parse(a.latlong, "--latlong");
        latOptions = writeOptionsFor(latPattern->expand(1), a, "--latlong", false);
    }
    if (!a.preview.empty()) {
        previewPattern = OutputPattern::parse(a.preview, "--preview");
        previewOptions = writeOptionsFor(previewPattern->expand(1), a, "--preview", false);
    }
    std::optional<glm::dvec3> eye, lightPos, lightDir;
    if (!a.camera.empty()) eye = parseVec3(a.camera, "--camera");
    if (!a.light.empty()) lightPos = parseVec3(a.light, "--light");
    if (!a.lightDir.empty()) {
        lightDir = parseVec3(a.lightDir, "--light-dir");
        if (*lightDir == glm::dvec3(0.0)) throw usage("--light-dir", "the direction must not be zero");
    }
    std::vector<int> frames;
    if (!a.frames.empty()) frames = parseFrameRange(a.frames, "--frames");

    const fs::path presetPath = a.preset;
    Document doc = loadPreset(presetPath);
    if (frames.empty()) frames = {a.frame.value_or(doc.frame)};
    const std::pair<const OutputPattern*, const char*> patterns[] = {
        {&pattern, "--out"}, {latPattern ? &*latPattern : nullptr, "--latlong"},
        {previewPattern ? &*previewPattern : nullptr, "--preview"}};
    for (const auto& [p, option] : patterns)
        if (p && frames.size() > 1 && !p->hasFrame())
            throw usage(option, "several frames need a frame number token (#### or %04d) in '" + p->text() + "'");
    if (!a.scene.empty()) {
        SceneImportOptions so;
        so.camera = a.sceneCamera;
        so.light = a.sceneLight;
        so.node = a.sceneNode;
        so.fps = doc.fps();
        so.firstFrame = *std::min_element(frames.begin(), frames.end());
        so.lastFrame = *std::max_element(frames.begin(), frames.end());
        applyImportedScene(doc, importScene(a.scene, so));
    }
    const EvalContext baseCtx = contextFor(doc, presetPath);
    if (!a.node.empty()) {
        const Node* n = doc.findNode(a.node);
        if (!n || n->type != node_types::kGuideSphere)
            throw usage("--node", "'" + a.node + "' is not a guide_sphere node of " + a.preset);
    }
    // Evaluate every frame up front: a bad curve value at frame 200 is bad input, found
    // before the first file is written.
    const auto evaluateAt = [&](int frame) {
        EvalContext ctx = baseCtx;
        ctx.frame = frame;
        Evaluated ev = evaluate(doc, ctx);
        if (!a.node.empty()) ev.sphere = evaluateSphere(doc, a.node, ctx);
        if (eye) ev.scene.eye = *eye;
        if (lightPos) ev.scene.light = Light::point(*lightPos);
        if (lightDir) ev.scene.light = Light::directional(*lightDir);
        return ev;
    };
    for (const int f : frames) (void)evaluateAt(f);

    // The files of each frame, and the folders they go in.
    const auto outputsOf = [&](int frame) {
        std::vector<FrameOutput> out;
        if (*layout == CubeLayout::Faces) {
            for (const CubeFace f : kCubeFaces) out.push_back({pattern.expand(frame, f), f, FrameOutput::Kind::Layout});
        } else {
            out.push_back({pattern.expand(frame), std::nullopt, FrameOutput::Kind::Layout});
        }
        if (latPattern) out.push_back({latPattern->expand(frame), std::nullopt, FrameOutput::Kind::LatLong});
        if (previewPattern) out.push_back({previewPattern->expand(frame), std::nullopt, FrameOutput::Kind::Preview});
        return out;
    };
    std::set<fs::path> folders;
    for (const int f : frames)
        for (const FrameOutput& o : outputsOf(f)) {
            const fs::path dir = fs::path(o.file).parent_path();
            if (folders.insert(dir).second)
                prepareFolder(o.file, o.kind == FrameOutput::Kind::Layout ? "--out"
                                       : o.kind == FrameOutput::Kind::LatLong ? "--latlong" : "--preview");
        }
    if (a.resume) removeStaleTemporaries(folders);

    // Frames are baked by workers, each with its own baker; a frame depends only on its
    // number, so the files are the same whatever the split (and in chunks on a farm).
    const int threads = a.threads > 0 ? a.threads : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
    const int workers = std::max(1, std::min(threads, static_cast<int>(frames.size())));
    const int bakeThreads = std::max(1, threads / workers);
    Progress progress(progressMode, frames.size());
    const StopSignals signals;
    gStopRequested.store(false);

    std::atomic<std::size_t> next{0};
    std::mutex failMutex, printMutex;
    std::exception_ptr failure;
    const auto meta = [&](int frame, std::string_view lay) {
        return std::vector<std::pair<std::string, std::string>>{
            {"glint:frame", std::to_string(frame)}, {"glint:preset", doc.name}, {"glint:layout", std::string(lay)}};
    };
    const auto worker = [&] {
        Baker baker({bakeThreads, a.maskHeight});
        for (;;) {
            const std::size_t i = next.fetch_add(1);
            if (i >= frames.size() || gStopRequested.load()) return;
            {
                const std::lock_guard lock(failMutex);
                if (failure) return;
            }
            const int frame = frames[i];
            const std::vector<FrameOutput> outputs = outputsOf(frame);
            if (a.resume && std::all_of(outputs.begin(), outputs.end(), [](const FrameOutput& o) { return fs::exists(o.file); })) {
                progress.skipped(frame);
                continue;
            }
            try {
                const auto t0 = std::chrono::steady_clock::now();
                const Evaluated ev = evaluateAt(frame);
                std::optional<RgbaImage> lat;
                const auto latLong = [&]() -> const RgbaImage& {
                    if (!lat) lat = baker.bakeLatLong(ev.sphere, ev.scene, 4 * a.size, 2 * a.size);
                    return *lat;
                };
                std::vector<std::string> written;
                const auto write = [&](const FrameOutput& o, const RgbaImage& img, ImageWriteOptions opt) {
                    if (gStopRequested.load()) throw Interrupted("interrupted");
                    writeImage(o.file, img.width, img.height, img.rgba.data(), opt);
                    written.push_back(o.file);
                };
                std::vector<LayoutImage> arranged;
                if (*layout != CubeLayout::LatLong) arranged = arrangeCube(*layout, baker.bakeCube(ev.sphere, ev.scene, a.size));
                std::size_t nextArranged = 0;
                for (const FrameOutput& o : outputs) {
                    ImageWriteOptions opt;
                    if (o.kind == FrameOutput::Kind::Layout) {
                        opt = layoutOptions;
                        opt.attributes = meta(frame, layoutName(*layout));
                        for (auto& kv : layoutAttributes(*layout, opt.format)) opt.attributes.push_back(kv);
                        if (o.face) opt.attributes.push_back({"glint:face", std::string(faceToken(*o.face))});
                        write(o, *layout == CubeLayout::LatLong ? latLong() : arranged[nextArranged++].image, opt);
                    } else if (o.kind == FrameOutput::Kind::LatLong) {
                        opt = *latOptions;
                        opt.attributes = meta(frame, "latlong");
                        for (auto& kv : layoutAttributes(CubeLayout::LatLong, opt.format)) opt.attributes.push_back(kv);
                        write(o, latLong(), opt);
                    } else {
                        opt = *previewOptions;
                        opt.attributes = meta(frame, "preview");
                        write(o, latLongPreview(latLong()), opt);
                    }
                }
                const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
                if (!a.quiet) {
                    const std::lock_guard lock(printMutex);
                    for (const std::string& f : written) std::cout << f << "\n";
                    std::cout.flush();
                }
                progress.frame(frame, written, seconds);
            } catch (...) {
                const std::lock_guard lock(failMutex);
                if (!failure) failure = std::current_exception();
                return;
            }
        }
    };
    {
        std::vector<std::jthread> pool;
        for (int w = 1; w < workers; ++w) pool.emplace_back(worker);
        worker();
    }
    if (failure) {
        try {
            std::rethrow_exception(failure);
        } catch (const Interrupted&) {
            throw Interrupted("interrupted: finished images are in place; rerun with --resume to complete the bake");
        }
    }
    if (gStopRequested.load())
        throw Interrupted("interrupted: finished images are in place; rerun with --resume to complete the bake");
    progress.done();
    return kExitOk;
}

void addImportSceneCommand(CLI::App& app, ImportSceneArgs& a) {
    CLI::App* c = app.add_subcommand("import-scene",
                                     "Write a preset whose camera, light and model tracks come from a glTF/GLB shot");
    c->add_option("preset", a.preset, "Preset to start from (JSON)")->required();
    c->add_option("--scene", a.scene, "glTF 2.0 / GLB file with the shot's camera, light and head node")->required();
    c->add_option("--out", a.out, "The preset to write (may be the same file)")->required();
    c->add_option("--camera", a.camera, "Camera name (default: the first)");
    c->add_option("--light", a.light, "Light name (default: the first)");
    c->add_option("--node", a.node, "Node whose transform is the model (head bone) frame (default: none)");
    c->add_option("--frames", a.frames, "Frames to sample, START-END (default: the preset's frame range)");
}

int runImportScene(const ImportSceneArgs& a) {
    Document doc = loadPreset(a.preset);
    SceneImportOptions so;
    so.camera = a.camera;
    so.light = a.light;
    so.node = a.node;
    so.fps = doc.fps();
    const FrameRange range = doc.frameRange();
    so.firstFrame = range.start;
    so.lastFrame = range.end;
    if (!a.frames.empty()) {
        const std::vector<int> f = parseFrameRange(a.frames, "--frames");
        so.firstFrame = *std::min_element(f.begin(), f.end());
        so.lastFrame = *std::max_element(f.begin(), f.end());
    }
    const ImportedScene imported = importScene(a.scene, so);
    applyImportedScene(doc, imported);
    prepareFolder(a.out, "--out");
    // The mesh path is relative to the preset's folder: keep it pointing at the same file.
    if (doc.mesh && fs::path(*doc.mesh).is_relative()) {
        const fs::path mesh = fs::absolute(resolveMeshPath(doc, a.preset));
        std::error_code ec;
        const fs::path rel = fs::relative(mesh, fs::absolute(fs::path(a.out)).parent_path(), ec);
        doc.mesh = (ec || rel.empty() ? mesh : rel).string();
    }
    savePreset(doc, a.out);
    std::cout << a.out << ": camera '" << imported.cameraName << "'"
              << (imported.lightName.empty() ? "" : ", light '" + imported.lightName + "'")
              << (imported.nodeName.empty() ? "" : ", model node '" + imported.nodeName + "'") << ", frames "
              << so.firstFrame << "-" << so.lastFrame << "\n";
    return kExitOk;
}

}  // namespace glint::cli
