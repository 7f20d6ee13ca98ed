// Reading presets: JSON text -> Document, collecting every problem.
//
// [SECTION] JSON parsing (SAX builder: paths, duplicate keys, line/column)
// [SECTION] reader helpers (types, fields, suggestions)
// [SECTION] parameters and shapes
// [SECTION] scene
// [SECTION] nodes and connections
// [SECTION] entry points
#include "glint/graph/preset.hpp"
#include "glint/graph/scene.hpp"

#include "glint/graph/evaluate.hpp"
#include "glint/graph/pose.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <system_error>

#include <nlohmann/json.hpp>

#include "glint/io/text_file.hpp"
#include "graph/channels.hpp"

namespace glint {

namespace {

using Json = nlohmann::ordered_json;

// Every field of the newest version; kNewIn2 lists those a version 1 file may not have.
constexpr std::string_view kTopLevelFields[] = {"$schema", "format", "version", "name",   "mesh",        "fps",
                                                "frame_range", "scene", "frame", "output", "nodes"};
constexpr std::string_view kNodeFields[] = {"id", "type", "params", "animation", "inputs", "position", "poses"};
constexpr std::string_view kPosesFields[] = {"version", "list"};
constexpr std::string_view kPoseFields[] = {"frame", "eye", "light", "anchor", "target", "weight", "surface"};
constexpr std::string_view kSceneFields[] = {"camera", "light", "model", "animation", "head", "front", "hair"};
constexpr std::string_view kCameraFields[] = {"eye", "target", "up", "orbit"};
constexpr std::string_view kOrbitFields[] = {"azimuth", "elevation", "distance"};
constexpr std::string_view kModelFields[] = {"translation", "rotation", "scale"};
constexpr std::string_view kCurveFields[] = {"keys", "before", "after"};
constexpr std::string_view kKeyFields[] = {"time", "value", "interpolation", "tangent", "left", "right"};
constexpr std::string_view kNewIn2[] = {"fps", "frame_range", "animation", "model", "orbit"};
constexpr std::string_view kNewIn4[] = {"head", "front", "hair"};   // scene fields of the character
constexpr std::string_view kLightFields[] = {"type", "position", "direction"};
constexpr std::string_view kOutlineFields[] = {"points"};
constexpr std::string_view kPointFields[] = {"id", "u", "v", "smooth", "weight"};
// The largest point id a preset may give (ids are unsigned 32-bit in memory).
constexpr long long kMaxPointId = 1000000000;

std::string key(const std::string& path, std::string_view k) {
    return path.empty() ? std::string(k) : path + "." + std::string(k);
}
std::string index(const std::string& path, std::size_t i) { return path + "[" + std::to_string(i) + "]"; }
// A name or value from the file, quoted for a message: at most 80 bytes, escaped (a
// 4096-byte key or a control character never reaches the terminal whole).
std::string ticked(std::string_view s) { return excerptForMessage(s, 80); }

// ---------------------------------------------------------------------------------------
// [SECTION] JSON parsing

// Builds the DOM like nlohmann's own parser, and also knows the JSON path of the value
// being read, so that duplicate keys and numbers too large for a double get a path.
// Bounded: it refuses strings and keys over limits::kMaxStringLength and nesting deeper
// than limits::kMaxJsonDepth (jsonNestingTooDeep finds that first, with its place), and adds an
// object's members in constant time (nlohmann's ordered_json searches the object for
// each key it adds, quadratic in the number of members).
class SaxBuilder {
public:
    using number_integer_t = Json::number_integer_t;
    using number_unsigned_t = Json::number_unsigned_t;
    using number_float_t = Json::number_float_t;
    using string_t = Json::string_t;
    using binary_t = Json::binary_t;

    Json root;
    std::vector<std::string> duplicates;   // JSON paths of repeated keys (the first few)
    std::size_t duplicateCount = 0;
    struct Error {
        std::size_t position = 0;
        std::string lastToken;
        int id = 0;
        std::string what;
        std::string path;
    };
    std::optional<Error> error;
    std::optional<std::pair<std::string, std::string>> refused;   // path, why: stopped by a limit

    bool null() { return add(nullptr); }
    bool boolean(bool v) { return add(v); }
    bool number_integer(number_integer_t v) { return add(v); }
    bool number_unsigned(number_unsigned_t v) { return add(v); }
    bool number_float(number_float_t v, const string_t&) { return add(v); }
    bool string(string_t& v) {
        if (v.size() > limits::kMaxStringLength) return refuse(nextPath(), tooLong("string", v.size()));
        return add(std::move(v));
    }
    bool binary(binary_t&) { return add(nullptr); }
    bool start_object(std::size_t) { return open(Json::object()); }
    bool start_array(std::size_t) { return open(Json::array()); }
    bool end_object() { return close(); }
    bool end_array() { return close(); }
    bool key(string_t& k) {
        Frame& top = frames_.back();
        if (k.size() > limits::kMaxStringLength) return refuse(containerPath(), tooLong("key", k.size()));
        top.key = k;
        if (!top.keys.insert(k).second) {
            if (duplicates.size() < kMaxListedProblems) duplicates.push_back(nextPath());
            ++duplicateCount;
        }
        return true;
    }
    bool parse_error(std::size_t position, const std::string& lastToken, const Json::exception& ex) {
        error = Error{position, lastToken, ex.id, ex.what(), nextPath()};
        return false;
    }

private:
    struct Frame {
        Json* value;
        std::string key;
        std::set<std::string> keys;
    };
    std::vector<Frame> frames_;

    static std::string tooLong(const char* what, std::size_t n) {
        return std::string(what) + " too long: " + std::to_string(n) + " bytes (at most " +
               std::to_string(limits::kMaxStringLength) + ")";
    }
    bool refuse(std::string path, std::string why) {
        refused = {std::move(path), std::move(why)};
        return false;
    }

    // Path of the array or object being filled.
    std::string containerPath() const {
        std::string p;
        for (std::size_t i = 0; i + 1 < frames_.size(); ++i) {
            const Frame& f = frames_[i];
            p = f.value->is_array() ? index(p, f.value->size() - 1) : glint::key(p, f.key);
        }
        return p;
    }

    // Path of the value about to be added (or of the key just read).
    std::string nextPath() const {
        std::string p;
        for (std::size_t i = 0; i < frames_.size(); ++i) {
            const Frame& f = frames_[i];
            if (f.value->is_array()) {
                const std::size_t n = f.value->size();
                p = index(p, i + 1 < frames_.size() ? n - 1 : n);
            } else {
                p = glint::key(p, f.key);
            }
        }
        return p;
    }

