// Fuzz harness: loadMesh on Collada files (core/src/io/mesh_assimp.cpp: the content check,
// then Assimp in its confined I/O, on its large stack), then every base colour texture
// the materials name, read as glint render reads it (fuzz_mesh_textures.hpp). Any input
// must load or give an InputError naming the file; never a crash, a hang or an allocation
// beyond the file's size warrants. Seeds: tests/fuzz/corpus/mesh_dae/, made by
// tests/unit/test_fuzz_seeds.cpp (docs/security.md).
#include "fuzz_mesh_textures.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    return glint::fuzz::fuzzMeshWithTextures(data, size, ".dae");
}
