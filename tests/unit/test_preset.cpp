// Preset JSON: loading (strict, every problem with file and JSON path), evaluation of the
// bundled and fixture presets, writing (round trips, atomic save) and the JSON Schema.
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "glint/graph/evaluate.hpp"
#include "glint/graph/preset.hpp"
#include "glint/io/mesh.hpp"
#include "graph_test_support.hpp"
#include "test_support.hpp"

using namespace glint;
using ::testing::HasSubstr;
using Json = nlohmann::ordered_json;
namespace fs = std::filesystem;

namespace {

fs::path presetData() { return test::dataDir() / "presets"; }
fs::path docsDir() { return test::sourceResourceDir().parent_path() / "docs"; }

std::string readText(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

Json minimalJson() { return Json::parse(readText(presetData() / "minimal.json")); }

std::vector<Diagnostic> problems(const std::string& text, const std::string& label = "test.json",
                                 const NodeTypeRegistry& registry = builtinNodeTypes()) {
    try {
        (void)presetFromJson(text, label, registry);
    } catch (const InputError& e) {
        return e.diagnostics();
    }
    return {};
}
std::vector<Diagnostic> problemsOf(const Json& j) { return problems(j.dump(2)); }

std::string describe(const std::vector<Diagnostic>& ds) {
    std::string s;
    for (const auto& d : ds) s += "\n  " + d.format();
    return s.empty() ? "\n  (no diagnostics)" : s;
}

// There is a diagnostic at exactly `where` whose message contains `text`.
::testing::AssertionResult has(const std::vector<Diagnostic>& ds, const std::string& where, const std::string& text) {
    for (const auto& d : ds) {
        if (d.where == where && d.message.find(text) != std::string::npos) return ::testing::AssertionSuccess();
    }
    return ::testing::AssertionFailure() << "no diagnostic at '" << where << "' containing '" << text << "' in:"
                                         << describe(ds);
}

// The only diagnostic is at `where` and contains `text`; every diagnostic names the file.
::testing::AssertionResult only(const std::vector<Diagnostic>& ds, const std::string& where, const std::string& text,
                                const std::string& file = "test.json") {
    if (ds.size() != 1) return ::testing::AssertionFailure() << "expected one diagnostic, got:" << describe(ds);
    if (ds[0].file != file || ds[0].format().rfind(file + ": ", 0) != 0) {
        return ::testing::AssertionFailure() << "file not named:" << describe(ds);
    }
    return has(ds, where, text);
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
    const auto at = s.find(from);
    if (at == std::string::npos) ADD_FAILURE() << "'" << from << "' not found";
    else s.replace(at, from.size(), to);
    return s;
}

}  // namespace

// --- good presets ------------------------------------------------------------------------

TEST(PresetMinimal, LoadsAndEvaluatesToItsJsonValues) {
    const fs::path path = presetData() / "minimal.json";
    const Document doc = loadPreset(path);
    const Evaluated e = evaluate(doc);
    const Json j = minimalJson();
    const Json& hp = j["nodes"][0]["params"];
    EXPECT_EQ(doc.name, "minimal");
    EXPECT_FALSE(doc.mesh.has_value());
    EXPECT_EQ(e.sphere.origin, test::vec3(j["nodes"][1]["params"]["center"]));
    ASSERT_EQ(e.sphere.layers.size(), 1u);
    const LayerSpec& l = e.sphere.layers[0];
    EXPECT_EQ(l.name, "spot");
    EXPECT_EQ(l.motion.alphaView, hp["alpha_view"].get<double>());
    EXPECT_EQ(l.motion.alphaLight, hp["alpha_light"].get<double>());
    EXPECT_EQ(l.motion.betaView, hp["beta_view"].get<double>());
    EXPECT_EQ(l.motion.betaLight, hp["beta_light"].get<double>());
    EXPECT_EQ(l.motion.dvMin, hp["dv_min"].get<double>());
    EXPECT_EQ(l.motion.dvMax, hp["dv_max"].get<double>());
    EXPECT_EQ(l.color, test::vec3(hp["color"]));
    EXPECT_EQ(l.intensity, 1.0);      // defaults for what the file leaves out
    EXPECT_EQ(l.softness, 0.004);
    EXPECT_EQ(l.blend, BlendMode::Add);
    ASSERT_EQ(l.shape.outlines.size(), 1u);
    const auto& pts = l.shape.outlines[0].points;
    const Json& jp = hp["shape"][0]["points"];
    ASSERT_EQ(pts.size(), jp.size());
    for (std::size_t i = 0; i < pts.size(); ++i) {
        EXPECT_EQ(pts[i].uv.x, jp[i][0].get<double>());
        EXPECT_EQ(pts[i].uv.y, jp[i][1].get<double>());
        EXPECT_FALSE(pts[i].smooth);
        EXPECT_EQ(pts[i].weight, 1.0);
    }
    EXPECT_EQ(e.shading.gamma, j["nodes"][2]["params"]["gamma"].get<double>());
    EXPECT_EQ(e.scene.eye, test::vec3(j["scene"]["camera"]["eye"]));
    EXPECT_EQ(e.scene.light.kind, Light::Kind::Directional);
    EXPECT_EQ(e.scene.light.direction, test::vec3(j["scene"]["light"]["direction"]));
    EXPECT_TRUE(validatePreset(path).empty()) << describe(validatePreset(path));
}

TEST(PresetMinimal, DocsShowTheSameText) {
    const std::string docs = readText(docsDir() / "presets.md");
    const std::string minimal = readText(presetData() / "minimal.json");
    EXPECT_NE(docs.find("```json\n" + minimal + "```"), std::string::npos)
        << "docs/presets.md must hold tests/data/presets/minimal.json verbatim in a ```json block";
    const std::string readme = readText(docsDir().parent_path() / "README.md");
    EXPECT_NE(readme.find("```json\n" + minimal + "```"), std::string::npos)
        << "README.md must hold tests/data/presets/minimal.json verbatim in a ```json block";
}

TEST(PresetAngelRing, LoadsAndEvaluates) {
    const fs::path path = test::sourceResourceDir() / "presets" / "angel_ring.json";
    const Document doc = loadPreset(path);
    EXPECT_EQ(doc.name, "angel ring");
    EXPECT_EQ(resolveMeshPath(doc, path), test::sourceResourceDir() / "presets" / "hair_sample.obj");
    // No explicit centre: O is the bounding-box centre of the generated hair mesh.
    EXPECT_FALSE(doc.findNode("sphere")->params.contains("center"));
    EXPECT_THROW((void)evaluate(doc), InputError);
    const fs::path built = test::resourceDir() / "angel_ring.json";
    EvalContext ctx;
    ctx.defaultOrigin = boundingBox(loadMesh(resolveMeshPath(loadPreset(built), built))).centre();
    EXPECT_NEAR(ctx.defaultOrigin->y, 1.6, 0.1);
    const Evaluated e = evaluate(doc, ctx);
    EXPECT_EQ(e.sphere.origin, *ctx.defaultOrigin);
    ASSERT_EQ(e.sphere.layers.size(), 1u);
    const LayerSpec& l = e.sphere.layers[0];
    EXPECT_EQ(l.motion.alphaView, 1.0);
    EXPECT_EQ(l.motion.alphaLight, 0.0);
    EXPECT_EQ(l.motion.betaView, 1.0);
    EXPECT_EQ(l.motion.betaLight, 0.0);
    EXPECT_EQ(l.motion.dvMin, -0.25);
    EXPECT_EQ(l.motion.dvMax, 0.25);
    EXPECT_EQ(e.shading.gamma, 1.0);
    EXPECT_EQ(l.color, glm::dvec3(1.0, 0.96, 0.88));
    EXPECT_EQ(l.intensity, 1.0);
    EXPECT_EQ(l.softness, 0.004);
    ASSERT_EQ(l.shape.outlines.size(), 1u);
    int smooth = 0;
    double uMin = 1, uMax = 0, vMin = 1, vMax = 0;
    for (const auto& p : l.shape.outlines[0].points) {
        smooth += p.smooth ? 1 : 0;
        uMin = std::min(uMin, p.uv.x);
        uMax = std::max(uMax, p.uv.x);
        vMin = std::min(vMin, p.uv.y);
        vMax = std::max(vMax, p.uv.y);
        if (p.smooth) {
            EXPECT_GT(p.uv.y, 0.65);   // the smooth edge is the upper one
        }
    }
    EXPECT_GE(smooth, 3);
    EXPECT_EQ(uMin, 0.22);
    EXPECT_EQ(uMax, 0.78);
    EXPECT_GE(vMin, 0.59);
    EXPECT_LE(vMax, 0.69);
    EXPECT_EQ(e.scene.eye, glm::dvec3(0, 1.9, 4.5));
    EXPECT_EQ(doc.scene.camera.target, glm::dvec3(0, 1.55, 0));
    EXPECT_EQ(e.scene.light.kind, Light::Kind::Directional);
    EXPECT_TRUE(validatePreset(path).empty());
}

TEST(PresetAngelRing, IsWrittenInTheCanonicalForm) {
    // Saving the bundled preset gives back the file byte for byte.
    const fs::path path = test::sourceResourceDir() / "presets" / "angel_ring.json";
    EXPECT_EQ(presetToJson(loadPreset(path)), readText(path));
}

TEST(PresetTwoLayers, FeedOneSphereInOrder) {
    const fs::path path = presetData() / "two_layers.json";
    const Document doc = loadPreset(path);
    EXPECT_EQ(doc.frame, 12);
    EXPECT_EQ(doc.output, "sphere");
    EXPECT_EQ(doc.findNode("rim")->position, glm::dvec2(10, 20));
    EvalContext ctx;
    ctx.defaultOrigin = glm::dvec3(0, 1.6, -0.05);   // as if from the mesh's bbox
    const Evaluated e = evaluate(doc, ctx);
    EXPECT_EQ(e.sphere.origin, glm::dvec3(0, 1.6, -0.05));
    ASSERT_EQ(e.sphere.layers.size(), 2u);
    EXPECT_EQ(e.sphere.layers[0].name, "base");
    EXPECT_EQ(e.sphere.layers[1].name, "rim");
    EXPECT_EQ(e.sphere.layers[0].blend, BlendMode::Over);
    const LayerSpec& rim = e.sphere.layers[1];
    EXPECT_EQ(rim.blend, BlendMode::Screen);
    EXPECT_EQ(rim.motion.betaLight, -0.5);
    ASSERT_EQ(rim.shape.outlines.size(), 2u);
    const ControlPoint& p = rim.shape.outlines[0].points[1];
    EXPECT_TRUE(p.smooth);
    EXPECT_EQ(p.weight, 0.5);
    EXPECT_EQ(p.uv, glm::dvec2(0.3, 0.2));
    EXPECT_EQ(e.scene.light.kind, Light::Kind::Point);
    EXPECT_EQ(e.scene.light.position, glm::dvec3(2, 4, 6));
    EXPECT_EQ(doc.scene.camera.up, glm::dvec3(0, 1, 0));
    // validate: a missing centre is fine when the preset names a mesh
    EXPECT_TRUE(validatePreset(path).empty()) << describe(validatePreset(path));
}

// --- writing -----------------------------------------------------------------------------

TEST(PresetRoundTrip, LoadSaveLoadGivesAnEqualDocument) {
    for (const fs::path& path : {presetData() / "minimal.json", presetData() / "two_layers.json",
                                 test::sourceResourceDir() / "presets" / "angel_ring.json"}) {
        SCOPED_TRACE(path.string());
        const Document a = loadPreset(path);
        const Document b = presetFromJson(presetToJson(a), "memory");
        EXPECT_EQ(a, b);
        const fs::path dir = test::scratchDir("preset_round_trip");
        savePreset(a, dir / "copy.json");
        EXPECT_EQ(loadPreset(dir / "copy.json"), a);
    }
}

TEST(PresetRoundTrip, DoublesComeBackExactly) {
    Document d = loadPreset(presetData() / "minimal.json");
    const double values[] = {0.1 + 0.2, 1e-300, 123456789.123456789, -0.0, 5e-324, 1.0 / 3.0, 1e300, -2.5e-7};
    Shape s;
    Outline o;
    for (double v : values) o.points.push_back({{v > 10 || v < -10 ? 0.5 : v, 0.25}, 1.0, false});
    s.outlines.push_back(o);
    d.setParam("spot", "shape", s);
    for (double v : values) {
        d.setParam("spot", "alpha_view", v);
        const Document back = presetFromJson(presetToJson(d), "memory");
        const double got = std::get<double>(*back.param("spot", "alpha_view"));
        EXPECT_EQ(got, v);
        EXPECT_EQ(std::signbit(got), std::signbit(v));
        EXPECT_EQ(back, d);
    }
}

TEST(PresetRoundTrip, WritesReadableJson) {
    const std::string text = presetToJson(loadPreset(presetData() / "two_layers.json"));
    EXPECT_THAT(text, HasSubstr("\n  \"version\": 1,\n"));                         // 2-space indent
    EXPECT_THAT(text, HasSubstr("[0.1, 0.2],\n"));                                   // a point on one line
    EXPECT_THAT(text, HasSubstr(R"({"u": 0.3, "v": 0.2, "smooth": true, "weight": 0.5})"));
    EXPECT_THAT(text, HasSubstr(R"("layers": ["base", "rim"])"));                 // port left out
    EXPECT_THAT(text, HasSubstr("\"intensity\": 2,"));                              // integers as written
    EXPECT_EQ(text.back(), '\n');
}

TEST(PresetSave, IsAtomicAndLeavesNoTemporaryFile) {
    const Document doc = loadPreset(presetData() / "minimal.json");
    const fs::path dir = test::scratchDir("preset_save");
    const fs::path target = dir / "out.json";
    savePreset(doc, target);
    {
        std::ofstream(dir / "other.json") << "x";   // an old file is replaced, others left alone
    }
    Document changed = doc;
    changed.name = "changed";
    savePreset(changed, target);
    std::set<std::string> names;
    for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
    EXPECT_EQ(names, (std::set<std::string>{"out.json", "other.json"}));
    EXPECT_EQ(loadPreset(target).name, "changed");
}

TEST(PresetSave, IntoAMissingFolderThrowsAndLeavesNothing) {
    const Document doc = loadPreset(presetData() / "minimal.json");
    const fs::path dir = test::scratchDir("preset_save_missing");
    const fs::path target = dir / "no" / "such" / "out.json";
    try {
        savePreset(doc, target);
        FAIL() << "expected RuntimeFailure";
    } catch (const RuntimeFailure& e) {
        EXPECT_THAT(e.what(), HasSubstr(target.string()));
    }
    EXPECT_FALSE(fs::exists(dir / "no"));
    EXPECT_TRUE(fs::is_empty(dir));
    // A folder in the way of the rename: the temporary file is removed too.
    fs::create_directories(dir / "taken.json" / "inside");
    EXPECT_THROW(savePreset(doc, dir / "taken.json"), RuntimeFailure);
    std::size_t count = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++count;
    EXPECT_EQ(count, 1u);
}

// --- bad input: one test per class, each on the exact JSON path -------------------------

TEST(PresetErrors, InvalidJsonHasLineAndColumn) {
    const fs::path path = presetData() / "bad_trailing_comma.json";
    const auto ds = validatePreset(path);
    EXPECT_TRUE(only(ds, "line 5, column 1", "invalid JSON", path.string()));
    EXPECT_TRUE(has(ds, "line 5, column 1", "trailing comma"));
    EXPECT_TRUE(only(problems("{\n  \"format\": \"glint-preset\",\n  \"version\": tru\n}"), "line 3, column 17",
                     "invalid JSON"));
    EXPECT_TRUE(only(problems(""), "line 1, column 1", "invalid JSON"));
    EXPECT_TRUE(only(problems("[1, 2]"), "", "expected a JSON object at the top level, got array"));
}

TEST(PresetErrors, FormatAndVersion) {
    Json j = minimalJson();
    j.erase("format");
    EXPECT_TRUE(only(problemsOf(j), "format", "missing field 'format'"));
    j["format"] = "glint-presets";
    EXPECT_TRUE(only(problemsOf(j), "format", "not a Glint preset"));
    j["format"] = 1;
    EXPECT_TRUE(only(problemsOf(j), "format", "expected a string, got number"));
    j = minimalJson();
    j.erase("version");
    EXPECT_TRUE(only(problemsOf(j), "version", "missing field 'version' (supported versions: 1, 2, 3, 4)"));
    j["version"] = "1";
    EXPECT_TRUE(only(problemsOf(j), "version", "expected an integer, got string"));
    const fs::path path = presetData() / "bad_version.json";
    EXPECT_TRUE(only(validatePreset(path), "version", "unsupported version 7 (supported versions: 1, 2, 3, 4)", path.string()));
}

TEST(PresetErrors, WrongTypes) {
    Json j = minimalJson();
    j["nodes"][0]["params"]["alpha_view"] = "one";
    EXPECT_TRUE(only(problemsOf(j), "nodes[0].params.alpha_view", "expected a number, got string"));
    j = minimalJson();
    j["nodes"][0]["params"]["color"] = Json::array({1, true, 1});
    EXPECT_TRUE(only(problemsOf(j), "nodes[0].params.color[1]", "expected a number, got boolean"));
    j = minimalJson();
    j["nodes"][0]["params"]["color"] = Json::array({1, 1});
    EXPECT_TRUE(only(problemsOf(j), "nodes[0].params.color", "expected [r, g, b], got an array of 2 elements"));
    j = minimalJson();
    j["nodes"][1]["params"]["center"] = "middle";
    EXPECT_TRUE(only(problemsOf(j), "nodes[1].params.center", "expected [x, y, z], got string"));
    j = minimalJson();
    j["nodes"] = Json::object();
    EXPECT_TRUE(only(problemsOf(j), "nodes", "expected a list of nodes, got object"));
    j = minimalJson();
    j["frame"] = 1.5;
    EXPECT_TRUE(only(problemsOf(j), "frame", "expected an integer, got number"));
    j = minimalJson();
    j["nodes"][0]["params"]["shape"][0]["points"][1] = Json{{"u", 0.5}, {"v", 0.6}, {"smooth", "yes"}};
    EXPECT_TRUE(only(problemsOf(j), "nodes[0].params.shape[0].points[1].smooth", "expected true or false"));
    j = minimalJson();
    j["nodes"][1]["position"] = Json::array({1, 2, 3});
    EXPECT_TRUE(only(problemsOf(j), "nodes[1].position", "expected [x, y]"));
}

TEST(PresetErrors, MissingRequiredFields) {
    Json j = minimalJson();
    j.erase("nodes");
    EXPECT_TRUE(only(problemsOf(j), "nodes", "missing field 'nodes'"));
    j = minimalJson();
    j["nodes"][0].erase("type");
    auto ds = problemsOf(j);
    EXPECT_TRUE(has(ds, "nodes[0]", "missing field 'type'"));
    EXPECT_EQ(ds.size(), 1u) << describe(ds);   // its connection into "sphere" isn't reported again
    j = minimalJson();
    j["nodes"][2].erase("id");
    EXPECT_TRUE(only(problemsOf(j), "nodes[2]", "missing field 'id'"));
    j = minimalJson();
    j["scene"]["light"].erase("direction");
    EXPECT_TRUE(only(problemsOf(j), "scene.light", "missing field 'direction'"));
    j = minimalJson();
    j["scene"]["camera"].erase("eye");
    EXPECT_TRUE(only(problemsOf(j), "scene.camera", "missing field 'eye'"));
    j = minimalJson();
    j["nodes"][0]["params"]["shape"][0]["points"][2] = Json{{"u", 0.5}};
    EXPECT_TRUE(only(problemsOf(j), "nodes[0].params.shape[0].points[2]", "missing field 'v'"));
    j = minimalJson();
    j["nodes"][0]["params"]["shape"][0].erase("points");
    EXPECT_TRUE(only(problemsOf(j), "nodes[0].params.shape[0]", "missing field 'points'"));
}

TEST(PresetErrors, UnknownFieldsSuggestTheClosestName) {
    Json j = minimalJson();
    j["nmae"] = "x";
    EXPECT_TRUE(only(problemsOf(j), "nmae", "unknown field 'nmae' (did you mean 'name'?)"));
    j = minimalJson();
    j["nodes"][0]["params"]["alpha_veiw"] = 1;
    EXPECT_TRUE(only(problemsOf(j), "nodes[0].params.alpha_veiw", "unknown field 'alpha_veiw' (did you mean 'alpha_view'?)"));
    j = minimalJson();
    j["nodes"][0]["params"]["sparkle"] = 1;
    EXPECT_TRUE(only(problemsOf(j), "nodes[0].params.sparkle", "unknown field 'sparkle' (highlight parameters: shape,"));
    j = minimalJson();
    j["nodes"][1]["colour"] = 1;
    EXPECT_TRUE(only(problemsOf(j), "nodes[1].colour", "unknown field 'colour'"));
    j = minimalJson();
    j["scene"]["camera"]["targte"] = Json::array({0, 0, 0});
    EXPECT_TRUE(only(problemsOf(j), "scene.camera.targte", "did you mean 'target'?"));
    j = minimalJson();
    j["nodes"][0]["params"]["shape"][0]["points"][0] = Json{{"u", 0.42}, {"v", 0.62}, {"wieght", 2}};
    EXPECT_TRUE(only(problemsOf(j), "nodes[0].params.shape[0].points[0].wieght", "did you mean 'weight'?"));
    j = minimalJson();
    j["nodes"][2]["inputs"]["enviroment"] = j["nodes"][2]["inputs"]["environment"];
    j["nodes"][2]["inputs"].erase("environment");
    EXPECT_TRUE(only(problemsOf(j), "nodes[2].inputs.enviroment", "did you mean 'environment'?"));
}

TEST(PresetErrors, NonFiniteNumbers) {
    const std::string text = readText(presetData() / "minimal.json");
    auto ds = problems(replaced(text, "\"alpha_view\": 1,", "\"alpha_view\": 1e999,"));
    EXPECT_TRUE(only(ds, "nodes[0].params.alpha_view", "out of range"));
    EXPECT_THAT(ds[0].message, HasSubstr("line 12, column 27"));
    ds = problems(replaced(text, "[0.58, 0.70]", "[0.58, -1e400]"));
    EXPECT_TRUE(only(ds, "nodes[0].params.shape[0].points[2][1]", "out of range"));
}

TEST(PresetErrors, OutOfRangeValues) {
    Json j = minimalJson();
    j["nodes"][2]["params"]["gamma"] = 1.5;
    EXPECT_TRUE(only(problemsOf(j), "nodes[2].params.gamma", "must be in [0, 1], got 1.5"));
    j = minimalJson();
    j["nodes"][0]["params"]["dv_min"] = 0.5;
    j["nodes"][0]["params"]["dv_max"] = 0.2;
    EXPECT_TRUE(only(problemsOf(j), "nodes[0].params.dv_min", "dv_min (0.5) must not be greater than dv_max (0.2)"));
    j = minimalJson();
    j["nodes"][0]["params"].erase("dv_max");
    j["nodes"][0]["params"]["dv_min"] = 1.5;   // against the default dv_max = 1
    EXPECT_TRUE(only(problemsOf(j), "nodes[0].params.dv_min", "must not be greater than dv_max (1)"));
    j = minimalJson();
    j["nodes"][0]["params"]["color"] = Json::array({1, -0.5, 1});
    EXPECT_TRUE(only(problemsOf(j), "nodes[0].params.color[1]", "must be >= 0, got -0.5"));
    j = minimalJson();
    j["nodes"][0]["params"]["softness"] = 0.9;
    EXPECT_TRUE(only(problemsOf(j), "nodes[0].params.softness", "must be in [0, 0.5]"));
    j = minimalJson();
    j["nodes"][0]["params"]["intensity"] = -1;
    EXPECT_TRUE(only(problemsOf(j), "nodes[0].params.intensity", "must be >= 0"));
    j = minimalJson();
    j["nodes"][2]["params"]["threshold"] = -2;
    EXPECT_TRUE(only(problemsOf(j), "nodes[2].params.threshold", "must be in [-1, 1]"));
    j = minimalJson();
    j["nodes"][0]["params"]["blend"] = "multiply";
    EXPECT_TRUE(only(problemsOf(j), "nodes[0].params.blend", "expected one of: add, screen, over"));
    j = minimalJson();
    j["scene"]["light"]["direction"] = Json::array({0, 0, 0});
    EXPECT_TRUE(only(problemsOf(j), "scene.light.direction", "must not be [0, 0, 0]"));
    j = minimalJson();
    j["nodes"][0]["params"]["shape"][0]["points"][1] = Json::array({20, 0.5});
    EXPECT_TRUE(only(problemsOf(j), "nodes[0].params.shape[0].points[1]", "u must be in [-10, 10], got 20"));
    j = minimalJson();
    j["nodes"][0]["params"]["shape"][0]["points"][1] = Json{{"u", 0.5}, {"v", 0.5}, {"weight", 1000}};
    EXPECT_TRUE(only(problemsOf(j), "nodes[0].params.shape[0].points[1]", "weight must be"));
}

TEST(PresetErrors, SizesAndPointCounts) {
    Json j = minimalJson();
    Json& shape = j["nodes"][0]["params"]["shape"];
    shape.push_back(Json{{"points", Json::array({Json::array({0.1, 0.1}), Json::array({0.2, 0.2})})}});
    EXPECT_TRUE(only(problemsOf(j), "nodes[0].params.shape[1].points", "an outline needs at least 3 points, got 2"));

    j = minimalJson();
    Json many = Json::array();
    for (int i = 0; i < 10001; ++i) many.push_back(Json::array({0.5 + 0.1 * std::cos(i), 0.5 + 0.1 * std::sin(i)}));
    j["nodes"][0]["params"]["shape"][0]["points"] = many;
    EXPECT_TRUE(only(problemsOf(j), "nodes[0].params.shape[0].points", "too many points: 10001 (at most 10000"));

    j = minimalJson();
    const Json outline = j["nodes"][0]["params"]["shape"][0];
    Json outlines = Json::array();
    for (int i = 0; i < 257; ++i) outlines.push_back(outline);
    j["nodes"][0]["params"]["shape"] = outlines;
    EXPECT_TRUE(only(problemsOf(j), "nodes[0].params.shape", "too many outlines: 257 (at most 256"));

    j = minimalJson();
    const Json extra = Json{{"id", "x"}, {"type", "highlight"}};
    for (int i = 0; i < 260; ++i) {
        Json n = extra;
        n["id"] = "x" + std::to_string(i);
        j["nodes"].push_back(n);
    }
    EXPECT_TRUE(has(problemsOf(j), "nodes", "too many nodes: 263 (at most 256)"));

    j = minimalJson();
    j["nodes"][0]["id"] = std::string(65, 'a');
    EXPECT_TRUE(has(problemsOf(j), "nodes[0].id", "at most 64 characters"));
}

TEST(PresetErrors, BadPointForm) {
    Json j = minimalJson();
    j["nodes"][0]["params"]["shape"][0]["points"][3] = "corner";
    EXPECT_TRUE(only(problemsOf(j), "nodes[0].params.shape[0].points[3]", R"(expected [u, v] or {"u": ..., "v": ...}, got string)"));
    j["nodes"][0]["params"]["shape"][0]["points"][3] = Json::array({0.1, 0.2, 0.3});
    EXPECT_TRUE(only(problemsOf(j), "nodes[0].params.shape[0].points[3]", "got an array of 3 elements"));
    j["nodes"][0]["params"]["shape"][0]["points"][3] = Json::array({0.1, "v"});
    EXPECT_TRUE(only(problemsOf(j), "nodes[0].params.shape[0].points[3][1]", "expected a number, got string"));
    j = minimalJson();
    j["nodes"][0]["params"]["shape"][0] = Json::array({0.1, 0.2});
    EXPECT_TRUE(only(problemsOf(j), "nodes[0].params.shape[0]", R"(expected an outline {"points": [...]}, got array)"));
}

TEST(PresetErrors, UnknownNodeTypeListsTheKnownOnes) {
    Json j = minimalJson();
    j["nodes"][0]["type"] = "hilight";
    const auto ds = problemsOf(j);
    EXPECT_TRUE(only(ds, "nodes[0].type",
                     "unknown node type 'hilight' (did you mean 'highlight'?) (known types: highlight, guide_sphere, "
                     "toon_shading, translate, rotate, scale, split, square, bend)"));
}

TEST(PresetErrors, DuplicateIdsAndKeys) {
    Json j = minimalJson();
    j["nodes"][2]["id"] = "spot";
    auto ds = problemsOf(j);
    EXPECT_TRUE(has(ds, "nodes[2].id", "duplicate node id 'spot' (first used at nodes[0])"));
    EXPECT_EQ(ds.size(), 1u) << describe(ds);
    // A key written twice in one object (JSON itself would silently keep the last).
    const std::string text = readText(presetData() / "minimal.json");
    ds = problems(replaced(text, "\"dv_min\": -0.25,", "\"dv_min\": -0.25, \"dv_min\": -0.5,"));
    EXPECT_TRUE(only(ds, "nodes[0].params.dv_min", "duplicate field"));
}

TEST(PresetErrors, BadConnections) {
    Json j = minimalJson();
    j["nodes"][1]["inputs"]["layers"] = Json::array({"spto"});
    EXPECT_TRUE(only(problemsOf(j), "nodes[1].inputs.layers[0]", "unknown node 'spto' (did you mean 'spot'?)"));
    j["nodes"][1]["inputs"]["layers"] = Json::array({"spot.glow"});
    EXPECT_TRUE(only(problemsOf(j), "nodes[1].inputs.layers[0]", "has no output 'glow' (its outputs: layer)"));
    j = minimalJson();
    j["nodes"][2]["inputs"]["environment"] = Json::array({"spot"});
    EXPECT_TRUE(only(problemsOf(j), "nodes[2].inputs.environment[0]",
                     "cannot connect 'spot.layer' (layer) to 'shade.environment' (cubemap)"));
    j = minimalJson();
    j["nodes"][2]["inputs"]["environment"] = Json::array({"sphere", "sphere"});
    EXPECT_TRUE(only(problemsOf(j), "nodes[2].inputs.environment", "takes one connection, got 2"));
    j = minimalJson();
    j["nodes"][2]["inputs"]["environment"] = "sphere";   // a single source may be a plain string
    EXPECT_TRUE(problemsOf(j).empty());
    j["nodes"][2]["inputs"]["environment"] = 3;
    EXPECT_TRUE(only(problemsOf(j), "nodes[2].inputs.environment", "expected a list of sources"));
    j = minimalJson();
    j["nodes"][1]["inputs"]["layers"] = Json::array({"spot", "spot"});
    EXPECT_TRUE(only(problemsOf(j), "nodes[1].inputs.layers[1]", "already connected"));
    j = minimalJson();
    j["output"] = "spot";
    EXPECT_TRUE(only(problemsOf(j), "output", "is a highlight node; the output must be a toon_shading or guide_sphere"));
    j["output"] = "shde";
    EXPECT_TRUE(only(problemsOf(j), "output", "unknown node 'shde' (did you mean 'shade'?)"));
}

TEST(PresetErrors, Cycles) {
    NodeTypeRegistry r = test::registryWithPassNode();
    const std::string text = R"({"format": "glint-preset", "version": 1, "nodes": [
        {"id": "a", "type": "pass", "inputs": {"in": ["c"]}},
        {"id": "b", "type": "pass", "inputs": {"in": ["a"]}},
        {"id": "c", "type": "pass", "inputs": {"in": ["b"]}}]})";
    EXPECT_TRUE(only(problems(text, "test.json", r), "nodes[2].inputs.in[0]",
                     "connecting 'b' to 'c' would make a cycle"));
}