    Json* place(Json v) {
        if (frames_.empty()) {
            root = std::move(v);
            return &root;
        }
        Json& top = *frames_.back().value;
        if (top.is_array()) {
            top.push_back(std::move(v));
            return &top.back();
        }
        // Appended without a search (a repeated key, already reported, is kept twice).
        auto& members = static_cast<Json::object_t::Container&>(top.get_ref<Json::object_t&>());
        members.emplace_back(frames_.back().key, std::move(v));
        return &members.back().second;
    }
    bool add(Json v) {
        place(std::move(v));
        return true;
    }
    bool open(Json v) {
        if (frames_.size() >= limits::kMaxJsonDepth) {   // jsonNestingTooDeep stops such text first
            return refuse(nextPath(), "nested deeper than " + std::to_string(limits::kMaxJsonDepth) + " levels");
        }
        frames_.push_back({place(std::move(v)), {}, {}});
        return true;
    }
    bool close() {
        frames_.pop_back();
        return true;
    }
};

// `position` is nlohmann's count of bytes read: the 1-based index of the last one.
TextPosition lineColumnOf(std::string_view text, std::size_t position) {
    return textPositionOf(text, position == 0 ? 0 : position - 1);
}

std::optional<Json> parseJson(std::string_view text, const std::string& file, std::vector<Diagnostic>& diags) {
    if (const auto at = jsonNestingTooDeep(text, limits::kMaxJsonDepth)) {
        const TextPosition lc = lineColumnOf(text, *at + 1);
        diags.push_back({file, "line " + std::to_string(lc.line) + ", column " + std::to_string(lc.column),
                         "arrays and objects nested deeper than " + std::to_string(limits::kMaxJsonDepth) +
                             " levels (a preset needs fewer than 10)"});
        return std::nullopt;
    }
    SaxBuilder b;
    const bool ok = Json::sax_parse(text.begin(), text.end(), &b);
    if (b.refused) {
        diags.push_back({file, b.refused->first, b.refused->second});
        return std::nullopt;
    }
    if (!ok || b.error) {
        const SaxBuilder::Error e = b.error.value_or(SaxBuilder::Error{});
        const TextPosition lc = lineColumnOf(text, e.position);
        const std::string at = "line " + std::to_string(lc.line) + ", column " + std::to_string(lc.column);
        if (e.id == 406) {   // out_of_range: number overflow, e.g. 1e999
            diags.push_back({file, e.path.empty() ? at : e.path,
                             "number " + excerptForMessage(e.lastToken) + " is out of range (not a finite double), at " + at});
            return std::nullopt;
        }
        std::string message = "invalid JSON: " + jsonParseErrorMessage(e.what);
        // A trailing comma is the commonest slip in hand-written JSON.
        if (e.position > 0 && e.position <= text.size()) {
            const char last = text[e.position - 1];
            std::size_t i = e.position - 1;
            while (i > 0 && std::isspace(static_cast<unsigned char>(text[i - 1]))) --i;
            if ((last == '}' || last == ']') && i > 0 && text[i - 1] == ',') message += " (trailing comma?)";
        }
        diags.push_back({file, at, message});
        return std::nullopt;
    }
    for (const auto& p : b.duplicates) {
        diags.push_back({file, p, "duplicate field (each field may appear once)"});
    }
    if (b.duplicateCount > b.duplicates.size()) diags.push_back({file, "", "", b.duplicateCount - b.duplicates.size()});
    return std::move(b.root);
}

// ---------------------------------------------------------------------------------------
// [SECTION] reader helpers

// " (did you mean 'x'?)" when a known name is close to `word`, else "".
template <class Names>
std::string suggestionFor(std::string_view word, const Names& known) {
    const std::string best = detail::nearestName(word, known);
    return best.empty() ? std::string() : " (did you mean " + ticked(best) + "?)";
}

std::string typeName(const Json& j) {
    switch (j.type()) {
        case Json::value_t::null: return "null";
        case Json::value_t::boolean: return "boolean";
        case Json::value_t::number_integer:
        case Json::value_t::number_unsigned:
        case Json::value_t::number_float: return "number";
        case Json::value_t::string: return "string";
        case Json::value_t::array: return "array";
        case Json::value_t::object: return "object";
        default: return "binary";
    }
}

struct Reader {
    std::string file;
    const NodeTypeRegistry& registry;
    std::vector<Diagnostic> diags;   // the first kMaxListedProblems problems
    std::size_t problemsFound = 0;   // all of them (code compares counts before and after a step)

    void error(const std::string& where, std::string message) {
        ++problemsFound;
        if (diags.size() < kMaxListedProblems) diags.push_back({file, where, std::move(message)});
        else ++unlisted;
    }
    std::size_t unlisted = 0;   // problems found beyond the listed ones
    // False once the report is full: work that only makes messages better can stop.
    bool listing() const { return diags.size() < kMaxListedProblems; }
    template <class Names>
    std::string suggestion(std::string_view word, const Names& known) const {
        return listing() ? suggestionFor(word, known) : std::string();
    }

    void expected(const std::string& where, std::string_view what, const Json& got) {
        error(where, "expected " + std::string(what) + ", got " + typeName(got));
    }

    int version = kPresetVersion;
    std::size_t channelCount = 0;   // curves read so far, over every "animation" object
    std::size_t connectionEntries = 0;   // sources read so far, over every "inputs" object

    template <class Names>
    void checkFields(const Json& obj, const std::string& path, const Names& known) {
        for (const auto& [k, v] : obj.items()) {
            const bool newer = version < 2 && std::find(std::begin(kNewIn2), std::end(kNewIn2), k) != std::end(kNewIn2);
            if (newer) {
                error(key(path, k), "unknown field " + ticked(k) + " in a version 1 preset (it is new in version 2: "
                                                                    "write \"version\": 2)");
            } else if (std::find(std::begin(known), std::end(known), k) == std::end(known)) {
                error(key(path, k), "unknown field " + ticked(k) + suggestion(k, known));
            }
        }
    }
    bool has(const Json& obj, std::string_view k) const {
        return obj.contains(k) && !(version < 2 && std::find(std::begin(kNewIn2), std::end(kNewIn2), k) != std::end(kNewIn2));
    }

    const Json* field(const Json& obj, std::string_view k) {
        auto it = obj.find(k);
        return it == obj.end() ? nullptr : &*it;
    }

    std::optional<double> number(const Json& j, const std::string& path) {
        if (!j.is_number()) {
            expected(path, "a number", j);
            return std::nullopt;
        }
        const double x = j.get<double>();
        if (!std::isfinite(x)) {
            error(path, "expected a finite number");
            return std::nullopt;
        }
        return x;
    }

    std::optional<std::string> string(const Json& j, const std::string& path, bool nonEmpty = false) {
        if (!j.is_string()) {
            expected(path, "a string", j);
            return std::nullopt;
        }
        auto s = j.get<std::string>();
        if (s.size() > limits::kMaxStringLength) {
            error(path, "string too long (at most " + std::to_string(limits::kMaxStringLength) + " bytes)");
            return std::nullopt;
        }
        if (nonEmpty && s.empty()) {
            error(path, "must not be empty");
            return std::nullopt;
        }
        return s;
    }

