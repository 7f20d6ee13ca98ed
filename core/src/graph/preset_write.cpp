// Writing presets: Document -> pretty JSON text, and the atomic save.
#include <nlohmann/json.hpp>

#include "glint/graph/preset.hpp"
#include "glint/graph/scene.hpp"
#include "glint/io/file.hpp"
#include "graph/channels.hpp"

namespace glint {

namespace {

using Json = nlohmann::ordered_json;

Json vec(const glm::dvec3& v) { return Json::array({v.x, v.y, v.z}); }

// True when the shape's point ids must be written: they are not 1, 2, 3, ... in order,
// which is what the loader gives points without ids (docs/animation.md, "Point ids").
bool needsIds(const ParamValue& v) {
    const auto* s = std::get_if<Shape>(&v);
    return s && !hasSequentialIds(*s);
}

Json shapeJson(const Shape& shape) {
    const bool ids = !hasSequentialIds(shape);
    Json outlines = Json::array();
    for (const auto& o : shape.outlines) {
        Json pts = Json::array();
        for (const auto& p : o.points) {
            if (!ids && !p.smooth && p.weight == 1.0) {
                pts.push_back(Json::array({p.uv.x, p.uv.y}));
                continue;
            }
            Json obj = Json::object();
            if (ids) obj["id"] = p.id;
            obj["u"] = p.uv.x;
            obj["v"] = p.uv.y;
            if (p.smooth) obj["smooth"] = true;
            if (p.weight != 1.0) obj["weight"] = p.weight;
            pts.push_back(std::move(obj));
        }
        outlines.push_back(Json{{"points", std::move(pts)}});
    }
    return outlines;
}

Json paramJson(const ParamValue& v) {
    if (const auto* d = std::get_if<double>(&v)) return *d;
    if (const auto* x = std::get_if<glm::dvec3>(&v)) return vec(*x);
    if (const auto* s = std::get_if<std::string>(&v)) return *s;
    return shapeJson(std::get<Shape>(v));
}

Json keyJson(const Key& k) {
    if (k.interpolation == Interpolation::Bezier && k.tangentMode == TangentMode::Auto) {
        return Json::array({k.time, k.value});
    }
    Json o = Json::object();
    o["time"] = k.time;
    o["value"] = k.value;
    if (k.interpolation != Interpolation::Bezier) o["interpolation"] = std::string(nameOf(k.interpolation));
    if (k.tangentMode != TangentMode::Auto) {
        o["tangent"] = std::string(nameOf(k.tangentMode));
        o["left"] = Json::array({k.left.dt, k.left.dv});
        o["right"] = Json::array({k.right.dt, k.right.dv});
    }
    return o;
}

Json curveJson(const Curve& c) {
    Json keys = Json::array();
    for (const Key& k : c.keys()) keys.push_back(keyJson(k));
    Json o = Json::object();
    o["keys"] = std::move(keys);
    if (c.extrapolationBefore() != Extrapolation::Constant) o["before"] = std::string(nameOf(c.extrapolationBefore()));
    if (c.extrapolationAfter() != Extrapolation::Constant) o["after"] = std::string(nameOf(c.extrapolationAfter()));
    return o;
}

// Curves in the order of `order` (the owner's channel list), any others after them.
Json animationJson(const std::map<std::string, Curve, std::less<>>& curves, const std::vector<std::string>& order) {
    Json o = Json::object();
    for (const auto& name : order) {
        if (auto it = curves.find(name); it != curves.end()) o[name] = curveJson(it->second);
    }
    for (const auto& [name, c] : curves) {
        if (!o.contains(name)) o[name] = curveJson(c);
    }
    return o;
}

// The node's "animation" object. Its curves are named by point id when its shape needs
// ids, else by place ("shape[0].points[3].u", what version 2 files use), in the order of
// the node's channels.
Json nodeAnimationJson(const Document& doc, const Node& n) {
    const NodeType* type = doc.registry().find(n.type);
    const Shape* shape = type ? detail::currentShape(*type, n) : nullptr;
    std::vector<std::string> order = doc.channels(n.id);
    if (!shape || !hasSequentialIds(*shape)) return animationJson(n.animation, order);
    const auto presetName = [&](const std::string& name) {
        const auto ch = detail::resolveNodeChannel(*type, n, shape, name, nullptr);
        return ch && ch->part == detail::NodeChannel::Part::Point ? detail::positionalName(*ch) : name;
    };
    std::map<std::string, Curve, std::less<>> curves;
    for (const auto& [name, c] : n.animation) curves.emplace(presetName(name), c);
    for (auto& name : order) name = presetName(name);
    return animationJson(curves, order);
}

Json posesJson(const std::vector<Pose>& poses) {
    Json list = Json::array();
    for (const Pose& p : poses) {
        Json j = Json::object();
        j["frame"] = p.frame;
        j["eye"] = vec(p.eye);
        if (p.light.kind == Light::Kind::Point) j["light"] = Json{{"type", "point"}, {"position", vec(p.light.position)}};
        else j["light"] = Json{{"type", "directional"}, {"direction", vec(p.light.direction)}};
        j["anchor"] = Json::array({p.anchor.x, p.anchor.y});
        j["target"] = Json::array({p.target.x, p.target.y});
        if (p.weight != 1.0) j["weight"] = p.weight;
        if (p.surface) j["surface"] = vec(*p.surface);
        list.push_back(std::move(j));
    }
    return Json{{"version", kPoseFormatVersion}, {"list", std::move(list)}};
}

Json documentJson(const Document& doc) {
    const int version = presetVersionFor(doc);
    Json root = Json::object();
    root["format"] = std::string(kPresetFormat);
    root["version"] = version;
    root["name"] = doc.name;
    if (doc.mesh) root["mesh"] = *doc.mesh;
    if (version >= 2) {
        root["fps"] = doc.fps();
        if (const auto& r = doc.explicitFrameRange()) root["frame_range"] = Json::array({r->start, r->end});
    }

    Json camera = Json::object();
    if (!doc.scene.camera.orbit) camera["eye"] = vec(doc.scene.camera.eye);
    if (doc.scene.camera.target) camera["target"] = vec(*doc.scene.camera.target);
    if (doc.scene.camera.up) camera["up"] = vec(*doc.scene.camera.up);
    if (const auto& o = doc.scene.camera.orbit) {
        camera["orbit"] = Json{{"azimuth", o->azimuth}, {"elevation", o->elevation}, {"distance", o->distance}};
    }
    Json light = Json::object();
    if (doc.scene.light.kind == Light::Kind::Point) {
        light["type"] = "point";
        light["position"] = vec(doc.scene.light.position);
    } else {
        light["type"] = "directional";
        light["direction"] = vec(doc.scene.light.direction);
    }
    Json scene = Json{{"camera", std::move(camera)}, {"light", std::move(light)}};
    if (!(doc.scene.model == ModelTransform{})) {
        const ModelTransform& m = doc.scene.model;
        scene["model"] = Json{{"translation", vec(m.translation)}, {"rotation", vec(m.rotation)}, {"scale", vec(m.scale)}};
    }
    if (!doc.scene.animation.empty()) scene["animation"] = animationJson(doc.scene.animation, doc.channels(kSceneOwner));
    if (doc.scene.head) scene["head"] = *doc.scene.head;
    if (doc.scene.front) scene["front"] = std::string(frontAxisName(*doc.scene.front));
    if (doc.scene.hair) scene["hair"] = *doc.scene.hair;
    root["scene"] = std::move(scene);
    if (doc.frame != 1) root["frame"] = doc.frame;
    if (doc.output) root["output"] = *doc.output;

    Json nodes = Json::array();
    for (const auto& n : doc.nodes()) {
        const NodeType* type = doc.registry().find(n.type);
        Json node = Json::object();
        node["id"] = n.id;
        node["type"] = n.type;
        if (n.position) node["position"] = Json::array({n.position->x, n.position->y});
        Json params = Json::object();
        if (type) {
            for (const auto& spec : type->params) {   // in the spec's order
                if (auto it = n.params.find(spec.name); it != n.params.end()) params[spec.name] = paramJson(it->second);
            }
        }
        if (!params.empty()) node["params"] = std::move(params);
        if (!n.animation.empty()) node["animation"] = nodeAnimationJson(doc, n);
        if (!n.poses.empty()) node["poses"] = posesJson(n.poses);
        else if (!n.foreignPoses.empty()) node["poses"] = Json::parse(n.foreignPoses);   // a later format, as read
        Json inputs = Json::object();
        if (type) {
            for (const auto& in : type->inputs) {
                Json sources = Json::array();
                for (const auto& c : doc.inputsOf(n.id, in.name)) {
                    const NodeType* from = doc.typeOf(c.fromNode);
                    const bool single = from && from->outputs.size() == 1;
                    sources.push_back(single ? c.fromNode : c.fromNode + "." + c.fromPort);
                }
                if (!sources.empty()) inputs[in.name] = std::move(sources);
            }
        }
        if (!inputs.empty()) node["inputs"] = std::move(inputs);
        nodes.push_back(std::move(node));
    }
    root["nodes"] = std::move(nodes);
    return root;
}

// Pretty printer: 2-space indent; a container whose children are all scalars goes on
// one line when it fits (points, colours, short parameter lists).
class Printer {
public:
    std::string out;

