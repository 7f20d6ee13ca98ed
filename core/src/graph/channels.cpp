// Channel names: parsing, listing and the scalar each one addresses.
#include "graph/channels.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>

namespace glint::detail {

namespace {

constexpr const char* kXyz[] = {"x", "y", "z"};
constexpr const char* kRgb[] = {"r", "g", "b"};
constexpr const char* kPointFields[] = {"u", "v", "weight"};

}  // namespace

std::size_t editDistance(std::string_view a, std::string_view b) {
    std::vector<std::size_t> row(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        std::size_t diag = row[0];
        row[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j) {
            const std::size_t up = row[j];
            row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0u : 1u)});
            diag = up;
        }
    }
    return row[b.size()];
}

const char* const* suffixes(ParamKind kind) { return kind == ParamKind::Color ? kRgb : kXyz; }

// Reads "[<digits>]" at the front of `s`, advancing it.
std::optional<std::size_t> readIndex(std::string_view& s) {
    if (s.empty() || s.front() != '[') return std::nullopt;
    const auto close = s.find(']');
    if (close == std::string_view::npos || close == 1) return std::nullopt;
    std::size_t value = 0;
    const char* b = s.data() + 1;
    const char* e = s.data() + close;
    const auto res = std::from_chars(b, e, value);
    if (res.ec != std::errc() || res.ptr != e) return std::nullopt;
    s.remove_prefix(close + 1);
    return value;
}

std::string closestName(std::string_view word, const std::vector<std::string>& known) {
    const std::string best = nearestName(word, known);
    return best.empty() ? std::string() : " (did you mean '" + best + "'?)";
}

const Shape* currentShape(const NodeType& type, const Node& node) {
    const ParamSpec* spec = type.param("shape");
    if (!spec || spec->kind != ParamKind::Shape) return nullptr;
    if (auto it = node.params.find("shape"); it != node.params.end()) return std::get_if<Shape>(&it->second);
    return spec->defaultValue ? std::get_if<Shape>(&*spec->defaultValue) : nullptr;
}

std::vector<std::string> nodeChannelNames(const NodeType& type, const Shape* shape) {
    std::vector<std::string> out;
    for (const auto& p : type.params) {
        switch (p.kind) {
            case ParamKind::Number: out.push_back(p.name); break;
            case ParamKind::Vec3:
            case ParamKind::Color:
                for (int k = 0; k < 3; ++k) out.push_back(p.name + "." + suffixes(p.kind)[k]);
                break;
            case ParamKind::Shape:
                if (p.name != "shape" || !shape) break;
                for (const auto& o : shape->outlines) {
                    for (const auto& pt : o.points) {
                        for (int f = 0; f < 3; ++f) out.push_back(pointChannelName(p.name, pt.id, f));
                    }
                }
                break;
            case ParamKind::Choice: break;
        }
    }
    return out;
}

namespace {
// The names a "did you mean" compares against: a shape's points only while there are few
// (a shape of a million points would make a million names for every misspelt channel).
std::vector<std::string> suggestedNames(const NodeType& type, const Shape* shape) {
    std::size_t points = 0;
    if (shape) {
        for (const auto& o : shape->outlines) points += o.points.size();
    }
    return nodeChannelNames(type, points <= 256 ? shape : nullptr);
}
}  // namespace

std::string canonicalName(const NodeChannel& c, std::string_view channel) {
    if (c.part != NodeChannel::Part::Point) return std::string(channel);
    return pointChannelName(c.spec->name, c.pointId, c.index);
}

std::string positionalName(const NodeChannel& c) {
    return c.spec->name + "[" + std::to_string(c.outline) + "].points[" + std::to_string(c.point) + "]." +
           kPointFields[c.index];
}