    std::optional<long long> integer(const Json& j, const std::string& path) {
        if (j.is_number_integer() || j.is_number_unsigned()) {
            if (j.is_number_unsigned() && j.get<std::uint64_t>() > std::uint64_t{1} << 62) {
                error(path, "integer out of range");
                return std::nullopt;
            }
            return j.get<long long>();
        }
        if (j.is_number_float()) {
            const double x = j.get<double>();
            if (std::isfinite(x) && x == std::trunc(x) && std::fabs(x) < 9e15) return static_cast<long long>(x);
        }
        expected(path, "an integer", j);
        return std::nullopt;
    }

    // An array of exactly `n` finite numbers.
    template <std::size_t N>
    std::optional<std::array<double, N>> numbers(const Json& j, const std::string& path, std::string_view form) {
        if (!j.is_array() || j.size() != N) {
            error(path, "expected " + std::string(form) + ", got " +
                            (j.is_array() ? "an array of " + std::to_string(j.size()) + " elements" : typeName(j)));
            return std::nullopt;
        }
        std::array<double, N> out{};
        bool ok = true;
        for (std::size_t k = 0; k < N; ++k) {
            auto x = number(j[k], index(path, k));
            ok = ok && x.has_value();
            if (x) out[k] = *x;
        }
        return ok ? std::optional(out) : std::nullopt;
    }

    std::optional<glm::dvec3> vec3(const Json& j, const std::string& path, std::string_view form = "[x, y, z]") {
        auto a = numbers<3>(j, path, form);
        if (!a) return std::nullopt;
        return glm::dvec3((*a)[0], (*a)[1], (*a)[2]);
    }

    // -----------------------------------------------------------------------------------
    // [SECTION] parameters and shapes

    // The JSON form of one point; a placeholder on error so later counts stay right.
    ControlPoint point(const Json& j, const std::string& path, bool& ok) {
        ControlPoint p;
        const std::string form = R"(expected [u, v] or {"u": ..., "v": ...})";
        if (j.is_array()) {
            if (j.size() != 2) {
                error(path, form + ", got an array of " + std::to_string(j.size()) + " elements");
                ok = false;
                return p;
            }
            auto u = number(j[0], index(path, 0));
            auto v = number(j[1], index(path, 1));
            if (!u || !v) {
                ok = false;
                return p;
            }
            p.uv = {*u, *v};
            return p;
        }
        if (!j.is_object()) {
            error(path, form + ", got " + typeName(j));
            ok = false;
            return p;
        }
        checkFields(j, path, kPointFields);
        const std::size_t before = problemsFound;
        for (const char* c : {"u", "v"}) {
            const Json* f = field(j, c);
            if (!f) {
                error(path, "missing field " + ticked(c) + " (" + form + ")");
                continue;
            }
            if (auto x = number(*f, key(path, c))) p.uv[c[0] == 'u' ? 0 : 1] = *x;
        }
        if (const Json* f = field(j, "smooth")) {
            if (f->is_boolean()) p.smooth = f->get<bool>();
            else expected(key(path, "smooth"), "true or false", *f);
        }
        if (const Json* f = field(j, "weight")) {
            if (auto w = number(*f, key(path, "weight"))) p.weight = *w;
        }
        if (const Json* f = field(j, "id")) {
            if (version < 3) {
                error(key(path, "id"), "point ids are new in version 3 (write \"version\": 3)");
            } else if (auto id = integer(*f, key(path, "id"))) {
                if (*id < 1 || *id > kMaxPointId) {
                    error(key(path, "id"), "a point id is an integer in [1, " + std::to_string(kMaxPointId) + "], got " +
                                               std::to_string(*id));
                } else {
                    p.id = static_cast<std::uint32_t>(*id);
                }
            }
        }
        if (problemsFound != before) ok = false;
        return p;
    }

    std::optional<Shape> shape(const Json& j, const std::string& path) {
        if (!j.is_array()) {
            error(path, R"(expected a list of outlines [{"points": [...]}, ...], got )" + typeName(j));
            return std::nullopt;
        }
        // Lengths are checked before the elements are read (docs/security.md).
        if (j.size() > limits::kMaxOutlinesPerShape) {
            error(path, "too many outlines: " + std::to_string(j.size()) + " (at most " +
                            std::to_string(limits::kMaxOutlinesPerShape) + " per layer)");
            return std::nullopt;
        }
        Shape s;
        bool ok = true;
        for (std::size_t i = 0; i < j.size(); ++i) {
            const std::string op = index(path, i);
            const Json& o = j[i];
            if (!o.is_object()) {
                expected(op, R"(an outline {"points": [...]})", o);
                ok = false;
                continue;
            }
            checkFields(o, op, kOutlineFields);
            const Json* pts = field(o, "points");
            if (!pts) {
                error(op, "missing field 'points'");
                ok = false;
                continue;
            }
            if (!pts->is_array()) {
                expected(key(op, "points"), "a list of points", *pts);
                ok = false;
                continue;
            }
            if (pts->size() > limits::kMaxPointsPerOutline) {
                error(key(op, "points"), "too many points: " + std::to_string(pts->size()) + " (at most " +
                                             std::to_string(limits::kMaxPointsPerOutline) + " per outline)");
                ok = false;
                continue;
            }
            Outline outline;
            outline.points.reserve(pts->size());
            for (std::size_t k = 0; k < pts->size(); ++k) {
                outline.points.push_back(point((*pts)[k], index(key(op, "points"), k), ok));
            }
            s.outlines.push_back(std::move(outline));
        }
        // Points without an id get the next free one (docs/animation.md, "Point ids").
        assignPointIds(s);
        // Counts, ranges and duplicate ids are checked even when some point was malformed.
        const std::size_t before = problemsFound;
        ParamSpec spec;
        spec.kind = ParamKind::Shape;
        for (const auto& p : checkParamValue(spec, s)) error(path + p.where, p.message);
        if (!ok || problemsFound != before) return std::nullopt;
        return s;
    }

    std::optional<ParamValue> paramValue(const ParamSpec& spec, const Json& j, const std::string& path) {
        std::optional<ParamValue> v;
        switch (spec.kind) {
            case ParamKind::Number:
                if (auto x = number(j, path)) v = *x;
                break;
            case ParamKind::Vec3:
                if (auto x = vec3(j, path)) v = *x;
                break;
            case ParamKind::Color:
                if (auto x = vec3(j, path, "[r, g, b]")) v = *x;
                break;
            case ParamKind::Choice:
                if (auto x = string(j, path)) v = *x;
                break;
            case ParamKind::Shape:
                return shape(j, path);   // fully checked already
        }
        if (!v) return std::nullopt;
        const auto problems = checkParamValue(spec, *v);
        for (const auto& p : problems) error(path + p.where, p.message);
        return problems.empty() ? v : std::nullopt;
    }

