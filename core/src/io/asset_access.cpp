// Confinement of the files an asset refers to (core/include/glint/io/asset_access.hpp,
// docs/security.md).

#include "glint/io/asset_access.hpp"

#include <algorithm>
#include <cctype>
#include <system_error>

#include "asset_scan.hpp"
#include "glint/error.hpp"

namespace glint {

std::string detail::quotedForMessage(std::string_view text, std::size_t maxLength) {
    std::string out(text.substr(0, maxLength));
    for (char& c : out)
        if (!std::isprint(static_cast<unsigned char>(c))) c = '?';
    return "'" + out + (text.size() > maxLength ? "...'" : "'");
}

namespace {

namespace fs = std::filesystem;

std::string shownRef(std::string_view s) { return detail::quotedForMessage(s, 120); }

// The canonical form of an existing folder, or nothing.
std::optional<fs::path> canonicalFolder(const fs::path& dir) {
    std::error_code ec;
    fs::path c = fs::canonical(dir.empty() ? fs::path(".") : dir, ec);
    if (ec || !fs::is_directory(c, ec)) return std::nullopt;
    return c;
}

bool inside(const fs::path& canonicalFile, const fs::path& canonicalDir) {
    const fs::path rel = canonicalFile.lexically_relative(canonicalDir);
    if (rel.empty()) return false;
    const auto first = rel.begin();
    return first != rel.end() && *first != ".." && !rel.is_absolute();
}

std::string kindOf(const fs::file_status& s) {
    switch (s.type()) {
        case fs::file_type::directory: return "a folder";
        case fs::file_type::block: return "a block device";
        case fs::file_type::character: return "a character device";
        case fs::file_type::fifo: return "a FIFO";
        case fs::file_type::socket: return "a socket";
        default: return "a special file";
    }
}

const char* const kHint = " (an asset may name only regular files inside its own folder; --asset-path DIR allows another)";

// Shared by both checks: `candidate` is what would be opened; `allowAssetFolder` is false
// for absolute references, which only a named folder admits.
std::optional<std::string> checkCandidate(const fs::path& assetFile, const fs::path& candidate, std::string_view shown,
                                          const AssetAccess& access, bool allowAssetFolder, fs::path* resolved) {
    std::error_code ec;
    const fs::file_status st = fs::status(candidate, ec);
    if (!fs::exists(st)) return "refers to " + shownRef(shown) + ", which does not exist";
    const fs::path real = fs::canonical(candidate, ec);
    if (ec) return "refers to " + shownRef(shown) + ", which cannot be resolved: " + ec.message();
    bool allowed = false;
    if (allowAssetFolder) {
        if (const auto home = canonicalFolder(assetFile.parent_path())) allowed = inside(real, *home);
    }
    for (const fs::path& extra : access.extraFolders) {
        if (allowed) break;
        if (const auto dir = canonicalFolder(extra)) allowed = inside(real, *dir);
    }
    if (!allowed) {
        if (!allowAssetFolder) {
            const auto home = canonicalFolder(assetFile.parent_path());
            if (home && inside(real, *home))
                return "refers to the absolute path " + shownRef(shown) +
                       ", which lies in the asset's own folder but is absolute: an asset may name an absolute path "
                       "only inside a folder named with --asset-path DIR; write it relative to the asset (" +
                       shownRef(real.lexically_relative(*home).generic_string()) + ") or name its folder with --asset-path";
            return "refers to the absolute path " + shownRef(shown) + ", outside the folders assets may read" + kHint;
        }
        return "refers to " + shownRef(shown) + ", which lies outside the asset's folder" + std::string(kHint);
    }
    const fs::file_status realStatus = fs::status(real, ec);
    if (!fs::is_regular_file(realStatus)) return "refers to " + shownRef(shown) + ", which is " + kindOf(realStatus) + kHint;
    if (resolved != nullptr) *resolved = real;
    return std::nullopt;
}

}  // namespace

std::optional<std::string> checkAssetReference(const fs::path& assetFile, std::string_view reference,
                                               const AssetAccess& access, fs::path& resolved) {
    if (reference.empty()) return std::string("has an empty file reference");
    if (reference.find('\0') != std::string_view::npos) return "refers to " + shownRef(reference) + ", which contains a NUL byte";
    std::string ref(reference);
    std::replace(ref.begin(), ref.end(), '\\', '/');
    // scheme ":" — a URL; a single letter before ':' is a Windows drive (an absolute path).
    const auto colon = ref.find(':');
    bool windowsAbsolute = false;
    if (colon != std::string::npos && colon > 0) {
        const bool scheme = std::isalpha(static_cast<unsigned char>(ref[0])) &&
                            std::all_of(ref.begin(), ref.begin() + static_cast<std::ptrdiff_t>(colon), [](char c) {
                                return std::isalnum(static_cast<unsigned char>(c)) || c == '+' || c == '-' || c == '.';
                            });
        if (scheme && colon == 1) windowsAbsolute = true;
        else if (scheme) return "refers to the URL " + shownRef(reference) + "; Glint reads no URLs" + std::string(kHint);
    }
    const fs::path p(ref);
    if (windowsAbsolute || p.is_absolute() || ref.front() == '/') {
        if (windowsAbsolute)
            return "refers to the absolute path " + shownRef(reference) + ", outside the folders assets may read" + kHint;
        return checkCandidate(assetFile, p, reference, access, false, &resolved);
    }
    return checkCandidate(assetFile, (assetFile.parent_path() / p).lexically_normal(), reference, access, true, &resolved);
}

std::optional<std::string> checkAssetOpen(const fs::path& assetFile, const fs::path& path, const AssetAccess& access) {
    std::error_code ec;
    const fs::path real = fs::weakly_canonical(path, ec);
    const fs::path self = fs::weakly_canonical(assetFile, ec);
    if (!real.empty() && real == self) return std::nullopt;
    return checkCandidate(assetFile, path, path.string(), access, true, nullptr);
}

AssetAccess assetAccessFromFolders(const std::vector<std::string>& folders, const std::string& option) {
    AssetAccess access;
    for (const std::string& f : folders) {
        std::error_code ec;
        if (!fs::is_directory(f, ec))
            throw InputError(Diagnostic{"", option, shownRef(f) + " is not a folder"});
        access.extraFolders.emplace_back(f);
    }
    return access;
}

fs::path resolveAssetReference(const fs::path& assetFile, std::string_view reference, const AssetAccess& access,
                               const std::string& where) {
    fs::path resolved;
    if (auto why = checkAssetReference(assetFile, reference, access, resolved))
        throw InputError(Diagnostic{assetFile.string(), where, std::move(*why)});
    return resolved;
}

std::uintmax_t checkedAssetFileSize(const fs::path& file) {
    const auto fail = [&](std::string message) { throw InputError(Diagnostic{file.string(), "", std::move(message)}); };
    std::error_code ec;
    const fs::file_status st = fs::status(file, ec);
    if (!fs::exists(st)) fail("file not found");
    if (!fs::is_regular_file(st)) fail("not a regular file (" + kindOf(st) + ")");
    const std::uintmax_t size = fs::file_size(file, ec);
    if (ec) fail("cannot read the file size: " + ec.message());
    if (size == 0) fail("the file is empty");
    if (size > asset_limits::kMaxFileBytes)
        fail("the file has " + std::to_string(size) + " bytes, more than the " +
             std::to_string(asset_limits::kMaxFileBytes >> 20) + " MiB Glint reads from an asset");
    return size;
}

}  // namespace glint
