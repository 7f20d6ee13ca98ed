// glint export --target blender (docs/engines/blender.md): glint_blender.py
// (templates/blender/glint_blender.py, the package's data put in), a script that builds
// Glint's direct lookup as a Blender material node group ("Glint Highlight"), keys its
// parameters per frame, drives the camera and light inputs and can build the shot.
//
// Blender's shader nodes cannot run the lookup's text (core/src/rule/), so the node
// builder (templates/blender/glint_blender.py) is the one other implementation of it: node
// by node, texture_space.glsl's shift, lat-long mapping and mask sampling, lookup.glsl's
// layer loop and step III, and highlight_rule.glsl's inverseOp (every operation, named by its file in
// core/src/bake/operations/) and blendLayer. It reads each frame's values from the frame's data block by its
// layout (core/src/rule/frame_data.hpp, written into the script), as the shaders do;
// tests/engines/test_blender.cpp renders it in Blender against Glint's own render (every
// operation).
//
// Baked mode (--mode baked): Blender's shader nodes have no cube-map texture, so every
// frame's cube map is written as one strip of its six faces (writeBakedCubeStrips) that
// the node group reads as a GPU reads a cube map, in place of the layers; the script keys
// which strip plays at each exported frame.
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
#include "glint/math/cube.hpp"
#include "glint/bake/layer_ops.hpp"
#include "glint/bake/operation.hpp"
#include "glint/error.hpp"
#include "glint/io/image.hpp"
#include "archive.hpp"
#include "package.hpp"
#include "templates.hpp"

namespace glint::export_detail {

namespace {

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
    } else {
        const ResolvedOp& rest = operationType(layer.ops[k].kind).identity;
        a = rest.a;
        b = rest.b;
    }
    return nlohmann::json::array({nlohmann::json::array({a.x, a.y, a.z, a.w}), nlohmann::json::array({b.x, b.y, b.z, b.w})});
}

nlohmann::json vec3(const glm::dvec3& v) { return {v.x, v.y, v.z}; }

// What the script needs, checked: the node structure (layers, their blend modes and
// operations, the map mode, the light's kind) is one for all frames.
// In baked mode the layers are in the cube maps: no layer is listed (the group has no
// layer nodes).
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
        for (const nlohmann::json& f : pkg.params["frames"]) files.push_back(f["cube_strip"]);
        j["cube_strip"] = {{"size", pkg.params["cube_strip"]["size"]}, {"files", files}};
    } else {
        j["mask"]["row0"] = pkg.maskRow0;
        j["mask"]["rows"] = pkg.maskRows;
    }
    nlohmann::json layers = nlohmann::json::array();
    for (int i = 0; i < layerCount; ++i) {
        const std::size_t index = pkg.layers[static_cast<std::size_t>(i)];
        const LayerSpec& l = first.sphere.layers[index];
        nlohmann::json ops = nlohmann::json::array();
        for (std::size_t k = 0; k < l.ops.size(); ++k) {
            ops.push_back(operationType(l.ops[k].kind).name);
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
    // A character's head bone (docs/engines/blender.md, "On a skinned character").
    if (pkg.params.contains("head")) j["head"] = pkg.params["head"];
    return j;
}

// Baked mode's images: every frame's cube map (Baker::bakeCube with the frame's camera eye
// and light, as writeBakedCubes bakes it for the other targets) as one OpenEXR strip per
// frame, cubes/cube_KKKK.exr, K = 1, 2, ... the exported frames in order (Blender's image
// sequences number files from 1; the script keys which one plays at each frame). The six
// faces, +X -X +Y -Y +Z -Z in OpenGL's orientation (docs/layouts.md), stand side by side,
// each with a border of one texel taken from the faces next to it: the node group reads
// the face a direction falls on bilinearly between texel centres as a GPU's seamless cube
// filtering does, so the picture is glint render --lookup cube's at every cube size (a
// corner's border texel is the mean of the three texels around it, as OpenGL's seamless
// filtering takes it). Half floats, linear, premultiplied RGB (values above 1 kept), A
// the coverage.
void writeBakedCubeStrips(Package& pkg) {
    const int n = pkg.options.cubeSize;
    if (n < 1 || n > 4096) throw InputError(Diagnostic{"", "--cube-size", "must be between 1 and 4096"});
    const int p = n + 2, w = 6 * p;
    std::vector<float> rgba(static_cast<std::size_t>(w) * static_cast<std::size_t>(p) * 4);
    // Where each padded texel of each face reads from: its face and texel when inside,
    // else the texel of the neighbouring face its centre's direction falls on.
    struct Source {
        int face, column, row;
    };
    std::vector<Source> sources;
    sources.reserve(static_cast<std::size_t>(6) * static_cast<std::size_t>(p) * static_cast<std::size_t>(p));
    for (int f = 0; f < 6; ++f)
        for (int y = -1; y <= n; ++y)
            for (int x = -1; x <= n; ++x) {
                if (x >= 0 && x < n && y >= 0 && y < n) {
                    sources.push_back({f, x, y});
                    continue;
                }
                const glm::dvec3 d = directionOf({static_cast<CubeFace>(f), (x + 0.5) / n, (y + 0.5) / n});
                const CubeTexel t = texelOf(d, n);
                sources.push_back({static_cast<int>(t.face), t.column, t.row});
            }
    Baker baker;
    std::error_code ec;
    std::filesystem::create_directories(pkg.dir / "cubes", ec);
    ImageWriteOptions exr;
    exr.format = ImageFormat::Exr;
    exr.depth = SampleDepth::Half;
    exr.encoding = ColorEncoding::Linear;
    for (std::size_t k = 0; k < pkg.frames.size(); ++k) {
        const ExportFrame& f = pkg.frames[k];
        SceneSpec scene;
        scene.eye = f.camera.eye;
        scene.light = f.light;
        const CubeMapImage cube = baker.bakeCube(f.sphere, scene, n);
        std::vector<RgbaImage> faces;
        for (const CubeFace face : kCubeFaces) faces.push_back(cube.face(face));
        std::size_t at = 0;
        for (int face = 0; face < 6; ++face)
            for (int y = 0; y < p; ++y)
                for (int x = 0; x < p; ++x, ++at) {
                    const Source& src = sources[at];
                    const glm::vec4 v = faces[static_cast<std::size_t>(src.face)].pixel(src.column, src.row);
                    float* q = &rgba[(static_cast<std::size_t>(y) * static_cast<std::size_t>(w) +
                                      static_cast<std::size_t>(face * p + x)) * 4];
                    for (int c = 0; c < 4; ++c) q[c] = v[c];
                }
        // The corners: the mean of the face's corner texel and the two border texels beside it.
        for (int face = 0; face < 6; ++face)
            for (const auto& [cx, cy] : {std::pair{0, 0}, std::pair{p - 1, 0}, std::pair{0, p - 1}, std::pair{p - 1, p - 1}}) {
                const int ix = cx == 0 ? 1 : p - 2, iy = cy == 0 ? 1 : p - 2;
                const auto texel = [&](int x, int y) {
                    return &rgba[(static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(face * p + x)) * 4];
                };
                float* q = texel(cx, cy);
                const float *a = texel(ix, iy), *b = texel(cx, iy), *c = texel(ix, cy);
                for (int ch = 0; ch < 4; ++ch) q[ch] = (a[ch] + b[ch] + c[ch]) / 3.0f;
            }
        char name[64];
        std::snprintf(name, sizeof name, "cubes/cube_%04d.exr", static_cast<int>(k + 1));
        writeImage(pkg.dir / name, w, p, rgba.data(), exr);
        pkg.files.emplace_back(name);
        pkg.params["frames"][k]["cube_strip"] = name;
    }
    pkg.params["cube_strip"] = {{"size", n},
                                {"width", w},
                                {"height", p},
                                {"faces", {"px", "nx", "py", "ny", "pz", "nz"}},
                                {"layout", "the six faces side by side in this order, each (N + 2) x (N + 2): the face in "
                                           "OpenGL's orientation (docs/layouts.md, faces) with a border of one texel from "
                                           "the faces next to it"},
                                {"numbering", "cube_KKKK.exr is the K-th exported frame (K from 1), listed in frames[i].cube_strip"},
                                {"format", "OpenEXR, half float, RGBA"},
                                {"rgb", "premultiplied highlight, linear (values above 1 kept)"},
                                {"alpha", "coverage"}};
}

}  // namespace