    void value(const Json& j, std::size_t indent) {
        if (!j.is_structured()) return scalar(j);
        if (j.empty()) {
            out += j.is_array() ? "[]" : "{}";
            return;
        }
        if (fitsOnOneLine(j, indent)) return inline_(j);
        const bool array = j.is_array();
        out += array ? "[\n" : "{\n";
        std::size_t i = 0;
        for (const auto& [k, v] : j.items()) {
            out.append(indent + 2, ' ');
            if (!array) {
                out += quote(k);
                out += ": ";
            }
            value(v, indent + 2);
            out += ++i < j.size() ? ",\n" : "\n";
        }
        out.append(indent, ' ');
        out += array ? "]" : "}";
    }

private:
    static constexpr std::size_t kLineWidth = 100;

    static std::string quote(const std::string& s) {
        return Json(s).dump(-1, ' ', false, Json::error_handler_t::replace);
    }

    void scalar(const Json& j) {
        if (j.is_number_float()) {
            out += formatNumber(j.get<double>());
        } else if (j.is_string()) {
            out += quote(j.get<std::string>());
        } else {
            out += j.dump();
        }
    }

    void inline_(const Json& j) {
        const bool array = j.is_array();
        out += array ? "[" : "{";
        std::size_t i = 0;
        for (const auto& [k, v] : j.items()) {
            if (i++) out += ", ";
            if (!array) {
                out += quote(k);
                out += ": ";
            }
            scalar(v);
        }
        out += array ? "]" : "}";
    }

