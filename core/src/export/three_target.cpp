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
#include <nlohmann/json.hpp>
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
    return shaderDefines(pkg.layerCount(), pkg.maxOps, pkg.maskWidth, pkg.maskHeight, pkg.maskRow0, pkg.maskRows);
}

// A shader stage: the one source (rule + lookup) after the WebGL2 and GLSL preludes and the
// stage's own `inputs`, then the stage's `main` (the vertex stage computes the frame's angles,
// glintFrameAngles, and each layer's shift, glintLayerShift). The lookup keeps the branches on
// both of the rule's hooks: the direct material's fragment stage defines them
// (templates/three/direct_inputs.glsl), the other stages take the rule's own path.
std::string stage(const Package& pkg, const char* what, std::string_view inputs, std::string_view main) {
    std::ostringstream s;
    s << "// Glint highlight, " << what << " (glint export --target three). Generated: do not edit.\n"
      << defines(pkg) << templates::kThreeWebgl2PreludeGlsl << templates::kGlslPreludeGlsl << inputs
      << "\n// ---- the per-texel rule, core/src/rule/highlight_rule.glsl ----\n"
      << rule::highlightRuleGlsl() << "\n// ---- Glint's lookup ----\n"
      << lookupBody(pkg.maxOps, false, pkg.layerCount(), rule::kAllHooks) << main;
    return s.str();
}




}  // namespace