void writeBlenderFiles(Package& pkg) {
    const bool baked = pkg.options.mode == ExportMode::Baked;
    if (baked) writeBakedCubeStrips(pkg);
    std::string data = scriptData(pkg).dump();
    // Inside a Python r'''...''' string: no quote can close it early (JSON's own escape).
    std::string safe;
    for (const char c : data) {
        if (c == '\'') safe += "\\u0027";
        else safe += c;
    }
    pkg.writeText("glint_blender.py",
                  fillTemplate("blender/glint_blender.py", templates::kBlenderGlintBlenderPy, {{"PACKAGE_JSON", safe}}));
    // The add-on (templates/blender/glint_addon.py as glint_highlight/__init__.py): the same
    // for every package; it loads a package's glint_blender.py onto the selected mesh.
    pkg.writeText("glint_blender_addon.zip", zipArchive({{"glint_highlight/__init__.py", std::string(templates::kBlenderGlintAddonPy)}}));
    pkg.writeText("README.md", std::string(templates::kBlenderREADMEMd));
    pkg.readme = "glint_blender_addon.zip, README.md\n"
                 "    The Blender add-on \"Glint Highlight\" (Edit > Preferences > Add-ons > Install...): a panel in\n"
                 "    Properties > Material that loads this package (or a preset, through the glint program named in\n"
                 "    its preferences) onto the selected mesh, reloads it and shows the frame table; README.md says how.\n"
                 "glint_blender.py\n"
                 "    A Blender 3.4 script (the add-on runs it; or Text editor > Run Script, or blender -P glint_blender.py\n"
                 "    -- --setup MESH.obj).\n";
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
            "    cube map, cubes/cube_KKKK.exr, in the direction of the gamma-blended pseudonormal, as a GPU reads\n"
            "    a cube map (the face, bilinear between texel centres, seamless at the edges), and puts it on\n"
            "    the toon diffuse, out as Emission (input \"Highlight Only\": the highlight term alone); the\n"
            "    image that plays is keyed per frame (the K-th from the K-th exported frame on). The camera is\n"
            "    in the cubes: a camera other than the exported shot's keeps the frame's picture. A driver (a\n"
            "    simple expression) feeds the light to the toon diffuse. --setup also imports the mesh and keys\n"
            "    the package's camera and light per frame.\n"
            "cubes/cube_KKKK.exr\n"
            "    Per exported frame, in order: Glint's cube map of the frame (" + std::to_string(pkg.options.cubeSize) + " per face), the six faces\n"
            "    +X -X +Y -Y +Z -Z side by side in OpenGL's orientation, each with a border of one texel from the\n"
            "    faces next to it; OpenEXR half float, RGB the premultiplied highlight, linear (values above 1\n"
            "    kept), A its coverage (listed in glint_params.json frames[i].cube_strip). The masks below are\n"
            "    not read in baked mode.\n";
}

}  // namespace glint::export_detail
