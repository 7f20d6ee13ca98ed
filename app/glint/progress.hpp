#pragma once
// Progress of `glint bake` and `glint render` (docs/cli.md, "Progress"), the same for both:
//   line  one line on stderr, updated in place: frames done of total, rate, time left;
//         then a summary (the default when stderr is a terminal);
//   text  a line per frame and a summary (the default otherwise: logs, pipes);
//   json  one object per line, for farms and scripts (glint farm uses it);
//   none  nothing.
// The list of the files written goes to stdout unless -q, or unless the progress is the
// in-place line and stdout is a terminal too (then the summary names the pattern).

#include <chrono>
#include <cstddef>
#include <mutex>
#include <string>
#include <vector>

namespace glint::cli {

enum class ProgressMode { Line, Text, Json, None };

// The mode for a --progress value ("auto" or "" picks line on a terminal, else text);
// -q gives none. Throws usage("--progress", ...) for an unknown value.
ProgressMode progressModeFor(const std::string& value, bool quiet);
// Whether the files written go to stdout: not with -q, nor with the in-place line when
// stdout is a terminal too.
bool listFilesFor(ProgressMode mode, bool quiet);
// The accepted --progress values, for the options' help.
inline constexpr const char* kProgressHelp =
    "auto (default: one line updated in place on a terminal, else text), text (a line per frame), "
    "json (one object per line, for farms) or none; on stderr";

// "0.41 s", "12.3 s", "2:05", "1:02:05": a duration as people read it.
std::string formatSeconds(double seconds);

class ProgressReporter {
public:
    // `verb`: "baked" or "rendered"; `count`: the frames of the run; `pattern`: the output
    // pattern, named in the summary; `listFiles`: the files go to stdout as they are written.
    ProgressReporter(ProgressMode mode, std::string verb, std::size_t count, std::string pattern, bool listFiles);
    ~ProgressReporter();   // ends an open line
    ProgressReporter(const ProgressReporter&) = delete;
    ProgressReporter& operator=(const ProgressReporter&) = delete;

    ProgressMode mode() const { return mode_; }
    // A frame skipped by --resume (already complete).
    void skipped(int frame);
    // A frame finished: its files (stdout list) and how long it took.
    void frame(int frame, const std::vector<std::string>& files, double seconds);
    // A message for the user while the run goes on (a warning): the line is cleared first
    // and drawn again after.
    void note(const std::string& text);
    // The summary; `extra` is added to it (" on llvmpipe ...").
    void done(const std::string& extra = {});

private:
    using Clock = std::chrono::steady_clock;
    void drawLine(bool force);
    void clearLine();

    ProgressMode mode_;
    std::string verb_;
    std::size_t count_, done_ = 0, skipped_ = 0, files_ = 0;
    std::string pattern_;
    bool listFiles_;
    Clock::time_point start_;
    Clock::time_point lastDraw_{};
    bool lineOpen_ = false;
    std::mutex mutex_;
};

}  // namespace glint::cli
