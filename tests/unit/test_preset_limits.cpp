// Hostile presets (issue 13, docs/security.md): every input class the fuzzing run found,
// generated here, each refused with the file and the place in it, quickly and in bounded
// memory, and validation that covers what bake does.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "glint/bake/layer_masks.hpp"
#include "glint/graph/bake_job.hpp"
#include "glint/graph/evaluate.hpp"
#include "glint/graph/preset.hpp"
#include "glint/shape/mask.hpp"
#include "test_support.hpp"

using namespace glint;
using ::testing::HasSubstr;
namespace fs = std::filesystem;

namespace {

// A valid version 2 preset with one highlight; `params` and `extra` are spliced in.
std::string preset(const std::string& params = {}, const std::string& nodeExtra = {}, const std::string& top = {},
                   const std::string& points = "[[0.42, 0.62], [0.58, 0.62], [0.58, 0.70], [0.42, 0.70]]") {
    return R"({"format": "glint-preset", "version": 2, )" + top + R"( "nodes": [
  {"id": "spot", "type": "highlight", "params": {)" + params + (params.empty() ? "" : ", ") +
           R"("shape": [{"points": )" + points + R"(}]})" + nodeExtra + R"(},
  {"id": "sphere", "type": "guide_sphere", "params": {"center": [0, 0, 0]}, "inputs": {"layers": ["spot"]}},
  {"id": "shade", "type": "toon_shading", "inputs": {"environment": ["sphere"]}}]})";
}

std::string describe(const std::vector<Diagnostic>& ds) {
    std::string s;
    for (const auto& d : ds) s += "\n  " + d.format();
    return s.empty() ? "\n  (no diagnostics)" : s;
}

::testing::AssertionResult has(const std::vector<Diagnostic>& ds, const std::string& where, const std::string& text) {
    for (const auto& d : ds) {
        if (d.where == where && d.message.find(text) != std::string::npos) return ::testing::AssertionSuccess();
    }
    return ::testing::AssertionFailure() << "no diagnostic at '" << where << "' containing '" << text << "' in:"
                                         << describe(ds);
}

std::vector<Diagnostic> validate(const std::string& text) { return validatePresetText(text, "hostile.json"); }

}  // namespace

TEST(PresetLimits, TheHelperPresetIsValid) {
    EXPECT_TRUE(validate(preset()).empty()) << describe(validate(preset()));
}

// Deep nesting crashed validate and bake (SIGSEGV): refused at the first level too deep,
// with its line and column, before any DOM is built.
TEST(PresetLimits, DeepNestingIsRefusedWithItsPlace) {
    const std::string inside = R"({"format": "glint-preset", "version": 1, "name": )" + std::string(5000, '[') + "1" +
                               std::string(5000, ']') + R"(, "nodes": []})";
    const auto ds = validate(inside);
    ASSERT_EQ(ds.size(), 1u) << describe(ds);
    EXPECT_EQ(ds[0].file, "hostile.json");
    // The 33rd level: the top object is level 1, so the 32nd '[' (column 50 + 31).
    EXPECT_EQ(ds[0].where, "line 1, column 81");
    EXPECT_THAT(ds[0].message, HasSubstr("nested deeper than 32 levels"));

    const std::string before = std::string(3000, '{') + R"("format": "glint-preset")";
    const auto db = validate(before);
    ASSERT_EQ(db.size(), 1u) << describe(db);
    EXPECT_EQ(db[0].where, "line 1, column 33");

    // Exactly at the limit: parsed (and then refused for what it is, not for its depth).
    std::string atLimit = R"({"format": "glint-preset", "version": 1, "name": )" + std::string(31, '[') +
                          std::string(31, ']') + R"(, "nodes": []})";
    const auto dl = validate(atLimit);
    EXPECT_TRUE(has(dl, "name", "expected a string, got array"));
}

// A megabyte of unterminated arrays ran past 20 s.
TEST(PresetLimits, AMegabyteOfUnterminatedArraysIsOneMessage) {
    const auto ds = validate(std::string(1u << 20, '['));
    ASSERT_EQ(ds.size(), 1u) << describe(ds);
    EXPECT_EQ(ds[0].where, "line 1, column 33");
}

