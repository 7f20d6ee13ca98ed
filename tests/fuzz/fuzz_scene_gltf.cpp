// Fuzz harness: importScene, the shot importer (core/src/io/scene_import.cpp), on glTF
// 2.0 files: inputs starting with "glTF" are written as .glb, others as .gltf; frames
// 1-3 at 24 fps. Any input must import or give an InputError naming the file; never a
// crash, a hang or an unbounded allocation. Seeds: tests/fuzz/corpus/scene_gltf/.
#include <cstring>

#include "fuzz_file_input.hpp"
#include "glint/io/scene_import.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const bool glb = size >= 4 && std::memcmp(data, "glTF", 4) == 0;
    const auto file = glint::fuzz::writeInput(data, size, glb ? ".glb" : ".gltf");
    glint::SceneImportOptions options;
    options.firstFrame = 1;
    options.lastFrame = 3;
    glint::fuzz::expectInputErrorsOnly(file, [&] { (void)glint::importScene(file, options); });
    return 0;
}
