// Baking a document to image files the way `glint bake` does (glint/graph/bake_job.hpp).
#include "glint/graph/bake_job.hpp"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <mutex>
#include <set>
#include <system_error>
#include <thread>

#include <signal.h>

#include "glint/bake/baker.hpp"
#include "glint/bake/layer_masks.hpp"
#include "glint/bake/pattern.hpp"
#include "glint/bake/preview.hpp"
#include "glint/error.hpp"
#include "glint/graph/scene.hpp"
#include "glint/io/scene_import.hpp"

namespace fs = std::filesystem;

namespace glint {
namespace {

InputError usage(const std::string& option, const std::string& message) {
    return InputError(Diagnostic{"", option, message});
}

ImageWriteOptions writeOptionsFor(const fs::path& file, const BakeJob& job, const std::string& option, bool fromJob) {
    std::optional<ImageFormat> fmt = formatFromExtension(file);
    if (fromJob && job.format) {
        if (fmt && *fmt != *job.format)
            throw usage("--format", "--format " + std::string(formatName(*job.format)) + " does not match the extension of " +
                                        option + " '" + file.string() + "'");
        fmt = job.format;
    }
    if (!fmt)
        throw usage(option, "cannot tell the image format of '" + file.string() +
                                "': end it in .png, .exr or .tif (or pass --format)");
    ImageWriteOptions o = ImageWriteOptions::defaultsFor(*fmt);
    if (fromJob && job.depth) o.depth = *job.depth;
    if (fromJob && job.color) o.encoding = *job.color;
    if (job.pngCompression) o.pngCompression = *job.pngCompression;
    if (const std::string p = o.problem(); !p.empty()) throw usage(fromJob ? "--depth/--color" : option, p);
    return o;
}


Evaluated evaluateJobFrame(const Document& doc, const EvalContext& base, const BakeJob& job, int frame) {
    EvalContext ctx = base;
    ctx.frame = frame;
    Evaluated ev = evaluate(doc, ctx);
    if (!job.node.empty()) ev.sphere = evaluateSphere(doc, job.node, ctx);
    if (job.eye) ev.scene.eye = *job.eye;
    if (job.lightPosition) ev.scene.light = Light::point(*job.lightPosition);
    if (job.lightDirection) ev.scene.light = Light::directional(*job.lightDirection);
    return ev;
}

}  // namespace

std::size_t PreparedBakeJob::fileCount() const {
    std::size_t n = 0;
    for (const auto& f : files) n += f.size();
    return n;
}

PreparedBakeJob prepareBakeJob(const Document& original, const EvalContext& context, const BakeJob& job) {
    if (job.size < 1 || job.size > 8192) throw usage("--size", "must be in [1, 8192], got " + std::to_string(job.size));
    if (job.threads < 0 || job.threads > 256) throw usage("--threads", "must be in [1, 256]");
    if (job.maskHeight != 0 && (job.maskHeight < 8 || job.maskHeight > 16384))
        throw usage("--mask-height", "must be in [8, 16384], got " + std::to_string(job.maskHeight));
    if (job.lightPosition && job.lightDirection) throw usage("--light-dir", "give either --light or --light-dir, not both");
    if (job.lightDirection && *job.lightDirection == glm::dvec3(0.0))
        throw usage("--light-dir", "the direction must not be zero");

    PreparedBakeJob p;
    p.job = job;
    const OutputPattern pattern = OutputPattern::parse(job.out, "--out");
    const CubeLayout layout = job.layout;
    if (layoutNeedsFaceToken(layout) && !pattern.hasFace())
        throw usage("--out", "the faces layout writes six files: the pattern needs a {face} token, e.g. out/hair_{face}.####.png");
    if (!layoutNeedsFaceToken(layout) && pattern.hasFace())
        throw usage("--out", "the " + std::string(layoutName(layout)) + " layout writes one file per frame: remove {face} from the pattern");
    p.layoutOptions = writeOptionsFor(pattern.expand(1, CubeFace::PX), job, "--out", true);
    std::optional<OutputPattern> latPattern, previewPattern;
    if (!job.latlong.empty()) {
        latPattern = OutputPattern::parse(job.latlong, "--latlong");
        p.latlongOptions = writeOptionsFor(latPattern->expand(1), job, "--latlong", false);
    }
    if (!job.preview.empty()) {
        previewPattern = OutputPattern::parse(job.preview, "--preview");
        p.previewOptions = writeOptionsFor(previewPattern->expand(1), job, "--preview", false);
    }
    if (job.pngCompression && p.layoutOptions.format != ImageFormat::Png &&
        (!p.latlongOptions || p.latlongOptions->format != ImageFormat::Png) &&
        (!p.previewOptions || p.previewOptions->format != ImageFormat::Png))
        throw usage("--png-compression", "the bake writes no PNG file (--out is " +
                                             std::string(formatName(p.layoutOptions.format)) + ")");
    p.frames = job.frames;
    if (p.frames.empty()) p.frames = {original.frame};
    // Repeated frames are baked once, at their first place (as parseFrameRange gives them).
    {
        std::set<int> seen;
        std::vector<int> unique;
        for (const int f : p.frames)
            if (seen.insert(f).second) unique.push_back(f);
        p.frames = std::move(unique);
    }
    if (job.sceneFrameOffset && !(std::isfinite(*job.sceneFrameOffset) && std::abs(*job.sceneFrameOffset) <= 1e9))
        throw usage("--scene-frame-offset", "must be a finite number of frames within +-1e9");
    if (job.sceneFrameOffset && job.scene.empty()) throw usage("--scene-frame-offset", "needs --scene");
    if (!job.scene.empty()) {
        // The whole shot is sampled, at times that depend on the frame number alone, so
        // every chunk of a sequence sees the same scene as the whole bake.
        SceneImportOptions so;
        so.camera = job.sceneCamera;
        so.light = job.sceneLight;
        so.node = job.sceneNode;
        setShotTiming(so, original, job.sceneFrameOffset);
        if (job.sceneStartTime && !job.sceneFrameOffset) so.startTime = job.sceneStartTime;
        so.assets = job.assets;
        so.firstFrame = *std::min_element(p.frames.begin(), p.frames.end());
        so.lastFrame = *std::max_element(p.frames.begin(), p.frames.end());
        so.wholeShot = true;
        ImportedScene shot = importScene(job.scene, so);
        p.warnings = std::move(shot.warnings);
        p.sceneDocument = original;
        applyImportedScene(*p.sceneDocument, shot);
    }
    const Document& doc = p.sceneDocument ? *p.sceneDocument : original;
    const std::pair<const OutputPattern*, const char*> patterns[] = {
        {&pattern, "--out"}, {latPattern ? &*latPattern : nullptr, "--latlong"},
        {previewPattern ? &*previewPattern : nullptr, "--preview"}};
    for (const auto& [pat, option] : patterns)
        if (pat && p.frames.size() > 1 && !pat->hasFrame())
            throw usage(option, "several frames need a frame number token (#### or %04d) in '" + pat->text() + "'");
    if (!job.node.empty()) {
        const Node* n = doc.findNode(job.node);
        if (!n || n->type != node_types::kGuideSphere)
            throw usage("--node", "'" + job.node + "' is not a guide_sphere node of the document");
    }
    // Every frame evaluates, and every layer's mask fits the raster at this mask height.
    const int maskHeight = job.maskHeight > 0 ? job.maskHeight : 2 * job.size;
    for (const int f : p.frames) {
        const Evaluated ev = evaluateJobFrame(doc, context, job, f);
        if (auto why = LayerMaskCache::checkMasks(ev.sphere, ev.scene, maskHeight))
            throw InputError(Diagnostic{context.file, "frame " + std::to_string(f), *why});
    }

    std::set<fs::path> folders;
    for (const int frame : p.frames) {
        std::vector<BakeJobFile> out;
        const LayoutSize size = layoutSize(layout, job.size);
        const int latW = 4 * job.size, latH = 2 * job.size;
        if (layout == CubeLayout::Faces) {
            for (const CubeFace f : kCubeFaces)
                out.push_back({pattern.expand(frame, f), f, BakeJobFile::Kind::Layout, size.width, size.height});
        } else {
            out.push_back({pattern.expand(frame), std::nullopt, BakeJobFile::Kind::Layout, size.width, size.height});
        }
        if (latPattern) out.push_back({latPattern->expand(frame), std::nullopt, BakeJobFile::Kind::LatLong, latW, latH});
        if (previewPattern)
            out.push_back({previewPattern->expand(frame), std::nullopt, BakeJobFile::Kind::Preview, latW, latH});
        for (const BakeJobFile& o : out) {
            const fs::path dir = fs::path(o.path).parent_path();
            if (folders.insert(dir).second)
                prepareOutputFolder(o.path, o.kind == BakeJobFile::Kind::Layout    ? "--out"
                                      : o.kind == BakeJobFile::Kind::LatLong ? "--latlong"
                                                                              : "--preview");
        }
        p.files.push_back(std::move(out));
    }
    if (job.resume)
        for (const fs::path& dir : folders) removeStaleBakeTemporaries(dir.string());
    return p;
}

void prepareOutputFolder(const std::filesystem::path& file, const std::string& option) {
    fs::path dir = file.parent_path();
    if (dir.empty()) dir = ".";
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) throw usage(option, "cannot create the output folder '" + dir.string() + "': " + ec.message());
    if (!fs::is_directory(dir)) throw usage(option, "'" + dir.string() + "' is not a folder");
    const fs::path probe = temporarySibling(dir / ".glint-write-probe");
    std::FILE* f = std::fopen(probe.c_str(), "wb");
    if (!f) throw usage(option, "the output folder '" + dir.string() + "' is not writable");
    std::fclose(f);
    fs::remove(probe, ec);
}

