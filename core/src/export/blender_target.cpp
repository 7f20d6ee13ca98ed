// glint export --target blender (docs/engines/blender.md): glint_blender.py
// (templates/blender/glint_blender.py, the package's data put in), a script that builds
// Glint's direct lookup as a Blender material node group ("Glint Highlight"), keys its
// parameters per frame, drives the camera and light inputs and can build the shot.
//
// Blender's shader nodes cannot run the lookup's text (core/src/rule/), so the node
// builder (templates/blender/glint_blender.py) is the one other implementation of it: node
// by node, texture_space.glsl's shift, lat-long mapping and mask sampling, lookup.glsl's
// layer loop and step III, and highlight_rule.glsl's inverseOp (translate, rotate, scale,
// split) and blendLayer. It reads each frame's values from the frame's data block by its
// layout (core/src/rule/frame_data.hpp, written into the script), as the shaders do;
// tests/engines/test_blender.cpp renders it in Blender against Glint's own render. A
// square operation has no exact node form here and is refused.
//
// Baked mode (--mode baked): Blender's shader nodes have no cube-map texture, so every
// frame's highlight is baked as a lat-long image (writeBakedLatLongs, 4N x 2N for
// --cube-size N) that the same node group reads at the lookup direction's (u, v) in place
// of the layers; the script keys which image plays at each exported frame.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include <nlohmann/json.hpp>

#include "glint/bake/baker.hpp"
#include "glint/bake/direction_table.hpp"
#include "glint/bake/frame_data.hpp"
#include "glint/bake/layer_ops.hpp"
#include "glint/error.hpp"
#include "glint/io/image.hpp"
#include "package.hpp"
#include "templates.hpp"