TEST(PresetErrors, CollectsEveryProblemAtOnce) {
    const fs::path path = presetData() / "bad_many.json";
    const auto ds = validatePreset(path);
    EXPECT_TRUE(has(ds, "nmae", "did you mean 'name'?"));
    EXPECT_TRUE(has(ds, "nodes[0].params.alpha_view", "expected a number, got string"));
    EXPECT_TRUE(has(ds, "nodes[0].params.alpha_veiw", "did you mean 'alpha_view'?"));
    EXPECT_TRUE(has(ds, "nodes[0].params.softness", "must be in [0, 0.5]"));
    EXPECT_TRUE(has(ds, "nodes[0].params.dv_min", "must not be greater than dv_max"));
    EXPECT_TRUE(has(ds, "nodes[0].params.color[1]", "must be >= 0"));
    EXPECT_TRUE(has(ds, "nodes[0].params.blend", "unknown blend 'multiply'"));
    EXPECT_TRUE(has(ds, "nodes[0].params.shape[0].points[3]", "expected [u, v] or"));
    EXPECT_TRUE(has(ds, "nodes[0].params.shape[1].points", "at least 3 points, got 2"));
    EXPECT_TRUE(has(ds, "nodes[1].id", "duplicate node id 'ring'"));
    EXPECT_TRUE(has(ds, "nodes[2].params.gamma", "must be in [0, 1]"));
    EXPECT_TRUE(has(ds, "nodes[2].inputs.environment[0]", "cannot connect 'ring.layer' (layer)"));
    EXPECT_TRUE(has(ds, "nodes[3].type", "unknown node type 'hilight'"));
    EXPECT_EQ(ds.size(), 13u) << describe(ds);
    for (const auto& d : ds) {
        EXPECT_EQ(d.file, path.string());
        EXPECT_EQ(d.format().rfind(path.string() + ": " + d.where + ": ", 0), 0u) << d.format();
    }
    // loadPreset throws the same list; what() is the first one
    try {
        (void)loadPreset(path);
        FAIL() << "expected InputError";
    } catch (const InputError& e) {
        EXPECT_EQ(e.diagnostics().size(), ds.size());
        EXPECT_EQ(std::string(e.what()), ds.front().format());
    }
}

