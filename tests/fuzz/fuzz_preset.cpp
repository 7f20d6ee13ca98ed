// Fuzz harness: the preset reader and validation, the same entry as `glint validate`
// (validatePresetText: bounded parsing, loading, evaluation over the frame range).
// Any input must come back as a list of diagnostics — never a crash, a hang, an
// exception other than the documented ones, or an unbounded allocation.
// Seeds: tests/fuzz/corpus/preset/, dictionary: tests/fuzz/preset.dict (docs/security.md).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include "glint/graph/preset.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    const auto problems = glint::validatePresetText(text, "fuzz.json");
    for (const auto& d : problems) {
        // Every problem names the file it is about (a "... and N more" entry says how many).
        if (d.file != "fuzz.json" || (d.message.empty() && d.more == 0)) {
            std::fprintf(stderr, "diagnostic without file or message: %s\n", d.format().c_str());
            std::abort();
        }
    }
    return 0;
}
