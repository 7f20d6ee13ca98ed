// glint render: frames of the character shaded with the highlight, rendered offscreen
// through EGL's surfaceless platform (no display, no GPU needed: Mesa's llvmpipe).
#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <set>
#include <tuple>

#include <CLI/CLI.hpp>
#include <glm/trigonometric.hpp>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "cli_warnings.hpp"
#include "commands.hpp"
#include "progress.hpp"
#include "farm_manifest.hpp"
#include "render_setup.hpp"
#include "glint/bake/frame_range.hpp"
#include "glint/bake/pattern.hpp"
#include "glint/error.hpp"
#include "glint/graph/bake_job.hpp"
#include "glint/graph/character_rig.hpp"
#include "glint/graph/evaluate.hpp"
#include "glint/graph/preset.hpp"
#include "glint/graph/scene.hpp"
#include "glint/io/image.hpp"
#include "glint/io/mesh.hpp"
#include "glint/io/scene_import.hpp"
#include "glint/render/headless.hpp"
#include "glint/render/renderer.hpp"

namespace fs = std::filesystem;

namespace glint::cli {
namespace {

std::pair<int, int> parseSize(const std::string& text) {
    const std::size_t x = text.find_first_of("xX");
    int w = 0, h = 0;
    const auto num = [](std::string_view s, int& out) {
        const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
        return ec == std::errc() && end == s.data() + s.size() && !s.empty();
    };
    if (x == std::string::npos || !num(std::string_view(text).substr(0, x), w) || !num(std::string_view(text).substr(x + 1), h))
        throw usage("--size", "expected WIDTHxHEIGHT, e.g. 960x540, got '" + text + "'");
    if (w < 1 || h < 1 || w > 16384 || h > 16384) throw usage("--size", "width and height must be between 1 and 16384, got '" + text + "'");
    return {w, h};
}

// "AZ,EL" or "AZ,EL,DIST" in degrees (Orbit's convention, glint/graph/document.hpp).
std::pair<Orbit, bool> parseOrbit(const std::string& text) {
    std::vector<double> v;
    std::size_t at = 0;
    while (at <= text.size()) {
        const std::size_t comma = text.find(',', at);
        const std::string part = text.substr(at, comma == std::string::npos ? std::string::npos : comma - at);
        double x = 0.0;
        const auto [end, ec] = std::from_chars(part.data(), part.data() + part.size(), x);
        if (ec != std::errc() || end != part.data() + part.size() || part.empty() || !std::isfinite(x))
            throw usage("--orbit", "expected AZIMUTH,ELEVATION[,DISTANCE] in degrees, got '" + text + "'");
        v.push_back(x);
        if (comma == std::string::npos) break;
        at = comma + 1;
    }
    if (v.size() < 2 || v.size() > 3) throw usage("--orbit", "expected AZIMUTH,ELEVATION[,DISTANCE], got '" + text + "'");
    if (v.size() == 3 && !(v[2] > 0.0)) throw usage("--orbit", "the distance must be > 0");
    Orbit o;
    o.azimuth = v[0];
    o.elevation = v[1];
    if (v.size() == 3) o.distance = v[2];
    return {o, v.size() == 3};
}

}  // namespace

void addRenderOptions(CLI::App* c, RenderArgs& a, bool outRequired) {
    const auto group = [](CLI::Option* o) { o->group(kRenderOptionGroup); };
    group(c->add_option("--out", a.out, "Output pattern: frames/hair.####.png (.png or .tif; #### = frame number)")->required(outRequired));
    group(c->add_option("--mesh", a.mesh, "Mesh to render (default: the preset's mesh)"));
    group(c->add_option("--submesh", a.submesh, "Apply the highlight to this sub-mesh only; its bounding-box centre is the default O"));
    group(c->add_option("--head", a.head,
                        "The mesh file's head joint: its world transform is the model frame, O rides it "
                        "(default: the preset's scene.head; a VRM's humanoid head)"));
    group(c->add_option("--hair", a.hair,
                        "The sub-meshes that get the highlight: glob patterns on sub-mesh, node or material names, "
                        "comma-separated (default: scene.hair, else names containing \"hair\")")
              ->excludes("--submesh"));
    group(c->add_option("--front", a.front, "Which axis of the head frame the character faces: +Z (default), -Z, +X, -X, +Y, -Y"));
    group(c->add_option("--animation", a.animation, "The mesh file's animation to play (default: each node's first)"));
    group(c->add_option("--size", a.size, "Image size WIDTHxHEIGHT (default 960x540)"));
    group(c->add_flag("--turntable", a.turntable, "Orbit the camera once around its target over the frames (keeps distance and elevation)"));
    group(c->add_option("--turntable-frames", a.turntableFrames,
                        "The frames one --turntable turn spans (default: the frames rendered); a farm chunk gets the shot's"));
    group(c->add_option("--orbit", a.orbit, "Camera at AZIMUTH,ELEVATION[,DISTANCE] (degrees) around its target, for every frame"));
    group(c->add_option("--camera", a.camera, "Camera eye X,Y,Z, model-local, for every frame"));
    group(c->add_flag("--fit", a.fit, "Aim the camera at the mesh's bounding-box centre from a distance that fits the whole mesh "
                                      "(keeps the view direction; for meshes other than the preset's)"));
    group(c->add_option("--light", a.light, "Point light position X,Y,Z, model-local, for every frame"));
    group(c->add_option("--light-dir", a.lightDir, "Directional light travelling along X,Y,Z, for every frame")->excludes("--light"));
    group(c->add_option("--gamma", a.gamma, "Pseudonormal blend gamma in [0, 1] (overrides the preset)")->check(CLI::Range(0.0, 1.0)));
    addShotOptions(c, kRenderOptionGroup,
                   {a.scene, a.sceneCamera, a.sceneLight, a.sceneNode, a.sceneFrameOffset, a.assetPaths});
    group(c->add_option("--lookup", a.lookup, "cube (default: the guide sphere's cube map) or direct (the shifted masks at u(b), v(b))"));
    group(c->add_option("--view", a.view, "final (default), highlight, diffuse, normals, pseudonormals or blended"));
    group(c->add_option("--cube-size", a.cubeSize, "Cube map face size N (default 512)")->check(CLI::Range(1, 8192)));
    group(c->add_option("--samples", a.samples, "MSAA samples (default 4; 1 = off)")->check(CLI::Range(1, 32)));
    group(c->add_option("--fov", a.fov, "Vertical field of view in degrees (default: the --scene camera's lens, else 30)")
              ->check(CLI::Range(1.0, 170.0)));
    group(c->add_option("--background", a.background, "Background colour R,G,B, linear, 0-1 (default 0.2,0.21,0.24)"));
    group(c->add_flag("--no-outline", a.noOutline, "No inverted-hull outline"));
    group(c->add_flag("--guide-sphere", a.guideSphere, "Draw the guide sphere as a wireframe"));
}

void addRenderCommand(CLI::App& app, RenderArgs& a) {
    CLI::App* c = app.add_subcommand("render", "Render frames of the mesh with toon shading and the highlight, offscreen (EGL)");
    c->add_option("preset", a.preset, "Preset file (JSON)")->required();
    c->add_option("--frames", a.frames, "Frames: 1-240, 1-240x2, 1,5,10-20 (default: the preset's frame)");
    c->add_option("--frame", a.frame, "One frame (same as --frames F)")->excludes("--frames");
    addRenderOptions(c, a);
    c->add_flag("--resume", a.resume, "Skip frames whose file exists and decodes whole (and clear temporaries of killed runs)");
    c->add_option("--progress", a.progress, kProgressHelp);
    c->add_flag("-q,--quiet", a.quiet, "Print nothing on success");
    c->add_option("--manifest", a.manifest,
                  "When every frame is done, write a JSON manifest: preset hash, Glint version, options, frames and "
                  "every file's SHA-256 (docs/farm.md)");
}

RenderSetup prepareRender(const RenderArgs& a) {
    RenderSetup r;
    // Usage first, before anything is read or written.
    if (!a.size.empty()) std::tie(r.width, r.height) = parseSize(a.size);
    const std::optional<render::HighlightLookup> lookup = a.lookup.empty() ? render::HighlightLookup::CubeMap
                                                                             : render::lookupFromName(a.lookup);
    if (!lookup) throw usage("--lookup", "unknown lookup '" + a.lookup + "' (known: cube, direct)");
    const std::optional<render::DebugView> view = a.view.empty() ? render::DebugView::Final : render::debugViewFromName(a.view);
    if (!view) throw usage("--view", "unknown view '" + a.view + "' (known: final, highlight, diffuse, normals, pseudonormals, blended)");
    r.lookup = *lookup;
    r.view = *view;
    (void)progressModeFor(a.progress, a.quiet);   // a bad --progress is a usage error before anything is read
    if (a.turntable && (!a.orbit.empty() || !a.camera.empty()))
        throw usage("--turntable", "--turntable moves the camera itself: leave out --orbit and --camera");
    if (!a.turntableFrames.empty() && !a.turntable) throw usage("--turntable-frames", "needs --turntable");
    if (!a.orbit.empty() && !a.camera.empty()) throw usage("--orbit", "give --orbit or --camera, not both");
    std::optional<FrontAxis> front;
    if (!a.front.empty()) {
        front = frontAxisFromName(a.front);
        if (!front) throw usage("--front", "unknown axis '" + a.front + "' (known: +Z, -Z, +X, -X, +Y, -Y)");
    }
    if (!a.head.empty() && !a.sceneNode.empty())
        throw usage("--head", "--head and --scene-node both choose the model frame: give one");
    if (!a.manifest.empty()) checkManifestPath(a.manifest, "--manifest");
    const OutputPattern pattern = OutputPattern::parse(a.out, "--out");
    if (pattern.hasFace()) throw usage("--out", "a render is one image per frame: remove {face} from the pattern");
    {
        const std::optional<ImageFormat> f = formatFromExtension(pattern.expand(1));
        if (!f || *f == ImageFormat::Exr) throw usage("--out", "rendered frames are written as .png or .tif, got '" + a.out + "'");
    }
    std::optional<glm::dvec3> eye, lightPos, lightDir;
    if (!a.background.empty()) {
        r.background = parseVec3(a.background, "--background");
        for (int k = 0; k < 3; ++k)
            if (!((*r.background)[k] >= 0.0 && (*r.background)[k] <= 1.0))
                throw usage("--background", "each component must be in [0, 1], got '" + a.background + "'");
    }
    if (!a.camera.empty()) eye = parseVec3(a.camera, "--camera");
    if (!a.light.empty()) lightPos = parseVec3(a.light, "--light");
    if (!a.lightDir.empty()) {
        lightDir = parseVec3(a.lightDir, "--light-dir");
        if (*lightDir == glm::dvec3(0.0)) throw usage("--light-dir", "the direction must not be zero");
    }
    std::optional<std::pair<Orbit, bool>> orbit;
    if (!a.orbit.empty()) orbit = parseOrbit(a.orbit);
    std::vector<int>& frames = r.frames;
    if (!a.frames.empty()) frames = parseFrameRange(a.frames, "--frames");
    const AssetAccess assets = assetAccessFromFolders(a.assetPaths, "--asset-path");

    const fs::path presetPath = a.preset;
    r.doc = loadPreset(presetPath);
    Document& doc = r.doc;
    if (frames.empty()) frames = {a.frame.value_or(doc.frame)};
    if (frames.size() > 1 && !pattern.hasFrame())
        throw usage("--out", "several frames need a frame number token (#### or %04d) in '" + pattern.text() + "'");
    // The turn: frame turn[k] is at k/turn.size() of a full circle, whatever frames are rendered.
    std::map<int, std::size_t> turnIndex;
    std::size_t turnLength = frames.size();
    if (a.turntable) {
        const std::vector<int> turn = a.turntableFrames.empty() ? frames : parseFrameRange(a.turntableFrames, "--turntable-frames");
        turnLength = turn.size();
        for (std::size_t k = 0; k < turn.size(); ++k) turnIndex.emplace(turn[k], k);
        for (const int f : frames)
            if (!turnIndex.count(f))
                throw usage("--turntable-frames", "frame " + std::to_string(f) + " is not in the turn's frames '" +
                                                      a.turntableFrames + "'");
    }
    for (const int f : frames) r.files.push_back(pattern.expand(f));

    if (!a.mesh.empty()) r.meshPath = a.mesh;
    else if (doc.mesh) r.meshPath = confinedMeshPath(doc, presetPath, assets);   // docs/security.md
    else throw usage("--mesh", a.preset + " names no mesh: pass --mesh FILE");
    r.character = std::make_shared<const Character>(loadCharacter(r.meshPath, assets));
    const Character& character = *r.character;
    r.mesh = &character.mesh;
    RigOptions cli;
    if (!a.head.empty()) cli.head = a.head;
    cli.front = front;
    if (!a.hair.empty()) cli.hair = a.hair;
    if (!a.submesh.empty()) cli.subMesh = a.submesh;
    cli.animation.animation = a.animation;
    const RigOptions options = rigOptions(doc, cli);
    if (options.head && !a.sceneNode.empty())
        throw usage("--scene-node", "the preset's scene.head already chooses the model frame: leave out --scene-node");
    // The character's clock before the shot changes the document's frame range.
    const ShotClock clock = characterClock(character, doc, a.sceneFrameOffset, options.animation);
    r.rig = std::make_shared<const CharacterRig>(r.character, options, clock);
    const CharacterRig& rig = *r.rig;
    r.highlight = rig.hair();
    // Drawn deformed when something moves it: a head bone (the model frame follows it) or an
    // animation. A still file without a head keeps its coordinates as the model frame.
    r.deform = !character.skin.empty() && (rig.headNode() || rig.animated());
    std::optional<CameraLens> lens;
    if (!a.scene.empty()) {
        SceneImportOptions so;
        so.camera = a.sceneCamera;
        so.light = a.sceneLight;
        so.node = a.sceneNode;
        setShotTiming(so, doc, a.sceneFrameOffset);
        // One file for the character and the shot: one timeline (the character's earliest key).
        std::error_code ec;
        if (!a.sceneFrameOffset && rig.animated() && fs::equivalent(a.scene, r.meshPath, ec)) so.startTime = clock.startTime;
        so.assets = assets;
        so.firstFrame = *std::min_element(frames.begin(), frames.end());
        so.lastFrame = *std::max_element(frames.begin(), frames.end());
        so.wholeShot = true;   // as glint bake: every chunk sees the same scene
        const ImportedScene shot = importScene(a.scene, so);
        r.warnings = shot.warnings;
        lens = shot.lens;
        applyImportedScene(doc, shot);
    } else if (a.sceneFrameOffset) {
        throw usage("--scene-frame-offset", "needs --scene");
    }
    for (const std::string& line : rig.choices()) r.notes.push_back(r.meshPath.string() + ": " + line);
    // The lens: --fov, else the shot camera's; the image keeps the camera's aspect unless --size.
    const double fov = a.fov ? *a.fov : lens ? lens->fovYDegrees : 30.0;
    if (r.width == 0) {
        r.width = 960;
        r.height = lens && lens->aspect ? std::clamp(static_cast<int>(std::lround(960.0 / *lens->aspect)), 1, 16384) : 540;
    }
    // The preset bound to the character as glint bake, fit and export bind it (presetContext),
    // with --head, --hair, --submesh and --front on top.
    const EvalContext baseCtx = characterContext(r.rig, presetPath.string());

    // Every frame's inputs up front: a bad curve value at frame 200 is bad input, found
    // before the first file is written.
    const auto inputsAt = [&](std::size_t index) {
        EvalContext ctx = baseCtx;
        ctx.frame = frames[index];
        const Evaluated evaluated = evaluate(doc, ctx);
        render::FrameInputs in = render::frameInputs(evaluated, fov);
        if (lens && !a.fov && lens->nearPlane) {
            in.camera.nearPlane = *lens->nearPlane;
            in.camera.farPlane = lens->farPlane.value_or(0.0);
        }
        if (r.deform) in.deformation = rig.deformationAt(static_cast<double>(frames[index]), evaluated.sceneState.model);
        if (a.gamma) in.shading.gamma = *a.gamma;
        if (lightPos) in.scene.light = Light::point(*lightPos);
        if (lightDir) in.scene.light = Light::directional(*lightDir);
        if (a.fit) {
            // The same direction, aimed at the box centre, far enough for the bounding sphere.
            const Aabb box = r.deform && !in.deformation.bounds.empty() ? in.deformation.bounds : boundingBox(character.mesh);
            glm::dvec3 dir = in.camera.eye - in.camera.target;
            if (glm::length(dir) < 1e-12) dir = {0.0, 0.0, 1.0};
            const double radius = std::max(0.5 * glm::length(box.size()), 1e-6);
            const double distance = 1.1 * radius / std::sin(glm::radians(fov) * 0.5);
            in.camera.target = box.centre();
            in.camera.eye = box.centre() + glm::normalize(dir) * distance;
            in.scene.eye = in.camera.eye;
        }
        const glm::dvec3 target = in.camera.target;
        std::optional<glm::dvec3> newEye = eye;
        if (orbit) {
            Orbit o = orbit->first;
            if (!orbit->second || a.fit) o.distance = std::max(glm::length(in.camera.eye - target), 1e-6);
            newEye = orbitEye(target, o);
        }
        if (a.turntable) {
            // Same distance and elevation, azimuth advanced by a full turn over the turn's frames.
            const glm::dvec3 rel = in.camera.eye - target;
            Orbit o;
            o.distance = std::max(glm::length(rel), 1e-6);
            o.elevation = glm::degrees(std::asin(std::clamp(rel.y / o.distance, -1.0, 1.0)));
            o.azimuth = glm::degrees(std::atan2(rel.x, rel.z)) +
                        360.0 * static_cast<double>(turnIndex.at(frames[index])) / static_cast<double>(turnLength);
            newEye = orbitEye(target, o);
        }
        if (newEye) {
            in.camera.eye = *newEye;
            in.scene.eye = *newEye;
        }
        return in;
    };
    r.inputs.reserve(frames.size());
    for (std::size_t i = 0; i < frames.size(); ++i) r.inputs.push_back(inputsAt(i));

    std::set<fs::path> folders;
    for (const std::string& file : r.files)
        if (folders.insert(fs::path(file).parent_path()).second) prepareOutputFolder(file, "--out");
    r.folders.assign(folders.begin(), folders.end());
    return r;
}

int runRender(const RenderArgs& a) {
    // From the start: a SIGINT/SIGTERM while the mesh loads or the frames are evaluated
    // stops the render before its first image, with the documented exit 1.
    const StopSignals signals;
    const RenderSetup setup = prepareRender(a);
    printWarnings(setup.warnings);
    if (!a.quiet)
        for (const std::string& note : setup.notes) std::cerr << "glint: " << note << "\n";
    const std::vector<int>& frames = setup.frames;
    const std::vector<render::FrameInputs>& inputs = setup.inputs;
    const int width = setup.width, height = setup.height;
    const Document& doc = setup.doc;
    const fs::path& meshPath = setup.meshPath;
    if (a.resume)   // hidden temporaries of killed runs, as glint bake --resume clears them
        for (const fs::path& dir : setup.folders) removeStaleBakeTemporaries(dir.string());

    render::HeadlessContext context;
    render::Renderer renderer;
    renderer.setMesh(*setup.mesh, setup.deform ? &setup.character->skin : nullptr);
    for (const std::string& w : renderer.warnings()) std::cerr << "glint: warning: " << meshPath.string() << ": " << w << "\n";
    render::OffscreenTarget target(width, height);
    render::RenderSettings settings;
    settings.lookup = setup.lookup;
    settings.view = setup.view;
    settings.cubeSize = a.cubeSize;
    settings.samples = a.samples;
    settings.outline = !a.noOutline;
    if (setup.background) settings.background = *setup.background;
    settings.guideSphere = a.guideSphere;
    settings.highlightSubMeshes = setup.highlight;
    // A character's guide sphere is drawn around its hair, not its whole body.
    if (!setup.highlight.empty() || setup.rig->headNode()) settings.guideSphereRadius = setup.rig->hairRadius();

    const ProgressMode progressMode = progressModeFor(a.progress, a.quiet);
    ProgressReporter progress(progressMode, "rendered", frames.size(), a.out, listFilesFor(progressMode, a.quiet));
    for (std::size_t i = 0; i < frames.size(); ++i) {
        if (gStopRequested.load())
            throw Interrupted("interrupted: finished frames are in place; rerun with --resume to complete the render");
        const std::string& file = setup.files[i];
        if (a.resume && fs::exists(file)) {
            // Kept only when it decodes whole, at this size, as this frame; else rendered again.
            const std::string why = imageFileProblem(file, width, height, {{"glint:frame", std::to_string(frames[i])}});
            if (why.empty()) {
                progress.skipped(frames[i]);
                continue;
            }
            if (!a.quiet) progress.note("glint: " + file + ": " + why + "; rendering it again");
        }
        const auto t0 = std::chrono::steady_clock::now();
        renderer.render(inputs[i], settings, target.target());
        const render::Rgba8Image img = target.read();
        writeDisplayImage(file, img.width, img.height, img.rgba.data(),
                          {{"glint:frame", std::to_string(frames[i])}, {"glint:preset", doc.name},
                           {"glint:view", std::string(render::debugViewName(setup.view))},
                           {"glint:lookup", std::string(render::lookupName(setup.lookup))}});
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        progress.frame(frames[i], {file}, seconds);
    }
    if (!a.manifest.empty()) {
        std::vector<ManifestEntry> entries;
        for (std::size_t i = 0; i < frames.size(); ++i) entries.push_back({frames[i], setup.files[i]});
        writeManifest(a.manifest, a.preset, renderOptionsJson(a), frames, entries);
    }
    progress.done(" on " + render::Renderer::contextDescription());
    return kExitOk;
}

}  // namespace glint::cli