    using Params = std::map<std::string, ParamValue, std::less<>>;

    Params params(const NodeType& type, const Json& j, const std::string& path) {
        Params out;
        if (!j.is_object()) {
            expected(path, "an object of parameters", j);
            return out;
        }
        std::vector<std::string> names;
        for (const auto& p : type.params) names.push_back(p.name);
        for (const auto& [k, v] : j.items()) {
            const ParamSpec* spec = type.param(k);
            if (!spec) {
                const std::string hint = suggestion(k, names);
                error(key(path, k), "unknown field " + ticked(k) +
                                        (hint.empty() ? " (" + type.name + " parameters: " + join(names) + ")" : hint));
                continue;
            }
            if (auto value = paramValue(*spec, v, key(path, k))) out.emplace(k, std::move(*value));
        }
        for (const auto& [lo, hi] : type.orderedParams) {
            auto valueOf = [&](const std::string& n) -> std::optional<double> {
                if (auto it = out.find(n); it != out.end()) return std::get<double>(it->second);
                if (j.contains(n)) return std::nullopt;   // given but bad: already reported
                const auto& def = type.param(n)->defaultValue;
                return def ? std::optional(std::get<double>(*def)) : std::nullopt;
            };
            const auto a = valueOf(lo);
            const auto b = valueOf(hi);
            if (a && b && *a > *b) {
                error(key(path, j.contains(lo) ? lo : hi), lo + " (" + formatNumber(*a) + ") must not be greater than " +
                                                               hi + " (" + formatNumber(*b) + ")");
                out.erase(lo);
                out.erase(hi);
            }
        }
        return out;
    }

    static std::string join(const std::vector<std::string>& names) {
        std::string s;
        for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
        return s;
    }

    // -----------------------------------------------------------------------------------
    // [SECTION] scene

    void camera(const Json& j, const std::string& path, Camera& cam) {
        if (!j.is_object()) return expected(path, "an object", j);
        checkFields(j, path, kCameraFields);
        const bool orbit = has(j, "orbit");
        if (const Json* e = field(j, "eye")) {
            if (orbit) error(key(path, "eye"), "an orbit camera has no 'eye' (it comes from target and orbit)");
            else if (auto v = vec3(*e, key(path, "eye"))) cam.eye = *v;
        } else if (!orbit) {
            error(path, "missing field 'eye'");
        }
        if (const Json* t = field(j, "target")) {
            if (auto v = vec3(*t, key(path, "target"))) {
                cam.target = *v;
                if (!orbit && *v == cam.eye) error(key(path, "target"), "target must differ from eye");
            }
        } else if (orbit) {
            error(path, "missing field 'target' (an orbit camera turns around it)");
        }
        if (const Json* u = field(j, "up")) {
            if (auto v = vec3(*u, key(path, "up"))) {
                cam.up = *v;
                if (*v == glm::dvec3(0.0)) error(key(path, "up"), "up must not be [0, 0, 0]");
            }
        }
        if (orbit) {
            const Json& o = j["orbit"];
            const std::string op = key(path, "orbit");
            if (!o.is_object()) return expected(op, R"(an object {"azimuth": ..., "elevation": ..., "distance": ...})", o);
            checkFields(o, op, kOrbitFields);
            Orbit orb;
            if (const Json* f = field(o, "azimuth")) orb.azimuth = number(*f, key(op, "azimuth")).value_or(0.0);
            if (const Json* f = field(o, "elevation")) orb.elevation = number(*f, key(op, "elevation")).value_or(0.0);
            if (const Json* f = field(o, "distance")) {
                if (auto d = number(*f, key(op, "distance"))) {
                    if (*d > 0.0) orb.distance = *d;
                    else error(key(op, "distance"), "the orbit distance must be > 0, got " + formatNumber(*d));
                }
            }
            cam.orbit = orb;
        }
    }

    void model(const Json& j, const std::string& path, ModelTransform& m) {
        if (!j.is_object()) return expected(path, R"(an object {"translation", "rotation", "scale"})", j);
        checkFields(j, path, kModelFields);
        if (const Json* f = field(j, "translation")) m.translation = vec3(*f, key(path, "translation")).value_or(m.translation);
        if (const Json* f = field(j, "rotation")) m.rotation = vec3(*f, key(path, "rotation")).value_or(m.rotation);
        if (const Json* f = field(j, "scale")) {
            if (auto v = vec3(*f, key(path, "scale"))) {
                for (int k = 0; k < 3; ++k) {
                    if ((*v)[k] == 0.0) error(index(key(path, "scale"), static_cast<std::size_t>(k)), "a scale must not be 0");
                }
                m.scale = *v;
            }
        }
    }

    // -----------------------------------------------------------------------------------
    // [SECTION] curves

    template <class T>
    std::optional<T> named(const Json& j, const std::string& path, std::string_view what,
                           std::optional<T> (*fromName)(std::string_view), std::initializer_list<std::string_view> names) {
        auto text = string(j, path);
        if (!text) return std::nullopt;
        if (auto v = fromName(*text)) return v;
        std::string list;
        for (auto n : names) list += (list.empty() ? "" : ", ") + std::string(n);
        error(path, "unknown " + std::string(what) + " " + ticked(*text) + suggestion(*text, names) +
                        " (expected one of: " + list + ")");
        return std::nullopt;
    }

    std::optional<Handle> handle(const Json& j, const std::string& path) {
        auto a = numbers<2>(j, path, "[dt, dv]");
        if (!a) return std::nullopt;
        return Handle{(*a)[0], (*a)[1]};
    }