namespace {
// "shape#<id>.<field>": `rest` starts at '#'.
std::optional<NodeChannel> resolvePointById(const NodeType& type, const ParamSpec& spec, const Shape* shape,
                                            std::string_view channel, std::string_view rest, std::string* why) {
    auto fail = [&](std::string message) -> std::optional<NodeChannel> {
        if (why) *why = std::move(message);
        return std::nullopt;
    };
    rest.remove_prefix(1);
    const auto dot = rest.find('.');
    std::uint32_t id = 0;
    const std::string_view digits = rest.substr(0, dot);
    const auto res = std::from_chars(digits.data(), digits.data() + digits.size(), id);
    int field = -1;
    if (dot != std::string_view::npos) {
        for (int k = 0; k < 3; ++k) {
            if (rest.substr(dot + 1) == kPointFields[k]) field = k;
        }
    }
    if (digits.empty() || res.ec != std::errc() || res.ptr != digits.data() + digits.size() || id == 0 || field < 0) {
        return fail("'" + std::string(channel) + "': shape points are animated as " + spec.name + "#<point id>.u, .v or " +
                    ".weight (or by place, " + spec.name + "[outline].points[point].u)" +
                    closestName(channel, suggestedNames(type, shape)));
    }
    const auto at = shape ? findPoint(*shape, id) : std::nullopt;
    if (!at) return fail("'" + std::string(channel) + "': the shape has no point with id " + std::to_string(id));
    NodeChannel c;
    c.spec = &spec;
    c.part = NodeChannel::Part::Point;
    c.index = field;
    c.outline = at->first;
    c.point = at->second;
    c.pointId = id;
    return c;
}
}  // namespace

std::optional<NodeChannel> resolveNodeChannel(const NodeType& type, const Node& node, const Shape* shape,
                                              std::string_view channel, std::string* why) {
    auto fail = [&](std::string message) -> std::optional<NodeChannel> {
        if (why) *why = std::move(message);
        return std::nullopt;
    };
    auto unknown = [&]() {
        return fail(type.name + " has no channel '" + std::string(channel) + "'" +
                    closestName(channel, suggestedNames(type, shape)));
    };
    const auto cut = channel.find_first_of(".[#");
    const std::string_view name = channel.substr(0, cut);
    std::string_view rest = cut == std::string_view::npos ? std::string_view() : channel.substr(cut);
    const ParamSpec* spec = type.param(name);
    if (!spec) return unknown();
    NodeChannel c;
    c.spec = spec;
    switch (spec->kind) {
        case ParamKind::Choice:
            return fail(type.name + " parameter '" + spec->name + "' is a choice and can't be animated");
        case ParamKind::Number:
            if (!rest.empty()) return unknown();
            return c;
        case ParamKind::Vec3:
        case ParamKind::Color: {
            c.part = NodeChannel::Part::Component;
            for (int k = 0; k < 3; ++k) {
                if (rest == std::string(".") + suffixes(spec->kind)[k]) {
                    c.index = k;
                    return c;
                }
            }
            return fail("'" + std::string(channel) + "': " + spec->name + " is animated per component: " + spec->name +
                        "." + suffixes(spec->kind)[0] + ", ." + suffixes(spec->kind)[1] + " or ." +
                        suffixes(spec->kind)[2]);
        }
        case ParamKind::Shape: {
            c.part = NodeChannel::Part::Point;
            if (!rest.empty() && rest.front() == '#') return resolvePointById(type, *spec, shape, channel, rest, why);
            const auto outline = readIndex(rest);
            constexpr std::string_view kPoints = ".points";
            bool ok = outline.has_value() && rest.substr(0, kPoints.size()) == kPoints;
            if (ok) rest.remove_prefix(kPoints.size());
            const auto point = ok ? readIndex(rest) : std::nullopt;
            ok = ok && point.has_value();
            int field = -1;
            for (int k = 0; ok && k < 3; ++k) {
                if (rest == std::string(".") + kPointFields[k]) field = k;
            }
            if (!ok || field < 0) {
                return fail("'" + std::string(channel) + "': shape points are animated as " + spec->name +
                            "[outline].points[point].u, .v or .weight" +
                            closestName(channel, suggestedNames(type, shape)));
            }
            if (!shape || *outline >= shape->outlines.size()) {
                return fail("'" + std::string(channel) + "': the shape has no outline " + std::to_string(*outline) +
                            " (it has " + std::to_string(shape ? shape->outlines.size() : 0) + ")");
            }
            if (*point >= shape->outlines[*outline].points.size()) {
                return fail("'" + std::string(channel) + "': outline " + std::to_string(*outline) + " has no point " +
                            std::to_string(*point) + " (it has " +
                            std::to_string(shape->outlines[*outline].points.size()) + ")");
            }
            c.index = field;
            c.outline = *outline;
            c.point = *point;
            c.pointId = shape->outlines[*outline].points[*point].id;
            return c;
        }
    }
    (void)node;
    return unknown();
}

