// Fuzz harness: reading a bake or render manifest as glint farm verify does
// (app/glint/farm_manifest.cpp: readBakeManifest). Any input must be read or give an
// InputError naming the file; never a crash, a hang or an allocation beyond the file's
// size warrants. Seeds: tests/fuzz/corpus/farm_manifest/, made by
// tests/unit/test_fuzz_seeds.cpp.
#include "farm_manifest.hpp"
#include "fuzz_file_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const auto file = glint::fuzz::writeInput(data, size, ".json");
    glint::fuzz::expectInputErrorsOnly(file, [&] { (void)glint::cli::readBakeManifest(file); });
    return 0;
}