// 7,000 nested duplicate keys ran past 20 s: the nesting is refused; and as many
// duplicates side by side are each found, listed up to the cap, and counted.
TEST(PresetLimits, NestedAndRepeatedDuplicateKeys) {
    std::string nested;
    for (int i = 0; i < 7000; ++i) nested += R"({"a": 1, "a": )";
    nested += "1" + std::string(7000, '}');
    const auto dn = validate(nested);
    ASSERT_EQ(dn.size(), 1u) << describe(dn);
    EXPECT_THAT(dn[0].message, HasSubstr("nested deeper than"));

    std::string flat = R"({"format": "glint-preset", "version": 1, "nodes": [])";
    for (int i = 0; i < 7000; ++i) flat += R"(, "name": "x")";
    flat += "}";
    const auto df = validate(flat);
    ASSERT_EQ(df.size(), kMaxListedProblems + 1) << describe(df);
    EXPECT_TRUE(has(df, "name", "duplicate field"));
    EXPECT_EQ(df.back().more, 6999u - kMaxListedProblems);
    EXPECT_EQ(problemCount(df), 6999u);
    EXPECT_THAT(df.back().format(), HasSubstr("hostile.json: ... and 6949 more problems (only the first 50 are listed)"));
}

// A file with a million bad values printed a million lines.
TEST(PresetLimits, TheReportIsCappedAndCounted) {
    std::string points = "[";
    for (int i = 0; i < 9000; ++i) points += std::string(i ? ", " : "") + "\"oops\"";
    points += "]";
    const auto ds = validate(preset({}, {}, {}, points));
    ASSERT_EQ(ds.size(), kMaxListedProblems + 1) << describe(ds);
    EXPECT_TRUE(has(ds, "nodes[0].params.shape[0].points[0]", "expected [u, v]"));
    EXPECT_TRUE(has(ds, "nodes[0].params.shape[0].points[49]", "expected [u, v]"));
    EXPECT_EQ(problemCount(ds), 9000u);

    // Too many points: one message, the points are not read.
    std::string many = "[";
    for (int i = 0; i < 10001; ++i) many += std::string(i ? ", " : "") + "\"oops\"";
    many += "]";
    const auto dm = validate(preset({}, {}, {}, many));
    ASSERT_EQ(dm.size(), 1u) << describe(dm);
    EXPECT_TRUE(has(dm, "nodes[0].params.shape[0].points", "too many points: 10001 (at most 10000 per outline)"));
}