TEST(PresetErrors, MissingFileAndEvaluationProblems) {
    const auto missing = validatePreset(presetData() / "does_not_exist.json");
    ASSERT_EQ(missing.size(), 1u);
    EXPECT_THAT(missing[0].message, HasSubstr("no such file"));
    EXPECT_EQ(missing[0].file, (presetData() / "does_not_exist.json").string());

    // No centre and no mesh: loads, but validate reports the evaluation problem.
    Json j = minimalJson();
    j["nodes"][1].erase("params");
    const fs::path dir = test::scratchDir("preset_validate");
    std::ofstream(dir / "nocenter.json") << j.dump(2);
    const auto ds = validatePreset(dir / "nocenter.json");
    EXPECT_TRUE(only(ds, "nodes[1]", "guide_sphere 'sphere': center not set and no mesh to take it from",
                     (dir / "nocenter.json").string()));
}

// --- the schema --------------------------------------------------------------------------

TEST(PresetSchema, MatchesTheRegistryAndTheLoader) {
    const Json schema = Json::parse(readText(docsDir() / "preset.schema.json"));
    EXPECT_EQ(schema.at("$schema"), "https://json-schema.org/draft/2020-12/schema");
    auto keys = [](const Json& obj) {
        std::set<std::string> out;
        for (const auto& [k, v] : obj.items()) out.insert(k);
        return out;
    };
    auto asSet = [](auto&& range) {
        std::set<std::string> out;
        for (const auto& s : range) out.insert(std::string(s));
        return out;
    };
    const Json& defs = schema.at("$defs");
    EXPECT_EQ(keys(schema.at("properties")), asSet(presetTopLevelFields()));
    EXPECT_EQ(keys(defs.at("node").at("properties")), asSet(presetNodeFields()));
    EXPECT_EQ(asSet(defs.at("node").at("properties").at("type").at("enum").get<std::vector<std::string>>()),
              asSet(builtinNodeTypes().names()));
    for (const auto& type : builtinNodeTypes().types()) {
        SCOPED_TRACE(type.name);
        const Json& params = defs.at(type.name + "_params").at("properties");
        std::set<std::string> names;
        for (const auto& p : type.params) {
            names.insert(p.name);
            ASSERT_TRUE(params.contains(p.name)) << p.name;
            const Json& ps = params.at(p.name);
            if (p.kind == ParamKind::Number) {
                EXPECT_EQ(ps.at("type"), "number") << p.name;
                EXPECT_EQ(ps.at("default").get<double>(), std::get<double>(*p.defaultValue)) << p.name;
                EXPECT_EQ(ps.contains("minimum"), p.min.has_value()) << p.name;
                EXPECT_EQ(ps.contains("maximum"), p.max.has_value()) << p.name;
                if (p.min) {
                    EXPECT_EQ(ps.at("minimum").get<double>(), *p.min) << p.name;
                }
                if (p.max) {
                    EXPECT_EQ(ps.at("maximum").get<double>(), *p.max) << p.name;
                }
            } else if (p.kind == ParamKind::Color) {
                EXPECT_EQ(ps.at("$ref"), "#/$defs/color") << p.name;
                EXPECT_EQ(test::vec3(ps.at("default")), std::get<glm::dvec3>(*p.defaultValue)) << p.name;
            } else if (p.kind == ParamKind::Choice) {
                EXPECT_EQ(ps.at("enum").get<std::vector<std::string>>(), p.choices) << p.name;
            }
        }
        EXPECT_EQ(keys(params), names);
        std::set<std::string> inputs;
        for (const auto& in : type.inputs) inputs.insert(in.name);
        EXPECT_EQ(keys(defs.at(type.name + "_inputs").at("properties")), inputs);
    }
    EXPECT_EQ(defs.at("outline").at("properties").at("points").at("minItems"), limits::kMinPointsPerOutline);
    EXPECT_EQ(defs.at("outline").at("properties").at("points").at("maxItems"), limits::kMaxPointsPerOutline);
    EXPECT_EQ(defs.at("shape").at("maxItems"), limits::kMaxOutlinesPerShape);
    EXPECT_EQ(schema.at("properties").at("nodes").at("maxItems"), limits::kMaxNodes);
}