    // One channel's curve: {"keys": [[t, v] or {...}, ...], "before": ..., "after": ...}.
    // `owner` / `channel` name the channel, whose key values are range-checked.
    std::optional<Curve> curve(const Json& j, const std::string& path, const Document& doc, std::string_view owner,
                               std::string_view channel) {
        if (!j.is_object()) {
            expected(path, R"(a curve {"keys": [[time, value], ...]})", j);
            return std::nullopt;
        }
        checkFields(j, path, kCurveFields);
        const std::size_t before = problemsFound;
        Extrapolation ex[2] = {Extrapolation::Constant, Extrapolation::Constant};
        const char* ends[2] = {"before", "after"};
        for (int e = 0; e < 2; ++e) {
            if (const Json* f = field(j, ends[e])) {
                if (auto x = named<Extrapolation>(*f, key(path, ends[e]), "extrapolation", &extrapolationFromName,
                                                  {"constant", "linear", "cycle", "cycle_with_offset"})) {
                    ex[e] = *x;
                }
            }
        }
        const Json* ks = field(j, "keys");
        if (!ks) {
            error(path, "missing field 'keys'");
            return std::nullopt;
        }
        const std::string kp = key(path, "keys");
        if (!ks->is_array()) {
            expected(kp, "a list of keys", *ks);
            return std::nullopt;
        }
        if (ks->empty()) {
            error(kp, "a curve needs at least one key (leave the channel out to keep it static)");
            return std::nullopt;
        }
        if (ks->size() > limits::kMaxKeysPerCurve) {
            error(kp, "too many keys: " + std::to_string(ks->size()) + " (at most " +
                          std::to_string(limits::kMaxKeysPerCurve) + " per curve)");
            return std::nullopt;
        }
        struct Paths {
            std::string key, time, value, left, right;
        };
        std::vector<Key> keys;
        std::vector<Paths> paths;
        for (std::size_t i = 0; i < ks->size(); ++i) {
            const Json& kj = (*ks)[i];
            const std::string at = index(kp, i);
            Key k;
            const std::size_t mark = problemsFound;
            if (kj.is_array()) {
                paths.push_back({at, index(at, 0), index(at, 1), at, at});
                if (auto a = numbers<2>(kj, at, R"([time, value] or {"time": ..., "value": ...})")) {
                    k.time = (*a)[0];
                    k.value = (*a)[1];
                }
            } else if (kj.is_object()) {
                paths.push_back({at, key(at, "time"), key(at, "value"), key(at, "left"), key(at, "right")});
                checkFields(kj, at, kKeyFields);
                for (const char* f : {"time", "value"}) {
                    const Json* x = field(kj, f);
                    if (!x) {
                        error(at, "missing field " + ticked(f));
                        continue;
                    }
                    if (auto v = number(*x, key(at, f))) (f[0] == 't' ? k.time : k.value) = *v;
                }
                if (const Json* f = field(kj, "interpolation")) {
                    if (auto v = named<Interpolation>(*f, key(at, "interpolation"), "interpolation",
                                                      &interpolationFromName, {"constant", "linear", "bezier"})) {
                        k.interpolation = *v;
                    }
                }
                if (const Json* f = field(kj, "tangent")) {
                    if (auto v = named<TangentMode>(*f, key(at, "tangent"), "tangent", &tangentModeFromName,
                                                    {"auto", "free", "broken"})) {
                        k.tangentMode = *v;
                    }
                }
                for (const char* side : {"left", "right"}) {
                    const Json* f = field(kj, side);
                    if (!f) continue;
                    if (k.tangentMode == TangentMode::Auto) {
                        error(key(at, side), R"(an auto key's handles are computed: set "tangent" to "free" or "broken" to give them)");
                        continue;
                    }
                    if (auto h = handle(*f, key(at, side))) (side[0] == 'l' ? k.left : k.right) = *h;
                }
            } else {
                paths.push_back({at, at, at, at, at});
                error(at, R"(expected [time, value] or {"time": ..., "value": ...}, got )" + typeName(kj));
            }
            if (problemsFound == mark) {
                if (auto why = detail::checkChannelValue(doc, owner, channel, k.value)) error(paths.back().value, *why);
            }
            keys.push_back(k);
        }
        if (problemsFound != before) return std::nullopt;
        for (const auto& p : validateKeys(keys)) {
            const Paths& kp2 = paths[p.index];
            if (p.field == "time" && p.index > 0 && keys[p.index].time == keys[p.index - 1].time) {
                error(kp2.key, "two keys at time " + formatNumber(keys[p.index].time) + " (keys[" +
                                   std::to_string(p.index - 1) + "] and keys[" + std::to_string(p.index) + "])");
            } else {
                error(p.field == "left" ? kp2.left : p.field == "right" ? kp2.right : p.field == "value" ? kp2.value
                                                                                                       : kp2.time,
                      p.message);
            }
        }
        if (problemsFound != before) return std::nullopt;
        return Curve::fromKeys(std::move(keys), ex[0], ex[1]);
    }

    // The "animation" object of a node or the scene: channel name -> curve.
    void animation(const Json& j, const std::string& path, Document& doc, std::string_view owner) {
        if (!j.is_object()) return expected(path, R"(an object {"channel": {"keys": [...]}, ...})", j);
        if (channelCount + j.size() > limits::kMaxAnimatedChannels) {
            error(path, "too many animated channels: " + std::to_string(channelCount + j.size()) +
                            " in the document (at most " + std::to_string(limits::kMaxAnimatedChannels) + ")");
            return;
        }
        channelCount += j.size();
        std::map<std::string, std::string> named;   // stored name -> the name the file used
        for (const auto& [name, cj] : j.items()) {
            const std::string cp = key(path, name);
            if (version < 3 && name.find('#') != std::string::npos) {
                error(cp, "channels named by point id are new in version 3 (write \"version\": 3)");
                continue;
            }
            if (auto why = doc.checkChannel(owner, name)) {
                error(cp, *why);
                continue;
            }
            const std::string stored = doc.canonicalChannel(owner, name);
            if (auto [it, fresh] = named.emplace(stored, name); !fresh) {
                error(cp, "the same channel as " + ticked(it->second) + " (both are " + ticked(stored) + ")");
                continue;
            }
            if (auto c = curve(cj, cp, doc, owner, name)) {
                try {
                    doc.setCurve(owner, name, std::move(*c));
                } catch (const InputError& e) {   // not expected: checked above
                    for (const auto& d : e.diagnostics()) error(cp, d.message);
                }
            }
        }
    }

    void light(const Json& j, const std::string& path, Light& l) {
        if (!j.is_object()) return expected(path, "an object", j);
        checkFields(j, path, kLightFields);
        const Json* t = field(j, "type");
        if (!t) return error(path, R"(missing field 'type' ("point" or "directional"))");
        auto type = string(*t, key(path, "type"));
        if (!type) return;
        const bool point = *type == "point";
        if (!point && *type != "directional") {
            return error(key(path, "type"), "unknown light type " + ticked(*type) + R"( (expected "point" or "directional"))");
        }
        const char* needed = point ? "position" : "direction";
        const char* other = point ? "direction" : "position";
        if (field(j, other)) {
            error(key(path, other), std::string("a ") + *type + " light has '" + needed + "', not '" + other + "'");
        }
        const Json* v = field(j, needed);
        if (!v) return error(path, std::string("missing field '") + needed + "' (a " + *type + " light needs it)");
        auto x = vec3(*v, key(path, needed));
        if (!x) return;
        if (point) {
            l = Light::point(*x);
        } else {
            if (*x == glm::dvec3(0.0)) return error(key(path, needed), "direction must not be [0, 0, 0]");
            l = Light::directional(*x);
        }
    }

