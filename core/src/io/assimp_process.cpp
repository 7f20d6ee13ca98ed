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

#if defined(__SANITIZE_ADDRESS__)
#define GLINT_UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define GLINT_UNDER_ASAN 1
#endif
#endif

namespace glint::detail {

namespace {

// Every field of MeshData goes through the pipe: a field added to it must be added here
// (the check below fails to compile until it is).
static_assert(sizeof(MeshData) == 6 * sizeof(std::vector<int>),
              "MeshData changed: carry its new fields through the Assimp reading process (assimp_process.cpp)");

// ---- the pipe's message: 'M' and a mesh, or 'E' and diagnostics --------------------------

class Writer {
public:
    std::string bytes;
    void u64(std::uint64_t v) { bytes.append(reinterpret_cast<const char*>(&v), 8); }
    void str(const std::string& s) {
        u64(s.size());
        bytes += s;
    }
    template <class T>
    void array(const std::vector<T>& v) {
        u64(v.size());
        if (!v.empty()) bytes.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
    }
};

class Reader {
public:
    explicit Reader(const std::string& b) : b_(b) {}
    bool ok() const { return ok_; }
    std::uint64_t u64() {
        std::uint64_t v = 0;
        if (!take(8)) return 0;
        std::memcpy(&v, b_.data() + at_ - 8, 8);
        return v;
    }
    std::string str() {
        const std::uint64_t n = u64();
        if (!take(n)) return {};
        return b_.substr(at_ - n, n);
    }
    template <class T>
    std::vector<T> array() {
        const std::uint64_t n = u64();
        if (n > (b_.size() - at_) / sizeof(T) || !take(n * sizeof(T))) {
            ok_ = false;
            return {};
        }
        std::vector<T> v(n);
        if (n > 0) std::memcpy(v.data(), b_.data() + at_ - n * sizeof(T), n * sizeof(T));
        return v;
    }

private:
    bool take(std::uint64_t n) {
        if (!ok_ || n > b_.size() - at_) return ok_ = false;
        at_ += n;
        return true;
    }
    const std::string& b_;
    std::size_t at_ = 1;   // after the message's tag
    bool ok_ = true;
};

std::string meshMessage(const MeshData& m) {
    Writer w;
    w.bytes = "M";
    w.array(m.positions);
    w.array(m.normals);
    w.array(m.uvs);
    w.array(m.triangles);
    w.u64(m.subMeshes.size());
    for (const SubMesh& s : m.subMeshes) {
        w.str(s.name);
        w.u64(s.firstTriangle);
        w.u64(s.triangleCount);
        w.str(s.material);
        w.str(s.baseColorTexture);
    }
    w.u64(m.warnings.size());
    for (const std::string& s : m.warnings) w.str(s);
    return w.bytes;
}

std::string errorMessage(const std::vector<Diagnostic>& diagnostics) {
    Writer w;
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
[[noreturn]] void child(int fd, const ChildLimits& limits, const std::function<MeshData()>& read) {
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
        message = meshMessage(read());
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

MeshData readMeshInChildProcess(const std::filesystem::path& file, const ChildLimits& limits,
                                const std::function<MeshData()>& read) {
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
    std::string answer;
    char buf[65536];
    for (;;) {
        const ssize_t n = ::read(fds[0], buf, sizeof buf);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) break;
        answer.append(buf, static_cast<std::size_t>(n));
    }
    ::close(fds[0]);
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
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
    Reader r(answer);
    if (answer[0] == 'E') {
        std::vector<Diagnostic> diagnostics(r.u64());
        if (diagnostics.size() > 1000) diagnostics.clear();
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
    MeshData m;
    m.positions = r.array<glm::vec3>();
    m.normals = r.array<glm::vec3>();
    m.uvs = r.array<glm::vec2>();
    m.triangles = r.array<glm::uvec3>();
    const std::uint64_t subs = r.u64();
    for (std::uint64_t i = 0; r.ok() && i < subs; ++i) {
        SubMesh s;
        s.name = r.str();
        s.firstTriangle = r.u64();
        s.triangleCount = r.u64();
        s.material = r.str();
        s.baseColorTexture = r.str();
        m.subMeshes.push_back(std::move(s));
    }
    const std::uint64_t warnings = r.u64();
    for (std::uint64_t i = 0; r.ok() && i < warnings; ++i) m.warnings.push_back(r.str());
    if (!r.ok() || answer[0] != 'M') fail("Assimp's reader gave a damaged answer");
    return m;
}

}  // namespace glint::detail
