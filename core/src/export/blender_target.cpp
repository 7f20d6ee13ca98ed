// glint export --target blender (docs/engines/blender.md): glint_blender.py, a script that
// builds Glint's direct lookup as a Blender material node group ("Glint Highlight"), keys
// its parameters per frame, drives the camera and light inputs and can build the shot.
//
// The nodes repeat, node by node, the lookup of engine_export.cpp kLookupBodyGlsl and the
// operations of core/src/rule/highlight_rule.glsl inverseOp (translate, rotate, scale,
// split): Blender's shader nodes cannot run that text, so the rule is written again in
// the node builder below; tests/engines/test_blender.cpp renders it in Blender against
// Glint's own render. A square operation has no exact node form here and is refused.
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
#include "glint/bake/layer_ops.hpp"
#include "glint/error.hpp"
#include "glint/io/image.hpp"
#include "package.hpp"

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
        layers.push_back({{"name", l.name}, {"mask", mask}, {"blend", blendText(l.blend)}, {"ops", ops}});
    }
    j["layers"] = layers;
    nlohmann::json frames = nlohmann::json::array();
    for (const ExportFrame& f : pkg.frames) {
        const std::string at = "frame " + std::to_string(f.frame);
        if (mapBlendMode(f.sphere) != mapBlendMode(first.sphere))
            throw InputError(Diagnostic{"", at, "the sphere's map mode changes over the frames: the blender target builds one node group"});
        if (f.light.kind != first.light.kind)
            throw InputError(Diagnostic{"", at, "the light changes between point and directional over the frames: the blender target keys one light"});
        nlohmann::json fr;
        fr["frame"] = f.frame;
        fr["origin"] = vec3(f.sphere.origin);
        fr["gamma"] = f.shading.gamma;
        const ToonParams& t = f.shading.toon;
        fr["toon"] = {{"lit", vec3(t.litColor)}, {"shadow", vec3(t.shadowColor)}, {"threshold", t.threshold},
                      {"softness", t.softness}, {"base", vec3(f.shading.baseColor)}};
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
            nlohmann::json ops = nlohmann::json::array();
            for (std::size_t k = 0; k < l.ops.size(); ++k) ops.push_back(resolvedOp(l, k));
            const MotionParams& m = l.motion;
            fl.push_back({{"alpha_view", m.alphaView}, {"alpha_light", m.alphaLight}, {"beta_view", m.betaView},
                          {"beta_light", m.betaLight}, {"dv_min", m.dvMin}, {"dv_max", m.dvMax},
                          {"color", vec3(l.color * l.intensity)}, {"ops", ops}});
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

// The script after its header (GLINT, the package data): the node builder.
constexpr const char* kBlenderScriptBody = R"PYTHON(GROUP_NAME = "Glint Highlight"
MATERIAL_NAME = "Glint Highlight Material"
TWO_PI = 2.0 * math.pi
BAKED = GLINT["mode"] == "baked"   # the layers baked per frame into latlong/ (docs/engines/blender.md)

# Frames. Glint's model-local frame (+Y up, the character faces +Z, +X its left) is the
# mesh object's own space: Blender's OBJ importer (bpy.ops.wm.obj_import, default axes)
# keeps the file's vertex coordinates and turns the object +90 degrees about X. So a
# model-local point p is p in object space, and Glint's world maps to Blender's world by
# GLINT_TO_BLENDER = Rx(+90 deg): (x, y, z) -> (x, -z, y); the object's matrix_world is
# GLINT_TO_BLENDER @ model_matrix. The node group works in the shaded object's space
# (Texture Coordinate > Object, Vector Transform world -> object), so it needs nothing else.
GLINT_TO_BLENDER = Matrix.Rotation(math.pi / 2.0, 4, 'X')


def package_dir():
    """The folder of this package (the masks are read from there)."""
    candidates = []
    try:
        candidates.append(os.path.dirname(os.path.abspath(__file__)))
    except NameError:
        pass
    for text in bpy.data.texts:
        if text.filepath and os.path.basename(text.filepath) == "glint_blender.py":
            candidates.append(os.path.dirname(bpy.path.abspath(text.filepath)))
    candidates.append(os.getcwd())
    anchor = GLINT["latlong"]["files"][0] if GLINT["mode"] == "baked" else GLINT["layers"][0]["mask"]
    for c in candidates:
        if os.path.isfile(os.path.join(c, anchor)):
            return c
    raise RuntimeError("glint_blender.py: cannot find the package's %s (%s) next to the script; "
                       "run the script from its package folder" %
                       ("baked images" if GLINT["mode"] == "baked" else "masks", anchor))


class _Nodes:
    """Builds a node tree: each helper makes one node and returns its output socket."""

    def __init__(self, tree):
        self.tree = tree
        self.depth = {}
        self.rows = {}

    def math(self, op, a, b=None, c=None):
        n = self.tree.nodes.new('ShaderNodeMath')
        n.operation = op
        n.use_clamp = False
        d = 0
        for i, v in enumerate((a, b, c)):
            if isinstance(v, bpy.types.NodeSocket):
                self.tree.links.new(v, n.inputs[i])
                d = max(d, self.depth.get(v.node.name, 0))
            elif v is not None:
                n.inputs[i].default_value = v
        self._relocate(n, d + 1)
        return n.outputs[0]

    def _relocate(self, n, d):
        self.depth[n.name] = d
        row = self.rows.get(d, 0)
        self.rows[d] = row + 1
        n.location = (180.0 * d, -40.0 * row)

    def add(self, a, b): return self.math('ADD', a, b)
    def sub(self, a, b): return self.math('SUBTRACT', a, b)
    def mul(self, a, b): return self.math('MULTIPLY', a, b)
    def div(self, a, b): return self.math('DIVIDE', a, b)
    def floor(self, a): return self.math('FLOOR', a)
    def fract(self, a): return self.math('FRACT', a)
    def atan2(self, y, x): return self.math('ARCTAN2', y, x)
    def less(self, a, b): return self.math('LESS_THAN', a, b)
    def greater(self, a, b): return self.math('GREATER_THAN', a, b)
    def lerp(self, a, b, t): return self.add(a, self.mul(t, self.sub(b, a)))

    def vmath(self, op, a, b=None, scale=None):
        n = self.tree.nodes.new('ShaderNodeVectorMath')
        n.operation = op
        d = 0
        for sock, v in ((n.inputs[0], a), (n.inputs[1], b), (n.inputs[3], scale)):
            if isinstance(v, bpy.types.NodeSocket):
                self.tree.links.new(v, sock)
                d = max(d, self.depth.get(v.node.name, 0))
            elif v is not None:
                sock.default_value = v
        self._relocate(n, d + 1)
        out = 'Value' if op in ('DOT_PRODUCT', 'LENGTH', 'DISTANCE') else 'Vector'
        return n.outputs[out]

    def separate(self, v):
        n = self.tree.nodes.new('ShaderNodeSeparateXYZ')
        self.tree.links.new(v, n.inputs[0])
        self._relocate(n, self.depth.get(v.node.name, 0) + 1)
        return n.outputs[0], n.outputs[1], n.outputs[2]

    def combine(self, x, y, z=0.0):
        n = self.tree.nodes.new('ShaderNodeCombineXYZ')
        d = 0
        for i, v in enumerate((x, y, z)):
            if isinstance(v, bpy.types.NodeSocket):
                self.tree.links.new(v, n.inputs[i])
                d = max(d, self.depth.get(v.node.name, 0))
            else:
                n.inputs[i].default_value = v
        self._relocate(n, d + 1)
        return n.outputs[0]

    def to_object(self, v, kind):
        n = self.tree.nodes.new('ShaderNodeVectorTransform')
        n.vector_type = kind
        n.convert_from = 'WORLD'
        n.convert_to = 'OBJECT'
        self.tree.links.new(v, n.inputs[0])
        self._relocate(n, self.depth.get(v.node.name, 0) + 1)
        return n.outputs[0]

    def image_node(self, image, u, v):
        """An Image Texture node reading `image` at (u, v), Closest (the caller asks at texel
        centres), wrapping."""
        n = self.tree.nodes.new('ShaderNodeTexImage')
        n.image = image
        n.interpolation = 'Closest'
        n.extension = 'REPEAT'
        n.projection = 'FLAT'
        uv = self.combine(u, v)
        self.tree.links.new(uv, n.inputs['Vector'])
        self._relocate(n, self.depth.get(uv.node.name, 0) + 1)
        return n

    def texel(self, image, u, v):
        """The red channel of `image` at (u, v) (image_node)."""
        n = self.image_node(image, u, v)
        s = self.tree.nodes.new('ShaderNodeSeparateColor')
        s.mode = 'RGB'
        self.tree.links.new(n.outputs['Color'], s.inputs[0])
        self._relocate(s, self.depth[n.name] + 1)
        return s.outputs[0]


def _angles(b, v):
    """Azimuth atan2(x, z) and elevation atan2(y, |xz|) of v (glintAngles)."""
    x, y, z = b.separate(v)
    horizontal = b.math('SQRT', b.add(b.mul(x, x), b.mul(z, z)))
    return b.atan2(x, z), b.atan2(y, horizontal)


def _bilinear(b, fetch, lerp, u, v, width, height, clamp_rows):
    """Bilinear between texel centres ((i + 0.5) / W, (j + 0.5) / H) of a W x H image,
    wrapping in u: four Closest lookups fetch(u, v) at texel centres (the image node's
    Repeat wraps), weighted here by lerp(a, b, t). Rows beyond [0, H) are 0 (a mask) or,
    with clamp_rows, the nearest row (a lat-long image: its top and bottom rows are the
    poles)."""
    x = b.sub(b.mul(u, float(width)), 0.5)
    y = b.sub(b.mul(v, float(height)), 0.5)
    xf = b.floor(x)
    yf = b.floor(y)
    fx = b.sub(x, xf)
    fy = b.sub(y, yf)
    u0 = b.div(b.add(xf, 0.5), float(width))
    u1 = b.div(b.add(xf, 1.5), float(width))
    if clamp_rows:
        v0 = b.div(b.add(b.math('MAXIMUM', yf, 0.0), 0.5), float(height))
        v1 = b.div(b.add(b.math('MINIMUM', yf, float(height) - 2.0), 1.5), float(height))
    else:
        v0 = b.div(b.add(yf, 0.5), float(height))
        v1 = b.div(b.add(yf, 1.5), float(height))
        # Rows outside [0, H) are 0.
        in0 = b.mul(b.greater(yf, -0.5), b.less(yf, float(height) - 0.5))
        in1 = b.mul(b.greater(yf, -1.5), b.less(yf, float(height) - 1.5))
    lower = lerp(fetch(u0, v0), fetch(u1, v0), fx)
    upper = lerp(fetch(u0, v1), fetch(u1, v1), fx)
    if not clamp_rows:
        lower = b.mul(lower, in0)
        upper = b.mul(upper, in1)
    return lerp(lower, upper, fy)


def _sample_mask(b, image, u, v, width, height):
    """glintSampleMask: bilinear between texel centres, wrapping in u, 0 beyond v."""
    return _bilinear(b, lambda x, y: b.texel(image, x, y), b.lerp, u, v, width, height, False)


def _inverse_op(b, kind, names, gin, q, du, dv):
    """inverseOp (core/src/rule/highlight_rule.glsl) of one operation: (q', keep)."""
    qx, qy = q
    if kind == "translate":
        ox, oy, _ = b.separate(gin[names[0]])
        return (b.sub(qx, ox), b.sub(qy, oy)), 1.0
    # Pivots travel with the layer's shift.
    px0, py0, _ = b.separate(gin[names[0]])
    px = b.add(px0, du)
    py = b.add(py0, dv)
    ax, ay, _ = b.separate(gin[names[1]])
    # d = (2 (unwrapNear(q.x, P.x) - P.x), q.y - P.y)
    dx = b.mul(2.0, b.sub(b.fract(b.add(b.sub(qx, px), 0.5)), 0.5))
    dy = b.sub(qy, py)
    keep = 1.0
    if kind == "rotate":   # axis = (cos, sin)
        sx = b.add(b.mul(ax, dx), b.mul(ay, dy))
        sy = b.sub(b.mul(ax, dy), b.mul(ay, dx))
    elif kind == "scale":  # axis = its unit direction, k = 1/scale - 1
        k = gin[names[2]]
        e = b.mul(b.add(b.mul(dx, ax), b.mul(dy, ay)), k)
        sx = b.add(dx, b.mul(e, ax))
        sy = b.add(dy, b.mul(e, ay))
    else:                  # split: axis = the cut's unit normal, h = gap / 2
        h = gin[names[2]]
        e = b.add(b.mul(dx, ax), b.mul(dy, ay))
        keep = b.sub(1.0, b.less(b.math('ABSOLUTE', e), h))          # not in the gap
        side = b.sub(b.mul(2.0, b.sub(1.0, b.less(e, 0.0))), 1.0)    # e >= 0 ? 1 : -1
        push = b.mul(side, h)
        sx = b.sub(dx, b.mul(push, ax))
        sy = b.sub(dy, b.mul(push, ay))
    # Within the half turn around the pivot: -1 <= s.x < 1.
    within = b.mul(b.sub(1.0, b.less(sx, -1.0)), b.less(sx, 1.0))
    keep = within if keep == 1.0 else b.mul(keep, within)
    return (b.add(px, b.mul(0.5, sx)), b.add(py, sy)), keep


def _op_inputs(layer, k, kind):
    """The group inputs of operation k of layer `layer` (names, socket types)."""
    p = "L%d %s%d " % (layer + 1, kind.capitalize(), k + 1)
    if kind == "translate":
        return [(p + "Offset", 'NodeSocketVector')]
    second = {"rotate": "CosSin", "scale": "Axis", "split": "Normal"}[kind]
    out = [(p + "Pivot", 'NodeSocketVector'), (p + second, 'NodeSocketVector')]
    if kind == "scale":
        out.append((p + "Amount", 'NodeSocketFloat'))
    if kind == "split":
        out.append((p + "HalfGap", 'NodeSocketFloat'))
    return out


def _op_values(kind, a, bb):
    """The inputs' values of one operation from its packed (a, b) (resolveOps)."""
    if kind == "translate":
        return [(a[0], a[1], 0.0)]
    out = [(a[0], a[1], 0.0), (a[2], a[3], 0.0)]
    if kind in ("scale", "split"):
        out.append(bb[0])
    return out


def group_inputs():
    """(name, socket type) of every input of the group, in order."""
    ins = [("Highlight Only", 'NodeSocketFloat')] + ([] if BAKED else [("Eye", 'NodeSocketVector')]) + [
           ("Light", 'NodeSocketVector'),
           ("Light Is Point", 'NodeSocketFloat'), ("Origin", 'NodeSocketVector'), ("Gamma", 'NodeSocketFloat'),
           ("Lit", 'NodeSocketColor'), ("Shadow", 'NodeSocketColor'), ("Threshold", 'NodeSocketFloat'),
           ("Softness", 'NodeSocketFloat'), ("Base", 'NodeSocketColor')]
    for i, layer in enumerate(GLINT["layers"]):
        p = "L%d " % (i + 1)
        ins += [(p + "Alpha View", 'NodeSocketFloat'), (p + "Alpha Light", 'NodeSocketFloat'),
                (p + "Beta View", 'NodeSocketFloat'), (p + "Beta Light", 'NodeSocketFloat'),
                (p + "dv Min", 'NodeSocketFloat'), (p + "dv Max", 'NodeSocketFloat'),
                (p + "Colour", 'NodeSocketVector')]
        for k, kind in enumerate(layer["ops"]):
            ins += _op_inputs(i, k, kind)
    return ins


def frame_values(frame):
    """{input name: value} of one frame of the package (what gets keyed)."""
    f = frame
    t = f["toon"]
    vals = {"Origin": tuple(f["origin"]), "Gamma": f["gamma"], "Lit": tuple(t["lit"]) + (1.0,),
            "Shadow": tuple(t["shadow"]) + (1.0,), "Threshold": t["threshold"], "Softness": t["softness"],
            "Base": tuple(t["base"]) + (1.0,)}
    for i, (layer, fl) in enumerate(zip(GLINT["layers"], f["layers"])):
        p = "L%d " % (i + 1)
        vals.update({p + "Alpha View": fl["alpha_view"], p + "Alpha Light": fl["alpha_light"],
                     p + "Beta View": fl["beta_view"], p + "Beta Light": fl["beta_light"],
                     p + "dv Min": fl["dv_min"], p + "dv Max": fl["dv_max"], p + "Colour": tuple(fl["color"])})
        for k, kind in enumerate(layer["ops"]):
            a, bb = fl["ops"][k]
            for (name, _), v in zip(_op_inputs(i, k, kind), _op_values(kind, a, bb)):
                vals[name] = v
    return vals


# An image user's first frame far below any scene frame: with a sequence length of 1 the
# image shown is then always 1 + the node's frame offset (keyed per frame, baked_images).
SEQUENCE_START = -1048574
BAKED_NODE = "Glint Baked"


def _baked_image(folder):
    """The lat-long images as one Blender image sequence (latlong_0001.png, ...), every
    file checked first; sRGB, RGB and A independent (RGB is premultiplied already)."""
    files = GLINT["latlong"]["files"]
    for name in files:
        path = os.path.join(folder, name)
        if not os.path.isfile(path):
            raise RuntimeError("glint_blender.py: the baked image %s is missing (frame %d of the package)" %
                               (path, GLINT["frames"][files.index(name)]["frame"]))
    image = bpy.data.images.load(os.path.join(folder, files[0]), check_existing=False)
    image.source = 'SEQUENCE' if len(files) > 1 else 'FILE'
    image.colorspace_settings.name = 'sRGB'
    image.alpha_mode = 'CHANNEL_PACKED'
    return image


def _baked_highlight(b, folder, u, v):
    """The frame's baked highlight (premultiplied RGB, A) at (u, v): bilinear between the
    lat-long image's texel centres, wrapping in u, clamped at the poles."""
    image = _baked_image(folder)
    w, h = GLINT["latlong"]["width"], GLINT["latlong"]["height"]

    def fetch(x, y):
        n = b.image_node(image, x, y)
        n.name = n.label = BAKED_NODE + " %d" % (len(baked_images(b.tree)) + 1)
        iu = n.image_user
        iu.frame_start = SEQUENCE_START
        iu.frame_duration = 1
        iu.frame_offset = 0
        iu.use_cyclic = False
        iu.use_auto_refresh = True
        return n.outputs['Color'], n.outputs['Alpha']

    def lerp(a, c, t):
        rgb = b.vmath('ADD', a[0], b.vmath('SCALE', b.vmath('SUBTRACT', c[0], a[0]), scale=t))
        return rgb, b.lerp(a[1], c[1], t)

    return _bilinear(b, fetch, lerp, u, v, w, h, True)


def baked_images(tree):
    """The Image Texture nodes of the baked images in `tree` (the group)."""
    return [n for n in tree.nodes if n.name.startswith(BAKED_NODE)]


def _key_baked_images(tree):
    """Which image plays: the K-th exported frame's from that frame on (constant keys of
    the image user's frame offset, K - 1)."""
    for n in baked_images(tree):
        iu = n.image_user
        for k, f in enumerate(GLINT["frames"]):
            iu.frame_offset = k
            if len(GLINT["frames"]) > 1:
                iu.keyframe_insert("frame_offset", frame=f["frame"])
        iu.frame_offset = 0
    _interpolation(tree, 'CONSTANT')


def _direct_highlight(b, gin, folder, u, v, origin, light_point, light_dir, is_point):
    """Glint's direct lookup of the layers at (u, v): premultiplied RGB and A."""
    # The eye and the light in object space (the drivers feed them in world space).
    eye = b.vmath('SUBTRACT', b.to_object(gin["Eye"], 'POINT'), origin)
    to_light_point = b.vmath('SUBTRACT', light_point, origin)
    to_light_dir = b.vmath('SCALE', light_dir, scale=-1.0)
    light_vec = b.vmath('ADD', to_light_dir,
                        b.vmath('SCALE', b.vmath('SUBTRACT', to_light_point, to_light_dir), scale=is_point))
    eye_az, eye_el = _angles(b, eye)
    light_az, light_el = _angles(b, light_vec)

    mw, mh = GLINT["mask"]["width"], GLINT["mask"]["height"]
    rgb = b.combine(0.0, 0.0, 0.0)
    alpha = 0.0
    for i, layer in enumerate(GLINT["layers"]):
        pre = "L%d " % (i + 1)
        # (du, dv) of the layer (glintOffset).
        du_num = b.add(b.mul(gin[pre + "Alpha View"], eye_az), b.mul(gin[pre + "Alpha Light"], light_az))
        du = b.div(du_num, TWO_PI)  # du
        dv_num = b.add(b.mul(gin[pre + "Beta View"], eye_el), b.mul(gin[pre + "Beta Light"], light_el))
        dv = b.math('MAXIMUM', gin[pre + "dv Min"], b.math('MINIMUM', b.div(dv_num, math.pi), gin[pre + "dv Max"]))
        # Back through the operations, last to first.
        q = (u, v)
        keep = 1.0
        for k in reversed(range(len(layer["ops"]))):
            kind = layer["ops"][k]
            names = [nm for nm, _ in _op_inputs(i, k, kind)]
            q, kk = _inverse_op(b, kind, names, gin, q, du, dv)
            if kk != 1.0:
                keep = kk if keep == 1.0 else b.mul(keep, kk)
        image = bpy.data.images.load(os.path.join(folder, layer["mask"]), check_existing=True)
        image.colorspace_settings.name = 'Non-Color'
        image.alpha_mode = 'NONE'
        m = _sample_mask(b, image, b.sub(q[0], b.fract(du)), b.sub(q[1], dv), mw, mh)
        if keep != 1.0:
            m = b.mul(m, keep)
        # blendLayer onto the premultiplied result so far.
        c = gin[pre + "Colour"]
        cm = b.vmath('SCALE', c, scale=m)
        if layer["blend"] == "add":
            rgb = b.vmath('ADD', rgb, cm)
        elif layer["blend"] == "screen":
            one = (1.0, 1.0, 1.0)
            rgb = b.vmath('SUBTRACT', one, b.vmath('MULTIPLY', b.vmath('SUBTRACT', one, rgb), b.vmath('SUBTRACT', one, cm)))
        else:
            rgb = b.vmath('ADD', rgb, b.vmath('SCALE', b.vmath('SUBTRACT', c, rgb), scale=m))
        alpha = m if alpha == 0.0 else b.sub(b.add(alpha, m), b.mul(alpha, m))
    return rgb, alpha


def build_node_group():
    """The node group "Glint Highlight" (replaced if it exists): Glint's direct lookup, or
    in baked mode the frame's baked image at the same lookup direction; both onto the same
    toon diffuse."""
    old = bpy.data.node_groups.get(GROUP_NAME)
    if old is not None:
        bpy.data.node_groups.remove(old)
    tree = bpy.data.node_groups.new(GROUP_NAME, 'ShaderNodeTree')
    for name, kind in group_inputs():
        s = tree.inputs.new(kind, name)
        if kind == 'NodeSocketFloat':
            s.min_value, s.max_value = -1.0e9, 1.0e9
    tree.outputs.new('NodeSocketShader', "Emission")
    tree.outputs.new('NodeSocketColor', "Color")
    tree.outputs.new('NodeSocketColor', "Highlight")
    tree.outputs.new('NodeSocketFloat', "Alpha")
    b = _Nodes(tree)
    gi = tree.nodes.new('NodeGroupInput')
    gi.location = (0.0, 0.0)
    gin = {s.name: s for s in gi.outputs if s.name}

    # The shading point in object space (= Glint model-local) and its unit normal.
    tc = tree.nodes.new('ShaderNodeTexCoord')
    geo = tree.nodes.new('ShaderNodeNewGeometry')
    tc.location = geo.location = (0.0, 300.0)
    p = tc.outputs['Object']
    n = b.vmath('NORMALIZE', b.to_object(geo.outputs['Normal'], 'NORMAL'))
    origin = gin["Origin"]

    # The lookup direction: the pseudonormal blended with n by gamma (glintLookupDirection).
    pseudo = b.vmath('NORMALIZE', b.vmath('SUBTRACT', p, origin))
    gamma = gin["Gamma"]
    blended = b.vmath('ADD', b.vmath('SCALE', pseudo, scale=gamma), b.vmath('SCALE', n, scale=b.sub(1.0, gamma)))
    d = b.vmath('NORMALIZE', blended)
    # Lat-long (glintUv): u = 0.5 + atan2(d.x, d.z) / 2pi, v = 0.5 + atan2(d.y, |d.xz|) / pi.
    az, el = _angles(b, d)
    u = b.add(0.5, b.div(az, TWO_PI))
    v = b.add(0.5, b.div(el, math.pi))

    # The light in object space (the driver feeds it in world space).
    light_point = b.to_object(gin["Light"], 'POINT')
    light_dir = b.to_object(gin["Light"], 'VECTOR')
    is_point = gin["Light Is Point"]

    folder = package_dir()
    if BAKED:
        rgb, alpha = _baked_highlight(b, folder, u, v)
    else:
        rgb, alpha = _direct_highlight(b, gin, folder, u, v, origin, light_point, light_dir, is_point)

    # Toon diffuse (glintToon): base * mix(shadow, lit, smoothstep(t - s, t + s, n.l)).
    l_point = b.vmath('NORMALIZE', b.vmath('SUBTRACT', light_point, p))
    l_dir = b.vmath('NORMALIZE', b.vmath('SCALE', light_dir, scale=-1.0))
    l = b.vmath('ADD', l_dir, b.vmath('SCALE', b.vmath('SUBTRACT', l_point, l_dir), scale=is_point))
    nl = b.vmath('DOT_PRODUCT', n, l)
    e0 = b.sub(gin["Threshold"], gin["Softness"])
    e1 = b.add(gin["Threshold"], gin["Softness"])
    t = b.math('MINIMUM', 1.0, b.math('MAXIMUM', 0.0, b.div(b.sub(nl, e0), b.sub(e1, e0))))
    smooth = b.mul(b.mul(t, t), b.sub(3.0, b.mul(2.0, t)))
    step = b.sub(1.0, b.less(nl, e0))
    k = b.lerp(step, smooth, b.greater(b.math('ABSOLUTE', gin["Softness"]), 0.0))
    shadow = gin["Shadow"]
    toon = b.vmath('MULTIPLY', gin["Base"],
                   b.vmath('ADD', shadow, b.vmath('SCALE', b.vmath('SUBTRACT', gin["Lit"], shadow), scale=k)))
    # The map onto the toon diffuse in the sphere's map mode (glintShade).
    mode = GLINT["map_blend"]
    if mode == "add":
        shade = b.vmath('ADD', toon, rgb)
    elif mode == "screen":
        one = (1.0, 1.0, 1.0)
        shade = b.vmath('SUBTRACT', one, b.vmath('MULTIPLY', b.vmath('SUBTRACT', one, toon), b.vmath('SUBTRACT', one, rgb)))
    else:
        shade = b.vmath('ADD', b.vmath('SCALE', toon, scale=b.sub(1.0, alpha)), rgb)
    # "Highlight Only" 1: the highlight term alone (black where there is none).
    out = b.vmath('ADD', shade, b.vmath('SCALE', b.vmath('SUBTRACT', rgb, shade), scale=gin["Highlight Only"]))
    emission = tree.nodes.new('ShaderNodeEmission')
    tree.links.new(out, emission.inputs['Color'])
    emission.inputs['Strength'].default_value = 1.0
    go = tree.nodes.new('NodeGroupOutput')
    last = max(b.depth.values()) + 1
    emission.location = (180.0 * last, 0.0)
    go.location = (180.0 * (last + 1), 0.0)
    tree.links.new(emission.outputs[0], go.inputs["Emission"])
    tree.links.new(out, go.inputs["Color"])
    tree.links.new(rgb, go.inputs["Highlight"])
    if isinstance(alpha, bpy.types.NodeSocket):
        tree.links.new(alpha, go.inputs["Alpha"])
    return tree


def _set_socket(socket, value):
    if isinstance(value, tuple):
        for j, x in enumerate(value):
            socket.default_value[j] = x
    else:
        socket.default_value = value


def _interpolation(id_data, mode):
    ad = id_data.animation_data
    if ad is None or ad.action is None:
        return
    for fc in ad.action.fcurves:
        for kp in fc.keyframe_points:
            kp.interpolation = mode


def _driver(socket, index, expression, variables):
    """A driver on socket.default_value[index]: a simple expression of transform channels
    (evaluated without Python, so it works with auto-run scripts off)."""
    fc = socket.driver_add("default_value", index)
    drv = fc.driver
    drv.type = 'SCRIPTED'
    while drv.variables:
        drv.variables.remove(drv.variables[0])
    for name, obj, channel in variables:
        var = drv.variables.new()
        var.name = name
        var.type = 'TRANSFORMS'
        t = var.targets[0]
        t.id = obj
        t.transform_type = channel
        t.transform_space = 'WORLD_SPACE'
        t.rotation_mode = 'XYZ'
    drv.expression = expression
    return drv


def connect(group_node, camera, light):
    """Drives the group node's Eye from `camera` and Light from `light` (world space). A
    baked group has no Eye (its camera is in the images)."""
    if "Eye" in group_node.inputs:
        eye = group_node.inputs["Eye"]
        for j, axis in enumerate("XYZ"):
            _driver(eye, j, "c", [("c", camera, 'LOC_' + axis)])
    lin = group_node.inputs["Light"]
    point = light.data.type != 'SUN'
    group_node.inputs["Light Is Point"].default_value = 1.0 if point else 0.0
    if point:
        for j, axis in enumerate("XYZ"):
            _driver(lin, j, "l", [("l", light, 'LOC_' + axis)])
    else:
        # The direction a sun's light travels: its -Z axis, from the world rotation (XYZ Euler).
        rot = [("rx", light, 'ROT_X'), ("ry", light, 'ROT_Y'), ("rz", light, 'ROT_Z')]
        _driver(lin, 0, "-(cos(rz)*sin(ry)*cos(rx) + sin(rz)*sin(rx))", rot)
        _driver(lin, 1, "-(sin(rz)*sin(ry)*cos(rx) - cos(rz)*sin(rx))", rot)
        _driver(lin, 2, "-(cos(ry)*cos(rx))", rot)


def build_material(highlight_only=False):
    """The material "Glint Highlight Material" (replaced if it exists): the group's Emission
    as the surface, its inputs keyed from the package's frames."""
    group = build_node_group()
    if BAKED:
        _key_baked_images(group)
    old = bpy.data.materials.get(MATERIAL_NAME)
    if old is not None:
        bpy.data.materials.remove(old)
    mat = bpy.data.materials.new(MATERIAL_NAME)
    mat.use_nodes = True
    nt = mat.node_tree
    for node in list(nt.nodes):
        nt.nodes.remove(node)
    node = nt.nodes.new('ShaderNodeGroup')
    node.node_tree = group
    node.name = node.label = GROUP_NAME
    out = nt.nodes.new('ShaderNodeOutputMaterial')
    out.location = (300.0, 0.0)
    nt.links.new(node.outputs["Emission"], out.inputs["Surface"])
    node.inputs["Highlight Only"].default_value = 1.0 if highlight_only else 0.0
    node.inputs["Light Is Point"].default_value = 1.0 if GLINT["light_type"] == "point" else 0.0
    # Parameters: constant ones set, keyed ones (changing over the frames) keyed per frame.
    per_frame = [(f["frame"], frame_values(f)) for f in GLINT["frames"]]
    for name in per_frame[0][1]:
        values = [vals[name] for _, vals in per_frame]
        sock = node.inputs[name]
        _set_socket(sock, values[0])
        if all(v == values[0] for v in values):
            continue
        for (frame, _), value in zip(per_frame, values):
            _set_socket(sock, value)
            sock.keyframe_insert("default_value", frame=frame)
    _interpolation(nt, 'LINEAR')
    return mat


def _keyed(obj, frame, matrix):
    obj.rotation_mode = 'XYZ'
    obj.matrix_world = matrix
    obj.keyframe_insert("location", frame=frame)
    obj.keyframe_insert("rotation_euler", frame=frame)
    obj.keyframe_insert("scale", frame=frame)


def _camera_matrix(cam, world):
    """Blender's camera matrix for Glint's look-at (eye, target, up), model-local, placed by
    `world` (the mesh object's matrix): the camera looks down its -Z with +Y up."""
    eye = Vector(cam["eye"])
    forward = Vector(cam["target"]) - eye
    up = Vector(cam["up"])
    if forward.cross(up).length < 1e-9 * forward.length:
        up = Vector((0.0, 0.0, 1.0 if forward.y > 0 else -1.0))
    basis = world.to_3x3()
    f = (basis @ forward).normalized()
    r = f.cross(basis @ up).normalized()
    u = r.cross(f)
    rot = Matrix((r, u, -f)).transposed()
    m = rot.to_4x4()
    m.translation = world @ eye
    return m


def glint_normals(mesh):
    """Smooth shading with Glint's vertex normals: the file's normals where it has them (the
    OBJ importer keeps them as custom normals on flat faces; turning the faces smooth
    would reinterpret them, so they are read first and set again), else the normals Glint
    computes from the faces (glint/io/mesh computeVertexNormals: each triangle's unit
    normal weighted by its area times the corner's angle; Blender's own weight by the
    angle alone)."""
    if mesh.has_custom_normals:
        mesh.calc_normals_split()
        corner = [loop.normal.copy() for loop in mesh.loops]
        for poly in mesh.polygons:
            poly.use_smooth = True
        mesh.use_auto_smooth = True
        mesh.auto_smooth_angle = math.pi
        mesh.normals_split_custom_set(corner)
        return
    acc = [Vector((0.0, 0.0, 0.0)) for _ in mesh.vertices]
    co = [v.co.copy() for v in mesh.vertices]
    mesh.calc_loop_triangles()
    for tri in mesh.loop_triangles:
        idx = tri.vertices
        p = [co[i] for i in idx]
        cross = (p[1] - p[0]).cross(p[2] - p[0])
        twice_area = cross.length
        if not twice_area > 0.0:
            continue
        normal = cross / twice_area
        for k in range(3):
            a = p[(k + 1) % 3] - p[k]
            b = p[(k + 2) % 3] - p[k]
            if a.length > 0.0 and b.length > 0.0:
                acc[idx[k]] += normal * (0.5 * twice_area * a.angle(b))
    normals = [n.normalized() if n.length > 0.0 else Vector((0.0, 0.0, 1.0)) for n in acc]
    for poly in mesh.polygons:
        poly.use_smooth = True
    mesh.use_auto_smooth = True
    mesh.auto_smooth_angle = math.pi
    mesh.normals_split_custom_set_from_vertices(normals)


def setup_shot(mesh_path=None, obj=None, highlight_only=False):
    """The example scene of the package's shot: the mesh (imported from mesh_path with the
    OBJ importer's default axes and Glint's normals, glint_normals; or `obj`), the material on it, a camera and a light placed
    from glint_params.json's shot and keyed per frame, the drivers connected.
    Returns (object, camera, light, material)."""
    scene = bpy.context.scene
    if obj is None:
        if mesh_path is None:
            raise RuntimeError("setup_shot: give the mesh (mesh_path) or the object (obj)")
        before = set(bpy.data.objects)
        bpy.ops.wm.obj_import(filepath=mesh_path)
        new = [o for o in bpy.data.objects if o not in before and o.type == 'MESH']
        if not new:
            raise RuntimeError("setup_shot: no mesh imported from " + mesh_path)
        obj = new[0]
        glint_normals(obj.data)
    frames = GLINT["frames"]
    worlds = [GLINT_TO_BLENDER @ Matrix([f["model_matrix"][c * 4:c * 4 + 4] for c in range(4)]).transposed()
              for f in frames]
    if any(w != worlds[0] for w in worlds):
        for f, w in zip(frames, worlds):
            _keyed(obj, f["frame"], w)
        _interpolation(obj, 'CONSTANT')
    else:
        obj.matrix_world = worlds[0]

    cam_data = bpy.data.cameras.new("Glint Camera")
    cam_data.sensor_fit = 'VERTICAL'
    cam_data.clip_start = 0.01
    cam_data.clip_end = 1000.0
    camera = bpy.data.objects.new("Glint Camera", cam_data)
    scene.collection.objects.link(camera)
    point = GLINT["light_type"] == "point"
    light_data = bpy.data.lights.new("Glint Light", 'POINT' if point else 'SUN')
    light = bpy.data.objects.new("Glint Light", light_data)
    scene.collection.objects.link(light)
    for f, w in zip(frames, worlds):
        _keyed(camera, f["frame"], _camera_matrix(f["camera"], w))
        cam_data.angle_y = math.radians(f["camera"]["fov_y_deg"])
        cam_data.keyframe_insert("lens", frame=f["frame"])
        lm = Matrix.Identity(4)
        if point:
            lm.translation = w @ Vector(f["light"]["position"])
        else:
            travel = (w.to_3x3() @ Vector(f["light"]["direction"])).normalized()
            lm = travel.to_track_quat('-Z', 'Y').to_matrix().to_4x4()
        _keyed(light, f["frame"], lm)
    for ob in (camera, cam_data, light):
        _interpolation(ob, 'CONSTANT')
    scene.camera = camera
    # Glint's look: plain sRGB (Filmic would change the colours), glint render's default
    # size; no denoising (the material is an emission; Debian's Blender has no OIDN).
    scene.view_settings.view_transform = 'Standard'
    scene.view_settings.look = 'None'
    scene.render.resolution_x, scene.render.resolution_y = 960, 540
    if hasattr(scene, "cycles"):
        scene.cycles.use_denoising = False
        scene.cycles.samples = 16
    scene.frame_start = frames[0]["frame"]
    scene.frame_end = frames[-1]["frame"]

    mat = build_material(highlight_only)
    obj.data.materials.clear()
    obj.data.materials.append(mat)
    connect(mat.node_tree.nodes[GROUP_NAME], camera, light)
    scene.frame_set(scene.frame_start)
    return obj, camera, light, mat


def main(argv):
    """Run as a script: build the material; --setup MESH.obj also builds the example shot
    (--clean: in an emptied scene); --highlight-only turns the highlight-only switch on. Without --setup the material goes
    onto the selected meshes and its drivers onto the scene's camera and the first light."""
    import argparse
    ap = argparse.ArgumentParser(prog="glint_blender.py")
    ap.add_argument("--setup", metavar="MESH", help="import MESH (OBJ) and build the package's shot")
    ap.add_argument("--highlight-only", action="store_true")
    ap.add_argument("--clean", action="store_true", help="with --setup: remove the scene's objects first")
    args = ap.parse_args(argv)
    if args.setup:
        if args.clean:
            for ob in list(bpy.context.scene.objects):
                bpy.data.objects.remove(ob, do_unlink=True)
        setup_shot(mesh_path=args.setup, highlight_only=args.highlight_only)
        return
    mat = build_material(args.highlight_only)
    scene = bpy.context.scene
    for ob in bpy.context.selected_objects:
        if ob.type == 'MESH':
            ob.data.materials.clear()
            ob.data.materials.append(mat)
    lights = [o for o in scene.objects if o.type == 'LIGHT']
    if scene.camera is not None and lights:
        connect(mat.node_tree.nodes[GROUP_NAME], scene.camera, lights[0])
    else:
        print("glint_blender.py: no scene camera or light: connect(group_node, camera, light) to drive Eye and Light")


if __name__ == "__main__":
    main(sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else [])
)PYTHON";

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
    std::ostringstream s;
    s << "# Glint highlight for Blender 3.4 (glint export --target blender; docs/engines/blender.md).\n"
      << "# Generated by glint export: do not edit. Run it in Blender (Text editor > Run Script, with\n"
      << "# this package's folder holding it) or: blender -P glint_blender.py -- --setup MESH.obj\n"
      << "import json\nimport math\nimport os\nimport sys\n\nimport bpy\nfrom mathutils import Matrix, Vector\n\n"
      << "# The package: the node structure and, per frame, the parameters and the shot (model-local).\n"
      << "GLINT = json.loads(r'''" << safe << "''')\n\n"
      << kBlenderScriptBody;
    pkg.writeText("glint_blender.py", s.str());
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