    void scene(const Json& j, const std::string& path, Scene& s) {
        if (!j.is_object()) return expected(path, "an object", j);
        checkFields(j, path, kSceneFields);
        if (const Json* c = field(j, "camera")) camera(*c, key(path, "camera"), s.camera);
        if (const Json* l = field(j, "light")) light(*l, key(path, "light"), s.light);
        if (has(j, "model")) model(j["model"], key(path, "model"), s.model);
        character(j, path, s);
    }

    // scene.head / front / hair (version 4; docs/characters.md).
    void character(const Json& j, const std::string& path, Scene& s) {
        for (const std::string_view k : kNewIn4) {
            if (j.contains(k) && version < 4) {
                error(key(path, k), "the character's " + ticked(k) + " is new in version 4 (write \"version\": 4)");
                return;
            }
        }
        if (const Json* h = field(j, "head")) {
            if (auto v = string(*h, key(path, "head"), true)) s.head = *v;
        }
        if (const Json* f = field(j, "front")) {
            if (auto v = named<FrontAxis>(*f, key(path, "front"), "front axis", frontAxisFromName,
                                          {"+Z", "-Z", "+X", "-X", "+Y", "-Y"}))
                s.front = *v;
        }
        if (const Json* h = field(j, "hair")) {
            if (auto v = string(*h, key(path, "hair"), true)) s.hair = *v;
        }
        if (s.head && j.contains("model"))
            error(key(path, "model"), "the scene has a head bone (scene.head), whose transform is the model frame: "
                                      "leave out scene.model");
    }

    // -----------------------------------------------------------------------------------
    // [SECTION] nodes and connections

    struct PendingInputs {
        std::string nodeId;
        std::string path;
        const Json* inputs;
    };

    void node(const Json& j, const std::string& path, Document& doc, std::vector<PendingInputs>& pending,
              std::map<std::string, std::string>& firstSeen, std::set<std::string>& broken) {
        if (!j.is_object()) return expected(path, "a node object {\"id\": ..., \"type\": ...}", j);
        checkFields(j, path, kNodeFields);
        std::optional<std::string> id;
        if (const Json* f = field(j, "id")) {
            id = string(*f, key(path, "id"));
            if (id && !isValidNodeId(*id)) {
                error(key(path, "id"), "invalid node id " + ticked(*id) +
                                           ": use letters, digits and '_', not starting with a digit, at most " +
                                           std::to_string(limits::kMaxIdLength) + " characters");
                id.reset();
            }
            if (id) {
                if (auto it = firstSeen.find(*id); it != firstSeen.end()) {
                    error(key(path, "id"), "duplicate node id " + ticked(*id) + " (first used at " + it->second + ")");
                    return;   // the first one keeps the id
                }
                firstSeen.emplace(*id, path);
            }
        } else {
            error(path, "missing field 'id'");
        }
        const NodeType* type = nullptr;
        if (const Json* f = field(j, "type")) {
            if (auto t = string(*f, key(path, "type"))) {
                type = registry.find(*t);
                if (!type) {
                    error(key(path, "type"), "unknown node type " + ticked(*t) + suggestion(*t, registry.names()) +
                                                 " (known types: " + join(registry.names()) + ")");
                }
            }
        } else {
            error(path, "missing field 'type'");
        }
        std::optional<glm::dvec2> position;
        if (const Json* f = field(j, "position")) {
            if (auto p = numbers<2>(*f, key(path, "position"), "[x, y]")) position = glm::dvec2((*p)[0], (*p)[1]);
        }
        Params values;
        if (type) {
            if (const Json* f = field(j, "params")) values = params(*type, *f, key(path, "params"));
        }
        if (!id || !type) {
            if (id) broken.insert(*id);   // connections to it would only repeat the problem
            return;
        }
        if (doc.nodes().size() >= limits::kMaxNodes) {
            broken.insert(*id);
            return;   // reported once for the whole list
        }
        doc.addNode(*id, type->name, position);
        try {
            doc.setParams(*id, values);
        } catch (const InputError& e) {   // not expected: every value was checked above
            for (const auto& d : e.diagnostics()) error(key(path, "params"), d.message);
        }
        if (has(j, "animation")) animation(j["animation"], key(path, "animation"), doc, *id);
        if (const Json* f = field(j, "poses")) poses(*f, key(path, "poses"), doc, *id);
        if (const Json* f = field(j, "inputs")) pending.push_back({*id, key(path, "inputs"), f});
    }

    // A highlight's "poses": {"version": 1, "list": [...]} (glint/graph/pose.hpp). A later
    // version than this Glint's is kept as read, unread, and written back (docs/presets.md).
    void poses(const Json& j, const std::string& path, Document& doc, const std::string& id) {
        if (!j.is_object()) return expected(path, R"(an object {"version": 1, "list": [...]})", j);
        const Json* v = field(j, "version");
        if (!v) return error(path, "missing field 'version' (the poses' format, " + std::to_string(kPoseFormatVersion) + ")");
        const auto poseVersion = integer(*v, key(path, "version"));
        if (!poseVersion) return;
        if (*poseVersion < 1) return error(key(path, "version"), "unsupported poses version " + std::to_string(*poseVersion));
        if (doc.findNode(id)->type != node_types::kHighlight)
            return error(path, "poses belong to highlight nodes, not to a " + doc.findNode(id)->type + " node");
        if (*poseVersion > kPoseFormatVersion) {
            doc.setForeignPoses(id, j.dump());
            return;
        }
        checkFields(j, path, kPosesFields);
        const Json* list = field(j, "list");
        if (!list) return error(path, "missing field 'list' (the poses)");
        if (!list->is_array()) return expected(key(path, "list"), "a list of poses", *list);
        if (list->size() > limits::kMaxPosesPerLayer)
            return error(key(path, "list"), "too many poses: " + std::to_string(list->size()) + " (at most " +
                                                 std::to_string(limits::kMaxPosesPerLayer) + ")");
        std::vector<Pose> out;
        bool ok = true;
        for (std::size_t i = 0; i < list->size(); ++i) {
            const std::string at = index(key(path, "list"), i);
            if (auto p = pose((*list)[i], at)) out.push_back(*p);
            else ok = false;
        }
        if (!ok) return;
        try {
            doc.setPoses(id, std::move(out));
        } catch (const InputError& e) {   // not expected: every pose was checked above
            for (const auto& d : e.diagnostics()) error(path, d.message);
        }
    }