TEST(PresetSchema, GoodPresetsUseOnlyListedFields) {
    const Json schema = Json::parse(readText(docsDir() / "preset.schema.json"));
    const Json& defs = schema.at("$defs");
    std::vector<fs::path> files;
    for (const auto& dir : {test::sourceResourceDir() / "presets", presetData()}) {
        for (const auto& e : fs::directory_iterator(dir)) {
            const auto name = e.path().filename().string();
            if (e.path().extension() == ".json" && name.rfind("bad_", 0) != 0) files.push_back(e.path());
        }
    }
    ASSERT_GE(files.size(), 3u);
    for (const auto& f : files) {
        SCOPED_TRACE(f.string());
        const Json j = Json::parse(readText(f));
        for (const auto& [k, v] : j.items()) EXPECT_TRUE(schema.at("properties").contains(k)) << k;
        for (const auto& n : j.at("nodes")) {
            for (const auto& [k, v] : n.items()) EXPECT_TRUE(defs.at("node").at("properties").contains(k)) << k;
            const std::string type = n.at("type");
            const Json params = n.value("params", Json::object());
            const Json inputs = n.value("inputs", Json::object());
            for (const auto& [k, v] : params.items()) {
                EXPECT_TRUE(defs.at(type + "_params").at("properties").contains(k)) << k;
            }
            for (const auto& [k, v] : inputs.items()) {
                EXPECT_TRUE(defs.at(type + "_inputs").at("properties").contains(k)) << k;
            }
        }
        EXPECT_NO_THROW((void)loadPreset(f));
    }
}

