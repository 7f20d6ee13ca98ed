// Fuzz harness: the material library an OBJ names with `mtllib` (the input), read by
// loadMesh of a fixed OBJ triangle that uses it (core/src/io/mesh.cpp: the mtllib is
// confined to the OBJ's folder and checked as a file, then OpenMesh parses it, its
// map_Kd textures included). Any input must load or give an InputError naming a file of
// the input's folder. Seeds: tests/fuzz/corpus/mesh_mtl/, made by
// tests/unit/test_fuzz_seeds.cpp (docs/security.md).
#include <string>

#include "fuzz_mesh_textures.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const std::filesystem::path obj = [] {
        glint::fuzz::writeTextures();
        const std::string text = "mtllib input.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\n"
                                 "usemtl hair\nf 1/1 2/2 3/3\n";
        return glint::fuzz::writeNamed("triangle.obj", text.data(), text.size());
    }();
    const auto mtl = glint::fuzz::writeInput(data, size, ".mtl");
    glint::fuzz::expectInputErrorsOnly(mtl, [&] { (void)glint::loadMesh(obj); });
    return 0;
}
