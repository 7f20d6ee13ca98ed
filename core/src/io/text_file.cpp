// Bounded text files and safe excerpts (glint/io/text_file.hpp, docs/security.md).
#include "glint/io/text_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "glint/error.hpp"

namespace glint {

namespace {

const char* kindOf(mode_t mode) {
    if (S_ISDIR(mode)) return "it is a folder";
    if (S_ISCHR(mode)) return "it is a character device, not a file";
    if (S_ISBLK(mode)) return "it is a block device, not a file";
    if (S_ISFIFO(mode)) return "it is a FIFO (a pipe), not a file";
    if (S_ISSOCK(mode)) return "it is a socket, not a file";
    return "it is not a regular file";
}

class Descriptor {
public:
    explicit Descriptor(int fd) : fd_(fd) {}
    ~Descriptor() {
        if (fd_ >= 0) ::close(fd_);
    }
    Descriptor(const Descriptor&) = delete;
    Descriptor& operator=(const Descriptor&) = delete;
    int get() const { return fd_; }

private:
    int fd_;
};

}  // namespace

std::string readTextFile(const std::filesystem::path& path, std::uintmax_t maxBytes, const std::string& what,
                         const std::string& label) {
    const auto fail = [&](const std::string& why) { throw InputError(Diagnostic{label, "", "cannot read " + what + ": " + why}); };
    // Non-blocking: opening a FIFO for reading would wait for a writer; with O_NONBLOCK it
    // returns at once and fstat says what it is.
    int raw = -1;
    do raw = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
    while (raw < 0 && errno == EINTR);
    if (raw < 0) {
        const int err = errno;
        if (err == ENOENT) fail("no such file");
        if (err == ENOTDIR) fail("a part of the path is not a folder");
        if (err == ENXIO) fail("it is a socket or a device without a reader, not a file");
        fail(std::strerror(err));
    }
    const Descriptor fd(raw);
    struct stat st {};
    if (::fstat(fd.get(), &st) != 0) fail(std::strerror(errno));
    if (!S_ISREG(st.st_mode)) fail(kindOf(st.st_mode));
    const auto tooLarge = [&](std::uintmax_t bytes, bool atLeast) {
        throw InputError(Diagnostic{label, "", "file too large: " + std::string(atLeast ? "more than " : "") +
                                                   std::to_string(bytes) + " bytes (at most " + std::to_string(maxBytes) +
                                                   ")"});
    };
    if (static_cast<std::uintmax_t>(st.st_size) > maxBytes) tooLarge(static_cast<std::uintmax_t>(st.st_size), false);
    const int flags = ::fcntl(fd.get(), F_GETFL);
    if (flags >= 0) (void)::fcntl(fd.get(), F_SETFL, flags & ~O_NONBLOCK);
    std::string text;
    text.resize(static_cast<std::size_t>(st.st_size));
    std::size_t used = 0;
    for (;;) {
        if (used == text.size()) {
            if (used > maxBytes) tooLarge(maxBytes, true);   // it grew while being read
            text.resize(std::min<std::size_t>(static_cast<std::size_t>(maxBytes) + 1, used + 65536));
            if (used == text.size()) tooLarge(maxBytes, true);
        }
        const ssize_t n = ::read(fd.get(), text.data() + used, text.size() - used);
        if (n < 0) {
            if (errno == EINTR) continue;
            fail(std::string("read error: ") + std::strerror(errno));
        }
        if (n == 0) break;
        used += static_cast<std::size_t>(n);
    }
    if (used > maxBytes) tooLarge(maxBytes, true);
    text.resize(used);
    return text;
}

std::optional<std::size_t> jsonNestingTooDeep(std::string_view text, std::size_t maxDepth) {
    std::size_t depth = 0;
    bool inString = false;
    for (std::size_t i = 0; i < text.size(); ++i) {
        const char c = text[i];
        if (inString) {
            if (c == '\\') ++i;
            else if (c == '"') inString = false;
            continue;
        }
        switch (c) {
            case '"': inString = true; break;
            case '[':
            case '{':
                if (++depth > maxDepth) return i;
                break;
            case ']':
            case '}':
                if (depth > 0) --depth;
                break;
            default: break;
        }
    }
    return std::nullopt;
}

TextPosition textPositionOf(std::string_view text, std::size_t index) {
    const std::size_t end = std::min(index, text.size());
    TextPosition p;
    std::size_t lineStart = 0;
    for (std::size_t i = 0; i < end; ++i) {
        if (text[i] == '\n') {
            ++p.line;
            lineStart = i + 1;
        }
    }
    p.column = end - lineStart + 1;
    return p;
}

std::string excerptForMessage(std::string_view text, std::size_t maxBytes, bool keepEnd) {
    const bool cut = text.size() > maxBytes;
    const std::string_view shown = !cut ? text : keepEnd ? text.substr(text.size() - maxBytes) : text.substr(0, maxBytes);
    std::string out = cut && keepEnd ? "'..." : "'";
    for (const char ch : shown) {
        const auto c = static_cast<unsigned char>(ch);
        switch (c) {
            case '\n': out += "\\n"; break;
            case '\r': out += "\\r"; break;
            case '\t': out += "\\t"; break;
            case '\\': out += "\\\\"; break;
            case '\'': out += "\\'"; break;
            default:
                if (c >= 0x20 && c < 0x7F) {
                    out += static_cast<char>(c);
                } else {
                    static const char* const kHex = "0123456789ABCDEF";
                    out += "\\x";
                    out += kHex[c >> 4];
                    out += kHex[c & 0x0F];
                }
        }
    }
    return out + (cut && !keepEnd ? "...'" : "'");
}

std::string jsonParseErrorMessage(const std::string& what) {
    std::string m = what;
    if (const auto b = m.find("] "); m.rfind("[json.exception.", 0) == 0 && b != std::string::npos) m = m.substr(b + 2);
    if (m.rfind("parse error", 0) == 0)
        if (const auto c = m.find(": "); c != std::string::npos) m = m.substr(c + 2);
    // nlohmann ends the message with the token it read last, whole: "...; last read: '<token>'".
    static const std::string kLastRead = "; last read: '";
    if (const auto at = m.find(kLastRead); at != std::string::npos) {
        std::string token = m.substr(at + kLastRead.size());
        if (!token.empty() && token.back() == '\'') token.pop_back();
        m = m.substr(0, at) + "; last read: " + excerptForMessage(token, 32, /*keepEnd=*/true);
    } else if (m.size() > 300) {
        m = excerptForMessage(m, 300);
    }
    // Anything else nlohmann quoted from the input (an unexpected token's text) stays
    // printable: escape what is not.
    std::string out;
    for (const char ch : m) {
        const auto c = static_cast<unsigned char>(ch);
        if (c >= 0x20 && c < 0x7F) {
            out += ch;
        } else {
            static const char* const kHex = "0123456789ABCDEF";
            out += "\\x";
            out += kHex[c >> 4];
            out += kHex[c & 0x0F];
        }
    }
    return out;
}

}  // namespace glint
