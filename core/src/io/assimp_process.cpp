// Assimp's mesh import in a child process (assimp_process.hpp).
#include "io/assimp_process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <new>
#include <string>

#include "glint/error.hpp"
#include "glint/io/file.hpp"
#include "io/character_message.hpp"

#if defined(__SANITIZE_ADDRESS__)
#define GLINT_UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define GLINT_UNDER_ASAN 1
#endif
#endif

namespace glint::detail {

namespace {

// ---- the pipe's message: 'M' and a character (io/character_message.hpp), or 'E' and
// diagnostics, or 'A' (out of memory) --------------------------------------------------

std::string characterAnswer(const Character& c) {
    MessageWriter w;
    w.bytes = "M";
    writeCharacter(w, c);
    return w.bytes;
}

std::string errorMessage(const std::vector<Diagnostic>& diagnostics) {
    MessageWriter w;
    w.bytes = "E";
    w.u64(diagnostics.size());
    for (const Diagnostic& d : diagnostics) {
        w.str(d.file);
        w.str(d.where);
        w.str(d.message);
        w.u64(d.more);
    }
    return w.bytes;
}

// The child's side: run `read`, write its answer, end without running the parent's exit
// handlers (_exit: no static destructors, no leak check of memory the parent owns).
[[noreturn]] void child(int fd, const ChildLimits& limits, const std::function<Character()>& read) {
    // Nothing reaches the user's terminal from here: the parent says what happened.
    const int null = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
    if (null >= 0) {
        (void)::dup2(null, STDERR_FILENO);
        (void)::dup2(null, STDOUT_FILENO);
    }
    // A crash ends this process with its signal, for the parent to report: not through a
    // handler the host installed (a fuzzer's or a sanitizer's would write a crash report
    // of its own for what is the file's error).
    for (const int s : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT}) (void)::signal(s, SIG_DFL);
    rlimit cpu{};
    cpu.rlim_cur = static_cast<rlim_t>(limits.cpuSeconds);
    cpu.rlim_max = cpu.rlim_cur + 5;
    (void)::setrlimit(RLIMIT_CPU, &cpu);
#if !defined(GLINT_UNDER_ASAN)
    // What the process has mapped already (inherited from the parent), plus the allowance.
    std::uint64_t pages = 0;
    std::ifstream statm("/proc/self/statm");
    statm >> pages;
    const std::uint64_t have = pages * static_cast<std::uint64_t>(::sysconf(_SC_PAGESIZE));
    rlimit as{};
    as.rlim_cur = as.rlim_max = static_cast<rlim_t>(have + limits.extraAddressBytes);
    (void)::setrlimit(RLIMIT_AS, &as);
#endif
    std::string message;
    try {
        message = characterAnswer(read());
    } catch (const InputError& e) {
        message = errorMessage(e.diagnostics());
    } catch (const std::bad_alloc&) {
        message = "A";
    } catch (const std::exception& e) {
        message = errorMessage({Diagnostic{"", "", std::string("cannot read the mesh (Assimp: ") + e.what() + ")"}});
    } catch (...) {
        message = errorMessage({Diagnostic{"", "", "cannot read the mesh (Assimp failed on it)"}});
    }
    const int err = writeAll(fd, message.data(), message.size());
    ::close(fd);
    ::_exit(err == 0 ? 0 : 3);
}

std::string signalName(int s) {
    switch (s) {
        case SIGSEGV: return "SIGSEGV, a bad memory access";
        case SIGBUS: return "SIGBUS, a bad memory access";
        case SIGABRT: return "SIGABRT, an abort";
        case SIGFPE: return "SIGFPE, an arithmetic fault";
        case SIGILL: return "SIGILL";
        case SIGXCPU: return "SIGXCPU: it took longer than its CPU time limit";
        case SIGKILL: return "SIGKILL";
        default: return "signal " + std::to_string(s);
    }
}

}  // namespace

ChildLimits assimpChildLimits(std::uintmax_t fileBytes) {
    ChildLimits l;
    l.cpuSeconds = 60.0 + static_cast<double>(fileBytes >> 20);
    l.extraAddressBytes = std::max<std::uint64_t>(std::uint64_t{2} << 30, std::uint64_t{32} * fileBytes);
    return l;
}

Character readCharacterInChildProcess(const std::filesystem::path& file, const ChildLimits& limits,
                                      const std::function<Character()>& read) {
    const auto fail = [&](const std::string& why) { throw InputError(Diagnostic{file.string(), "", why}); };
    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0)
        throw RuntimeFailure("cannot read " + file.string() + ": no pipe for its reading process: " + std::strerror(errno));
    const pid_t pid = ::fork();
    if (pid < 0) {
        const int err = errno;
        ::close(fds[0]), ::close(fds[1]);
        throw RuntimeFailure("cannot read " + file.string() + ": cannot start its reading process: " + std::strerror(err));
    }
    if (pid == 0) {
        ::close(fds[0]);
        child(fds[1], limits, read);
    }
    ::close(fds[1]);
    // The answer is at most what the child may hold: a longer one is not read on (the
    // child, blocked on a full pipe, is ended).
    std::string answer;
    bool tooLong = false;
    char buf[65536];
    for (;;) {
        const ssize_t n = ::read(fds[0], buf, sizeof buf);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) break;
        if (static_cast<std::uint64_t>(n) > limits.extraAddressBytes - std::min<std::uint64_t>(answer.size(), limits.extraAddressBytes)) {
            tooLong = true;
            ::kill(pid, SIGKILL);
            break;
        }
        answer.append(buf, static_cast<std::size_t>(n));
    }
    ::close(fds[0]);
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    if (tooLong)
        fail("Assimp's reader gave an answer longer than its reading process may hold (" +
             std::to_string(limits.extraAddressBytes >> 20) + " MiB): a damaged or hostile file");
    const bool exited = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    if (WIFSIGNALED(status))
        fail("Assimp's reader crashed on it (" + signalName(WTERMSIG(status)) +
             "): a damaged or hostile file (Glint reads these formats in a process of their own, docs/meshes.md)");
    if (!exited || answer.empty())
        fail("Assimp's reader ended without an answer (exit status " + std::to_string(WEXITSTATUS(status)) +
             "): a damaged or hostile file");
    if (answer[0] == 'A')
        fail("the file announces more data than its reading process may hold (" +
             std::to_string(limits.extraAddressBytes >> 20) + " MiB, docs/meshes.md)");
    MessageReader r(answer, 1);   // after the message's tag
    if (answer[0] == 'E') {
        const std::uint64_t count = r.count(4 * 8);
        std::vector<Diagnostic> diagnostics(count <= 1000 ? count : 0);
        for (Diagnostic& d : diagnostics) {
            d.file = r.str();
            d.where = r.str();
            d.message = r.str();
            d.more = r.u64();
            if (d.file.empty()) d.file = file.string();
        }
        if (!r.ok() || diagnostics.empty()) fail("Assimp's reader gave a damaged answer");
        throw InputError(std::move(diagnostics));
    }
    if (answer[0] != 'M') fail("Assimp's reader gave a damaged answer");
    Character c;
    if (const std::string why = readCharacter(r, c); !why.empty())
        fail("what Assimp's reader read from it does not hold together (" + why + "): a damaged or hostile file");
    c.file = file;
    return c;
}

}  // namespace glint::detail
