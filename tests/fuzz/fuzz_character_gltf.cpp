// Fuzz harness: loadCharacter on glTF 2.0 characters (core/src/io/asset_scan.cpp's checks
// of skins, morph targets and animations, then Assimp and core/src/io/mesh_assimp.cpp),
// then what a render does with one: the rig (head, front, hair, O), the pose and the CPU
// deformation at three times, and every embedded base colour texture decoded from memory as
// the renderer decodes it (readStoredImage's in-memory variant: an InputError naming the
// file is a warning there). Inputs starting with "glTF" are written as .vrm (read as
// glTF binary, with its humanoid) when they name VRM's extension, else as .glb; others as
// .gltf. Any input must load or give an InputError naming the file; never a crash, a hang
// or an unbounded allocation. Seeds: tests/fuzz/corpus/character_gltf/ (skinned, morphing,
// animated characters written by tests/unit/character_fixture.hpp, and VRM 0.x / 1.0 copies;
// kit_embedded_png*.glb, written by tests/unit/test_fuzz_seeds.cpp: a PNG in a bufferView,
// good and damaged).
#include <cstring>
#include <memory>
#include <string_view>

#include "fuzz_file_input.hpp"
#include "glint/graph/character_rig.hpp"
#include "glint/io/character.hpp"
#include "glint/io/image.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const bool glb = size >= 4 && std::memcmp(data, "glTF", 4) == 0;
    const std::string_view bytes(reinterpret_cast<const char*>(data), size);
    const bool vrm = glb && (bytes.find("\"VRMC_vrm\"") != std::string_view::npos || bytes.find("\"VRM\"") != std::string_view::npos);
    const auto file = glint::fuzz::writeInput(data, size, vrm ? ".vrm" : glb ? ".glb" : ".gltf");
    glint::fuzz::expectInputErrorsOnly(file, [&] {
        const auto c = std::make_shared<const glint::Character>(glint::loadCharacter(file));
        const glint::CharacterRig rig(c, {}, glint::ShotClock{});
        for (const double frame : {1.0, 7.5, 30.0}) {
            const glint::MeshDeformation d = rig.deformationAt(frame, rig.modelAt(frame));
            (void)glint::deformMesh(c->mesh, c->skin, d);
        }
        for (const glint::SubMesh& s : c->mesh.subMeshes) {
            if (!s.baseColorImage) continue;
            const glint::EmbeddedImage& img = c->mesh.images.at(*s.baseColorImage);
            glint::fuzz::expectInputErrorsOnly(file, [&] { (void)glint::readStoredImage(*img.bytes, img.format, img.file, img.where); });
        }
    });
    return 0;
}
