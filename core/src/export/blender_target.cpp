// glint export --target blender (docs/engines/blender.md).
#include "package.hpp"

#include "glint/error.hpp"

namespace glint::export_detail {

void writeBlenderFiles(Package&) {
    throw InputError(Diagnostic{"", "--target", "the blender target is not built yet (built: glsl, hlsl)"});
}

}  // namespace glint::export_detail
