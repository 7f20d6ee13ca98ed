// glint export --target three (docs/engines/three.md): an ES module for three.js with a
// ShaderMaterial (GLSL3) whose fragment shader is Glint's rule and lookup, and a loader.
// The module's code and its shaders' own parts are in templates/three/ (module.mjs, then
// baked.mjs or no_cubes.mjs; vertex.glsl, webgl2_prelude.glsl, direct_main.glsl,
// baked_main.glsl); this file puts the package's constants and the one source among them.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "glint/bake/baker.hpp"
#include "glint/error.hpp"
#include "glint/io/image.hpp"
#include "glint/math/cube.hpp"
#include "package.hpp"
#include "rule/rule_glsl.hpp"
#include "templates.hpp"

namespace glint::export_detail {

namespace {

// Text inside a JavaScript template literal.
std::string jsTemplate(const std::string& text) {
    std::string out;
    out.reserve(text.size() + 16);
    for (std::size_t i = 0; i < text.size(); ++i) {
        const char c = text[i];
        if (c == '\\' || c == '`') out += '\\';
        if (c == '$' && i + 1 < text.size() && text[i + 1] == '{') out += '\\';
        out += c;
    }
    return out;
}

std::string defines(const Package& pkg) {
    std::ostringstream s;
    s << "#define GLINT_LAYERS " << pkg.layerCount() << "\n"
      << "#define GLINT_MAX_OPS " << pkg.maxOps << "\n"
      << "#define GLINT_DATA_VEC4S " << exportDataVec4Count(pkg.layerCount(), pkg.maxOps) << "\n"
      << "#define GLINT_MASK_WIDTH " << pkg.maskWidth << "\n"
      << "#define GLINT_MASK_HEIGHT " << pkg.maskHeight << "\n";
    return s.str();
}

// A shader stage: the one source (rule + lookup) after the WebGL2 and GLSL preludes, then
// the stage's `main` (the vertex stage computes the frame's angles, glintFrameAngles).
std::string stage(const Package& pkg, const char* what, std::string_view main) {
    std::ostringstream s;
    s << "// Glint highlight, " << what << " (glint export --target three). Generated: do not edit.\n"
      << defines(pkg) << templates::kThreeWebgl2PreludeGlsl << templates::kGlslPreludeGlsl
      << "\n// ---- the per-texel rule, core/src/rule/highlight_rule.glsl ----\n"
      << rule::highlightRuleGlsl() << "\n// ---- Glint's lookup ----\n" << lookupBody(pkg.maxOps) << main;
    return s.str();
}




}  // namespace

void writeThreeFiles(Package& pkg) {
    const bool baked = pkg.options.mode == ExportMode::Baked;
    if (baked) writeBakedCubes(pkg, CubeOrientation::ThreeJs);
    std::ostringstream js;
    js << "// Glint highlight for three.js (glint export --target three, " << (pkg.options.mode == ExportMode::Baked ? "baked" : "direct")
       << " mode; docs/engines/three.md).\n// Generated: do not edit. Needs three.js (r170) as the module 'three'.\n"
       << "import * as THREE from 'three';\n\n"
       << "export const GLINT_LAYERS = " << pkg.layerCount() << ";\n"
       << "export const GLINT_DATA_VEC4S = " << exportDataVec4Count(pkg.layerCount(), pkg.maxOps) << ";\n"
       << "export const GLINT_MASK_WIDTH = " << pkg.maskWidth << ";\n"
       << "export const GLINT_MASK_HEIGHT = " << pkg.maskHeight << ";\n\n"
       << "// Model-space position and normal for the fragment shader, and the frame's view and light angles.\n"
       << "export const glintVertexShader = `" << jsTemplate(stage(pkg, "vertex stage", templates::kThreeVertexGlsl)) << "`;\n\n"
       << "// Glint's rule and lookup (the one source) in GLSL ES 3.00.\n"
       << "export const glintFragmentShader = `" << jsTemplate(stage(pkg, "direct lookup", templates::kThreeDirectMainGlsl)) << "`;\n";
    if (baked)
        js << "\n// The baked lookup into the frame's cube (GlintBakedMaterial).\n"
           << "export const glintBakedFragmentShader = `" << jsTemplate(stage(pkg, "baked cube lookup", templates::kThreeBakedMainGlsl)) << "`;\n";
    js << templates::kThreeModuleMjs << (baked ? templates::kThreeBakedMjs : templates::kThreeNoCubesMjs);
    pkg.writeText("glint_highlight.js", js.str());

    std::ostringstream r;
    r << "glint_highlight.js\n"
      << "    An ES module for three.js (r170, imported as 'three'): GlintHighlightMaterial (a ShaderMaterial,\n"
      << "    GLSL3, two-sided) whose fragment shader is Glint's rule and lookup (glintOffset, inverseOp,\n"
      << "    blendLayer, glintSampleMask, glintUv, glintLookupDirection, glintHighlight, glintToon,\n"
      << "    glintShade); loadGlintPackage(url) reads glint_params.json and glint_masks.png;\n"
      << "    updateGlintMaterial(material, {object, camera, light, frame}) sets, every frame, the camera and\n"
      << "    the light in the mesh's local frame and that frame's data block; material.highlightOnly shows\n"
      << "    the highlight term alone; applyGlintShot(pkg, frame, {camera, light, object}) sets up the\n"
      << "    exported shot. Output is sRGB-encoded (linearToOutputTexel), like Glint's PNGs.\n";
    if (baked)
        r << "    Baked mode: GlintBakedMaterial looks each frame's cube up (the gamma-blended pseudonormal) and\n"
          << "    puts it onto the toon diffuse; glintCubeTexture(pkg, frame) gives the frame's CubeTexture for\n"
          << "    scene.background or envMap. The cubes hold for the exported cameras only.\n"
          << "cubes/frame_NNNN_{px,nx,py,ny,pz,nz}.png\n"
          << "    Glint's cube map of each frame (" << pkg.options.cubeSize << "x" << pkg.options.cubeSize
          << " per face), for THREE.CubeTextureLoader in this order.\n"
          << "    Written for three.js's built-in cube lookups, which negate x: face px holds Glint's -X face,\n"
          << "    nx its +X face, and every face is mirrored left to right; three.js then shows Glint's cube\n"
          << "    unmirrored. RGB: the premultiplied highlight (as on black), sRGB-encoded; A: its coverage.\n";
    pkg.readme = r.str();
}

}  // namespace glint::export_detail
