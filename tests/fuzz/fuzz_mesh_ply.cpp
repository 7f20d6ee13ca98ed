// Fuzz harness: loadMesh on .ply files (OpenMesh behind Glint's pre-scan, core/src/io/mesh.cpp).
// Any input must load or give an InputError naming the file; never a crash, a hang or an
// unbounded allocation. Seeds: tests/fuzz/corpus/mesh_ply/ (docs/security.md).
#include "fuzz_file_input.hpp"
#include "glint/io/mesh.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const auto file = glint::fuzz::writeInput(data, size, ".ply");
    glint::fuzz::expectInputErrorsOnly(file, [&] { (void)glint::loadMesh(file); });
    return 0;
}
