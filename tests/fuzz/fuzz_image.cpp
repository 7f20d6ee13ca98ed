// Fuzz harness: readStoredImage, the image reader used for meshes' base colour textures
// (core/src/io/image.cpp): the reader is chosen by the content's magic bytes (PNG, JPEG,
// TIFF, OpenEXR, BMP, HDR; TGA by the .tga name these inputs get). Any input must read
// or give an InputError naming the file; never a crash, a hang or an allocation past the
// documented limits. Seeds: tests/fuzz/corpus/image/ (docs/security.md).
#include "fuzz_file_input.hpp"
#include "glint/io/image.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const auto file = glint::fuzz::writeInput(data, size, ".tga");
    glint::fuzz::expectInputErrorsOnly(file, [&] { (void)glint::readStoredImage(file); });
    return 0;
}
