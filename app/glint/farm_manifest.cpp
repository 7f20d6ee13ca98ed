// Bake and render manifests (farm_manifest.hpp, docs/farm.md).
#include "farm_manifest.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <system_error>

#include "cli_support.hpp"
#include "glint/bake/frame_range.hpp"
#include "glint/error.hpp"
#include "glint/io/file.hpp"
#include "glint/io/sha256.hpp"
#include "glint/io/text_file.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace glint::cli {

json bakeOptionsJson(const BakeArgs& a) {
    json o = json::object();
    o["size"] = a.size;
    o["out"] = a.out;
    o["layout"] = a.layout.empty() ? "faces" : a.layout;
    const std::pair<const char*, const std::string*> strings[] = {
        {"camera", &a.camera},   {"light", &a.light},         {"light_dir", &a.lightDir},
        {"scene", &a.scene},     {"scene_camera", &a.sceneCamera}, {"scene_light", &a.sceneLight},
        {"scene_node", &a.sceneNode}, {"format", &a.format},  {"depth", &a.depth},
        {"color", &a.color},     {"png_compression", &a.pngCompression}, {"latlong", &a.latlong}, {"preview", &a.preview},
        {"node", &a.node}};
    for (const auto& [key, value] : strings)
        if (!value->empty()) o[key] = *value;
    if (a.sceneFrameOffset) o["scene_frame_offset"] = *a.sceneFrameOffset;
    if (a.maskHeight != 0) o["mask_height"] = a.maskHeight;
    // The shot is an input like the preset: its bytes are part of what was baked.
    if (!a.scene.empty()) o["scene_sha256"] = sha256OfFile(a.scene);
    return o;
}

json renderOptionsJson(const RenderArgs& a) {
    json o = json::object();
    o["command"] = "render";
    o["out"] = a.out;
    o["size"] = a.size.empty() ? "960x540" : a.size;
    const std::pair<const char*, const std::string*> strings[] = {
        {"mesh", &a.mesh},           {"submesh", &a.submesh},       {"turntable_frames", &a.turntableFrames},
        {"orbit", &a.orbit},         {"camera", &a.camera},         {"light", &a.light},
        {"light_dir", &a.lightDir},  {"scene", &a.scene},           {"scene_camera", &a.sceneCamera},
        {"scene_light", &a.sceneLight}, {"scene_node", &a.sceneNode}, {"lookup", &a.lookup},
        {"view", &a.view},           {"background", &a.background}};
    for (const auto& [key, value] : strings)
        if (!value->empty()) o[key] = *value;
    const std::pair<const char*, bool> flags[] = {
        {"turntable", a.turntable}, {"fit", a.fit}, {"no_outline", a.noOutline}, {"guide_sphere", a.guideSphere}};
    for (const auto& [key, on] : flags)
        if (on) o[key] = true;
    if (a.gamma) o["gamma"] = *a.gamma;
    if (a.sceneFrameOffset) o["scene_frame_offset"] = *a.sceneFrameOffset;
    o["cube_size"] = a.cubeSize;
    o["samples"] = a.samples;
    o["fov"] = a.fov;
    // The mesh and the shot are inputs like the preset: their bytes are part of the images.
    if (!a.mesh.empty()) o["mesh_sha256"] = sha256OfFile(a.mesh);
    if (!a.scene.empty()) o["scene_sha256"] = sha256OfFile(a.scene);
    return o;
}

void checkManifestPath(const std::string& path, const std::string& option) {
    if (fs::path(path).extension() != ".json") throw usage(option, "the manifest is a JSON file: end '" + path + "' in .json");
    prepareOutputFolder(path, option);
}

void writeManifest(const fs::path& path, const std::string& presetPath, const json& options, const std::vector<int>& frames,
                   const std::vector<ManifestEntry>& entries) {
    json files = json::array();
    for (const ManifestEntry& f : entries) {
        std::error_code ec;
        const std::uintmax_t bytes = fs::file_size(f.path, ec);
        if (ec) throw RuntimeFailure("cannot read back '" + f.path + "' for the manifest: " + ec.message());
        files.push_back({{"frame", f.frame}, {"path", f.path}, {"bytes", bytes}, {"sha256", sha256OfFile(f.path)}});
    }
    const json m = {{"format", kManifestFormat},
                    {"version", 1},
                    {"glint_version", GLINT_VERSION},
                    {"preset", {{"path", presetPath}, {"sha256", sha256OfFile(presetPath)}}},
                    {"options", options},
                    {"frames", formatFrameRange(frames)},
                    {"files", files}};
    writeFileAtomically(path, m.dump(1) + "\n");
}

