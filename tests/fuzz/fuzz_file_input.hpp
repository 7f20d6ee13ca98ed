#pragma once
// Shared by the file-reading fuzz harnesses (fuzz_mesh_*.cpp, fuzz_scene_gltf.cpp,
// fuzz_image.cpp): the loaders read files, so each input is written to a file of this
// process first; every failure must be an InputError naming that file (docs/security.md).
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

// `data` as the file <temp>/glint-fuzz-<pid>/input<ext> (the same path every call).
inline std::filesystem::path writeInput(const std::uint8_t* data, std::size_t size, const std::string& ext) {
    static const std::filesystem::path dir = [] {
        auto d = std::filesystem::temp_directory_path() / ("glint-fuzz-" + std::to_string(::getpid()));
        std::filesystem::create_directories(d);
        return d;
    }();
    const std::filesystem::path p = dir / ("input" + ext);
    std::ofstream out(p, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    out.close();
    if (!out) std::abort();
    return p;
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