    std::optional<Pose> pose(const Json& j, const std::string& path) {
        if (!j.is_object()) {
            expected(path, "a pose object", j);
            return std::nullopt;
        }
        const std::size_t before = diags.size() + unlisted;
        checkFields(j, path, kPoseFields);
        Pose p;
        const auto required = [&](const char* name) -> const Json* {
            const Json* f = field(j, name);
            if (!f) error(path, std::string("missing field '") + name + "'");
            return f;
        };
        if (const Json* f = required("frame")) {
            if (auto x = number(*f, key(path, "frame"))) p.frame = *x;
        }
        if (const Json* f = required("eye")) {
            if (auto x = vec3(*f, key(path, "eye"))) p.eye = *x;
        }
        if (const Json* f = required("light")) light(*f, key(path, "light"), p.light);
        if (const Json* f = required("anchor")) {
            if (auto a = numbers<2>(*f, key(path, "anchor"), "[u, v]")) p.anchor = {(*a)[0], (*a)[1]};
        }
        if (const Json* f = required("target")) {
            if (auto a = numbers<2>(*f, key(path, "target"), "[u, v]")) p.target = {(*a)[0], (*a)[1]};
        }
        if (const Json* f = field(j, "weight")) {
            if (auto x = number(*f, key(path, "weight"))) p.weight = *x;
        }
        if (const Json* f = field(j, "surface")) p.surface = vec3(*f, key(path, "surface"));
        if (diags.size() + unlisted != before) return std::nullopt;
        if (auto why = checkPose(p)) {
            error(path, *why);
            return std::nullopt;
        }
        return p;
    }

    void inputs(const PendingInputs& p, Document& doc, const std::set<std::string>& broken) {
        const Json& j = *p.inputs;
        const NodeType& type = *doc.typeOf(p.nodeId);
        if (!j.is_object()) return expected(p.path, R"(an object {"port": ["node", ...]})", j);
        std::vector<std::string> ports;
        for (const auto& in : type.inputs) ports.push_back(in.name);
        // In the type's port order, so that documents compare equal however it was written.
        for (const auto& [k, v] : j.items()) {
            if (!type.input(k)) {
                const std::string hint = suggestion(k, ports);
                error(key(p.path, k), "unknown field " + ticked(k) +
                                          (hint.empty() ? " (" + type.name + " inputs: " +
                                                              (ports.empty() ? std::string("none") : join(ports)) + ")"
                                                        : hint));
            }
        }
        for (const auto& in : type.inputs) {
            const Json* f = field(j, in.name);
            if (!f) continue;
            const std::string path = key(p.path, in.name);
            std::vector<std::pair<const Json*, std::string>> entries;
            if (f->is_string()) {
                entries.emplace_back(f, path);
            } else if (f->is_array()) {
                if (f->size() > limits::kMaxConnections) {
                    error(path, "too many connections: " + std::to_string(f->size()) + " (at most " +
                                    std::to_string(limits::kMaxConnections) + ")");
                    continue;
                }
                for (std::size_t i = 0; i < f->size(); ++i) entries.emplace_back(&(*f)[i], index(path, i));
            } else {
                expected(path, R"(a list of sources ["node" or "node.port", ...])", *f);
                continue;
            }
            if (connectionEntries + entries.size() > limits::kMaxConnections) {
                error(path, "too many connections in the document (at most " +
                                std::to_string(limits::kMaxConnections) + ")");
                return;
            }
            connectionEntries += entries.size();
            if (!in.multi && entries.size() > 1) {
                error(path, "input " + ticked(in.name) + " takes one connection, got " + std::to_string(entries.size()));
                continue;
            }
            for (const auto& [e, at] : entries) source(*e, at, p.nodeId, in.name, doc, broken);
        }
    }

    void source(const Json& j, const std::string& path, const std::string& toNode, const std::string& toPort,
                Document& doc, const std::set<std::string>& broken) {
        auto text = string(j, path);
        if (!text) return;
        const auto dot = text->find('.');
        const std::string from = text->substr(0, dot);
        if (broken.count(from)) return;
        const NodeType* type = doc.typeOf(from);
        if (!type) {
            std::vector<std::string> ids;
            for (const auto& n : doc.nodes()) ids.push_back(n.id);
            return error(path, "unknown node " + ticked(from) + suggestion(from, ids));
        }
        std::string port;
        if (dot != std::string::npos) {
            port = text->substr(dot + 1);
        } else if (type->outputs.size() == 1) {
            port = type->outputs.front().name;
        } else if (type->outputs.empty()) {
            return error(path, "node " + ticked(from) + " (" + type->name + ") has no outputs");
        } else {
            std::vector<std::string> outs;
            for (const auto& o : type->outputs) outs.push_back(o.name);
            return error(path, "node " + ticked(from) + " has several outputs (" + join(outs) + "): write " +
                                   ticked(from + "." + outs.front()) + " or another");
        }
        const Connection c{from, port, toNode, toPort};
        if (auto why = doc.checkConnection(c)) return error(path, *why);
        doc.connect(c);
    }

    // -----------------------------------------------------------------------------------

