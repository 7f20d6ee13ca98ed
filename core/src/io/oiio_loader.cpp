// Opening glint-oiio.so on first use (io/oiio_module.hpp; docs/architecture.md).

#include <dlfcn.h>
#include <unistd.h>

#include <array>
#include <cstring>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <string>
#include <vector>

#include "glint/error.hpp"
#include "io/oiio_module.hpp"

namespace glint::oiio {

namespace {

constexpr const char* kModuleName = "glint-oiio.so";

std::filesystem::path programFolder() {
    std::array<char, 4096> buf{};
    const ssize_t n = ::readlink("/proc/self/exe", buf.data(), buf.size() - 1);
    if (n <= 0) return {};
    return std::filesystem::path(std::string(buf.data(), static_cast<std::size_t>(n))).parent_path();
}

// Where the module is looked for, in order: GLINT_OIIO_MODULE (a file), the installed
// layout next to the program (bin/../lib/glint/), then the build tree that built this
// program (GLINT_OIIO_MODULE_BUILD_PATH, set by core/CMakeLists.txt).
std::vector<std::filesystem::path> candidates() {
    if (const char* env = std::getenv("GLINT_OIIO_MODULE"); env && *env) return {env};
    std::vector<std::filesystem::path> c;
    if (const std::filesystem::path bin = programFolder(); !bin.empty()) c.push_back(bin.parent_path() / "lib" / "glint" / kModuleName);
#ifdef GLINT_OIIO_MODULE_BUILD_PATH
    c.emplace_back(GLINT_OIIO_MODULE_BUILD_PATH);
#endif
    return c;
}

struct Loaded {
    const Api* api = nullptr;
    std::string error;
};

Loaded load() {
    const std::vector<std::filesystem::path> paths = candidates();
    std::string tried;
    for (const std::filesystem::path& p : paths) {
        std::error_code ec;
        if (!std::filesystem::is_regular_file(p, ec)) {
            tried += (tried.empty() ? "" : ", ") + p.string() + " (not found)";
            continue;
        }
        // Never closed: the readers it hands out live in it.
        void* handle = ::dlopen(p.c_str(), RTLD_NOW | RTLD_LOCAL);
        if (!handle) {
            const char* why = ::dlerror();
            return {nullptr, "cannot open Glint's OpenImageIO module " + p.string() + ": " + (why ? why : "unknown error")};
        }
        using Entry = const Api* (*)();
        void* symbol = ::dlsym(handle, "glint_oiio_api");
        if (!symbol) return {nullptr, "Glint's OpenImageIO module " + p.string() + " has no glint_oiio_api"};
        Entry entry = nullptr;
        static_assert(sizeof entry == sizeof symbol);
        std::memcpy(&entry, &symbol, sizeof entry);   // POSIX: a data pointer to a function pointer
        const Api* api = entry();
        if (!api || api->version != kApiVersion)
            return {nullptr, "Glint's OpenImageIO module " + p.string() + " is of another Glint build (interface " +
                                 std::to_string(api ? api->version : 0) + ", this program needs " +
                                 std::to_string(kApiVersion) + ")"};
        return {api, {}};
    }
    return {nullptr, "cannot find Glint's OpenImageIO module (" + std::string(kModuleName) + "; tried " + tried +
                         "); set GLINT_OIIO_MODULE to its path"};
}

}  // namespace

const Api& module() {
    static const Loaded loaded = load();   // once, thread-safe
    if (!loaded.api) throw RuntimeFailure(loaded.error + " (Glint reads textures and TIFF files through it)");
    return *loaded.api;
}

}  // namespace glint::oiio
