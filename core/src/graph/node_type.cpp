// Node types, parameter checks and the built-in registry.
//
// [SECTION] names and formatting
// [SECTION] parameter checks
// [SECTION] NodeType and NodeTypeRegistry
// [SECTION] built-in types
#include "glint/graph/node_type.hpp"

#include <charconv>
#include <cmath>
#include <set>
#include <stdexcept>
#include <unordered_map>

#include "glint/math/shading.hpp"
#include "glint/math/angles.hpp"
#include "graph/builtin_nodes.hpp"

namespace glint {

// ---------------------------------------------------------------------------------------
// [SECTION] names and formatting

std::string_view portTypeName(PortType type) {
    switch (type) {
        case PortType::Layer: return "layer";
        case PortType::Cubemap: return "cubemap";
        case PortType::Shading: return "shading";
    }
    return "?";
}

std::string_view paramKindName(ParamKind kind) {
    switch (kind) {
        case ParamKind::Number: return "number";
        case ParamKind::Vec3: return "vec3";
        case ParamKind::Color: return "color";
        case ParamKind::Choice: return "choice";
        case ParamKind::Shape: return "shape";
    }
    return "?";
}

std::string formatNumber(double x) {
    if (x == 0.0) return std::signbit(x) ? "-0.0" : "0";
    if (std::isfinite(x) && x == std::trunc(x) && std::fabs(x) < 1e15) {
        return std::to_string(static_cast<long long>(x));
    }
    char buf[64];
    const auto res = std::to_chars(buf, buf + sizeof buf, x);   // shortest round trip
    return std::string(buf, res.ptr);
}

namespace {
std::string formatVec(const glm::dvec3& v) {
    return "[" + formatNumber(v.x) + ", " + formatNumber(v.y) + ", " + formatNumber(v.z) + "]";
}
}  // namespace

std::string formatParamValue(const ParamValue& value) {
    if (const auto* d = std::get_if<double>(&value)) return formatNumber(*d);
    if (const auto* v = std::get_if<glm::dvec3>(&value)) return formatVec(*v);
    if (const auto* s = std::get_if<std::string>(&value)) return *s;
    const auto& shape = std::get<Shape>(value);
    const std::size_t n = shape.outlines.size();
    return n == 0 ? "empty" : std::to_string(n) + (n == 1 ? " outline" : " outlines");
}

// ---------------------------------------------------------------------------------------
// [SECTION] parameter checks

namespace {

std::string_view alternativeName(const ParamValue& v) {
    switch (v.index()) {
        case 0: return "number";
        case 1: return "vector";
        case 2: return "string";
        default: return "shape";
    }
}

std::string rangeText(const ParamSpec& spec) {
    if (spec.min && spec.max) return "in [" + formatNumber(*spec.min) + ", " + formatNumber(*spec.max) + "]";
    if (spec.min) return ">= " + formatNumber(*spec.min);
    if (spec.max) return "<= " + formatNumber(*spec.max);
    return {};
}

std::optional<std::string> checkNumber(const ParamSpec& spec, double x) {
    if (!std::isfinite(x)) return std::string("expected a finite number");
    if ((spec.min && x < *spec.min) || (spec.max && x > *spec.max)) {
        return "must be " + rangeText(spec) + ", got " + formatNumber(x);
    }
    return std::nullopt;
}

std::optional<std::string> coordinateProblem(const char* name, double c) {
    using namespace limits;
    if (!std::isfinite(c)) return std::string(name) + " must be a finite number";
    if (std::fabs(c) > kMaxShapeCoordinate) {
        return std::string(name) + " must be in [-" + formatNumber(kMaxShapeCoordinate) + ", " +
               formatNumber(kMaxShapeCoordinate) + "], got " + formatNumber(c);
    }
    return std::nullopt;
}

std::optional<std::string> weightProblem(double w) {
    using namespace limits;
    if (!std::isfinite(w) || std::fabs(w) > kMaxPointWeight) {
        return "weight must be a finite number in [-" + formatNumber(kMaxPointWeight) + ", " +
               formatNumber(kMaxPointWeight) + "]";
    }
    return std::nullopt;
}

void checkShape(const Shape& shape, std::vector<ParamProblem>& out) {
    using namespace limits;
    if (shape.outlines.size() > kMaxOutlinesPerShape) {
        out.push_back({"", "too many outlines: " + std::to_string(shape.outlines.size()) +
                               " (at most " + std::to_string(kMaxOutlinesPerShape) + " per layer)"});
    }
    for (std::size_t i = 0; i < shape.outlines.size(); ++i) {
        const auto& pts = shape.outlines[i].points;
        const std::string at = "[" + std::to_string(i) + "].points";
        if (pts.size() < kMinPointsPerOutline) {
            out.push_back({at, "an outline needs at least " + std::to_string(kMinPointsPerOutline) +
                                   " points, got " + std::to_string(pts.size())});
        } else if (pts.size() > kMaxPointsPerOutline) {
            out.push_back({at, "too many points: " + std::to_string(pts.size()) + " (at most " +
                                   std::to_string(kMaxPointsPerOutline) + " per outline)"});
        }
        for (std::size_t j = 0; j < pts.size(); ++j) {
            const auto& p = pts[j];
            const std::string pat = at + "[" + std::to_string(j) + "]";
            const std::pair<const char*, double> coords[] = {{"u", p.uv.x}, {"v", p.uv.y}};
            for (const auto& [name, c] : coords) {
                if (auto m = coordinateProblem(name, c)) out.push_back({pat, *m});
            }
            if (auto m = weightProblem(p.weight)) out.push_back({pat, *m});
        }
    }
    // Point ids are unique within the shape (0: not given yet, docs/animation.md).
    std::unordered_map<std::uint32_t, std::string> seen;
    for (std::size_t i = 0; i < shape.outlines.size(); ++i) {
        for (std::size_t j = 0; j < shape.outlines[i].points.size(); ++j) {
            const std::uint32_t id = shape.outlines[i].points[j].id;
            if (id == 0) continue;
            const std::string pat = "[" + std::to_string(i) + "].points[" + std::to_string(j) + "]";
            auto [it, fresh] = seen.emplace(id, pat);
            if (!fresh) out.push_back({pat, "point id " + std::to_string(id) + " is used twice (first at " + it->second + ")"});
        }
    }
}

}  // namespace

std::optional<std::string> checkParamScalar(const ParamSpec& spec, double value, int pointField) {
    if (spec.kind == ParamKind::Shape) {
        if (pointField == 2) return weightProblem(value);
        return coordinateProblem(pointField == 1 ? "v" : "u", value);
    }
    return checkNumber(spec, value);
}

std::vector<ParamProblem> checkParamValue(const ParamSpec& spec, const ParamValue& value) {
    std::vector<ParamProblem> out;
    auto wrong = [&](std::string_view expected) {
        out.push_back({"", "expected a " + std::string(expected) + ", got a " + std::string(alternativeName(value))});
    };
    switch (spec.kind) {
        case ParamKind::Number: {
            const auto* x = std::get_if<double>(&value);
            if (!x) { wrong("number"); break; }
            if (auto m = checkNumber(spec, *x)) out.push_back({"", *m});
            break;
        }
        case ParamKind::Vec3:
        case ParamKind::Color: {
            const auto* v = std::get_if<glm::dvec3>(&value);
            if (!v) { wrong(spec.kind == ParamKind::Color ? "colour" : "vector"); break; }
            for (int k = 0; k < 3; ++k) {
                if (auto m = checkNumber(spec, (*v)[k])) out.push_back({"[" + std::to_string(k) + "]", *m});
            }
            break;
        }
        case ParamKind::Choice: {
            const auto* s = std::get_if<std::string>(&value);
            if (!s) { wrong("string"); break; }
            bool known = false;
            std::string list;
            for (const auto& c : spec.choices) {
                known = known || c == *s;
                list += (list.empty() ? "" : ", ") + c;
            }
            if (!known) out.push_back({"", "unknown " + spec.name + " '" + *s + "' (expected one of: " + list + ")"});
            break;
        }
        case ParamKind::Shape: {
            const auto* sh = std::get_if<Shape>(&value);
            if (!sh) { wrong("shape"); break; }
            checkShape(*sh, out);
            break;
        }
    }
    return out;
}

// ---------------------------------------------------------------------------------------
// [SECTION] NodeType and NodeTypeRegistry

namespace {
template <class T>
const T* findByName(const std::vector<T>& items, std::string_view n) {
    for (const auto& item : items) {
        if (item.name == n) return &item;
    }
    return nullptr;
}
}  // namespace

const ParamSpec* NodeType::param(std::string_view n) const { return findByName(params, n); }
const PortSpec* NodeType::input(std::string_view n) const { return findByName(inputs, n); }
const PortSpec* NodeType::output(std::string_view n) const { return findByName(outputs, n); }

const NodeType& NodeTypeRegistry::registerType(NodeType type) {
    auto fail = [&](const std::string& why) {
        throw std::invalid_argument("node type '" + type.name + "': " + why);
    };
    if (type.name.empty()) fail("empty name");
    if (!type.evaluate) fail("no evaluate function (what the node computes)");
    if (find(type.name)) fail("already registered");
    auto uniqueNames = [&](const auto& items, const char* what) {
        std::set<std::string> seen;
        for (const auto& item : items) {
            if (item.name.empty() || !seen.insert(item.name).second) {
                fail(std::string("empty or duplicate ") + what + " name '" + item.name + "'");
            }
        }
    };
    uniqueNames(type.inputs, "input");
    uniqueNames(type.outputs, "output");
    uniqueNames(type.params, "parameter");
    for (const auto& p : type.params) {
        if (p.defaultValue && !checkParamValue(p, *p.defaultValue).empty()) {
            fail("default of parameter '" + p.name + "' fails its own spec");
        }
    }
    for (const auto& [a, b] : type.orderedParams) {
        const auto* pa = type.param(a);
        const auto* pb = type.param(b);
        if (!pa || !pb || pa->kind != ParamKind::Number || pb->kind != ParamKind::Number) {
            fail("ordered pair '" + a + "' <= '" + b + "' must name two number parameters");
        }
    }
    types_.push_back(std::move(type));
    return types_.back();
}

const NodeType* NodeTypeRegistry::find(std::string_view n) const {
    for (const auto& t : types_) {
        if (t.name == n) return &t;
    }
    return nullptr;
}

std::vector<std::string> NodeTypeRegistry::names() const {
    std::vector<std::string> out;
    out.reserve(types_.size());
    for (const auto& t : types_) out.push_back(t.name);
    return out;
}

// ---------------------------------------------------------------------------------------
// [SECTION] helpers for defining types, and the built-in registry

ParamSpec numberParam(std::string name, double def, std::optional<double> min, std::optional<double> max,
                      std::string description) {
    ParamSpec p;
    p.name = std::move(name);
    p.kind = ParamKind::Number;
    p.defaultValue = ParamValue{def};
    p.min = min;
    p.max = max;
    p.description = std::move(description);
    return p;
}

ParamSpec colorParam(std::string name, glm::dvec3 def, std::string description) {
    ParamSpec p;
    p.name = std::move(name);
    p.kind = ParamKind::Color;
    p.defaultValue = ParamValue{def};
    p.min = 0.0;
    p.description = std::move(description);
    return p;
}

ParamSpec choiceParam(std::string name, std::string def, std::vector<std::string> choices, std::string description) {
    ParamSpec p;
    p.name = std::move(name);
    p.kind = ParamKind::Choice;
    p.defaultValue = ParamValue{std::move(def)};
    p.choices = std::move(choices);
    p.description = std::move(description);
    return p;
}

ParamSpec shapeParam(std::string name, std::string description) {
    ParamSpec p;
    p.name = std::move(name);
    p.kind = ParamKind::Shape;
    p.defaultValue = ParamValue{Shape{}};
    p.description = std::move(description);
    return p;
}

ParamSpec withUi(ParamSpec spec, std::string displayName, std::optional<double> uiMin, std::optional<double> uiMax,
                 std::string unit, std::optional<std::uint32_t> curveColor) {
    spec.displayName = std::move(displayName);
    spec.uiMin = uiMin;
    spec.uiMax = uiMax;
    spec.unit = std::move(unit);
    spec.curveColor = curveColor;
    return spec;
}

std::string_view displayNameOf(const ParamSpec& spec) {
    return spec.displayName.empty() ? std::string_view(spec.name) : std::string_view(spec.displayName);
}

PortType portTypeOf(const NodeValue& value) {
    switch (value.index()) {
        case 0: return PortType::Layer;
        case 1: return PortType::Cubemap;
        default: return PortType::Shading;
    }
}

NodeValue NodeEval::input(std::string_view port) const {
    auto values = inputs(port);
    if (values.size() != 1) {
        fail("input '" + std::string(port) + "' is " +
             (values.empty() ? std::string("not connected") : std::to_string(values.size()) + " connections, not one"));
    }
    return std::move(values.front());
}

NodeTypeRegistry makeBuiltinRegistry() {
    NodeTypeRegistry r;
    detail::registerBuiltinTypes(r);
    return r;
}

NodeTypeRegistry& builtinNodeTypes() {
    static NodeTypeRegistry registry = makeBuiltinRegistry();
    return registry;
}

}  // namespace glint
