// glint export --target godot in the real client (docs/engines/godot.md). Label engines.
#include "engine_test_support.hpp"

namespace glint {
namespace {

using namespace engines_test;

// The shots render in Glint (the reference every client is compared with).
TEST(GodotExport, GlintRendersTheShots) {
    const fs::path dir = scratch("godot_reference");
    const fs::path preset = prepareShots(dir);
    renderGlintShots(preset, dir);
    for (int f = 1; f <= kShotFrames; ++f) EXPECT_TRUE(fs::exists(glintShot(dir, f))) << glintShot(dir, f);
}

}  // namespace
}  // namespace glint
