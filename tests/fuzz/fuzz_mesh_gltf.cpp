// Fuzz harness: loadMesh on glTF 2.0 files (the pre-scan of core/src/io/asset_scan.cpp,
// then Assimp): inputs starting with "glTF" are written as .glb, others as .gltf. Any
// input must load or give an InputError naming the file; never a crash, a hang or an
// unbounded allocation. Seeds: tests/fuzz/corpus/mesh_gltf/ (docs/security.md).
#include <cstring>

#include "fuzz_file_input.hpp"
#include "glint/io/mesh.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const bool glb = size >= 4 && std::memcmp(data, "glTF", 4) == 0;
    const auto file = glint::fuzz::writeInput(data, size, glb ? ".glb" : ".gltf");
    glint::fuzz::expectInputErrorsOnly(file, [&] { (void)glint::loadMesh(file); });
    return 0;
}
