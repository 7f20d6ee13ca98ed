#pragma once
// Shared by the file-reading fuzz harnesses (fuzz_mesh_*.cpp, fuzz_scene_gltf.cpp,
// fuzz_image.cpp, fuzz_farm_*.cpp): the loaders read files, so each input is written to a
// file of this process first; every failure must be an InputError naming that file, or a
// file beside it (docs/security.md).
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>

#include "glint/error.hpp"

namespace glint::fuzz {

// The folder of this process's inputs: <temp>/glint-fuzz-<pid>.
inline const std::filesystem::path& inputFolder() {
    static const std::filesystem::path dir = [] {
        auto d = std::filesystem::temp_directory_path() / ("glint-fuzz-" + std::to_string(::getpid()));
        std::filesystem::create_directories(d);
        return d;
    }();
    return dir;
}

// `size` bytes as the file `name` of inputFolder().
inline std::filesystem::path writeNamed(const std::string& name, const void* data, std::size_t size) {
    const std::filesystem::path p = inputFolder() / name;
    std::ofstream out(p, std::ios::binary | std::ios::trunc);
    out.write(static_cast<const char*>(data), static_cast<std::streamsize>(size));
    out.close();
    if (!out) std::abort();
    return p;
}

// `data` as the file <temp>/glint-fuzz-<pid>/input<ext> (the same path every call).
inline std::filesystem::path writeInput(const std::uint8_t* data, std::size_t size, const std::string& ext) {
    return writeNamed("input" + ext, data, size);
}

// Runs `read`; an InputError must name `file` and say something, anything else thrown
// is a bug (aborts, so libFuzzer keeps the input).
template <class Fn>
void expectInputErrorsOnly(const std::filesystem::path& file, Fn read) {
    try {
        read();
    } catch (const InputError& e) {
        if (e.diagnostics().empty() || e.diagnostics().front().message.empty()) {
            std::fprintf(stderr, "InputError without a message: %s\n", e.what());
            std::abort();
        }
        const std::string& named = e.diagnostics().front().file;
        if (named.empty() || (named != file.string() && named.find("glint-fuzz-") == std::string::npos)) {
            std::fprintf(stderr, "InputError that names no input file: %s\n", e.what());
            std::abort();
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "unexpected exception: %s\n", e.what());
        std::abort();
    }
}

}  // namespace glint::fuzz
