// glint export --target godot (docs/engines/godot.md).
#include "package.hpp"

#include "glint/error.hpp"

namespace glint::export_detail {

void writeGodotFiles(Package&) {
    throw InputError(Diagnostic{"", "--target", "the godot target is not built yet (built: glsl, hlsl)"});
}

}  // namespace glint::export_detail