TEST(PresetSchema, CoversVersionTwo) {
    const Json schema = Json::parse(readText(docsDir() / "preset.schema.json"));
    const Json& defs = schema.at("$defs");
    auto keys = [](const Json& obj) {
        std::set<std::string> out;
        for (const auto& [k, v] : obj.items()) out.insert(k);
        return out;
    };
    EXPECT_EQ(schema.at("properties").at("version").at("enum").get<std::vector<int>>(),
              std::vector<int>(std::begin(kSupportedPresetVersions), std::end(kSupportedPresetVersions)));
    EXPECT_EQ(keys(defs.at("scene").at("properties")),
              (std::set<std::string>{"camera", "light", "model", "animation", "head", "front", "hair"}));
    EXPECT_EQ(keys(defs.at("camera").at("properties")), (std::set<std::string>{"eye", "target", "up", "orbit"}));
    EXPECT_EQ(keys(defs.at("orbit").at("properties")), (std::set<std::string>{"azimuth", "elevation", "distance"}));
    EXPECT_EQ(keys(defs.at("model").at("properties")), (std::set<std::string>{"translation", "rotation", "scale"}));
    EXPECT_EQ(keys(defs.at("curve").at("properties")), (std::set<std::string>{"keys", "before", "after"}));
    EXPECT_EQ(keys(defs.at("key").at("oneOf").at(1).at("properties")),
              (std::set<std::string>{"time", "value", "interpolation", "tangent", "left", "right"}));
    const Json& key = defs.at("key").at("oneOf").at(1).at("properties");
    auto listed = [](const Json& e, std::string_view name) {
        const auto v = e.get<std::vector<std::string>>();
        return std::find(v.begin(), v.end(), name) != v.end();
    };
    for (auto i : {Interpolation::Constant, Interpolation::Linear, Interpolation::Bezier}) {
        EXPECT_TRUE(listed(key.at("interpolation").at("enum"), nameOf(i)));
    }
    for (auto m : {TangentMode::Auto, TangentMode::Free, TangentMode::Broken}) {
        EXPECT_TRUE(listed(key.at("tangent").at("enum"), nameOf(m)));
    }
    for (auto e : {Extrapolation::Constant, Extrapolation::Linear, Extrapolation::Cycle, Extrapolation::CycleWithOffset}) {
        EXPECT_TRUE(listed(defs.at("extrapolation").at("enum"), nameOf(e)));
    }
    // Every channel name the document offers matches the schema's patterns.
    const std::regex scenePattern(defs.at("scene_animation").at("patternProperties").items().begin().key());
    const std::regex nodePattern(defs.at("animation").at("propertyNames").at("pattern").get<std::string>());
    Document d = loadPreset(test::sourceResourceDir() / "presets" / "angel_ring_animated.json");
    std::vector<std::string> sceneChannels = d.channels(kSceneOwner);
    d.scene.camera.orbit.reset();
    d.scene.camera.up = glm::dvec3(0, 1, 0);
    d.scene.light = Light::point({1, 2, 3});
    for (const auto& c : d.channels(kSceneOwner)) sceneChannels.push_back(c);
    for (const auto& c : sceneChannels) EXPECT_TRUE(std::regex_match(c, scenePattern)) << c;
    for (const auto& n : d.nodes()) {
        for (const auto& c : d.channels(n.id)) EXPECT_TRUE(std::regex_match(c, nodePattern)) << c;
    }
}
