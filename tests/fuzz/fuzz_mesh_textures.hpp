#pragma once
// Shared by the Assimp mesh harnesses (fuzz_mesh_fbx.cpp, _dae, _x, _md2, _pmx): the input
// is loaded as a mesh with the given extension, then every base colour texture the mesh
// names is read the way `glint render` reads it (readStoredImage), so that the materials'
// texture references - confined to the input's folder - and the texture reader are
// reached through each format. The folder holds a real 2 x 2 PNG `tex.png` (the seeds'
// texture) and the tiny damaged TGA `bad.tga`, which must be refused, not crash.
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_file_input.hpp"
#include "glint/io/image.hpp"
#include "glint/io/mesh.hpp"

namespace glint::fuzz {

inline void writeTextures() {
    static const bool written = [] {
        const std::vector<float> rgba = {1, 0, 0, 1, 0, 1, 0, 1, 0, 0, 1, 1, 1, 1, 1, 1};
        glint::writeImage(inputFolder() / "tex.png", 2, 2, rgba.data(), glint::ImageWriteOptions::defaultsFor(glint::ImageFormat::Png));
        // A colour-mapped TGA whose first entry is 40000 (tests/fuzz/corpus/image/regress-tga-*).
        const unsigned char tga[] = {0, 1, 1, 0x40, 0x9C, 1, 0, 24, 0, 0, 0, 0, 1, 0, 1, 0, 8, 0, 0, 0, 255, 0};
        writeNamed("bad.tga", tga, sizeof tga);
        return true;
    }();
    (void)written;
}

inline int fuzzMeshWithTextures(const std::uint8_t* data, std::size_t size, const std::string& ext) {
    writeTextures();
    const auto file = writeInput(data, size, ext);
    expectInputErrorsOnly(file, [&] {
        const MeshData mesh = loadMesh(file);
        for (const SubMesh& s : mesh.subMeshes) {
            if (s.baseColorTexture.empty()) continue;
            // A texture that cannot be read is a warning in glint render: an InputError
            // naming the texture (a file of this folder) is fine, nothing else is.
            expectInputErrorsOnly(s.baseColorTexture, [&] { (void)readStoredImage(s.baseColorTexture); });
        }
    });
    return 0;
}

}  // namespace glint::fuzz