    std::optional<Document> document(const Json& root) {
        if (!root.is_object()) {
            error("", "expected a JSON object at the top level, got " + typeName(root));
            return std::nullopt;
        }
        // format and version first: without them nothing else can be read.
        const Json* format = field(root, "format");
        if (!format) {
            error("format", "missing field 'format' (a Glint preset starts with \"format\": \"" +
                                std::string(kPresetFormat) + "\")");
            return std::nullopt;
        }
        auto f = string(*format, "format");
        if (!f) return std::nullopt;
        if (*f != kPresetFormat) {
            error("format", "not a Glint preset: format is " + ticked(*f) + ", expected '" + std::string(kPresetFormat) + "'");
            return std::nullopt;
        }
        std::string supported;
        for (int v : kSupportedPresetVersions) supported += (supported.empty() ? "" : ", ") + std::to_string(v);
        const Json* versionField = field(root, "version");
        if (!versionField) {
            error("version", "missing field 'version' (supported versions: " + supported + ")");
            return std::nullopt;
        }
        auto v = integer(*versionField, "version");
        if (!v) return std::nullopt;
        if (std::find(std::begin(kSupportedPresetVersions), std::end(kSupportedPresetVersions), *v) ==
            std::end(kSupportedPresetVersions)) {
            error("version", "unsupported version " + std::to_string(*v) + " (supported versions: " + supported + ")");
            return std::nullopt;
        }

        version = static_cast<int>(*v);
        Document doc(registry);
        checkFields(root, "", kTopLevelFields);
        if (has(root, "fps")) {
            if (auto x = number(root["fps"], "fps")) {
                if (*x > 0.0 && *x <= 1000.0) doc.setFps(*x);
                else error("fps", "fps must be > 0 (and at most 1000), got " + formatNumber(*x));
            }
        }
        if (has(root, "frame_range")) {
            const Json& r = root["frame_range"];
            if (!r.is_array() || r.size() != 2) {
                error("frame_range", "expected [start, end], got " +
                                         (r.is_array() ? "an array of " + std::to_string(r.size()) + " elements" : typeName(r)));
            } else {
                auto a = integer(r[0], "frame_range[0]");
                auto b = integer(r[1], "frame_range[1]");
                if (a && b) {
                    if (*a < -1000000000 || *b > 1000000000 || *a > 1000000000 || *b < -1000000000) {
                        error("frame_range", "frame out of range");
                    } else if (*a > *b) {
                        error("frame_range", "the range is reversed: start " + std::to_string(*a) + " is after end " +
                                                 std::to_string(*b));
                    } else {
                        try {
                            doc.setFrameRange(FrameRange{static_cast<int>(*a), static_cast<int>(*b)});
                        } catch (const InputError& e) {   // the document's own rules (length)
                            for (const auto& d : e.diagnostics()) error("frame_range", d.message);
                        }
                    }
                }
            }
        }
        if (const Json* s = field(root, "$schema")) (void)string(*s, "$schema");
        if (const Json* n = field(root, "name")) {
            if (auto s = string(*n, "name")) doc.name = *s;
        }
        if (const Json* m = field(root, "mesh")) {
            if (auto s = string(*m, "mesh", true)) doc.mesh = *s;
        }
        if (const Json* fr = field(root, "frame")) {
            if (auto x = integer(*fr, "frame")) {
                if (*x < -1000000000 || *x > 1000000000) error("frame", "frame out of range");
                else doc.frame = static_cast<int>(*x);
            }
        }
        if (const Json* s = field(root, "scene")) {
            scene(*s, "scene", doc.scene);
            if (s->is_object() && has(*s, "animation")) animation((*s)["animation"], "scene.animation", doc, kSceneOwner);
            if (doc.scene.head)
                for (const auto& [channel, curve] : doc.scene.animation)
                    if (channel.rfind("model.", 0) == 0)
                        error("scene.animation." + channel, "the scene has a head bone (scene.head), whose transform is "
                                                            "the model frame: the model transform is not animated");
        }

        const Json* nodes = field(root, "nodes");
        std::vector<PendingInputs> pending;
        std::set<std::string> broken;
        if (!nodes) {
            error("nodes", "missing field 'nodes' (a list of nodes)");
        } else if (!nodes->is_array()) {
            expected("nodes", "a list of nodes", *nodes);
        } else {
            if (nodes->size() > limits::kMaxNodes) {
                error("nodes", "too many nodes: " + std::to_string(nodes->size()) + " (at most " +
                                   std::to_string(limits::kMaxNodes) + ")");
                return std::nullopt;   // not read: each could be as large as the file
            }
            std::map<std::string, std::string> firstSeen;
            for (std::size_t i = 0; i < nodes->size(); ++i) {
                node((*nodes)[i], index("nodes", i), doc, pending, firstSeen, broken);
            }
            for (const auto& p : pending) inputs(p, doc, broken);
        }

        if (const Json* o = field(root, "output")) {
            if (auto s = string(*o, "output")) {
                const Node* n = doc.findNode(*s);
                if (!n) {
                    if (!broken.count(*s)) {
                        std::vector<std::string> ids;
                        for (const auto& nd : doc.nodes()) ids.push_back(nd.id);
                        error("output", "unknown node " + ticked(*s) + suggestion(*s, ids));
                    }
                } else if (const NodeType* t = doc.registry().find(n->type); !t || !canBeOutput(*t)) {
                    error("output", "node " + ticked(*s) + " is a " + n->type +
                                        " node; the output must be a toon_shading or guide_sphere node");
                } else {
                    doc.output = *s;
                }
            }
        }
        return doc;
    }
};

// The preset's text: a regular file (a link to /dev/zero or a FIFO is refused before it
// is read) of at most kMaxPresetFileBytes (glint/io/text_file.hpp).
std::string readFile(const std::filesystem::path& path, const std::string& label) {
    return readTextFile(path, limits::kMaxPresetFileBytes, "preset", label);
}

}  // namespace

// ---------------------------------------------------------------------------------------
// [SECTION] entry points

std::span<const std::string_view> presetTopLevelFields() { return kTopLevelFields; }
std::span<const std::string_view> presetNodeFields() { return kNodeFields; }
std::span<const std::string_view> presetPoseFields() { return kPoseFields; }

Document presetFromJson(std::string_view text, const std::string& fileLabel, const NodeTypeRegistry& registry) {
    Reader r{fileLabel, registry, {}};
    std::optional<Document> doc;
    if (auto root = parseJson(text, fileLabel, r.diags)) doc = r.document(*root);
    if (!r.diags.empty() || !doc) {
        capProblems(r.diags, r.unlisted);
        throw InputError(std::move(r.diags));
    }
    return std::move(*doc);
}

Document loadPreset(const std::filesystem::path& path, const NodeTypeRegistry& registry) {
    const std::string label = path.string();
    return presetFromJson(readFile(path, label), label, registry);
}

std::vector<Diagnostic> validatePreset(const std::filesystem::path& path, const NodeTypeRegistry& registry) {
    const std::string label = path.string();
    std::string text;
    try {
        text = readFile(path, label);
    } catch (const InputError& e) {
        return e.diagnostics();
    }
    return validatePresetText(text, label, registry);
}

std::vector<Diagnostic> validatePresetText(std::string_view text, const std::string& fileLabel,
                                           const NodeTypeRegistry& registry) {
    try {
        const Document doc = presetFromJson(text, fileLabel, registry);
        EvalContext ctx;
        ctx.file = fileLabel;
        if (doc.mesh) ctx.defaultOrigin = glm::dvec3(0.0);   // stands in for the mesh's bbox centre
        // Every frame of the range (the first problem at each place).
        const FrameRange range = doc.frameRange();
        return checkFrames(doc, ctx, range.start, range.end);
    } catch (const InputError& e) {
        return e.diagnostics();
    }
}

std::filesystem::path resolveMeshPath(const Document& doc, const std::filesystem::path& presetPath) {
    if (!doc.mesh) return {};
    const std::filesystem::path mesh(*doc.mesh);
    if (mesh.is_absolute()) return mesh;
    return presetPath.parent_path() / mesh;
}

std::filesystem::path confinedMeshPath(const Document& doc, const std::filesystem::path& presetPath,
                                       const AssetAccess& access) {
    if (!doc.mesh) return {};
    return resolveAssetReference(presetPath, *doc.mesh, access, "mesh");
}

std::filesystem::path meshFolderToAllow(const Document& doc, const std::filesystem::path& presetPath) {
    if (!doc.mesh) return {};
    std::filesystem::path resolved;
    if (!checkAssetReference(presetPath, *doc.mesh, {}, resolved)) return {};   // read as it is
    std::error_code ec;
    const std::filesystem::path mesh =
        std::filesystem::weakly_canonical(std::filesystem::absolute(resolveMeshPath(doc, presetPath)), ec);
    if (ec || !std::filesystem::is_regular_file(mesh, ec)) return {};
    return mesh.parent_path();
}

}  // namespace glint