namespace glint::export_detail {

namespace {

const char* opName(LayerOpKind kind) {
    switch (kind) {
        case LayerOpKind::Translate: return "translate";
        case LayerOpKind::Rotate: return "rotate";
        case LayerOpKind::Scale: return "scale";
        case LayerOpKind::Split: return "split";
        case LayerOpKind::Square: return "square";
    }
    return "translate";
}

const char* blendText(BlendMode m) {
    switch (m) {
        case BlendMode::Add: return "add";
        case BlendMode::Screen: return "screen";
        case BlendMode::Over: return "over";
    }
    return "add";
}

std::string layerLabel(const LayerSpec& l, std::size_t index) {
    return l.name.empty() ? "layer " + std::to_string(index) : "highlight '" + l.name + "'";
}

// One operation's (a, b) at zero shift as resolveOps packs it; an operation at rest
// (which resolveOps leaves out) as the same kind's identity.
nlohmann::json resolvedOp(const LayerSpec& layer, std::size_t k) {
    LayerSpec one = layer;
    one.ops = {layer.ops[k]};
    const std::vector<ResolvedOp> r = resolveOps(one, Offset{});
    glm::vec4 a{0.0f}, b{0.0f};
    if (!r.empty()) {
        a = r.front().a;
        b = r.front().b;
    } else if (layer.ops[k].kind != LayerOpKind::Translate) {
        a = {0.5f, 0.5f, 1.0f, 0.0f};  // pivot anywhere, cos 1 / unit axis, nothing else
    }
    return nlohmann::json::array({nlohmann::json::array({a.x, a.y, a.z, a.w}), nlohmann::json::array({b.x, b.y, b.z, b.w})});
}

nlohmann::json vec3(const glm::dvec3& v) { return {v.x, v.y, v.z}; }

// What the script needs, checked: the node structure (layers, their blend modes and
// operations, the map mode, the light's kind) is one for all frames.
// In baked mode the layers are in the images: no layer is listed (the group has no layer
// nodes), and any operation the baker runs (square too) is fine.
nlohmann::json scriptData(const Package& pkg) {
    const bool baked = pkg.options.mode == ExportMode::Baked;
    const int layerCount = baked ? 0 : pkg.layerCount();
    const ExportFrame& first = pkg.frames.front();
    nlohmann::json j;
    j["preset"] = pkg.options.presetName;
    j["mode"] = baked ? "baked" : "direct";
    j["mask"] = {{"width", pkg.maskWidth}, {"height", pkg.maskHeight}};
    j["map_blend"] = blendText(mapBlendMode(first.sphere));
    j["light_type"] = first.light.kind == Light::Kind::Point ? "point" : "directional";
    if (baked) {
        nlohmann::json files = nlohmann::json::array();
        for (const nlohmann::json& f : pkg.params["frames"]) files.push_back(f["latlong"]);
        j["latlong"] = {{"width", pkg.params["latlong"]["width"]}, {"height", pkg.params["latlong"]["height"]}, {"files", files}};
    }
    nlohmann::json layers = nlohmann::json::array();
    for (int i = 0; i < layerCount; ++i) {
        const std::size_t index = pkg.layers[static_cast<std::size_t>(i)];
        const LayerSpec& l = first.sphere.layers[index];
        nlohmann::json ops = nlohmann::json::array();
        for (std::size_t k = 0; k < l.ops.size(); ++k) {
            const LayerOpKind kind = l.ops[k].kind;
            if (kind == LayerOpKind::Square)
                throw InputError(Diagnostic{"", layerLabel(l, index) + ", operation " + std::to_string(k + 1) + " (square" +
                                                    (l.ops[k].node.empty() ? std::string() : ", node '" + l.ops[k].node + "'") + ")",
                                            "the blender target builds translate, rotate, scale and split as nodes; a square "
                                            "operation is not supported there (the glsl and hlsl targets run the rule itself)"});
            ops.push_back(opName(kind));
        }
        char mask[32];
        std::snprintf(mask, sizeof mask, "masks/layer_%02d.png", i);
        layers.push_back({{"name", l.name}, {"mask", mask}, {"blend", blendText(l.blend)}, {"ops", ops},
                          {"base", rule::glintLayerBase(i, pkg.maxOps)}});
    }
    j["layers"] = layers;
    // The data block's layout (core/src/rule/frame_data.hpp): the node builder reads each
    // frame's O, gamma, toon colours and layers' weights, limits and colours from its
    // "data" by these names, as the shaders do.
    nlohmann::json layout = nlohmann::json::object();
#define GLINT_LAYOUT_JSON(name, value, what) layout[#name] = value;
    GLINT_FRAME_DATA_LAYOUT(GLINT_LAYOUT_JSON)
#undef GLINT_LAYOUT_JSON
    j["layout"] = layout;
    nlohmann::json frames = nlohmann::json::array();
    for (const ExportFrame& f : pkg.frames) {
        const std::string at = "frame " + std::to_string(f.frame);
        if (mapBlendMode(f.sphere) != mapBlendMode(first.sphere))
            throw InputError(Diagnostic{"", at, "the sphere's map mode changes over the frames: the blender target builds one node group"});
        if (f.light.kind != first.light.kind)
            throw InputError(Diagnostic{"", at, "the light changes between point and directional over the frames: the blender target keys one light"});
        nlohmann::json fr;
        fr["frame"] = f.frame;
        const std::vector<std::size_t> blockLayers(pkg.layers.begin(), pkg.layers.begin() + layerCount);
        const std::vector<UvBox> extents(pkg.extents.begin(), pkg.extents.begin() + layerCount);
        fr["data"] = exportFrameData(f.sphere, f.shading, blockLayers, pkg.maxOps, extents);
        nlohmann::json fl = nlohmann::json::array();
        for (int i = 0; i < layerCount; ++i) {
            const std::size_t index = pkg.layers[static_cast<std::size_t>(i)];
            const LayerSpec& l = f.sphere.layers[index];
            const LayerSpec& l0 = first.sphere.layers[index];
            if (l.blend != l0.blend)
                throw InputError(Diagnostic{"", at + ", " + layerLabel(l, index), "the blend mode changes over the frames: the blender target builds one node group"});
            bool sameOps = l.ops.size() == l0.ops.size();
            for (std::size_t k = 0; sameOps && k < l.ops.size(); ++k) sameOps = l.ops[k].kind == l0.ops[k].kind;
            if (!sameOps)
                throw InputError(Diagnostic{"", at + ", " + layerLabel(l, index), "the operations change over the frames: the blender target builds one node group"});
            // Every operation, at rest too (the block leaves those out; the node group has
            // a node for each).
            nlohmann::json ops = nlohmann::json::array();
            for (std::size_t k = 0; k < l.ops.size(); ++k) ops.push_back(resolvedOp(l, k));
            fl.push_back({{"ops", ops}});
        }
        fr["layers"] = fl;
        fr["camera"] = {{"eye", vec3(f.camera.eye)}, {"target", vec3(f.camera.target)}, {"up", vec3(f.camera.up)},
                        {"fov_y_deg", f.camera.fovYDegrees}};
        if (f.light.kind == Light::Kind::Point)
            fr["light"] = {{"type", "point"}, {"position", vec3(f.light.position)}};
        else
            fr["light"] = {{"type", "directional"}, {"direction", vec3(f.light.direction)}};
        nlohmann::json mm = nlohmann::json::array();
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r) mm.push_back(f.model[c][r]);
        fr["model_matrix"] = mm;
        frames.push_back(fr);
    }
    j["frames"] = frames;
    return j;
}

// Baked mode's images: every frame's highlight (Baker::bakeInto with the frame's camera eye
// and light, as writeBakedCubes bakes cubes) as latlong/latlong_KKKK.png, K = 1, 2, ... the
// exported frames in order (Blender's image sequences number files from 1; the script
// keys which one plays at each frame). W x H = 4N x 2N for --cube-size N: about one pixel
// per cube texel around the equator. The pixels are in Glint's texture space as Blender's
// Image Texture node reads it: pixel (x, y) (row 0 the file's top row) holds the direction
// of u = (x + 0.5) / W, v = 1 - (y + 0.5) / H, its centre (Baker::bakeLatLong's grid is
// OpenEXR's, samples on the edges at x / (W - 1) and mirrored in u, so it is not used).
// RGB the premultiplied highlight sRGB-encoded, A its coverage; the masks 2N tall, as the
// cube's and glint render --cube-size N's.
void writeBakedLatLongs(Package& pkg) {
    const int n = pkg.options.cubeSize;
    if (n < 1 || n > 4096) throw InputError(Diagnostic{"", "--cube-size", "must be between 1 and 4096"});
    const int w = 4 * n, h = 2 * n;
    const std::size_t count = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
    std::vector<double> us(count), vs(count);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x);
            us[i] = (x + 0.5) / w;
            vs[i] = 1.0 - (y + 0.5) / h;
        }
    const DirectionTable table(w, us, vs);
    Baker baker;
    std::vector<float> rgba(count * 4);
    std::vector<std::uint8_t> px(count * 4);
    std::error_code ec;
    std::filesystem::create_directories(pkg.dir / "latlong", ec);
    const auto byte = [](double x) { return static_cast<std::uint8_t>(std::lround(std::clamp(x, 0.0, 1.0) * 255.0)); };
    for (std::size_t k = 0; k < pkg.frames.size(); ++k) {
        const ExportFrame& f = pkg.frames[k];
        SceneSpec scene;
        scene.eye = f.camera.eye;
        scene.light = f.light;
        baker.bakeInto(table, 2 * n, f.sphere, scene, rgba.data());
        for (std::size_t i = 0; i < count * 4; ++i)
            px[i] = byte(i % 4 == 3 ? static_cast<double>(rgba[i]) : srgbEncode(static_cast<double>(rgba[i])));
        char name[64];
        std::snprintf(name, sizeof name, "latlong/latlong_%04d.png", static_cast<int>(k + 1));
        writeDisplayImage(pkg.dir / name, w, h, px.data());
        pkg.files.emplace_back(name);
        pkg.params["frames"][k]["latlong"] = name;
    }
    pkg.params["latlong"] = {{"width", w},
                             {"height", h},
                             {"orientation", "Glint's texture space: pixel (x, y), row 0 the file's top row, is u = (x + 0.5) / W "
                                             "(u = 0.5 the front, +Z; u = 0.75 +X), v = 1 - (y + 0.5) / H (v = 1 the top, +Y)"},
                             {"numbering", "latlong_KKKK.png is the K-th exported frame (K from 1), listed in frames[i].latlong"},
                             {"rgb", "premultiplied highlight, sRGB-encoded"},
                             {"alpha", "coverage"}};
}


}  // namespace

