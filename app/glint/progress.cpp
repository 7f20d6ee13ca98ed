// Progress of glint bake and glint render (progress.hpp).
#include "progress.hpp"

#include <cmath>
#include <cstdio>
#include <iostream>

#include <nlohmann/json.hpp>
#include <sys/ioctl.h>
#include <unistd.h>

#include "cli_support.hpp"

namespace glint::cli {

namespace {

// Redraws of the in-place line at most this often (the last one always).
constexpr double kRedrawSeconds = 0.1;

std::size_t terminalColumns() {
    winsize ws{};
    if (::ioctl(STDERR_FILENO, TIOCGWINSZ, &ws) == 0 && ws.ws_col > 0) return ws.ws_col;
    return 80;
}

std::string format(const char* fmt, double value) {
    char buf[64];
    std::snprintf(buf, sizeof buf, fmt, value);
    return buf;
}

std::string frames(std::size_t n) { return std::to_string(n) + (n == 1 ? " frame" : " frames"); }

// "3.2 frames/s" or, slower than one a second, "2.51 s a frame".
std::string rate(std::size_t done, double elapsed) {
    if (done == 0 || !(elapsed > 0.0)) return {};
    const double perSecond = static_cast<double>(done) / elapsed;
    return perSecond >= 1.0 ? format("%.1f frames/s", perSecond) : formatSeconds(1.0 / perSecond) + " a frame";
}

}  // namespace

ProgressMode progressModeFor(const std::string& value, bool quiet) {
    ProgressMode mode;
    if (value.empty() || value == "auto") mode = ::isatty(STDERR_FILENO) ? ProgressMode::Line : ProgressMode::Text;
    else if (value == "line") mode = ProgressMode::Line;
    else if (value == "text") mode = ProgressMode::Text;
    else if (value == "json") mode = ProgressMode::Json;
    else if (value == "none") mode = ProgressMode::None;
    else throw usage("--progress", "unknown progress mode '" + value + "' (known: auto, line, text, json, none)");
    return quiet ? ProgressMode::None : mode;
}

bool listFilesFor(ProgressMode mode, bool quiet) {
    return !quiet && !(mode == ProgressMode::Line && ::isatty(STDOUT_FILENO));
}

std::string formatSeconds(double seconds) {
    if (!(seconds >= 0.0) || !std::isfinite(seconds)) return "?";
    if (seconds < 10.0) return format("%.2f s", seconds);
    if (seconds < 60.0) return format("%.1f s", seconds);
    const long long s = std::llround(seconds);
    char buf[64];
    if (s < 3600) std::snprintf(buf, sizeof buf, "%lld:%02lld", s / 60, s % 60);
    else std::snprintf(buf, sizeof buf, "%lld:%02lld:%02lld", s / 3600, (s / 60) % 60, s % 60);
    return buf;
}

ProgressReporter::ProgressReporter(ProgressMode mode, std::string verb, std::size_t count, std::string pattern,
                                   bool listFiles)
    : mode_(mode), verb_(std::move(verb)), count_(count), pattern_(std::move(pattern)), listFiles_(listFiles),
      start_(Clock::now()) {
    if (mode_ == ProgressMode::Line && count_ > 1) drawLine(true);
}

ProgressReporter::~ProgressReporter() {
    const std::lock_guard lock(mutex_);
    if (lineOpen_) std::cerr << "\n" << std::flush;   // interrupted: the error goes below the line
}

void ProgressReporter::clearLine() {
    if (!lineOpen_) return;
    std::cerr << "\r\x1b[K" << std::flush;
    lineOpen_ = false;
}

void ProgressReporter::drawLine(bool force) {
    const Clock::time_point now = Clock::now();
    if (!force && std::chrono::duration<double>(now - lastDraw_).count() < kRedrawSeconds) return;
    lastDraw_ = now;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const std::size_t finished = done_ + skipped_;
    std::string text = verb_ + " " + std::to_string(finished) + "/" + frames(count_);
    if (count_ > 0) text += format(" (%.0f%%)", 100.0 * static_cast<double>(finished) / static_cast<double>(count_));
    if (skipped_ > 0) text += ", " + std::to_string(skipped_) + " skipped";
    if (const std::string r = rate(done_, elapsed); !r.empty()) {
        text += "  " + r;
        const double left = elapsed / static_cast<double>(done_) * static_cast<double>(count_ - finished);
        if (finished < count_) text += "  " + formatSeconds(left) + " left";
    }
    // Never wider than the terminal: a wrapped line can't be redrawn in place.
    const std::size_t columns = terminalColumns();
    if (text.size() >= columns) text.resize(columns > 1 ? columns - 1 : 0);
    std::cerr << "\r" << text << "\x1b[K" << std::flush;
    lineOpen_ = true;
}

void ProgressReporter::skipped(int frame) {
    const std::lock_guard lock(mutex_);
    ++skipped_;
    switch (mode_) {
        case ProgressMode::Json:
            std::cerr << nlohmann::json{{"event", "skip"}, {"frame", frame}, {"reason", "complete"}}.dump() << std::endl;
            break;
        case ProgressMode::Text:
            std::cerr << "frame " << frame << ": already complete, skipped (--resume)" << std::endl;
            break;
        case ProgressMode::Line: drawLine(false); break;
        case ProgressMode::None: break;
    }
}

void ProgressReporter::frame(int frame, const std::vector<std::string>& files, double seconds) {
    const std::lock_guard lock(mutex_);
    ++done_;
    files_ += files.size();
    if (listFiles_) {
        if (lineOpen_ && ::isatty(STDOUT_FILENO)) clearLine();
        for (const std::string& f : files) std::cout << f << "\n";
        std::cout.flush();
    }
    const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
    const std::size_t finished = done_ + skipped_;
    const double left = elapsed / static_cast<double>(done_) * static_cast<double>(count_ - finished);
    switch (mode_) {
        case ProgressMode::Json:
            std::cerr << nlohmann::json{{"event", "frame"}, {"frame", frame},    {"index", finished}, {"count", count_},
                                        {"files", files},   {"seconds", seconds}, {"eta_s", left}}
                             .dump()
                      << std::endl;
            break;
        case ProgressMode::Text:
            if (count_ > 1)
                std::cerr << "frame " << frame << " (" << finished << "/" << count_ << ") " << formatSeconds(seconds) << ", "
                          << formatSeconds(left) << " left" << std::endl;
            break;
        case ProgressMode::Line:
            if (count_ > 1) drawLine(finished == count_);
            break;
        case ProgressMode::None: break;
    }
}

void ProgressReporter::note(const std::string& text) {
    const std::lock_guard lock(mutex_);
    const bool redraw = lineOpen_;
    clearLine();
    std::cerr << text << std::endl;
    if (redraw) drawLine(true);
}

void ProgressReporter::done(const std::string& extra) {
    const std::lock_guard lock(mutex_);
    const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
    switch (mode_) {
        case ProgressMode::Json:
            std::cerr << nlohmann::json{{"event", "done"}, {"frames", done_}, {"skipped", skipped_}, {"seconds", elapsed}}.dump()
                      << std::endl;
            break;
        case ProgressMode::Text:
        case ProgressMode::Line: {
            clearLine();
            if (mode_ == ProgressMode::Text && count_ <= 1) break;   // one frame: its file list says it all
            std::string text = verb_ + " " + frames(done_);
            if (files_ != done_) text += " (" + std::to_string(files_) + (files_ == 1 ? " file)" : " files)");
            if (!listFiles_ && !pattern_.empty()) text += " to " + pattern_;
            if (skipped_ > 0) text += ", " + std::to_string(skipped_) + " skipped (already complete)";
            text += " in " + formatSeconds(elapsed);
            if (const std::string r = rate(done_, elapsed); !r.empty() && done_ > 1) text += " (" + r + ")";
            std::cerr << text << extra << std::endl;
            break;
        }
        case ProgressMode::None: break;
    }
}

}  // namespace glint::cli
