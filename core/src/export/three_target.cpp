// glint export --target three (docs/engines/three.md).
#include "package.hpp"

#include "glint/error.hpp"

namespace glint::export_detail {

void writeThreeFiles(Package&) {
    throw InputError(Diagnostic{"", "--target", "the three target is not built yet (built: glsl, hlsl)"});
}

}  // namespace glint::export_detail
