#pragma once
// Reading the text files Glint parses itself (presets, farm plans and manifests,
// docs/security.md): bounded before they are read, and quoted safely when a message
// shows a piece of them.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace glint {

// The whole content of a regular file of at most `maxBytes` bytes. Symbolic links are
// followed; what they lead to must be a regular file: a device (a link to /dev/zero), a
// FIFO (which would block the reader for ever), a socket or a folder is refused before
// a byte is read. The file is opened once (without blocking) and checked through that
// descriptor, so the file checked is the file read; a file that grows past the limit
// while it is read is refused too. Throws InputError{label, "", "cannot read WHAT: ..."}
// (label: the path as the user gave it; `what`: "preset", "plan", ...).
std::string readTextFile(const std::filesystem::path& path, std::uintmax_t maxBytes, const std::string& what,
                         const std::string& label);

// The byte offset of the first '[' or '{' nested deeper than `maxDepth` in JSON text, if
// any: one pass that skips strings, before a parser sees the text.
std::optional<std::size_t> jsonNestingTooDeep(std::string_view text, std::size_t maxDepth);

struct TextPosition {
    std::size_t line = 1;     // 1-based
    std::size_t column = 1;   // 1-based, in bytes
};
// The line and column of byte `index` (0-based) of `text`.
TextPosition textPositionOf(std::string_view text, std::size_t index);

// A piece of input for a message: at most `maxBytes` bytes of it (its start, or with
// `keepEnd` its end), cut with "..." where it was shortened, and escaped so that it is
// printable ASCII on one line: \n, \t, \r, \\, \' and \xHH for other bytes (a raw 0xFF
// never reaches a terminal), in single quotes.
std::string excerptForMessage(std::string_view text, std::size_t maxBytes = 40, bool keepEnd = false);

// nlohmann::json's parse error text for a message: the "[json.exception.parse_error.N]
// parse error at line L, column C: " prefix removed (the caller names the place), and the
// "last read: '...'" token, which can be a whole megabyte string, shortened to its last
// bytes and escaped (excerptForMessage).
std::string jsonParseErrorMessage(const std::string& what);

}  // namespace glint