TEST(PresetLimits, LongStringsAndKeysAreRefusedWithTheirPath) {
    const auto ds = validate(preset({}, {}, R"("name": ")" + std::string(5000, 'x') + R"(",)"));
    ASSERT_EQ(ds.size(), 1u) << describe(ds);
    EXPECT_TRUE(has(ds, "name", "string too long: 5000 bytes (at most 4096)"));
    const auto dk = validate(preset({}, {}, "\"" + std::string(5000, 'k') + R"(": 1,)"));
    ASSERT_EQ(dk.size(), 1u) << describe(dk);
    EXPECT_THAT(dk[0].message, HasSubstr("key too long"));
}

// alpha_v = 1e9 with a point weight 0.5 was accepted by validate, then failed to bake with
// "internal error: mask: shape extent too large to rasterize".
TEST(PresetLimits, AShapeThatWouldBeDrawnTooWideIsRefusedAtValidation) {
    const std::string pts = R"([[0.42, 0.62], {"u": 0.58, "v": 0.62, "weight": 0.5}, [0.58, 0.70], [0.42, 0.70]])";
    const auto ds = validate(preset(R"("alpha_view": 1e9)", {}, {}, pts));
    ASSERT_EQ(ds.size(), 1u) << describe(ds);
    EXPECT_TRUE(has(ds, "nodes[0].params.alpha_view", "the shape as drawn could span"));
    EXPECT_THAT(ds[0].message, HasSubstr("at most 20"));
    // evaluate() (and so every bake) refuses it the same way.
    const Document doc = presetFromJson(preset(R"("alpha_view": 1e9)", {}, {}, pts), "hostile.json");
    EXPECT_THROW((void)evaluate(doc), InputError);
    // With all weights 1 the shape moves as a whole: any alpha works.
    EXPECT_TRUE(validate(preset(R"("alpha_view": 1e9)")).empty());
    // Weights 0.5 apart with alpha_v 2: the shape spans at most 0.16 + 0.5 * 1 canvas units.
    EXPECT_TRUE(validate(preset(R"("alpha_view": 2)", {}, {}, pts)).empty());
    // In v the dv limits bound the offset: beta 1e9 with dv in [-0.25, 0.25] is fine.
    EXPECT_TRUE(validate(preset(R"("beta_view": 1e9, "dv_min": -0.25, "dv_max": 0.25)", {}, {}, pts)).empty());
    EXPECT_TRUE(has(validate(preset(R"("beta_light": 1e9, "dv_min": -1e9, "dv_max": 1e9)", {}, {}, pts)),
                    "nodes[0].params.beta_light", "canvas units in v"));
}

// A sequence whose second frame evaluates to such a value failed mid-sequence.
TEST(PresetLimits, AnAnimatedValueThatWouldBeDrawnTooWideNamesItsChannelAndFrame) {
    const std::string pts = R"([[0.42, 0.62], {"u": 0.58, "v": 0.62, "weight": 0.5}, [0.58, 0.70], [0.42, 0.70]])";
    const std::string text = preset({}, R"(, "animation": {"alpha_view": {"keys": [{"time": 1, "value": 1, "interpolation": "constant"}, [2, 1e9]]}})",
                                    {}, pts);
    const auto ds = validate(text);
    ASSERT_EQ(ds.size(), 1u) << describe(ds);
    EXPECT_TRUE(has(ds, "nodes[0].animation.alpha_view", "at frame 2"));
    // The bake refuses before it starts: prepareBakeJob evaluates every frame.
    const Document doc = presetFromJson(text, "hostile.json");
    BakeJob job;
    job.size = 8;
    job.frames = {1, 2};
    job.out = (test::scratchDir("limits_anim") / "f_{face}.####.png").string();
    EvalContext ctx;
    ctx.file = "hostile.json";
    EXPECT_THROW((void)prepareBakeJob(doc, ctx, job), InputError);
    EXPECT_TRUE(fs::is_empty(test::scratchDir("limits_anim")));
}

// validate checked at most 100,001 frames: a gamma leaving its range at frame 150,000
// passed. Ranges are bounded, and every frame of them is checked.
TEST(PresetLimits, EveryFrameOfTheRangeIsCheckedAndTheRangeIsBounded) {
    const auto gamma = [](const std::string& range, const std::string& keys) {
        std::string t = preset({}, {}, R"("frame_range": )" + range + ",");
        const std::string shade = R"({"id": "shade", "type": "toon_shading", )";
        t.replace(t.find(shade), shade.size(),
                  shade + R"("animation": {"gamma": {"keys": )" + keys + R"(}}, )");
        return t;
    };
    // Linear, extrapolated: 0.5 at frame 50001, 1e-5 more each frame, above 1 after frame
    // 100001 only: found at the end of a 100,000-frame range.
    const std::string keys = R"({"keys": [{"time": 1, "value": 0, "interpolation": "linear"}, [50001, 0.5]], "after": "linear"})";
    const auto gammaCurve = [&](const std::string& range) {
        std::string t = preset({}, {}, R"("frame_range": )" + range + ",");
        const std::string shade = R"({"id": "shade", "type": "toon_shading", )";
        t.replace(t.find(shade), shade.size(), shade + R"("animation": {"gamma": )" + keys + R"(}, )");
        return t;
    };
    const auto late = validate(gammaCurve("[6, 100005]"));
    ASSERT_EQ(late.size(), 1u) << describe(late);
    EXPECT_TRUE(has(late, "nodes[2].animation.gamma", "at frame 10000"));
    EXPECT_TRUE(validate(gammaCurve("[6, 100000]")).empty()) << describe(validate(gammaCurve("[6, 100000]")));

    const auto longRange = validate(gamma("[1, 150000]", "[[1, 1]]"));
    EXPECT_TRUE(has(longRange, "frame_range", "a shot has at most 100000 frames, got 150000")) << describe(longRange);
    // Without frame_range the keys' extent is the range: bounded the same way.
    std::string implicit = preset();
    const std::string shade = R"({"id": "shade", "type": "toon_shading", )";
    implicit.replace(implicit.find(shade), shade.size(),
                     shade + R"("animation": {"gamma": {"keys": [[1, 1], [150000, 1]]}}, )");
    EXPECT_TRUE(has(validate(implicit), "frame_range", "more than the 100000 a shot may have"));
}

// At a large mask height a shape spanning the whole ±10 box can't be rasterized: the bake
// says so for the layer before anything is written, instead of "internal error".
TEST(PresetLimits, AMaskTooLargeForTheRasterIsACleanErrorBeforeTheBake) {
    Shape big;
    big.outlines.push_back({{{{-10, -10}}, {{10, -10}}, {{10, 10}}, {{-10, 10}}}});
    MaskOptions small;
    small.height = 64;
    small.width = 128;
    EXPECT_FALSE(checkMaskSize(big, small));
    MaskOptions large;
    large.height = 8192;
    large.width = 16384;
    const auto why = checkMaskSize(big, large);
    ASSERT_TRUE(why);
    EXPECT_THAT(*why, HasSubstr("too large to rasterize at mask height 8192"));
    EXPECT_THROW((void)rasterizeMask(big, large), MaskTooLarge);

    const std::string text = preset({}, {}, {}, "[[-10, -10], [10, -10], [10, 10], [-10, 10]]");
    ASSERT_TRUE(validate(text).empty()) << describe(validate(text));
    const Document doc = presetFromJson(text, "big.json");
    BakeJob job;
    job.size = 4096;
    job.out = (test::scratchDir("limits_mask") / "f_{face}.png").string();
    EvalContext ctx;
    ctx.file = "big.json";
    try {
        (void)prepareBakeJob(doc, ctx, job);
        ADD_FAILURE() << "prepareBakeJob accepted a mask of 8192 x 16384 x 20 x 20 canvas units";
    } catch (const InputError& e) {
        EXPECT_EQ(e.diagnostics().front().file, "big.json");
        EXPECT_THAT(e.diagnostics().front().message, HasSubstr("highlight 'spot': the shape spans 20 x 20 canvas units"));
        EXPECT_THAT(e.diagnostics().front().message, HasSubstr("smaller --mask-height or --size"));
    }
    EXPECT_TRUE(fs::is_empty(test::scratchDir("limits_mask")));
}

// `glint validate` on a file with thousands of problems: 50 lines, one saying how many
// more, the full count, exit 2.
TEST(PresetLimits, ValidateListsTheFirstProblemsAndCountsThemAll) {
    std::string points = "[";
    for (int i = 0; i < 9000; ++i) points += std::string(i ? ", " : "") + "\"oops\"";
    points += "]";
    const fs::path file = test::scratchDir("limits_cli") / "many.json";
    std::ofstream(file) << preset({}, {}, {}, points);
    const test::CliRun r = test::runCommand(std::string(GLINT_CLI_PATH) + " validate " + file.string());
    EXPECT_EQ(r.code, 2) << r.output;
    std::size_t lines = 0;
    for (const char c : r.output) lines += c == '\n';
    EXPECT_EQ(lines, kMaxListedProblems + 2) << r.output;
    EXPECT_THAT(r.output, HasSubstr("many.json: ... and 8950 more problems (only the first 50 are listed)"));
    EXPECT_THAT(r.output, HasSubstr("many.json: 9000 problems"));
}