double* slot(ParamValue& value, const NodeChannel& c) {
    switch (c.part) {
        case NodeChannel::Part::Whole: return std::get_if<double>(&value);
        case NodeChannel::Part::Component: {
            auto* v = std::get_if<glm::dvec3>(&value);
            return v ? &(*v)[c.index] : nullptr;
        }
        case NodeChannel::Part::Point: {
            auto* s = std::get_if<Shape>(&value);
            if (!s || c.outline >= s->outlines.size() || c.point >= s->outlines[c.outline].points.size()) return nullptr;
            ControlPoint& p = s->outlines[c.outline].points[c.point];
            return c.index == 0 ? &p.uv.x : c.index == 1 ? &p.uv.y : &p.weight;
        }
    }
    return nullptr;
}

// --- scene -----------------------------------------------------------------------------

namespace {

struct VecGroup {
    std::string prefix;
    glm::dvec3* v;
};

std::vector<VecGroup> vecGroups(Scene& s) {
    std::vector<VecGroup> g;
    Camera& cam = s.camera;
    if (!cam.orbit) g.push_back({"camera.eye", &cam.eye});
    if (cam.target) g.push_back({"camera.target", &*cam.target});
    if (cam.up) g.push_back({"camera.up", &*cam.up});
    if (s.light.kind == Light::Kind::Point) g.push_back({"light.position", &s.light.position});
    else g.push_back({"light.direction", &s.light.direction});
    g.push_back({"model.translation", &s.model.translation});
    g.push_back({"model.rotation", &s.model.rotation});
    g.push_back({"model.scale", &s.model.scale});
    return g;
}

}  // namespace

double* sceneSlot(Scene& scene, std::string_view channel) {
    if (scene.camera.orbit) {
        Orbit& o = *scene.camera.orbit;
        if (channel == "camera.orbit.azimuth") return &o.azimuth;
        if (channel == "camera.orbit.elevation") return &o.elevation;
        if (channel == "camera.orbit.distance") return &o.distance;
    }
    for (const auto& [prefix, v] : vecGroups(scene)) {
        for (int k = 0; k < 3; ++k) {
            if (channel == prefix + "." + kXyz[k]) return &(*v)[k];
        }
    }
    return nullptr;
}

std::vector<std::string> sceneChannelNames(const Scene& scene) {
    Scene s = scene;
    std::vector<std::string> out;
    auto groups = vecGroups(s);
    for (std::size_t i = 0; i < groups.size(); ++i) {
        if (s.camera.orbit && groups[i].prefix.rfind("light.", 0) == 0) {
            for (const char* f : {"azimuth", "elevation", "distance"}) out.push_back(std::string("camera.orbit.") + f);
        }
        for (const char* x : kXyz) out.push_back(groups[i].prefix + "." + x);
    }
    return out;
}

std::string sceneChannelProblem(const Scene& scene, std::string_view channel) {
    const std::string c(channel);
    std::string why = "the scene has no channel '" + c + "'";
    auto starts = [&](std::string_view p) { return channel.substr(0, p.size()) == p; };
    if (starts("camera.orbit.") && !scene.camera.orbit) {
        why += " (the camera has no \"orbit\")";
    } else if (starts("camera.eye.") && scene.camera.orbit) {
        why += " (an orbit camera's eye comes from the orbit: animate camera.orbit.*)";
    } else if (starts("camera.target.") && !scene.camera.target) {
        why += " (set a static camera target first)";
    } else if (starts("camera.up.") && !scene.camera.up) {
        why += " (set a static camera up first)";
    } else if (starts("light.position.") && scene.light.kind != Light::Kind::Point) {
        why += " (the light is directional: animate light.direction.*)";
    } else if (starts("light.direction.") && scene.light.kind != Light::Kind::Directional) {
        why += " (the light is a point light: animate light.position.*)";
    } else {
        why += closestName(channel, sceneChannelNames(scene));
    }
    return why;
}

std::optional<std::string> checkSceneValue(std::string_view channel, double value) {
    if (!std::isfinite(value)) return std::string("must be a finite number");
    if (channel == "camera.orbit.distance" && !(value > 0.0)) return "the orbit distance must be > 0, got " + formatNumber(value);
    if (channel.substr(0, 12) == "model.scale." && value == 0.0) return std::string("a scale must not be 0");
    return std::nullopt;
}

}  // namespace glint::detail

namespace glint {

std::string pointChannelName(std::string_view param, std::uint32_t id, int field) {
    return std::string(param) + "#" + std::to_string(id) + "." + detail::kPointFields[field];
}

}  // namespace glint
