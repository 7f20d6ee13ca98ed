// Reading and checking farm plans (farm_plan.hpp, docs/farm.md, docs/security.md).
#include "farm_plan.hpp"

#include <algorithm>
#include <set>
#include <system_error>

#include <CLI/CLI.hpp>

#include "cli_support.hpp"
#include "commands.hpp"
#include "farm_manifest.hpp"
#include "glint/bake/frame_range.hpp"
#include "glint/bake/pattern.hpp"
#include "glint/error.hpp"
#include "glint/io/text_file.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace glint::cli {

Plan readPlan(const std::string& file) {
    const auto bad = [&](const std::string& where, const std::string& why) { return InputError(Diagnostic{file, where, why}); };
    const json j = readVersionedJson(file, kPlanFormat, "plan", kMaxPlanBytes, kMaxPlanJsonDepth);
    const auto str = [&](const json& o, const char* key, const std::string& where) { return jsonString(file, o, key, where); };
    const auto integer = [&](const json& o, const char* key, const std::string& where) {
        if (!o.contains(key) || !o[key].is_number_integer()) throw bad(where + key, "expected a whole number");
        const auto v = o[key].get<long long>();
        if (v < -2'000'000'000LL || v > 2'000'000'000LL) throw bad(where + key, "out of range");
        return static_cast<int>(v);
    };
    Plan p;
    p.file = file;
    p.name = str(j, "name", "");
    p.frames = str(j, "frames", "");
    p.command = j.contains("command") ? str(j, "command", "") : "bake";
    if (j.contains("glint")) p.glintExecutable = str(j["glint"], "executable", "glint.");
    if (!j.contains("preset")) throw bad("preset", "missing");
    p.presetPath = str(j["preset"], "path", "preset.");
    p.presetSha256 = str(j["preset"], "sha256", "preset.");
    if (!j.contains("options") || !j["options"].is_object()) throw bad("options", "expected an object");
    p.options = j["options"];
    if (!j.contains("chunks") || !j["chunks"].is_array() || j["chunks"].empty()) throw bad("chunks", "expected chunks");
    for (std::size_t i = 0; i < j["chunks"].size(); ++i) {
        const json& c = j["chunks"][i];
        const std::string where = "chunks[" + std::to_string(i) + "].";
        if (!c.is_object()) throw bad("chunks[" + std::to_string(i) + "]", "expected an object");
        PlanChunk chunk;
        chunk.index = integer(c, "index", where);
        if (chunk.index != static_cast<int>(i)) throw bad(where + "index", "expected " + std::to_string(i));
        chunk.frames = str(c, "frames", where);
        try {
            chunk.frameList = parseFrameRange(chunk.frames, "frames");
        } catch (const InputError& e) {
            throw bad(where + "frames", e.diagnostics().front().message);
        }
        chunk.manifest = str(c, "manifest", where);
        if (!c.contains("argv") || !c["argv"].is_array() || c["argv"].empty()) throw bad(where + "argv", "expected the command's arguments");
        for (std::size_t k = 0; k < c["argv"].size(); ++k) {
            if (!c["argv"][k].is_string()) throw bad(where + "argv[" + std::to_string(k) + "]", "expected a string");
            chunk.argv.push_back(c["argv"][k].get<std::string>());
        }
        if (!c.contains("files") || !c["files"].is_array()) throw bad(where + "files", "expected an array");
        for (std::size_t k = 0; k < c["files"].size(); ++k) {
            const json& f = c["files"][k];
            const std::string fw = where + "files[" + std::to_string(k) + "].";
            if (!f.is_object()) throw bad(where + "files[" + std::to_string(k) + "]", "expected an object");
            chunk.files.push_back({str(f, "path", fw), integer(f, "frame", fw), integer(f, "width", fw), integer(f, "height", fw)});
        }
        p.chunks.push_back(std::move(chunk));
    }
    return p;
}

namespace {

bool sameProgram(const std::string& a, const fs::path& b) {
    if (a == b.string()) return true;
    std::error_code ec;
    return fs::equivalent(a, b, ec) && !ec;
}

}  // namespace