    bool fitsOnOneLine(const Json& j, std::size_t indent) const {
        for (const auto& v : j) {
            if (v.is_structured()) return false;
        }
        Printer p;
        p.inline_(j);
        return indent + p.out.size() + 24 <= kLineWidth;   // room for the key in front
    }
};

}  // namespace

int presetVersionFor(const Document& doc) {
    if (doc.scene.head || doc.scene.front || doc.scene.hair) return 4;
    for (const auto& n : doc.nodes()) {
        for (const auto& [name, v] : n.params) {
            if (needsIds(v)) return 3;
        }
    }
    const bool v1 = !doc.isAnimated() && doc.fps() == 24.0 && !doc.explicitFrameRange() &&
                    doc.scene.model == ModelTransform{} && !doc.scene.camera.orbit;
    return v1 ? 1 : 2;
}

std::string presetToJson(const Document& doc) {
    Printer p;
    p.value(documentJson(doc), 0);
    p.out += '\n';
    return std::move(p.out);
}

void savePreset(const Document& doc, const std::filesystem::path& path) {
    const std::string text = presetToJson(doc);
    if (text.size() > limits::kMaxPresetFileBytes) {   // Glint would refuse to read it back
        throw InputError(Diagnostic{path.string(), "",
                                    "the preset would be " + std::to_string(text.size()) + " bytes, more than the " +
                                        std::to_string(limits::kMaxPresetFileBytes) +
                                        " Glint reads (docs/security.md): fewer frames of keys (import-scene "
                                        "--frames) or fewer points; nothing was written"});
    }
    // Durable: a preset is the artist's work, so it reaches the disk before it replaces
    // the old file; a failure ("cannot write PATH: No space left on device") leaves the
    // old file as it was.
    writeFileAtomically(path, text, AtomicWriteOptions{.durable = true});
}

}  // namespace glint
