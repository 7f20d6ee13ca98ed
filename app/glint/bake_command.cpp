// glint bake: the six cube faces of one frame (and optionally a lat-long preview).
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <set>
#include <system_error>

#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "glint/bake/baker.hpp"
#include "glint/bake/pattern.hpp"
#include "glint/bake/preview.hpp"
#include "glint/error.hpp"
#include "glint/graph/evaluate.hpp"
#include "glint/graph/preset.hpp"
#include "glint/io/image.hpp"
#include "glint/io/mesh.hpp"

namespace fs = std::filesystem;

namespace glint::cli {
namespace {

InputError usage(const std::string& option, const std::string& message) {
    return InputError(Diagnostic{"", option, message});
}

glm::dvec3 parseVec3(const std::string& text, const std::string& option) {
    glm::dvec3 v{};
    std::size_t at = 0;
    for (int i = 0; i < 3; ++i) {
        const std::size_t comma = text.find(',', at);
        const std::string part = text.substr(at, comma == std::string::npos ? std::string::npos : comma - at);
        double x = 0.0;
        const auto [end, ec] = std::from_chars(part.data(), part.data() + part.size(), x);
        if (ec != std::errc() || end != part.data() + part.size() || part.empty() || !std::isfinite(x))
            throw usage(option, "expected three finite numbers X,Y,Z, got '" + text + "'");
        v[i] = x;
        if (i < 2 && comma == std::string::npos) throw usage(option, "expected three numbers X,Y,Z, got '" + text + "'");
        at = comma + 1;
        if (i == 2 && comma != std::string::npos) throw usage(option, "expected three numbers X,Y,Z, got '" + text + "'");
    }
    return v;
}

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

// Creates the folder if needed and checks that files can be made in it.
void prepareFolder(const fs::path& file, const std::string& option) {
    fs::path dir = file.parent_path();
    if (dir.empty()) dir = ".";
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) throw usage(option, "cannot create the output folder '" + dir.string() + "': " + ec.message());
    if (!fs::is_directory(dir)) throw usage(option, "'" + dir.string() + "' is not a folder");
    // Root passes access() checks everywhere, so really try to make a file there.
    const fs::path probe = temporarySibling(dir / ".glint-write-probe");
    std::FILE* f = std::fopen(probe.c_str(), "wb");
    if (!f) throw usage(option, "the output folder '" + dir.string() + "' is not writable");
    std::fclose(f);
    fs::remove(probe, ec);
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

}  // namespace

void addBakeCommand(CLI::App& app, BakeArgs& a) {
    CLI::App* c = app.add_subcommand("bake", "Bake the guide sphere's cube map (six faces) for one frame");
    c->add_option("preset", a.preset, "Preset file (JSON)")->required();
    c->add_option("--size", a.size, "Cube face size N in texels (N x N faces)")->check(CLI::Range(1, 8192));
    c->add_option("--out", a.out,
                  "Output pattern with a {face} token (px nx py ny pz nz) and optional frame padding "
                  "(#### or %04d), e.g. out/hair_{face}.####.png")
        ->required();
    c->add_option("--camera", a.camera, "Camera eye X,Y,Z in the model-local frame (overrides the preset)");
    c->add_option("--light", a.light, "Point light position X,Y,Z, model-local (overrides the preset)");
    c->add_option("--light-dir", a.lightDir, "Directional light travelling along X,Y,Z (overrides the preset)")
        ->excludes("--light");
    c->add_option("--frame", a.frame, "Frame number written into the file names (default: the preset's frame)");
    c->add_option("--threads", a.threads, "Worker threads (default: one per hardware thread)")
        ->check(CLI::Range(1, 256));
    c->add_option("--format", a.format, "png, exr or tif (default: from the pattern's extension)");
    c->add_option("--depth", a.depth, "8 or 16 (PNG, TIFF), half or float (EXR, TIFF)");
    c->add_option("--color", a.color, "srgb (default for PNG/TIFF) or linear (EXR is always linear)");
    c->add_option("--latlong", a.latlong,
                  "Also write the bake as a 4N x 2N lat-long image (RGBA, OpenEXR orientation) to this file");
    c->add_option("--preview", a.preview,
                  "Also write an opaque 4N x 2N lat-long picture over a dark grid, for looking at");
    c->add_option("--node", a.node, "The guide_sphere node to bake (default: the preset's output)");
    c->add_option("--mask-height", a.maskHeight, "Mask raster height H (width 2H; default 2N)")
        ->check(CLI::Range(8, 16384));
    c->add_flag("-q,--quiet", a.quiet, "Print nothing on success");
}

int runBake(const BakeArgs& a) {
    // Usage problems first, before any file is read or written.
    const OutputPattern pattern = OutputPattern::parse(a.out, "--out");
    if (!pattern.hasFace())
        throw usage("--out", "the pattern needs a {face} token for the six faces, e.g. out/hair_{face}.####.png");
    const ImageWriteOptions faceOptions = writeOptionsFor(pattern.expand(1, CubeFace::PX), a, "--out", true);
    std::optional<ImageWriteOptions> latOptions;
    if (!a.latlong.empty()) latOptions = writeOptionsFor(a.latlong, a, "--latlong", false);
    std::optional<ImageWriteOptions> previewOptions;
    if (!a.preview.empty()) previewOptions = writeOptionsFor(a.preview, a, "--preview", false);
    std::optional<glm::dvec3> eye, lightPos, lightDir;
    if (!a.camera.empty()) eye = parseVec3(a.camera, "--camera");
    if (!a.light.empty()) lightPos = parseVec3(a.light, "--light");
    if (!a.lightDir.empty()) {
        lightDir = parseVec3(a.lightDir, "--light-dir");
        if (*lightDir == glm::dvec3(0.0)) throw usage("--light-dir", "the direction must not be zero");
    }

    const fs::path presetPath = a.preset;
    const Document doc = loadPreset(presetPath);
    const EvalContext ctx = contextFor(doc, presetPath);
    Evaluated ev = evaluate(doc, ctx);
    if (!a.node.empty()) {
        const Node* n = doc.findNode(a.node);
        if (!n || n->type != node_types::kGuideSphere)
            throw usage("--node", "'" + a.node + "' is not a guide_sphere node of " + a.preset);
        ev.sphere = evaluateSphere(doc, a.node, ctx);
        ev.sphereNode = a.node;
    }
    if (eye) ev.scene.eye = *eye;
    if (lightPos) ev.scene.light = Light::point(*lightPos);
    if (lightDir) ev.scene.light = Light::directional(*lightDir);
    const int frame = a.frame.value_or(doc.frame);

    // {face} may name folders too (out/{face}/hair.png): prepare each distinct one.
    std::set<fs::path> folders;
    for (const CubeFace f : kCubeFaces)
        if (folders.insert(fs::path(pattern.expand(frame, f)).parent_path()).second)
            prepareFolder(pattern.expand(frame, f), "--out");
    if (!a.latlong.empty()) prepareFolder(a.latlong, "--latlong");
    if (!a.preview.empty()) prepareFolder(a.preview, "--preview");

    Baker baker({a.threads, a.maskHeight});
    const CubeMapImage cube = baker.bakeCube(ev.sphere, ev.scene, a.size);
    for (const CubeFace f : kCubeFaces) {
        const std::string file = pattern.expand(frame, f);
        ImageWriteOptions o = faceOptions;
        o.attributes = {{"glint:face", std::string(faceToken(f))},
                        {"glint:frame", std::to_string(frame)},
                        {"glint:preset", doc.name},
                        {"ImageDescription", "Glint guide-sphere cube face " + std::string(faceToken(f)) +
                                                 " (OpenGL orientation), premultiplied highlight"}};
        const RgbaImage img = cube.face(f);
        writeImage(file, img.width, img.height, img.rgba.data(), o);
        if (!a.quiet) std::cout << file << "\n";
    }
    if (latOptions || previewOptions) {
        const RgbaImage lat = baker.bakeLatLong(ev.sphere, ev.scene, 4 * a.size, 2 * a.size);
        const std::vector<std::pair<std::string, std::string>> meta{{"glint:layout", "latlong"},
                                                                    {"glint:frame", std::to_string(frame)}};
        if (latOptions) {
            ImageWriteOptions o = *latOptions;
            o.attributes = meta;
            writeImage(a.latlong, lat.width, lat.height, lat.rgba.data(), o);
            if (!a.quiet) std::cout << a.latlong << "\n";
        }
        if (previewOptions) {
            ImageWriteOptions o = *previewOptions;
            o.attributes = meta;
            const RgbaImage pic = latLongPreview(lat);
            writeImage(a.preview, pic.width, pic.height, pic.rgba.data(), o);
            if (!a.quiet) std::cout << a.preview << "\n";
        }
    }
    return kExitOk;
}

}  // namespace glint::cli
