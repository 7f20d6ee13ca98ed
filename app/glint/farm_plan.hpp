#pragma once
// Farm plans as `glint farm submit` and `glint farm verify` read them (docs/farm.md, "The
// plan"; docs/security.md, "Farm plans and manifests"). A plan travels between machines
// and people, so it is read like any file from elsewhere - a regular file within a size
// limit, JSON nested at most kMaxPlanJsonDepth deep - and its commands are checked before
// any of them reaches a scheduler: each chunk runs Glint's own `bake` or `render` of the
// plan's preset with options Glint knows, its own frames and manifest, and writes only
// the files its output patterns name.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace glint::cli {

inline constexpr const char* kPlanFormat = "glint-farm-plan";
// A plan lists every file of the shot: 256 MiB holds about 1.5 million of them.
inline constexpr std::uintmax_t kMaxPlanBytes = std::uintmax_t{256} << 20;
inline constexpr std::size_t kMaxPlanJsonDepth = 32;

struct PlanFile {
    std::string path;
    int frame = 0;
    int width = 0, height = 0;
};

struct PlanChunk {
    int index = 0;
    std::string frames;
    std::vector<std::string> argv;
    std::string manifest;
    std::vector<PlanFile> files;
    std::vector<int> frameList;
};

struct Plan {
    std::string file, name, command, glintExecutable, presetPath, presetSha256, frames;
    nlohmann::json options;
    std::vector<PlanChunk> chunks;
};

// Reads and checks the plan's structure; InputError naming the file and the JSON path.
Plan readPlan(const std::string& file);

// Checks every chunk's command (InputError at chunks[i].argv[k] with the reason):
// - argv[0] is `glint`, the Glint that submits the plan (when `glint` is not empty: a plan
//   runs no other program, `/bin/sh -c ...` included);
// - argv[1] is the plan's command (bake or render) and argv[2] its preset;
// - the rest parses as that command's options, as `glint` itself parses them: only options
//   Glint knows, each with a value of its kind;
// - --frames is the chunk's frames, --manifest its manifest, with --resume and
//   --progress json (what docs/farm.md says each chunk runs);
// - every file the chunk lists is one its output patterns (--out, --latlong, --preview)
//   name for its frames, so that verify --delete-bad can only remove the plan's own output.
void checkPlanCommands(const Plan& plan, const std::filesystem::path& glint);

}  // namespace glint::cli
