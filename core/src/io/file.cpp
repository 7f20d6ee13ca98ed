#include "glint/io/file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <system_error>

#include "glint/error.hpp"

namespace glint {

std::filesystem::path temporarySibling(const std::filesystem::path& finalPath) {
    static std::atomic<unsigned> counter{0};
    const std::string name = "." + finalPath.stem().string() + ".tmp-" + std::to_string(::getpid()) + "-" +
                             std::to_string(counter.fetch_add(1)) + finalPath.extension().string();
    return finalPath.parent_path() / name;
}

void commitTemporary(const std::filesystem::path& tmp, const std::filesystem::path& finalPath) {
    std::error_code ec;
    std::filesystem::rename(tmp, finalPath, ec);
    if (ec) {
        std::filesystem::remove(tmp, ec);
        throw RuntimeFailure("cannot move " + tmp.string() + " to " + finalPath.string() + ": " + ec.message());
    }
}

int writeAll(int fd, const void* data, std::size_t size) {
    const char* p = static_cast<const char*>(data);
    while (size > 0) {
        const ssize_t n = ::write(fd, p, size);
        if (n < 0) {
            if (errno == EINTR) continue;
            return errno;
        }
        if (n == 0) return EIO;
        p += n;
        size -= static_cast<std::size_t>(n);
    }
    return 0;
}

void writeFileAtomically(const std::filesystem::path& path, std::string_view bytes, const AtomicWriteOptions& options) {
    const std::filesystem::path tmp = temporarySibling(path);
    const auto fail = [&](int err) {
        std::error_code ec;
        std::filesystem::remove(tmp, ec);
        throw RuntimeFailure("cannot write " + path.string() + ": " + std::strerror(err));
    };
    int fd = -1;
    do fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    while (fd < 0 && errno == EINTR);
    if (fd < 0) {
        const int err = errno;
        throw RuntimeFailure("cannot write " + path.string() + ": " + std::strerror(err));
    }
    int err = writeAll(fd, bytes.data(), bytes.size());
    if (err == 0 && options.durable && ::fsync(fd) != 0) err = errno;
    if (::close(fd) != 0 && err == 0 && errno != EINTR) err = errno;
    if (err != 0) fail(err);
    commitTemporary(tmp, path);
}

}  // namespace glint