void removeStaleBakeTemporaries(const std::string& folder) {
    std::error_code ec;
    const fs::path dir = folder.empty() ? fs::path(".") : fs::path(folder);
    for (const auto& e : fs::directory_iterator(dir, ec)) {
        const std::string name = e.path().filename().string();
        const std::size_t at = name.find(".tmp-");
        if (name.empty() || name[0] != '.' || at == std::string::npos) continue;
        const long pid = std::strtol(name.c_str() + at + 5, nullptr, 10);
        if (pid <= 0 || (::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH)) fs::remove(e.path(), ec);
    }
}

BakeJobResult runBakeJob(const Document& original, const EvalContext& context, const PreparedBakeJob& p,
                         const std::function<void(const BakeJobProgress&)>& onFrame, const std::atomic<bool>* cancel) {
    const BakeJob& job = p.job;
    const Document& doc = p.sceneDocument ? *p.sceneDocument : original;
    const auto cancelled = [&] { return cancel != nullptr && cancel->load(); };
    const int threads =
        job.threads > 0 ? job.threads : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
    const int workers = std::max(1, std::min(threads, static_cast<int>(p.frames.size())));
    const int bakeThreads = std::max(1, threads / workers);

    // What the outputs' formats need is loaded here, before the workers (an OpenImageIO
    // module opened first on a worker thread also trips LeakSanitizer's TLS scan).
    if (!p.files.empty()) {
        for (const BakeJobFile& f : p.files.front()) {
            const ImageWriteOptions* o = f.kind == BakeJobFile::Kind::LatLong   ? &*p.latlongOptions
                                         : f.kind == BakeJobFile::Kind::Preview ? &*p.previewOptions
                                                                                : &p.layoutOptions;
            prepareImageFormat(o->format, f.path);
        }
    }

    struct Stop {};
    BakeJobResult result;
    std::atomic<std::size_t> next{0};
    std::mutex mutex;   // result, failure and onFrame
    std::exception_ptr failure;
    const auto meta = [&](int frame, std::string_view lay) {
        return std::vector<std::pair<std::string, std::string>>{
            {"glint:frame", std::to_string(frame)}, {"glint:preset", doc.name}, {"glint:layout", std::string(lay)}};
    };
    const auto worker = [&] {
        Baker baker({bakeThreads, job.maskHeight});
        for (;;) {
            const std::size_t i = next.fetch_add(1);
            if (i >= p.frames.size() || cancelled()) return;
            {
                const std::lock_guard lock(mutex);
                if (failure) return;
            }
            const int frame = p.frames[i];
            const std::vector<BakeJobFile>& outputs = p.files[i];
            std::vector<std::string> redone;
            if (job.resume) {
                // A file under its final name was renamed there complete, but it may have been
                // damaged since (a full disk on another tool's write, a copy cut short): each
                // is decoded whole, and any doubt bakes the frame again.
                bool complete = true;
                for (const BakeJobFile& o : outputs) {
                    if (!fs::exists(o.path)) {
                        complete = false;
                        continue;
                    }
                    const std::string why =
                        imageFileProblem(o.path, o.width, o.height, {{"glint:frame", std::to_string(frame)}});
                    if (!why.empty()) {
                        complete = false;
                        redone.push_back(o.path + ": " + why);
                    }
                }
                if (complete) {
                    const std::lock_guard lock(mutex);
                    ++result.skipped;
                    if (onFrame) onFrame({frame, result.baked + result.skipped, p.frames.size(), true, {}, {}, 0.0});
                    continue;
                }
            }
            try {
                const auto t0 = std::chrono::steady_clock::now();
                const Evaluated ev = evaluateJobFrame(doc, context, job, frame);
                std::optional<RgbaImage> lat;
                const auto latLong = [&]() -> const RgbaImage& {
                    if (!lat) lat = baker.bakeLatLong(ev.sphere, ev.scene, 4 * job.size, 2 * job.size);
                    return *lat;
                };
                std::vector<std::string> written;
                const auto write = [&](const BakeJobFile& o, const RgbaImage& img, const ImageWriteOptions& opt) {
                    if (cancelled()) throw Stop{};
                    writeImage(o.path, img.width, img.height, img.rgba.data(), opt);
                    written.push_back(o.path);
                };
                std::vector<LayoutImage> arranged;
                if (job.layout != CubeLayout::LatLong)
                    arranged = arrangeCube(job.layout, baker.bakeCube(ev.sphere, ev.scene, job.size));
                std::size_t nextArranged = 0;
                try {
                    for (const BakeJobFile& o : outputs) {
                        ImageWriteOptions opt;
                        if (o.kind == BakeJobFile::Kind::Layout) {
                            opt = p.layoutOptions;
                            opt.attributes = meta(frame, layoutName(job.layout));
                            for (auto& kv : layoutAttributes(job.layout, opt.format)) opt.attributes.push_back(kv);
                            if (o.face) opt.attributes.push_back({"glint:face", std::string(faceToken(*o.face))});
                            write(o, job.layout == CubeLayout::LatLong ? latLong() : arranged[nextArranged++].image, opt);
                        } else if (o.kind == BakeJobFile::Kind::LatLong) {
                            opt = *p.latlongOptions;
                            opt.attributes = meta(frame, "latlong");
                            for (auto& kv : layoutAttributes(CubeLayout::LatLong, opt.format)) opt.attributes.push_back(kv);
                            write(o, latLong(), opt);
                        } else {
                            opt = *p.previewOptions;
                            opt.attributes = meta(frame, "preview");
                            write(o, latLongPreview(latLong()), opt);
                        }
                    }
                } catch (const Stop&) {
                    const std::lock_guard lock(mutex);
                    for (const std::string& f : written) result.files.push_back(f);
                    return;
                }
                const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
                const std::lock_guard lock(mutex);
                ++result.baked;
                for (const std::string& f : written) result.files.push_back(f);
                if (onFrame)
                    onFrame({frame, result.baked + result.skipped, p.frames.size(), false, redone, written, seconds});
            } catch (...) {
                const std::lock_guard lock(mutex);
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
    if (failure) std::rethrow_exception(failure);
    result.cancelled = cancelled() && result.baked + result.skipped < p.frames.size();
    return result;
}

}  // namespace glint
