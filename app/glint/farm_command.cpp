// glint farm: plan a shot's bake in chunks, submit the plan to a scheduler (Slurm job
// arrays; OpenCue and Flamenco job files), and verify what the farm wrote (docs/farm.md).
//
// One plan drives every scheduler: each chunk is a frame range, the exact `glint bake` or
// `glint render` command line that makes it (with --resume, --progress json and
// --manifest), and the files it writes. Submitting and verifying read the plan file, nothing else.
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <regex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "bake_setup.hpp"
#include "render_setup.hpp"
#include "cli_support.hpp"
#include "cli_warnings.hpp"
#include "commands.hpp"
#include "farm_manifest.hpp"
#include "farm_plan.hpp"
#include "progress.hpp"
#include "glint/bake/frame_range.hpp"
#include "glint/bake/layout.hpp"
#include "glint/error.hpp"
#include "glint/io/file.hpp"
#include "glint/io/image.hpp"
#include "glint/io/sha256.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace glint::cli {
namespace {

// The bake and render options whose value is a path: made absolute in the plan, so that
// its commands run from any folder on any node.
bool isPathOption(const std::string& name) {
    return name == "--out" || name == "--latlong" || name == "--preview" || name == "--scene" || name == "--asset-path" ||
           name == "--mesh";
}

std::string absolutePath(const std::string& p) { return fs::absolute(fs::path(p)).lexically_normal().string(); }

// One argument for a POSIX shell: as is when it is plainly safe, else in single quotes.
std::string shellQuote(const std::string& s) {
    static const std::regex kSafe("[A-Za-z0-9_./:=,+%@-]+");
    if (!s.empty() && std::regex_match(s, kSafe)) return s;
    std::string out = "'";
    for (const char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return out + "'";
}

std::string shellJoin(const std::vector<std::string>& argv) {
    std::string out;
    for (const std::string& a : argv) out += (out.empty() ? "" : " ") + shellQuote(a);
    return out;
}

fs::path selfExecutable() {
    std::error_code ec;
    const fs::path p = fs::read_symlink("/proc/self/exe", ec);
    return ec ? fs::path("glint") : p;
}

// ---- plan -------------------------------------------------------------------------------

// What a plan splits: one command over the shot's frames, checked as that command checks it.
struct ShotToPlan {
    std::string command;                 // bake | render
    std::string preset;                  // absolute
    std::vector<std::string> options;    // the image-shaping options as given, paths absolute
    std::vector<std::string> perChunk;   // added to every chunk's command
    std::vector<int> frames;
    std::vector<std::vector<json>> files;   // per frame: {frame, path, width, height}
    std::string out;                     // the output pattern (absolute)
    json optionsJson;                    // bakeOptionsJson / renderOptionsJson
};

ShotToPlan bakeShot(const FarmArgs& a) {
    // The bake of the whole shot, with every path absolute, checked as glint bake checks it.
    BakeArgs bake = a.bake;
    bake.preset = absolutePath(a.bake.preset);
    for (std::string* p : {&bake.out, &bake.latlong, &bake.preview, &bake.scene})
        if (!p->empty()) *p = absolutePath(*p);
    for (std::string& p : bake.assetPaths) p = absolutePath(p);
    const BakeSetup setup = prepareBake(bake);
    printWarnings(setup.prepared.warnings);
    const PreparedBakeJob& job = setup.prepared;
    const LayoutSize layoutImage = layoutSize(job.job.layout, job.job.size);
    ShotToPlan shot{"bake", bake.preset, a.optionArgv, {}, job.frames, {}, bake.out, bakeOptionsJson(bake)};
    for (std::size_t i = 0; i < job.frames.size(); ++i) {
        std::vector<json>& files = shot.files.emplace_back();
        for (const BakeJobFile& f : job.files[i]) {
            const bool layoutFile = f.kind == BakeJobFile::Kind::Layout;
            // The lat-long image and the preview are 4N x 2N (docs/cli.md).
            files.push_back({{"frame", job.frames[i]}, {"path", f.path},
                             {"width", layoutFile ? layoutImage.width : 4 * job.job.size},
                             {"height", layoutFile ? layoutImage.height : 2 * job.job.size}});
        }
    }
    return shot;
}

ShotToPlan renderShot(const FarmArgs& a) {
    RenderArgs render = a.render;
    render.preset = absolutePath(a.render.preset);
    for (std::string* p : {&render.out, &render.mesh, &render.scene})
        if (!p->empty()) *p = absolutePath(*p);
    for (std::string& p : render.assetPaths) p = absolutePath(p);
    // One turn over the whole shot: each chunk's command names the shot's frames.
    if (render.turntable && render.turntableFrames.empty()) render.turntableFrames = render.frames;
    const RenderSetup setup = prepareRender(render);
    printWarnings(setup.warnings);
    ShotToPlan shot{"render", render.preset, a.optionArgv, {}, setup.frames, {}, render.out, renderOptionsJson(render)};
    if (a.render.turntable && a.render.turntableFrames.empty()) shot.perChunk = {"--turntable-frames", render.turntableFrames};
    for (std::size_t i = 0; i < setup.frames.size(); ++i)
        shot.files.push_back({json{{"frame", setup.frames[i]}, {"path", setup.files[i]}, {"width", setup.width},
                                   {"height", setup.height}}});
    return shot;
}

json makePlan(const FarmArgs& a) {
    const bool render = a.action == "plan-render";
    const std::string& preset = render ? a.render.preset : a.bake.preset;
    const std::string& frames = render ? a.render.frames : a.bake.frames;
    if (preset.empty()) throw usage("preset", "give the preset to plan, e.g. glint farm plan" + std::string(render ? " render" : "") + " shot.json --frames 1-240 --chunk 20 --out ...");
    if (a.chunk < 1) throw usage("--chunk", "must be at least 1 frame per chunk, got " + std::to_string(a.chunk));
    if (frames.empty()) throw usage("--frames", "give the shot's frames, e.g. --frames 1-240");
    if ((render ? a.render.out : a.bake.out).empty()) throw usage("--out", "give the output pattern, e.g. --out out/hair.####.png");
    const std::string name = a.name.empty() ? fs::path(preset).stem().string() : a.name;
    static const std::regex kName("[A-Za-z0-9_.-]{1,64}");
    if (!std::regex_match(name, kName))
        throw usage("--name", "'" + name + "' is not a job name: use 1 to 64 letters, digits, '_', '.' or '-'");

    const ShotToPlan shot = render ? renderShot(a) : bakeShot(a);
    const fs::path outDir = fs::path(shot.out).parent_path();
    const std::string exe = selfExecutable().string();
    json chunks = json::array();
    for (std::size_t start = 0; start < shot.frames.size(); start += static_cast<std::size_t>(a.chunk)) {
        const std::size_t end = std::min(shot.frames.size(), start + static_cast<std::size_t>(a.chunk));
        const std::vector<int> chunkFrames(shot.frames.begin() + static_cast<std::ptrdiff_t>(start),
                                           shot.frames.begin() + static_cast<std::ptrdiff_t>(end));
        const std::string range = formatFrameRange(chunkFrames);
        const std::string manifest = (outDir / (name + "." + std::to_string(chunkFrames.front()) + "-" +
                                                std::to_string(chunkFrames.back()) + ".manifest.json"))
                                         .string();
        std::vector<std::string> argv = {exe, shot.command, shot.preset};
        argv.insert(argv.end(), shot.options.begin(), shot.options.end());
        argv.insert(argv.end(), shot.perChunk.begin(), shot.perChunk.end());
        for (const char* x : {"--frames", range.c_str(), "--resume", "--progress", "json", "--manifest", manifest.c_str()})
            argv.emplace_back(x);
        json files = json::array();
        for (std::size_t i = start; i < end; ++i)
            for (const json& f : shot.files[i]) files.push_back(f);
        chunks.push_back({{"index", chunks.size()}, {"frames", range}, {"command", shellJoin(argv)}, {"argv", argv},
                          {"manifest", manifest}, {"files", files}});
    }
    return {{"format", kPlanFormat},
            {"version", 1},
            {"name", name},
            {"glint", {{"version", GLINT_VERSION}, {"executable", exe}}},
            {"preset", {{"path", shot.preset}, {"sha256", sha256OfFile(shot.preset)}}},
            {"command", shot.command},
            {"frames", formatFrameRange(shot.frames)},
            {"chunk", a.chunk},
            {"options", shot.optionsJson},
            {"chunks", chunks}};
}

int runPlan(const FarmArgs& a) {
    const json plan = makePlan(a);
    const std::string text = plan.dump(1) + "\n";
    if (!a.planOut.empty()) {
        if (fs::path(a.planOut).extension() != ".json") throw usage("--plan", "the plan is a JSON file: end '" + a.planOut + "' in .json");
        prepareOutputFolder(a.planOut, "--plan");
        writeFileAtomically(a.planOut, text);
    }
    if (a.json) {
        std::cout << text;
        return kExitOk;
    }
    std::size_t files = 0;
    for (const json& c : plan["chunks"]) files += c["files"].size();
    std::cout << plan["name"].get<std::string>() << ": frames " << plan["frames"].get<std::string>() << " in "
              << plan["chunks"].size() << " chunks of up to " << a.chunk << " frames, " << files << " files\n";
    for (const json& c : plan["chunks"])
        std::cout << "chunk " << c["index"].get<int>() << ": frames " << c["frames"].get<std::string>() << " ("
                  << c["files"].size() << " files)\n  " << c["command"].get<std::string>() << "\n";
    if (!a.planOut.empty()) std::cout << "plan written to " << a.planOut << "\n";
    return kExitOk;
}

// ---- reading a plan: farm_plan.cpp ---------------------------------------------------------

// The chunks holding any of `frames` (all chunks when `frames` is empty); usage error for
// a frame that is not in the plan.
std::vector<const PlanChunk*> selectChunks(const Plan& plan, const std::string& frames) {
    std::vector<const PlanChunk*> out;
    if (frames.empty()) {
        for (const PlanChunk& c : plan.chunks) out.push_back(&c);
        return out;
    }
    const std::vector<int> wanted = parseFrameRange(frames, "--frames");
    std::map<int, const PlanChunk*> owner;
    for (const PlanChunk& c : plan.chunks)
        for (const int f : c.frameList) owner.emplace(f, &c);
    std::set<int> picked;
    for (const int f : wanted) {
        const auto it = owner.find(f);
        if (it == owner.end())
            throw usage("--frames", "frame " + std::to_string(f) + " is not in the plan (frames " + plan.frames + ")");
        picked.insert(it->second->index);
    }
    for (const int i : picked) out.push_back(&plan.chunks[static_cast<std::size_t>(i)]);
    return out;
}

// ---- submit -----------------------------------------------------------------------------

// "--max-pending": "90s", "10m", "2h" or minutes; seconds.
double parseDuration(const std::string& text) {
    static const std::regex kDuration("([0-9]+(\\.[0-9]+)?)([smh]?)");
    std::smatch m;
    if (!std::regex_match(text, m, kDuration))
        throw usage("--max-pending", "'" + text + "' is not a duration: SECONDSs, MINUTESm (or a bare number of minutes), HOURSh");
    const double v = std::stod(m[1].str());
    const std::string unit = m[3].str();
    return v * (unit == "s" ? 1.0 : unit == "h" ? 3600.0 : 60.0);
}

void checkSchedulerOptions(const FarmArgs& a) {
    static const std::regex kPartition("[A-Za-z0-9_.-]{1,64}(,[A-Za-z0-9_.-]{1,64})*");
    // Slurm's time formats: M, M:S, H:M:S, D-H, D-H:M, D-H:M:S, or UNLIMITED.
    static const std::regex kTime("([0-9]+|[0-9]+:[0-9]{1,2}|[0-9]+:[0-9]{1,2}:[0-9]{1,2}|[0-9]+-[0-9]{1,2}"
                                  "|[0-9]+-[0-9]{1,2}:[0-9]{1,2}|[0-9]+-[0-9]{1,2}:[0-9]{1,2}:[0-9]{1,2}|UNLIMITED|INFINITE)");
    static const std::regex kJobs("[0-9]+(_[0-9]+)?([:,][0-9]+(_[0-9]+)?)*");
    if (a.scheduler != "slurm" && a.scheduler != "opencue" && a.scheduler != "flamenco")
        throw usage("--scheduler", "unknown scheduler '" + a.scheduler + "' (known: slurm, opencue, flamenco)");
    if (!a.partition.empty() && !std::regex_match(a.partition, kPartition))
        throw usage("--partition", "'" + a.partition + "' is not a partition name (letters, digits, '_', '.', '-'; several with ',')");
    if (!a.timeLimit.empty() && !std::regex_match(a.timeLimit, kTime))
        throw usage("--time-limit", "'" + a.timeLimit + "' is not a Slurm time (MINUTES, M:S, H:M:S, D-H, D-H:M, D-H:M:S or UNLIMITED)");
    if (!a.dependency.empty() && !std::regex_match(a.dependency, kJobs))
        throw usage("--dependency", "'" + a.dependency + "' is not a job id (or ids separated by ':'), e.g. 1234");
    if (!a.maxPending.empty()) {
        (void)parseDuration(a.maxPending);
        if (!a.wait) throw usage("--max-pending", "needs --wait");
    }
    if (a.scheduler != "slurm") {
        const std::pair<const char*, bool> slurmOnly[] = {
            {"--partition", !a.partition.empty()}, {"--time-limit", !a.timeLimit.empty()},
            {"--dependency", !a.dependency.empty()}, {"--max-running", a.maxRunning != 0},
            {"--log-dir", !a.logDir.empty()},     {"--hold", a.hold},
            {"--wait", a.wait}, {"--max-pending", !a.maxPending.empty()}};
        for (const auto& [option, given] : slurmOnly)
            if (given)
                throw usage(option, std::string(option) + " is a Slurm option; --scheduler " + a.scheduler +
                                        " writes a job file that its own tools submit");
    }
}

std::string planBase(const std::string& planPath) {
    fs::path p = fs::absolute(planPath);
    p.replace_extension();
    return p.string();
}

std::string slurmScript(const Plan& plan, const std::vector<const PlanChunk*>& chunks, const FarmArgs& a,
                        const std::string& logDir) {
    std::string array;
    for (const PlanChunk* c : chunks) array += (array.empty() ? "" : ",") + std::to_string(c->index);
    if (a.maxRunning > 0) array += "%" + std::to_string(a.maxRunning);
    std::string s = "#!/bin/bash\n";
    s += "# Generated by glint farm submit --scheduler slurm from " + shellQuote(fs::absolute(plan.file).string()) +
         " (docs/farm.md).\n# One array task per chunk of the plan; --resume makes a retry bake only what is missing.\n";
    s += "#SBATCH --job-name=" + plan.name + "\n";
    s += "#SBATCH --array=" + array + "\n";
    s += "#SBATCH --output=" + logDir + "/" + plan.name + "-%A_%a.log\n";
    s += "#SBATCH --requeue\n";
    if (a.cpusPerTask > 0) s += "#SBATCH --cpus-per-task=" + std::to_string(a.cpusPerTask) + "\n";
    if (!a.partition.empty()) s += "#SBATCH --partition=" + a.partition + "\n";
    if (!a.timeLimit.empty()) s += "#SBATCH --time=" + a.timeLimit + "\n";
    if (!a.dependency.empty()) {
        std::string ids = a.dependency;
        std::replace(ids.begin(), ids.end(), ',', ':');
        s += "#SBATCH --dependency=afterok:" + ids + "\n";
    }
    s += "set -euo pipefail\ncase \"${SLURM_ARRAY_TASK_ID:?not run as a Slurm array task}\" in\n";
    for (const PlanChunk* c : chunks) s += "  " + std::to_string(c->index) + ")  # frames " + c->frames + "\n    exec " + shellJoin(c->argv) + " ;;\n";
    s += "  *) echo \"glint farm: no chunk $SLURM_ARRAY_TASK_ID in this job\" >&2; exit 2 ;;\nesac\n";
    return s;
}

std::string chunkListJson(const std::vector<const PlanChunk*>& chunks, const std::string& indent) {
    std::string s = "[\n";
    for (const PlanChunk* c : chunks) {
        char name[32];
        std::snprintf(name, sizeof name, "chunk-%03d", c->index);
        s += indent + json{{"name", name}, {"frames", c->frames}, {"argv", c->argv}}.dump() + ",\n";
    }
    return s + "]";
}

std::string openCueOutline(const Plan& plan, const std::vector<const PlanChunk*>& chunks, const FarmArgs& a) {
    std::string s = "# Generated by glint farm submit --scheduler opencue from " + fs::absolute(plan.file).string() +
                    " (docs/farm.md).\n"
                    "# One OpenCue layer per chunk of the plan, each running the chunk's exact glint bake command.\n"
                    "# Submit with OpenCue's PyOutline installed and CUEBOT_HOSTS set: python3 THIS_FILE\n"
                    "from outline import Outline, cuerun\nfrom outline.modules.shell import Shell\n\n";
    s += "CHUNKS = " + chunkListJson(chunks, "    ") + "\n\n";
    s += "ol = Outline(" + json(plan.name).dump() + ")\n";
    s += "for chunk in CHUNKS:\n    ol.add_layer(Shell(chunk[\"name\"], command=chunk[\"argv\"], range=\"1\", chunk=1, threads=" +
         std::to_string(std::max(1, a.cpusPerTask)) + "))\n";
    s += "cuerun.launch(ol, use_pycuerun=False)\n";
    return s;
}

std::string flamencoJobType(const Plan& plan, const std::vector<const PlanChunk*>& chunks) {
    std::string s = "// Generated by glint farm submit --scheduler flamenco from " + fs::absolute(plan.file).string() +
                    " (docs/farm.md).\n"
                    "// A Flamenco v3 job type with the plan's chunks: save it in the Manager's scripts/ folder,\n"
                    "// restart the Manager and submit a job of this type; each chunk is one task.\n";
    s += "const JOB_TYPE = {\n  label: " + json("Glint " + plan.name).dump() + ",\n  settings: [],\n};\n\n";
    s += "const CHUNKS = " + chunkListJson(chunks, "  ") + ";\n\n";
    s += "function compileJob(job) {\n  for (const chunk of CHUNKS) {\n    const task = author.Task(chunk.name, \"misc\");\n"
         "    task.addCommand(author.Command(\"exec\", { exe: chunk.argv[0], args: chunk.argv.slice(1) }));\n"
         "    job.addTask(task);\n  }\n}\n";
    return s;
}

// Runs a command line through the shell; its exit status and stdout.
std::pair<int, std::string> capture(const std::string& commandLine) {
    std::FILE* pipe = ::popen(commandLine.c_str(), "r");
    if (!pipe) throw RuntimeFailure("cannot run '" + commandLine + "'");
    std::string out;
    char buf[4096];
    std::size_t n = 0;
    while ((n = std::fread(buf, 1, sizeof buf, pipe)) > 0) out.append(buf, n);
    const int status = ::pclose(pipe);
    return {WIFEXITED(status) ? WEXITSTATUS(status) : 128, out};
}

// ---- following a Slurm job (submit --wait) ------------------------------------------------

// One array task as Slurm reports it.
struct TaskState {
    std::string state;      // JobState: PENDING, RUNNING, COMPLETED, FAILED, ...
    std::string reason;     // Reason: why it waits, is held or failed ("None" when none)
    std::string exitCode;   // "CODE:SIGNAL"
    bool operator==(const TaskState&) const = default;
};

// "0-11", "1,3,5-7", "2-11%4", "0-10:2" -> the task ids.
std::vector<int> taskIds(const std::string& text) {
    std::vector<int> ids;
    const std::string list = text.substr(0, text.find('%'));
    std::size_t at = 0;
    while (at <= list.size()) {
        const std::size_t comma = std::min(list.find(',', at), list.size());
        const std::string part = list.substr(at, comma - at);
        at = comma + 1;
        int first = 0, last = 0, step = 1;
        char dash = 0, colon = 0;
        const int n = std::sscanf(part.c_str(), "%d%c%d%c%d", &first, &dash, &last, &colon, &step);
        if (n == 1) last = first;
        else if (n < 3 || dash != '-') continue;
        if (step < 1 || last < first || last - first > 1'000'000) continue;
        for (int k = first; k <= last; k += step) ids.push_back(k);
    }
    return ids;
}

// The value of `key=` in one record of `scontrol -o show job` (space-separated KEY=VALUE;
// Reason may hold spaces, so it runs to the next field, Dependency=).
std::string recordField(const std::string& record, const std::string& key) {
    const std::string k = " " + key + "=";
    std::size_t at = (" " + record).find(k);
    if (at == std::string::npos) return {};
    at += k.size() - 1;
    const std::size_t end = key == "Reason" ? record.find(" Dependency=", at) : record.find(' ', at);
    return record.substr(at, end == std::string::npos ? std::string::npos : end - at);
}

// Every array task of job `id`: from `scontrol -o show job` (tasks still pending in one
// record are listed by their range), else from `sacct` (accounting, for a job the
// controller has forgotten). nullopt when neither knows the job.
std::optional<std::map<int, TaskState>> slurmTasks(const std::string& id) {
    std::map<int, TaskState> tasks;
    const auto [code, out] = capture("scontrol -o show job " + id + " 2>/dev/null");
    if (code == 0) {
        std::size_t at = 0;
        while (at < out.size()) {
            const std::size_t end = std::min(out.find('\n', at), out.size());
            const std::string record = out.substr(at, end - at);
            at = end + 1;
            if (recordField(record, "ArrayJobId") != id) continue;
            const TaskState t{recordField(record, "JobState"), recordField(record, "Reason"), recordField(record, "ExitCode")};
            for (const int task : taskIds(recordField(record, "ArrayTaskId"))) tasks[task] = t;
        }
        if (!tasks.empty()) return tasks;
    }
    // JobID|State|ExitCode, e.g. "41_3|COMPLETED|0:0", "41_[4-11]|PENDING|0:0".
    const auto [acode, acct] = capture("sacct -n -P -X -j " + id + " --format=JobID,State,ExitCode 2>/dev/null");
    if (acode != 0) return std::nullopt;
    std::size_t at = 0;
    while (at < acct.size()) {
        const std::size_t end = std::min(acct.find('\n', at), acct.size());
        const std::string line = acct.substr(at, end - at);
        at = end + 1;
        const std::size_t bar1 = line.find('|'), bar2 = line.find('|', bar1 + 1);
        if (bar1 == std::string::npos || bar2 == std::string::npos || line.rfind(id + "_", 0) != 0) continue;
        std::string ids = line.substr(id.size() + 1, bar1 - id.size() - 1);
        if (!ids.empty() && ids.front() == '[') ids = ids.substr(1, ids.find(']') - 1);
        std::string state = line.substr(bar1 + 1, bar2 - bar1 - 1);
        state = state.substr(0, state.find(' '));   // "CANCELLED by 0"
        for (const int task : taskIds(ids)) tasks[task] = TaskState{state, "None", line.substr(bar2 + 1)};
    }
    if (tasks.empty()) return std::nullopt;
    return tasks;
}

enum class TaskKind { Waiting, Running, Completed, Failed, Stuck };

// What a task's state means for the wait; `why` says it for a stuck one.
TaskKind kindOf(const TaskState& t, bool heldOnPurpose, std::string& why) {
    static const std::set<std::string> kRunning = {"RUNNING", "COMPLETING", "CONFIGURING", "SIGNALING", "STAGE_OUT", "RESIZING"};
    static const std::set<std::string> kFailed = {"CANCELLED", "FAILED", "TIMEOUT", "NODE_FAIL", "BOOT_FAIL", "DEADLINE",
                                                 "OUT_OF_MEMORY", "PREEMPTED", "REVOKED"};
    // States no task leaves without someone acting on it.
    static const std::set<std::string> kStuck = {"REQUEUE_HOLD", "SPECIAL_EXIT", "SUSPENDED", "STOPPED", "RESV_DEL_HOLD"};
    // Pending reasons that no wait resolves: held (by a user, an admin, or Slurm after a
    // launch failure) or a request Slurm will never grant.
    static const std::set<std::string> kNever = {"DependencyNeverSatisfied", "BadConstraints", "InvalidAccount", "InvalidQOS",
                                                "AccountNotAllowed", "QOSNotAllowed", "PartitionNodeLimit", "PartitionTimeLimit"};
    if (t.state == "COMPLETED") return TaskKind::Completed;
    if (kRunning.count(t.state)) return TaskKind::Running;
    if (kFailed.count(t.state)) return TaskKind::Failed;
    std::string reason = t.reason;
    std::replace(reason.begin(), reason.end(), '_', ' ');
    if (kStuck.count(t.state)) {
        why = t.state + (t.reason.empty() || t.reason == "None" ? "" : " (" + reason + ")");
        return TaskKind::Stuck;
    }
    const bool held = t.reason.find("Held") != std::string::npos || t.reason.find("held") != std::string::npos;
    if (held && !(heldOnPurpose && t.reason == "JobHeldUser")) {
        why = "held: " + reason;
        return TaskKind::Stuck;
    }
    if (kNever.count(t.reason)) {
        why = "can never start: " + reason;
        return TaskKind::Stuck;
    }
    return TaskKind::Waiting;
}

std::string shownState(const TaskState& t) {
    std::string s = t.state;
    if (!t.reason.empty() && t.reason != "None") {
        std::string reason = t.reason;
        std::replace(reason.begin(), reason.end(), '_', ' ');
        s += " (" + reason + ")";
    }
    if ((t.state == "FAILED" || t.state == "TIMEOUT" || t.state == "OUT_OF_MEMORY") && !t.exitCode.empty())
        s += ", exit " + t.exitCode.substr(0, t.exitCode.find(':'));
    return s;
}

// Follows job `id` until every task has ended, one has stopped where it can never go on
// by itself (held, a request Slurm cannot grant), or one has been pending longer than
// --max-pending. Each change of a task's state is one line on stderr ("glint farm: job
// 41: tasks 3-5 (frames 61-120): RUNNING"); on a terminal one line is updated in place
// and only failures stay. The exit status is 0 when every task completed.
int followSlurmJob(const std::string& id, const Plan& plan, const std::vector<const PlanChunk*>& chunks, const FarmArgs& a,
                   const std::string& logDir) {
    using Clock = std::chrono::steady_clock;
    const bool terminal = ::isatty(STDERR_FILENO) == 1;
    const double maxPending = a.maxPending.empty() ? -1.0 : parseDuration(a.maxPending);   // < 0: no limit
    std::map<int, const PlanChunk*> byTask;
    for (const PlanChunk* c : chunks) byTask[c->index] = c;
    const auto framesOf = [&](const std::vector<int>& ids) {
        std::vector<int> frames;
        for (const int i : ids)
            if (const auto it = byTask.find(i); it != byTask.end())
                frames.insert(frames.end(), it->second->frameList.begin(), it->second->frameList.end());
        std::sort(frames.begin(), frames.end());
        return formatFrameRange(frames);
    };
    const auto tasksText = [&](const std::vector<int>& ids) {
        return std::string(ids.size() == 1 ? "task " : "tasks ") + formatFrameRange(ids) + " (frames " + framesOf(ids) + ")";
    };
    const auto logOf = [&](int task) { return logDir + "/" + plan.name + "-" + id + "_" + std::to_string(task) + ".log"; };
    const auto start = Clock::now();
    bool lineShown = false;   // a terminal's status line is on screen
    const auto say = [&](const std::string& line) {
        std::cerr << (lineShown ? "\r\033[K" : "") << "glint farm: job " << id << ": " << line << "\n";
        lineShown = false;
    };
    std::map<int, TaskState> last;
    std::map<int, Clock::time_point> waitingSince;
    for (int poll = 0;; ++poll) {
        std::optional<std::map<int, TaskState>> now = slurmTasks(id);
        if (!now) {
            say("Slurm no longer knows the job (scontrol and sacct): the end of its tasks was not seen; glint farm verify " +
                a.plan + " says what was written");
            return kExitFailure;
        }
        // A task cancelled while it was pending leaves the array: it will not run.
        for (const auto& [task, chunk] : byTask)
            if (!now->count(task)) (*now)[task] = TaskState{"CANCELLED", "gone from the job", ""};
        // The changes since the last poll, one line per new state.
        std::map<std::string, std::vector<int>> changed;
        for (const auto& [task, t] : *now) {
            if (!byTask.count(task)) continue;
            const auto was = last.find(task);
            if (was == last.end() || !(was->second == t)) changed[shownState(t)].push_back(task);
        }
        std::vector<int> stuck, failed, completed, running, waiting;
        std::string stuckWhy;
        for (const auto& [task, t] : *now) {
            if (!byTask.count(task)) continue;
            std::string why;
            switch (kindOf(t, a.hold, why)) {
                case TaskKind::Completed: completed.push_back(task); break;
                case TaskKind::Running: running.push_back(task); break;
                case TaskKind::Failed: failed.push_back(task); break;
                case TaskKind::Stuck:
                    stuck.push_back(task);
                    if (stuckWhy.empty()) stuckWhy = why;
                    break;
                case TaskKind::Waiting: {
                    waiting.push_back(task);
                    const auto was = last.find(task);
                    if (was == last.end() || was->second.state != t.state || was->second.reason != t.reason)
                        waitingSince[task] = Clock::now();
                    const double waited = std::chrono::duration<double>(Clock::now() - waitingSince[task]).count();
                    if (maxPending >= 0.0 && waited > maxPending) {
                        stuck.push_back(task);
                        if (stuckWhy.empty())
                            stuckWhy = shownState(t) + " for more than " + a.maxPending + " (--max-pending)";
                    }
                    break;
                }
            }
        }
        for (const auto& [state, ids] : changed) {
            const bool bad = state.rfind("FAILED", 0) == 0 || state.rfind("CANCELLED", 0) == 0 ||
                             state.rfind("TIMEOUT", 0) == 0 || state.rfind("NODE_FAIL", 0) == 0 ||
                             state.rfind("OUT_OF_MEMORY", 0) == 0;
            if (terminal && !bad && poll > 0) continue;   // the status line shows it
            if (!bad) say(tasksText(ids) + ": " + state);
            else   // each with its log
                for (const int task : ids) say(tasksText({task}) + ": " + state + "; log " + logOf(task));
        }
        last = *now;
        const std::size_t total = byTask.size();
        if (!stuck.empty()) {
            std::sort(stuck.begin(), stuck.end());
            say("cannot finish: " + tasksText(stuck) + ": " + stuckWhy + ". The job stays in Slurm: see scontrol show job " +
                id + "; release it (scontrol release " + id + ") or cancel it (scancel " + id + "); glint farm verify " +
                a.plan + " lists what is missing");
            return kExitFailure;
        }
        if (completed.size() + failed.size() == total) {
            if (failed.empty()) {
                say("all " + std::to_string(total) + " task" + (total == 1 ? "" : "s") + " completed");
                return kExitOk;
            }
            say(std::to_string(completed.size()) + " of " + std::to_string(total) + " tasks completed; " + tasksText(failed) +
                " did not: glint farm verify " + a.plan + " lists what is missing");
            return kExitFailure;
        }
        if (terminal) {
            const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
            std::cerr << "\r\033[Kglint farm: job " << id << ": " << running.size() << " running, " << waiting.size()
                      << " pending, " << completed.size() << " completed" << (failed.empty() ? "" : ", ")
                      << (failed.empty() ? std::string() : std::to_string(failed.size()) + " failed") << " ["
                      << formatSeconds(std::floor(seconds)) << "]" << std::flush;
            lineShown = true;
        }
        // Every second at first, then less often (at most every 10 s) for a long job.
        const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
        std::this_thread::sleep_for(std::chrono::duration<double>(std::min(10.0, 1.0 + elapsed / 30.0)));
    }
}

int runSubmit(const FarmArgs& a) {
    checkSchedulerOptions(a);
    const Plan plan = readPlan(a.plan);
    // Only Glint's own commands reach a scheduler (farm_plan.hpp, docs/security.md).
    checkPlanCommands(plan, selfExecutable());
    const std::vector<const PlanChunk*> chunks = selectChunks(plan, a.frames);
    if (a.scheduler == "slurm") {
        const std::string logDir = a.logDir.empty() ? (fs::path(planBase(a.plan)).parent_path() / "logs").string()
                                                    : absolutePath(a.logDir);
        const std::string script = slurmScript(plan, chunks, a, logDir);
        if (a.dryRun) {
            std::cout << script;
            return kExitOk;
        }
        const std::string scriptPath = a.script.empty() ? planBase(a.plan) + ".slurm.sh" : a.script;
        prepareOutputFolder(scriptPath, "--script");
        prepareOutputFolder(fs::path(logDir) / "log", "--log-dir");
        writeFileAtomically(scriptPath, script);
        ::chmod(scriptPath.c_str(), 0755);
        std::string cmd = "sbatch --parsable";
        if (a.hold) cmd += " --hold";
        const auto [code, out] = capture(cmd + " " + shellQuote(scriptPath) + " 2>&1");
        std::string id = out.substr(0, out.find_first_of(";\n"));
        const bool gotId = !id.empty() && std::all_of(id.begin(), id.end(), [](char c) { return c >= '0' && c <= '9'; });
        if (!gotId) {
            if (code == 127) throw RuntimeFailure("sbatch not found: is Slurm installed? (scripts/slurm-local.sh starts a local cluster)");
            throw RuntimeFailure("sbatch refused " + scriptPath + " (exit " + std::to_string(code) + "): " + out);
        }
        std::cout << id << std::endl;
        std::cerr << "glint farm: submitted job " << id << " (" << chunks.size() << " array task"
                  << (chunks.size() == 1 ? "" : "s") << ", script " << scriptPath << ", logs " << logDir << ")\n";
        if (!a.wait) return kExitOk;
        return followSlurmJob(id, plan, chunks, a, logDir);
    }
    const bool cue = a.scheduler == "opencue";
    const std::string text = cue ? openCueOutline(plan, chunks, a) : flamencoJobType(plan, chunks);
    if (a.dryRun) {
        std::cout << text;
        return kExitOk;
    }
    const std::string path = a.script.empty() ? planBase(a.plan) + (cue ? ".opencue.py" : ".flamenco.js") : a.script;
    prepareOutputFolder(path, "--script");
    writeFileAtomically(path, text);
    std::cout << path << "\n";
    std::cerr << "glint farm: wrote the " << (cue ? "OpenCue outline" : "Flamenco job type") << " for " << chunks.size()
              << " chunk" << (chunks.size() == 1 ? "" : "s") << " (not submitted: "
              << (cue ? "run it with python3 where PyOutline reaches a Cuebot" : "install it in the Flamenco Manager")
              << ")\n";
    return kExitOk;
}

// ---- verify -----------------------------------------------------------------------------

struct Problem {
    int frame = 0;
    std::string path, why;
};

int runVerify(const FarmArgs& a) {
    const Plan plan = readPlan(a.plan);
    // The files it checks (and --delete-bad removes) are the plan's own outputs; the
    // command may name another Glint than this one (a farm's install).
    checkPlanCommands(plan, {});
    std::vector<std::string> notes;
    std::set<int> allFrames, missing, bad, unverified;
    std::vector<Problem> problems;
    std::error_code ec;
    if (!fs::exists(plan.presetPath, ec)) notes.push_back("the preset " + plan.presetPath + " is gone");
    else if (sha256OfFile(plan.presetPath) != plan.presetSha256)
        notes.push_back("the preset " + plan.presetPath + " changed since the plan was made: a resubmit would mix "
                        "two versions; make a new plan (and bake the whole shot again)");

    for (const PlanChunk& c : plan.chunks) {
        // The chunk's manifest: absent (the chunk did not finish), good, or stale (another
        // preset, other options, other frames, unreadable): then every file of the chunk is bad.
        std::optional<BakeManifest> manifest;
        std::string stale;
        const bool hasManifest = fs::exists(c.manifest, ec);
        if (hasManifest) {
            try {
                manifest = readBakeManifest(c.manifest);
                if (manifest->presetSha256 != plan.presetSha256)
                    stale = "baked from another preset (its SHA-256 differs from the plan's)";
                else if (manifest->options != plan.options) stale = "baked with other options than the plan's";
                else if (manifest->frames != c.frames) stale = "the manifest is of frames " + manifest->frames;
            } catch (const InputError& e) {
                stale = "bad manifest: " + e.diagnostics().front().format();
            }
            if (!stale.empty()) {
                manifest.reset();
                problems.push_back({c.frameList.front(), c.manifest, stale});
            }
        }
        for (const PlanFile& f : c.files) {
            allFrames.insert(f.frame);
            if (!fs::exists(f.path, ec)) {
                missing.insert(f.frame);
                continue;
            }
            std::string why = stale;
            if (why.empty()) {
                // Decoded whole (in bands) at the planned size: Glint's own output, so not
                // held to the limits of textures from the internet.
                why = imageFileProblem(f.path, f.width, f.height);
                if (!why.empty() && why.rfind("is ", 0) != 0) why = "not a complete image (truncated?): " + why;
            }
            if (why.empty() && manifest) {
                const auto it = manifest->files.find(f.path);
                if (it == manifest->files.end()) why = "not in the chunk's manifest";
                else if (it->second.frame != f.frame) why = "the manifest has it as frame " + std::to_string(it->second.frame);
                else if (sha256OfFile(f.path) != it->second.sha256)
                    why = "its SHA-256 differs from the manifest's: written by another bake (another preset or version?)";
            }
            if (!why.empty()) {
                bad.insert(f.frame);
                problems.push_back({f.frame, f.path, why});
            }
        }
        if (!stale.empty())
            for (const int f : c.frameList) bad.insert(f);
        // A chunk without a manifest did not finish (or was not run by this plan): its files
        // that look right are not proven. It is resubmitted whole; --resume keeps what
        // decodes whole, bakes the rest and writes the manifest.
        if (!hasManifest)
            for (const int f : c.frameList)
                if (!missing.count(f) && !bad.count(f)) unverified.insert(f);
    }
    for (const int f : bad) missing.erase(f);
    std::set<int> resubmit(missing);
    resubmit.insert(bad.begin(), bad.end());
    resubmit.insert(unverified.begin(), unverified.end());
    const auto rangeOf = [](const std::set<int>& s) { return formatFrameRange(std::vector<int>(s.begin(), s.end())); };
    const bool complete = resubmit.empty() && notes.empty();

    std::size_t deleted = 0;
    if (a.deleteBad)
        for (const Problem& p : problems)
            if (fs::remove(p.path, ec)) ++deleted;

    if (a.json) {
        json report = {{"plan", plan.file}, {"complete", complete}, {"frames", allFrames.size()},
                       {"complete_frames", allFrames.size() - resubmit.size()}, {"missing", rangeOf(missing)},
                       {"bad", rangeOf(bad)}, {"unverified", rangeOf(unverified)}, {"resubmit", rangeOf(resubmit)},
                       {"notes", notes}, {"problems", json::array()}};
        for (const Problem& p : problems) report["problems"].push_back({{"frame", p.frame}, {"path", p.path}, {"problem", p.why}});
        if (a.deleteBad) report["deleted"] = deleted;
        std::cout << report.dump(1) << "\n";
        return complete ? kExitOk : kExitFailure;
    }
    for (const std::string& n : notes) std::cout << "glint farm verify: " << n << "\n";
    for (const Problem& p : problems) std::cout << p.path << ": frame " << p.frame << ": " << p.why << "\n";
    std::cout << plan.name << ": " << allFrames.size() - resubmit.size() << " of " << allFrames.size() << " frames complete\n";
    if (!missing.empty()) std::cout << "missing: " << rangeOf(missing) << "\n";
    if (!bad.empty()) std::cout << "bad: " << rangeOf(bad) << "\n";
    if (!unverified.empty()) std::cout << "unverified (chunk without manifest): " << rangeOf(unverified) << "\n";
    if (a.deleteBad) std::cout << "deleted " << deleted << " bad file" << (deleted == 1 ? "" : "s") << "\n";
    if (!resubmit.empty()) {
        std::cout << "resubmit: " << rangeOf(resubmit) << "\n";
        if (!bad.empty() && !a.deleteBad)
            std::cout << "(bad files stay in place and --resume would keep them: rerun verify with --delete-bad first)\n";
    }
    return complete ? kExitOk : kExitFailure;
}

}  // namespace

void addFarmCommand(CLI::App& app, FarmArgs& a) {
    CLI::App* farm = app.add_subcommand("farm", "Bake a shot on a render farm: plan chunks, submit them, verify the output");
    farm->require_subcommand(1);

    // glint farm plan PRESET ... plans a bake; glint farm plan render PRESET ... a render.
    // Both check their own required options (makePlan), so that either parses.
    CLI::App* plan = farm->add_subcommand("plan", "Split a bake (or, with 'render', a render) into chunks: frame range, "
                                                  "exact command and files of each");
    const auto planOptions = [&a](CLI::App* c, std::string& preset, std::string& frames) {
        c->add_option("preset", preset, "Preset file (JSON)");
        c->add_option("--frames", frames, "The shot's frames: 1-240, 1001-1240x2, 1,5,10-20 (required)");
        c->add_option("--chunk", a.chunk, "Frames per chunk, one farm task each (required)");
        c->add_option("--name", a.name, "Job name, also the manifests' file names (default: the preset's file name)");
        c->add_option("--plan", a.planOut, "Write the plan as JSON to this file (what submit and verify read)");
        c->add_flag("--json", a.json, "Print the plan as JSON instead of a list");
    };
    // The image-shaping options given, as argv with paths made absolute: what every chunk's
    // command repeats.
    const auto collect = [&a](const CLI::App* c, const char* group) {
        a.optionArgv.clear();
        for (const CLI::Option* o : c->get_options()) {
            if (o->get_group() != group || o->count() == 0) continue;
            if (o->get_expected_max() == 0) {   // a flag
                a.optionArgv.push_back(o->get_name());
                continue;
            }
            for (const std::string& v : o->results()) {
                a.optionArgv.push_back(o->get_name());
                a.optionArgv.push_back(isPathOption(o->get_name()) ? absolutePath(v) : v);
            }
        }
    };
    planOptions(plan, a.bake.preset, a.bake.frames);
    addBakeOptions(plan, a.bake, /*outRequired=*/false);
    CLI::App* planRender = plan->add_subcommand("render", "Split a glint render into chunks (render options)");
    planOptions(planRender, a.render.preset, a.render.frames);
    addRenderOptions(planRender, a.render, /*outRequired=*/false);
    planRender->callback([planRender, collect, &a] {
        a.action = "plan-render";
        collect(planRender, kRenderOptionGroup);
    });
    plan->callback([plan, planRender, collect, &a] {
        if (planRender->parsed()) return;
        a.action = "plan";
        collect(plan, kBakeOptionGroup);
    });

    CLI::App* submit = farm->add_subcommand("submit", "Submit a plan: a Slurm job array, or OpenCue / Flamenco job files");
    submit->add_option("plan", a.plan, "Plan file written by glint farm plan --plan")->required();
    submit->add_option("--scheduler", a.scheduler, "slurm (submitted with sbatch), opencue or flamenco (files written)")->required();
    submit->add_option("--frames", a.frames, "Only the chunks holding these frames (e.g. the range verify reports)");
    submit->add_option("--partition", a.partition, "Slurm partition");
    submit->add_option("--cpus-per-task", a.cpusPerTask, "CPUs booked per task (match the bake's --threads)")
        ->check(CLI::Range(1, 1024));
    submit->add_option("--time-limit", a.timeLimit, "Slurm time limit per task: MINUTES, H:M:S, D-H:M:S ...");
    submit->add_option("--dependency", a.dependency, "Start after this Slurm job (or jobs, a:b) completed successfully");
    submit->add_option("--max-running", a.maxRunning, "At most this many array tasks at once")->check(CLI::Range(1, 100000));
    submit->add_option("--log-dir", a.logDir, "Folder of the tasks' logs (default: logs/ beside the plan)");
    submit->add_option("--script", a.script, "Where to write the job script or file (default: beside the plan)");
    submit->add_flag("--dry-run", a.dryRun, "Print the job script instead of writing and submitting it");
    submit->add_flag("--hold", a.hold, "Submit the Slurm job held (release with scontrol release JOB)");
    submit->add_flag("--wait", a.wait,
                     "Wait until the Slurm job has ended, showing its tasks' states as they change (exit 1 if a task "
                     "failed, or when one is held or can never start)");
    submit->add_option("--max-pending", a.maxPending,
                       "With --wait: stop waiting (exit 1) when a task has been pending this long for the same reason "
                       "(90s, 10m, 2h; a bare number is minutes)");
    submit->callback([&a] { a.action = "submit"; });

    CLI::App* verify = farm->add_subcommand("verify", "Check every planned file against the plan and the chunks' manifests");
    verify->add_option("plan", a.plan, "Plan file written by glint farm plan --plan")->required();
    verify->add_flag("--json", a.json, "Print the report as JSON");
    verify->add_flag("--delete-bad", a.deleteBad, "Remove present but bad files, so that resubmitting rebakes them");
    verify->callback([&a] { a.action = "verify"; });
}

int runFarm(const FarmArgs& a) {
    if (a.action == "plan" || a.action == "plan-render") return runPlan(a);
    if (a.action == "submit") return runSubmit(a);
    if (a.action == "verify") return runVerify(a);
    throw usage("farm", "give a subcommand: plan, submit or verify");
}

}  // namespace glint::cli
