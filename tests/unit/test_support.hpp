#pragma once
// Helpers shared by the unit tests: paths to test data and the design's reference values.

#include <pty.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <glm/vec3.hpp>
#include <nlohmann/json.hpp>

namespace glint::test {

inline std::filesystem::path dataDir() { return GLINT_TEST_DATA_DIR; }
inline std::filesystem::path resourceDir() { return GLINT_RESOURCE_DIR; }
inline std::filesystem::path sourceResourceDir() { return GLINT_SOURCE_RESOURCE_DIR; }

// The reference values of DESIGN.md sections 1 and 2 (a copy of shared/test-vectors.json).
inline const nlohmann::json& designVectors() {
    static const nlohmann::json j = [] {
        std::ifstream in(dataDir() / "design-test-vectors.json");
        return nlohmann::json::parse(in);
    }();
    return j;
}

inline glm::dvec3 vec3(const nlohmann::json& a) {
    return {a.at(0).get<double>(), a.at(1).get<double>(), a.at(2).get<double>()};
}

// A fresh, empty folder under the build tree's test folder.
inline std::filesystem::path scratchDir(const std::string& name) {
    auto p = std::filesystem::path(GLINT_SCRATCH_DIR) / name;
    std::filesystem::remove_all(p);
    std::filesystem::create_directories(p);
    return p;
}

// A file's bytes, and a file made of bytes (truncating it).
inline std::string readFileBytes(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
inline void writeFileBytes(const std::filesystem::path& p, const std::string& bytes) {
    std::ofstream(p, std::ios::binary | std::ios::trunc) << bytes;
}

struct CliRun {
    int code = -1;
    std::string output;   // stdout and stderr together
};

// Runs a shell command line; its exit code (-1 if it didn't exit) and its output.
inline CliRun runCommand(const std::string& commandLine) {
    std::string cmd = commandLine + " 2>&1";
#if defined(__SANITIZE_ADDRESS__)
    // Under the sanitizer pass, LeakSanitizer (GCC 12's, glibc 2.36) can crash at exit in
    // its TLS scan of a glint process that opened the OpenImageIO module (a garbage DTLS
    // entry: "Tracer caught signal 11"), depending on the build's layout. Runs that name a
    // TIFF file skip the leak check only; ASan's and UBSan's checks stay on.
    if (commandLine.find(".tif") != std::string::npos)
        cmd = "export ASAN_OPTIONS=detect_leaks=0:abort_on_error=1; " + cmd;
#endif
    CliRun r;
    FILE* pipe = ::popen(cmd.c_str(), "r");
    if (!pipe) return r;
    char buf[4096];
    std::size_t n = 0;
    while ((n = std::fread(buf, 1, sizeof buf, pipe)) > 0) r.output.append(buf, n);
    const int status = ::pclose(pipe);
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return r;
}

// Runs a shell command line with stdout and stderr on a pseudo-terminal, as a person at
// a terminal runs it (isatty is true for both); everything it wrote, as the terminal got it.
inline CliRun runOnTerminal(const std::string& commandLine) {
    CliRun r;
    int master = -1;
    winsize ws{};
    ws.ws_col = 160;
    ws.ws_row = 40;
    const pid_t pid = ::forkpty(&master, nullptr, nullptr, &ws);
    if (pid < 0) return r;
    if (pid == 0) {
        ::execl("/bin/sh", "sh", "-c", commandLine.c_str(), static_cast<char*>(nullptr));
        ::_exit(127);
    }
    char buf[4096];
    for (;;) {
        const ssize_t n = ::read(master, buf, sizeof buf);
        if (n <= 0) break;   // EIO once the child has closed the terminal
        r.output.append(buf, static_cast<std::size_t>(n));
    }
    ::close(master);
    int status = 0;
    ::waitpid(pid, &status, 0);
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return r;
}

// Starts `commandLine` in the background (output discarded), kills it with SIGKILL after
// `micros` microseconds, and waits until it is gone.
inline void runThenKill(const std::string& commandLine, unsigned micros) {
    FILE* pipe = ::popen((commandLine + " >/dev/null 2>&1 & echo $!").c_str(), "r");
    if (!pipe) return;
    int pid = 0;
    const bool started = std::fscanf(pipe, "%d", &pid) == 1;
    ::pclose(pipe);
    if (!started || pid <= 0) return;
    ::usleep(micros);
    ::kill(pid, SIGKILL);
    for (int i = 0; i < 500 && ::kill(pid, 0) == 0; ++i) ::usleep(10000);
}

}  // namespace glint::test