void writeBlenderFiles(Package& pkg) {
    const bool baked = pkg.options.mode == ExportMode::Baked;
    if (baked) writeBakedLatLongs(pkg);
    std::string data = scriptData(pkg).dump();
    // Inside a Python r'''...''' string: no quote can close it early (JSON's own escape).
    std::string safe;
    for (const char c : data) {
        if (c == '\'') safe += "\\u0027";
        else safe += c;
    }
    pkg.writeText("glint_blender.py",
                  fillTemplate("blender/glint_blender.py", templates::kBlenderGlintBlenderPy, {{"PACKAGE_JSON", safe}}));
    pkg.readme = "glint_blender.py\n"
                 "    A Blender 3.4 script (Text editor > Run Script, or blender -P glint_blender.py -- --setup MESH.obj).\n";
    if (!baked)
        pkg.readme +=
            "    It builds the material node group \"Glint Highlight\" (Glint's direct lookup in nodes: the\n"
            "    pseudonormal blended by gamma, the lat-long mapping, each layer's (du, dv) from the camera and\n"
            "    light, its operations, its mask from masks/layer_NN.png, the blend modes and the toon diffuse,\n"
            "    out as Emission; input \"Highlight Only\" shows the highlight term alone) and the material\n"
            "    \"Glint Highlight Material\" with the parameters keyed per frame; drivers (simple expressions,\n"
            "    no Python auto-run needed) feed the camera and light. --setup also imports the mesh and keys\n"
            "    the package's camera and light per frame. The parameters are in the script (from the same\n"
            "    frames as glint_params.json).\n";
    else
        pkg.readme +=
            "    Baked mode: it builds the material node group \"Glint Highlight\" that reads the frame's baked\n"
            "    image, latlong/latlong_KKKK.png, at the lookup direction's lat-long (u, v) (the pseudonormal\n"
            "    blended by gamma) and puts it on the toon diffuse, out as Emission (input \"Highlight Only\":\n"
            "    the highlight term alone); the image that plays is keyed per frame (the K-th from the K-th\n"
            "    exported frame on). The camera is in the images: a camera other than the exported shot's keeps\n"
            "    the frame's picture. A driver (a simple expression) feeds the light to the toon diffuse.\n"
            "    --setup also imports the mesh and keys the package's camera and light per frame.\n"
            "latlong/latlong_KKKK.png\n"
            "    Per exported frame, in order: the highlight as a lat-long image in Glint's texture space (u = 0.5\n"
            "    the front in the middle column, v = 1 the top row, pixel centres at ((x + 0.5) / W, 1 - (y + 0.5) / H)),\n"
            "    4N x 2N for --cube-size N; RGB the premultiplied highlight sRGB-encoded, A its coverage\n"
            "    (listed in glint_params.json frames[i].latlong). The masks below are not read in baked mode.\n";
}

}  // namespace glint::export_detail
