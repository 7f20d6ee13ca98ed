#pragma once
// Writing files so that a reader never sees a partial one (docs/security.md, "Output
// files and interrupted runs"): the bytes go to a temporary name in the destination
// folder, every write() and close() is checked, and only a complete file is renamed
// into place. A full disk, a quota or an I/O error fails the call with the path named,
// and nothing is left behind under the final name or the temporary one.

#include <filesystem>
#include <string>
#include <string_view>

namespace glint {

// A temporary path beside `finalPath`, unique to this process and call
// ("dir/.name.tmp-PID-N.ext"); removeStaleBakeTemporaries recognises the pattern.
std::filesystem::path temporarySibling(const std::filesystem::path& finalPath);

// Moves `tmp` onto `finalPath` (atomic on one file system); removes tmp and throws
// RuntimeFailure on failure.
void commitTemporary(const std::filesystem::path& tmp, const std::filesystem::path& finalPath);

struct AtomicWriteOptions {
    // Flush the data to the device before the rename (fsync): the file survives a power
    // loss, at about 1-2 ms per file on a local disk. Presets use it; images don't
    // (a killed process never leaves a partial image either way).
    bool durable = false;
};

// Writes `bytes` to `path` through a temporary sibling. Throws RuntimeFailure
// ("cannot write PATH: No space left on device") when any step fails.
void writeFileAtomically(const std::filesystem::path& path, std::string_view bytes,
                         const AtomicWriteOptions& options = {});

// Writes `bytes` to an already open descriptor, retrying short writes and EINTR.
// Returns 0 or the errno of the failure.
int writeAll(int fd, const void* data, std::size_t size);

}  // namespace glint