void checkPlanCommands(const Plan& plan, const fs::path& glint) {
    const auto bad = [&](const std::string& where, const std::string& why) {
        return InputError(Diagnostic{plan.file, where, why});
    };
    if (plan.command != "bake" && plan.command != "render")
        throw bad("command", "a plan runs glint bake or glint render, not " + excerptForMessage(plan.command));
    for (const PlanChunk& c : plan.chunks) {
        const std::string at = "chunks[" + std::to_string(c.index) + "].argv";
        const std::vector<std::string>& argv = c.argv;
        if (argv.size() < 3)
            throw bad(at, "a chunk runs 'glint " + plan.command + " PRESET OPTIONS...': it has " + std::to_string(argv.size()) +
                              " argument" + (argv.size() == 1 ? "" : "s"));
        if (!glint.empty() && !sameProgram(argv[0], glint))
            throw bad(at + "[0]", "runs " + excerptForMessage(argv[0], 120) + ", not this Glint (" + glint.string() +
                                      "): a plan runs only the Glint that submits it (make the plan with it: glint farm plan)");
        if (argv[1] != plan.command)
            throw bad(at + "[1]", "runs " + excerptForMessage(argv[1]) + "; this plan's chunks run glint " + plan.command);
        if (argv[2] != plan.presetPath)
            throw bad(at + "[2]", "the preset " + excerptForMessage(argv[2], 120) + " is not the plan's (" + plan.presetPath + ")");
        // The options, parsed by the command's own definition: anything Glint does not know,
        // or a value not of its option's kind, is refused with CLI11's reason.
        CLI::App app;
        app.allow_extras(false);
        BakeArgs bake;
        RenderArgs render;
        if (plan.command == "bake") addBakeCommand(app, bake);
        else addRenderCommand(app, render);
        std::vector<std::string> args(argv.rbegin(), argv.rend() - 1);   // CLI11 takes them reversed, without argv[0]
        try {
            app.parse(args);
        } catch (const CLI::ParseError& e) {
            throw bad(at, "not a glint " + plan.command + " command Glint knows: " + std::string(e.what()));
        }
        const bool isBake = plan.command == "bake";
        const std::string& frames = isBake ? bake.frames : render.frames;
        const std::string& manifest = isBake ? bake.manifest : render.manifest;
        const bool resume = isBake ? bake.resume : render.resume;
        const std::string& progress = isBake ? bake.progress : render.progress;
        std::vector<int> listed;
        try {
            listed = frames.empty() ? std::vector<int>{} : parseFrameRange(frames, "--frames");
        } catch (const InputError& e) {
            throw bad(at, e.diagnostics().front().message);
        }
        if (listed != c.frameList)
            throw bad(at, "the command bakes frames " + excerptForMessage(frames) + "; its chunk is frames " + c.frames);
        if (manifest != c.manifest)
            throw bad(at, "the command writes the manifest " + excerptForMessage(manifest, 120) + "; its chunk's is " + c.manifest);
        if (!resume || progress != "json")
            throw bad(at, "a chunk's command runs with --resume and --progress json (docs/farm.md)");
        // Every file the chunk lists is one of its output patterns' files for its frames.
        std::vector<OutputPattern> patterns;
        try {
            for (const std::string* p : {isBake ? &bake.out : &render.out, &bake.latlong, &bake.preview})
                if (!p->empty()) patterns.push_back(OutputPattern::parse(*p));
        } catch (const InputError& e) {
            throw bad(at, e.diagnostics().front().format());
        }
        if (patterns.empty()) throw bad(at, "the command names no --out");
        std::set<std::string> writes;
        for (const int f : c.frameList)
            for (const OutputPattern& p : patterns) {
                if (!p.hasFace()) writes.insert(p.expand(f));
                else
                    for (const CubeFace face : kCubeFaces) writes.insert(p.expand(f, face));
            }
        for (std::size_t k = 0; k < c.files.size(); ++k)
            if (!writes.count(c.files[k].path))
                throw bad("chunks[" + std::to_string(c.index) + "].files[" + std::to_string(k) + "].path",
                          excerptForMessage(c.files[k].path, 120) + " is not a file the chunk's command writes (" +
                              patterns.front().text() + " for frames " + c.frames + ")");
    }
}

}  // namespace glint::cli
