// Fuzz harness: reading a farm plan as glint farm submit and verify do (app/glint/
// farm_plan.cpp: readPlan, then checkPlanCommands - a plan may run only Glint's own
// commands with options Glint knows). Any input must be read or give an InputError
// naming the file; never a crash, a hang or an allocation beyond the file's size
// warrants. The seeds' commands name /opt/glint/bin/glint, taken here as "this Glint".
// Seeds: tests/fuzz/corpus/farm_plan/, made by tests/unit/test_fuzz_seeds.cpp.
#include "farm_plan.hpp"
#include "fuzz_file_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const auto file = glint::fuzz::writeInput(data, size, ".json");
    glint::fuzz::expectInputErrorsOnly(file, [&] {
        const glint::cli::Plan plan = glint::cli::readPlan(file.string());
        glint::cli::checkPlanCommands(plan, "/opt/glint/bin/glint");
    });
    return 0;
}