void writeThreeFiles(Package& pkg) {
    const bool baked = pkg.options.mode == ExportMode::Baked;
    if (baked) writeBakedCubes(pkg, CubeOrientation::ThreeJs, CubeFiles::Exr);
    std::ostringstream js;
    js << "// Glint highlight for three.js (glint export --target three, " << (pkg.options.mode == ExportMode::Baked ? "baked" : "direct")
       << " mode; docs/engines/three.md).\n// Generated: do not edit. Needs three.js (r170) as the module 'three'.\n"
       << "import * as THREE from 'three';\n"
       << (baked ? "import { EXRLoader } from 'three/addons/loaders/EXRLoader.js';\n" : "") << "\n"
       << "export const GLINT_LAYERS = " << pkg.layerCount() << ";\n"
       << "export const GLINT_DATA_VEC4S = " << exportDataVec4Count(pkg.layerCount(), pkg.maxOps) << ";\n"
       << "export const GLINT_MASK_WIDTH = " << pkg.maskWidth << ";\n"
       << "export const GLINT_MASK_HEIGHT = " << pkg.maskHeight << ";\n"
       << "export const GLINT_MASK_ROW0 = " << pkg.maskRow0 << ";\n"
       << "export const GLINT_MASK_ROWS = " << pkg.maskRows << ";\n\n"
       << "// Model-space position and normal for the fragment shader, and the frame's view and light angles.\n"
       << "export const glintVertexShader = `" << jsTemplate(stage(pkg, "vertex stage", "", templates::kThreeVertexGlsl)) << "`;\n\n"
       << "// Glint's rule and lookup (the one source) in GLSL ES 3.00.\n"
       << "export const glintFragmentShader = `" << jsTemplate(stage(pkg, "direct lookup", templates::kThreeDirectInputsGlsl, templates::kThreeDirectMainGlsl)) << "`;\n";
    if (baked)
        js << "\n// The baked lookup into the frame's cube (GlintBakedMaterial).\n"
           << "export const glintBakedFragmentShader = `" << jsTemplate(stage(pkg, "baked cube lookup", "", templates::kThreeBakedMainGlsl)) << "`;\n";
    js << templates::kThreeModuleMjs << (baked ? templates::kThreeBakedMjs : templates::kThreeNoCubesMjs);
    pkg.writeText("glint_highlight.js", js.str());
    if (!baked) pkg.writeText("glint_masks.f32", floatMaskAtlas(pkg));

    // The npm-style package (docs/engines/three.md, "The package"): package.json with its
    // exports and types, index.d.ts, a README; no build step.
    const std::string name = "glint-" + packageSlug(pkg.options.presetName, '-');
    pkg.writeText("index.d.ts", fillTemplate("three/index.d.ts", templates::kThreeIndexDTs, {}, {{"BAKED", baked}}));
    pkg.writeText("README.md", fillTemplate("three/README.md", templates::kThreeREADMEMd, {{"NAME", name}}));
    // In this order (ordered_json): an "exports" condition is matched in its object's order,
    // and TypeScript wants "types" first.
    nlohmann::ordered_json files = nlohmann::ordered_json::array({"glint_highlight.js", "index.d.ts", "glint_params.json", "glint_masks.png",
                                                  "masks/", "README.md"});
    if (baked) files.push_back("cubes/");
    else files.push_back("glint_masks.f32");
    nlohmann::ordered_json manifest = {
        {"name", name},
        {"version", "1.0.0"},
        {"description", "Glint highlight '" + pkg.options.presetName + "' for three.js (glint export --target three, " +
                            (baked ? "baked" : "direct") + " mode)"},
        {"private", true},
        {"type", "module"},
        {"main", "./glint_highlight.js"},
        {"types", "./index.d.ts"},
        {"exports", {{".", {{"types", "./index.d.ts"}, {"default", "./glint_highlight.js"}}}, {"./package.json", "./package.json"}}},
        {"sideEffects", false},
        {"peerDependencies", {{"three", "^0.170.0"}}},
        {"files", files}};
    pkg.writeText("package.json", manifest.dump(2) + "\n");

    std::ostringstream r;
    r << "package.json, index.d.ts, README.md\n"
      << "    An npm-style package (\"" << name << "\", an ES module with TypeScript types, no build step):\n"
      << "    npm install ./THIS_FOLDER in an app beside three.js ^0.170, or map \"" << name << "\" to\n"
      << "    glint_highlight.js in an import map (with \"three\" and \"three/addons/\").\n"
      << "glint_highlight.js\n"
      << "    An ES module for three.js (r170, imported as 'three'): GlintHighlightMaterial (a ShaderMaterial,\n"
      << "    GLSL3, two-sided) whose fragment shader is Glint's rule and lookup (glintOffset, inverseOp,\n"
      << "    blendLayer, glintSampleMask, glintUv, glintLookupDirection, glintHighlight, glintToon,\n"
      << "    glintShade); loadGlintPackage(url) reads glint_params.json and the masks (url: by default this\n"
      << "    folder); updateGlintMaterial(material, {object, camera, light, frame}) sets, every frame, the\n"
      << "    camera and the light in the mesh's local frame and that frame's data block; material.highlightOnly\n"
      << "    shows the highlight term alone; createGlintLight(pkg) makes a light of the shot's kind (PointLight\n"
      << "    or DirectionalLight) and applyGlintShot(pkg, frame, {camera, light, object}) sets up the exported\n"
      << "    shot. Output is sRGB-encoded (linearToOutputTexel), like Glint's PNGs.\n";
    if (pkg.options.head)
        r << "    This package follows the head joint '" << pkg.options.head->joint << "' (glint_params.json \"head\"): on the\n"
          << "    character's THREE.SkinnedMesh (GLTFLoader), three.js skins and morphs it, and updateGlintMaterial takes\n"
          << "    the skinned hair, the camera and the light into the frame of that bone of three.js's skeleton\n"
          << "    (bone.matrixWorld times head.front; glintHeadBone finds the bone by name, or pass {head: bone}).\n"
          << "    applyGlintShot moves no mesh of such a package.\n";
    if (!baked)
        r << "glint_masks.f32\n"
          << "    The masks as Glint samples them: raw little-endian float32, the layout of glint_masks.png\n"
          << "    (" << pkg.maskWidth << " x " << pkg.maskRows * pkg.layerCount() << ", row 0 = the top row); loadGlintPackage reads it\n"
          << "    (a browser decodes PNGs to 8 bits).\n";
    if (baked)
        r << "    Baked mode: GlintBakedMaterial looks each frame's cube up (the gamma-blended pseudonormal) and\n"
          << "    puts it onto the toon diffuse; glintCubeTexture(pkg, frame) gives the frame's CubeTexture for\n"
          << "    scene.background or envMap. The cubes hold for the exported cameras only.\n"
          << "cubes/frame_NNNN_{px,nx,py,ny,pz,nz}.exr\n"
          << "    Glint's cube map of each frame (" << pkg.options.cubeSize << "x" << pkg.options.cubeSize
          << " per face), OpenEXR half float (three.js's EXRLoader):\n"
          << "    RGB the premultiplied highlight, linear (values above 1 kept), A its coverage; written for\n"
          << "    three.js's built-in cube lookups, which negate x: face px holds Glint's -X face, nx its +X face,\n"
          << "    and every face is mirrored left to right; three.js then shows Glint's cube unmirrored.\n";
    pkg.readme = r.str();
}

}  // namespace glint::export_detail