void writeBakeManifest(const fs::path& path, const BakeArgs& a, const PreparedBakeJob& job) {
    std::vector<ManifestEntry> entries;
    for (std::size_t i = 0; i < job.frames.size(); ++i)
        for (const BakeJobFile& f : job.files[i]) entries.push_back({job.frames[i], f.path});
    writeManifest(path, a.preset, bakeOptionsJson(a), job.frames, entries);
}

json readVersionedJson(const fs::path& path, const std::string& format, const std::string& what, std::uintmax_t maxBytes,
                       std::size_t maxDepth) {
    const auto bad = [&](const std::string& where, const std::string& why) {
        return InputError(Diagnostic{path.string(), where, why});
    };
    const std::string text = readTextFile(path, maxBytes, "the " + what, path.string());
    const auto place = [&](std::size_t index) {
        const TextPosition at = textPositionOf(text, index);
        return "line " + std::to_string(at.line) + ", column " + std::to_string(at.column);
    };
    if (const auto deep = jsonNestingTooDeep(text, maxDepth))
        throw bad(place(*deep), "arrays and objects nested deeper than " + std::to_string(maxDepth) + " levels");
    json j;
    try {
        j = json::parse(text);
    } catch (const json::parse_error& e) {
        throw bad(place(e.byte == 0 ? 0 : e.byte - 1), "not JSON: " + jsonParseErrorMessage(e.what()));
    } catch (const json::exception& e) {
        throw bad("", "not JSON: " + jsonParseErrorMessage(e.what()));
    }
    if (!j.is_object() || !j.contains("format") || !j["format"].is_string() || j["format"].get<std::string>() != format)
        throw bad("format", "not a " + format + " file");
    if (!j.contains("version") || !j["version"].is_number_integer() || j["version"].get<long long>() != 1)
        throw bad("version", "unknown " + what + " version (this Glint reads version 1)");
    return j;
}

std::string jsonString(const fs::path& path, const json& object, const char* key, const std::string& where) {
    if (!object.is_object() || !object.contains(key) || !object[key].is_string())
        throw InputError(Diagnostic{path.string(), where + key, "expected a string"});
    return object[key].get<std::string>();
}

BakeManifest readBakeManifest(const fs::path& path) {
    const auto bad = [&](const std::string& where, const std::string& why) {
        return InputError(Diagnostic{path.string(), where, why});
    };
    const json m = readVersionedJson(path, kManifestFormat, "manifest");
    const auto str = [&](const json& j, const char* key, const std::string& where) { return jsonString(path, j, key, where); };
    BakeManifest r;
    r.glintVersion = str(m, "glint_version", "");
    if (!m.contains("preset") || !m["preset"].is_object()) throw bad("preset", "expected an object");
    r.presetSha256 = str(m["preset"], "sha256", "preset.");
    r.frames = str(m, "frames", "");
    if (!m.contains("options") || !m["options"].is_object()) throw bad("options", "expected an object");
    r.options = m["options"];
    if (!m.contains("files") || !m["files"].is_array()) throw bad("files", "expected an array");
    for (std::size_t i = 0; i < m["files"].size(); ++i) {
        const json& f = m["files"][i];
        const std::string where = "files[" + std::to_string(i) + "].";
        if (!f.is_object()) throw bad("files[" + std::to_string(i) + "]", "expected an object");
        ManifestFile mf;
        mf.sha256 = str(f, "sha256", where);
        if (!f.contains("frame") || !f["frame"].is_number_integer()) throw bad(where + "frame", "expected a whole number");
        if (!f.contains("bytes") || !f["bytes"].is_number_unsigned()) throw bad(where + "bytes", "expected a byte count");
        mf.frame = f["frame"].get<int>();
        mf.bytes = f["bytes"].get<std::uintmax_t>();
        r.files[str(f, "path", where)] = mf;
    }
    return r;
}

}  // namespace glint::cli
