// glint export --target three (docs/engines/three.md): an ES module for three.js with a
// ShaderMaterial (GLSL3) whose fragment shader is Glint's rule and lookup, and a loader.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "glint/bake/baker.hpp"
#include "glint/error.hpp"
#include "glint/io/image.hpp"
#include "glint/math/cube.hpp"
#include "package.hpp"
#include "rule/highlight_rule_glsl.hpp"

namespace glint::export_detail {

namespace {

// Between the defines and the rule: WebGL2 (GLSL ES 3.00) for the one source. three.js
// puts "#version 300 es" and its own prefix in front of this.
constexpr const char* kWebGl2Prelude = R"GLSL(precision highp float;
precision highp int;
precision highp sampler2D;
uniform sampler2D glintMasks;                 // glint_masks.png: NearestFilter, flipY false, no mipmaps
uniform vec4 glintData[GLINT_DATA_VEC4S];     // one frame of glint_params.json "data"
#define GLINT_ATAN2(y, x) atan(y, x)
#define GLINT_MASK_TEXEL(col, row) texelFetch(glintMasks, ivec2(col, row), 0).r
)GLSL";

// The material's own part: model-space p and n from the vertex shader, the camera and the
// light in model space (updateGlintMaterial), the sRGB (output colour space) encoding.
constexpr const char* kDirectMain = R"GLSL(
uniform vec3 glintEye;          // the camera position, model space
uniform vec4 glintLight;        // (position, 1) point light, (direction it travels, 0) directional; model space
uniform bool glintHighlightOnly;
in vec3 glintPosition;
in vec3 glintNormal;
out highp vec4 glintFragColor;

void main() {
    vec3 n = normalize(glintNormal);
    if (!gl_FrontFacing) n = -n;   // two-sided, as Glint draws hair cards
    // The highlight once, then the switch picks (glintShadeMap: llvmpipe runs both sides).
    vec4 map = glintHighlight(glintPosition, n, glintEye, glintLight);
    vec3 c = glintHighlightOnly ? map.xyz : glintShadeMap(glintPosition, n, glintLight, map);
    // ShaderMaterial output is not converted by three.js: encode for the renderer's output
    // colour space here (sRGB by default), as Glint writes its 8-bit PNGs.
    glintFragColor = linearToOutputTexel(vec4(clamp(c, 0.0, 1.0), 1.0));
}
)GLSL";

// The baked material's own part: the gamma-blended pseudonormal looks the frame's cube up.
// The faces are written for three.js's built-in cube lookups, which negate x
// (flipEnvMap): the same negation here finds Glint's texel for direction b.
constexpr const char* kBakedMain = R"GLSL(
uniform samplerCube glintCube;  // this frame's cubes/frame_NNNN_*.png (RGB: the highlight on black, sRGB; A: coverage)
uniform vec3 glintEye;          // unused by the lookup (baked for the exported camera); kept for symmetry
uniform vec4 glintLight;        // the light in model space, for the toon diffuse
uniform bool glintHighlightOnly;
in vec3 glintPosition;
in vec3 glintNormal;
out highp vec4 glintFragColor;

void main() {
    vec3 n = normalize(glintNormal);
    if (!gl_FrontFacing) n = -n;
    vec3 origin = vec3(glintData[0].x, glintData[0].y, glintData[0].z);
    vec3 b = glintLookupDirection(glintPosition, n, origin, glintData[0].w);
    vec4 map = texture(glintCube, vec3(-b.x, b.y, b.z));
    vec3 c = glintHighlightOnly ? map.xyz : glintShadeMap(glintPosition, n, glintLight, map);
    glintFragColor = linearToOutputTexel(vec4(clamp(c, 0.0, 1.0), 1.0));
}
)GLSL";

constexpr const char* kVertex = R"GLSL(out vec3 glintPosition;
out vec3 glintNormal;
void main() {
    glintPosition = position;   // model space (the mesh's local frame)
    glintNormal = normal;
    gl_Position = projectionMatrix * modelViewMatrix * vec4(position, 1.0);
}
)GLSL";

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

// A fragment shader: the one source (rule + lookup) after the WebGL2 prelude, then `main`.
std::string fragment(const Package& pkg, const char* what, const char* main) {
    std::ostringstream s;
    s << "// Glint highlight, " << what << " (glint export --target three). Generated: do not edit.\n"
      << defines(pkg) << kWebGl2Prelude
      << "\n// ---- the per-texel rule, core/src/rule/highlight_rule.glsl ----\n"
      << render::detail::kHighlightRuleGlsl << "\n// ---- Glint's lookup ----" << lookupBody(pkg.maxOps) << main;
    return s.str();
}

// The module's JavaScript around the shaders.
constexpr const char* kModuleJs = R"JS(
// The package: glint_params.json and the mask atlas as a texture. `url` is the package
// folder (or its glint_params.json).
export async function loadGlintPackage(url) {
    const where = typeof document !== 'undefined' ? document.baseURI : globalThis.location?.href;
    let base = new URL(url, where);
    if (!base.pathname.endsWith('/') && !base.pathname.endsWith('.json')) base = new URL(base.href + '/');
    const paramsUrl = base.pathname.endsWith('.json') ? base : new URL('glint_params.json', base);
    const response = await fetch(paramsUrl);
    if (!response.ok) throw new Error(`${paramsUrl.href}: cannot read it (HTTP ${response.status})`);
    let params;
    try {
        params = await response.json();
    } catch (e) {
        throw new Error(`${paramsUrl.href}: not JSON (${e.message})`);
    }
    checkParams(params, paramsUrl.href);
    const atlasUrl = new URL(params.mask.atlas, paramsUrl);
    const masks = await new THREE.TextureLoader().loadAsync(atlasUrl.href).catch(() => {
        throw new Error(`${atlasUrl.href}: cannot load the mask atlas`);
    });
    // Texel row 0 = the file's top row; values as stored (linear); texelFetch reads it.
    masks.flipY = false;
    masks.colorSpace = THREE.NoColorSpace;
    masks.magFilter = THREE.NearestFilter;
    masks.minFilter = THREE.NearestFilter;
    masks.generateMipmaps = false;
    masks.needsUpdate = true;
    const pkg = { url: paramsUrl.href, params, frames: params.frames, masks };
    await loadBakedCubes(pkg, paramsUrl);
    return pkg;
}

function checkParams(p, file) {
    const fail = (where, what) => { throw new Error(`${file}: ${where}: ${what}`); };
    if (p === null || typeof p !== 'object') fail('(top)', 'not an object');
    if (p.format !== 'glint-engine-export') fail('format', `expected "glint-engine-export", found ${JSON.stringify(p.format)}`);
    if (p.version !== 1) fail('version', `expected 1, found ${JSON.stringify(p.version)}`);
    if (p.target !== 'three') fail('target', `expected "three", found ${JSON.stringify(p.target)}`);
    if (p.data_vec4s !== GLINT_DATA_VEC4S) fail('data_vec4s', `expected ${GLINT_DATA_VEC4S} (this module's shader), found ${JSON.stringify(p.data_vec4s)}`);
    if (!p.mask || p.mask.width !== GLINT_MASK_WIDTH || p.mask.height !== GLINT_MASK_HEIGHT || typeof p.mask.atlas !== 'string')
        fail('mask', `expected ${GLINT_MASK_WIDTH}x${GLINT_MASK_HEIGHT} and an atlas file name`);
    if (!Array.isArray(p.frames) || p.frames.length === 0) fail('frames', 'expected a non-empty array');
    p.frames.forEach((f, i) => {
        if (!Number.isInteger(f.frame)) fail(`frames[${i}].frame`, 'expected an integer');
        if (!Array.isArray(f.data) || f.data.length !== 4 * GLINT_DATA_VEC4S || f.data.some((x) => typeof x !== 'number'))
            fail(`frames[${i}].data`, `expected ${4 * GLINT_DATA_VEC4S} numbers`);
        if (p.mode === 'baked' && (!Array.isArray(f.cube) || f.cube.length !== 6 || f.cube.some((x) => typeof x !== 'string')))
            fail(`frames[${i}].cube`, 'expected six face file names (+X -X +Y -Y +Z -Z)');
    });
}

// The exported frame for `frame` (Glint's frame number): the nearest one in the range.
export function glintFrame(pkg, frame) {
    const frames = pkg.frames;
    let best = frames[0];
    for (const f of frames) if (Math.abs(f.frame - frame) < Math.abs(best.frame - frame)) best = f;
    return best;
}

const scratch = { inverse: new THREE.Matrix4(), a: new THREE.Vector3(), b: new THREE.Vector3() };

// Camera and light in `object`'s local frame (the mesh's model space): eye (Vector3) and
// the light as (position, 1) for a PointLight, (direction it travels, 0) for a
// DirectionalLight (position towards target). `light` may also be a model-space light as
// glint_params.json writes it ({type: 'directional', direction} or {type: 'point', position}).
export function glintLocalEyeAndLight(object, camera, light, eye, lightVec) {
    object.updateWorldMatrix(true, false);
    camera.updateWorldMatrix(true, false);
    const inv = scratch.inverse.copy(object.matrixWorld).invert();
    eye.setFromMatrixPosition(camera.matrixWorld).applyMatrix4(inv);
    if (light.isPointLight) {
        light.updateWorldMatrix(true, false);
        const p = scratch.a.setFromMatrixPosition(light.matrixWorld).applyMatrix4(inv);
        lightVec.set(p.x, p.y, p.z, 1);
    } else if (light.isDirectionalLight) {
        light.updateWorldMatrix(true, false);
        light.target.updateWorldMatrix(true, false);
        const from = scratch.a.setFromMatrixPosition(light.matrixWorld).applyMatrix4(inv);
        const to = scratch.b.setFromMatrixPosition(light.target.matrixWorld).applyMatrix4(inv);
        to.sub(from).normalize();
        lightVec.set(to.x, to.y, to.z, 0);
    } else if (light.type === 'point' && Array.isArray(light.position)) {
        lightVec.set(light.position[0], light.position[1], light.position[2], 1);
    } else if (light.type === 'directional' && Array.isArray(light.direction)) {
        const d = scratch.a.fromArray(light.direction).normalize();
        lightVec.set(d.x, d.y, d.z, 0);
    } else {
        throw new Error('glint: the light must be a THREE.DirectionalLight, a THREE.PointLight or a glint_params.json light');
    }
}

// Per frame, before rendering: the camera and light in the mesh's local frame and that
// frame's data block (keyed parameters play, sampled per frame).
export function updateGlintMaterial(material, { object, camera, light, frame }) {
    const u = material.uniforms;
    glintLocalEyeAndLight(object, camera, light, u.glintEye.value, u.glintLight.value);
    const f = glintFrame(material.glintPackage, frame);
    u.glintData.value.set(f.data);
    if (u.glintCube) u.glintCube.value = material.glintPackage.cubes[material.glintPackage.frames.indexOf(f)];
    return f;
}

// The exported shot of `frame` on a three.js camera, light and mesh: the model matrix
// (model-local -> world), and the camera and light (model-local in the file) put in world.
export function applyGlintShot(pkg, frame, { camera, light, object }) {
    const f = glintFrame(pkg, frame);
    const m = new THREE.Matrix4().fromArray(f.model_matrix);   // column-major, like three.js
    if (object) {
        object.matrixAutoUpdate = false;
        object.matrix.copy(m);
        object.matrixWorldNeedsUpdate = true;
        object.updateMatrixWorld(true);
    }
    if (camera) {
        const c = f.camera;
        camera.fov = c.fov_y_deg;
        camera.scale.set(1, 1, 1);
        camera.position.fromArray(c.eye).applyMatrix4(m);
        camera.up.fromArray(c.up).transformDirection(m);
        camera.lookAt(new THREE.Vector3().fromArray(c.target).applyMatrix4(m));
        // Near and far fitted to the mesh's bounds as glint render fits them (the same
        // depth precision, so the same hair card wins where cards lie close together).
        const geometry = object && object.geometry;
        if (geometry) {
            if (!geometry.boundingBox) geometry.computeBoundingBox();
            const box = geometry.boundingBox.clone().applyMatrix4(m);
            const radius = Math.max(0.5 * box.getSize(new THREE.Vector3()).length(), 1e-6);
            const d = box.getCenter(new THREE.Vector3()).distanceTo(camera.position);
            camera.far = d + 2 * radius;
            camera.near = Math.max(d - 2 * radius, camera.far * 1e-3, 1e-6);
        }
        camera.updateProjectionMatrix();
        camera.updateMatrixWorld(true);
    }
    if (light) {
        const l = f.light;
        if (l.type === 'point') {
            light.position.fromArray(l.position).applyMatrix4(m);
        } else {
            const d = new THREE.Vector3().fromArray(l.direction).transformDirection(m);
            light.position.set(0, 0, 0).addScaledVector(d, -10);
            light.target.position.set(0, 0, 0);
            light.target.updateMatrixWorld(true);
        }
        light.updateMatrixWorld(true);
    }
    return f;
}

// What both materials share: the package's shaders, two-sided, its uniforms (the masks,
// frame 0's data block, the eye, the light, the highlight-only switch) and `extra` ones.
class GlintMaterialBase extends THREE.ShaderMaterial {
    constructor(pkg, fragmentShader, highlightOnly, extra) {
        super({
            glslVersion: THREE.GLSL3,
            vertexShader: glintVertexShader,
            fragmentShader,
            side: THREE.DoubleSide,
            uniforms: {
                ...extra,
                glintMasks: { value: pkg.masks },
                glintData: { value: new Float32Array(pkg.frames[0].data) },
                glintEye: { value: new THREE.Vector3(0, 0, 5) },
                glintLight: { value: new THREE.Vector4(0, -1, -1, 0) },
                glintHighlightOnly: { value: highlightOnly },
            },
        });
        this.glintPackage = pkg;
    }
    get highlightOnly() { return this.uniforms.glintHighlightOnly.value; }
    set highlightOnly(v) { this.uniforms.glintHighlightOnly.value = !!v; }
    update(args) { return updateGlintMaterial(this, args); }
}

// Glint's highlight on a mesh: toon diffuse + highlight (glintShade) by default, the
// highlight term alone with `highlightOnly = true`. Call updateGlintMaterial every frame.
export class GlintHighlightMaterial extends GlintMaterialBase {
    constructor(pkg, { highlightOnly = false } = {}) {
        super(pkg, glintFragmentShader, highlightOnly, {});
    }
}

)JS";

// Direct packages load no cubes.
constexpr const char* kNoCubesJs = R"JS(
async function loadBakedCubes() {}
)JS";

// Baked packages: one CubeTexture per frame and the lookup-only material.
constexpr const char* kBakedJs = R"JS(
// Every frame's six faces as a THREE.CubeTexture (CubeTextureLoader: px nx py ny pz nz),
// sRGB, bilinear without mipmaps (as glint render samples its cube map).
async function loadBakedCubes(pkg, paramsUrl) {
    const loader = new THREE.CubeTextureLoader();
    pkg.cubes = await Promise.all(pkg.frames.map((f, i) => {
        const urls = f.cube.map((name) => new URL(name, paramsUrl).href);
        return loader.loadAsync(urls).catch(() => {
            throw new Error(`${paramsUrl.href}: frames[${i}].cube: cannot load ${urls.join(', ')}`);
        });
    }));
    for (const t of pkg.cubes) {
        t.colorSpace = THREE.SRGBColorSpace;
        t.magFilter = THREE.LinearFilter;
        t.minFilter = THREE.LinearFilter;
        t.generateMipmaps = false;
        t.needsUpdate = true;
    }
}

// The CubeTexture of `frame`: usable as scene.background or envMap, where three.js shows
// Glint's cube unmirrored (the faces are written for its x-negating lookup).
export function glintCubeTexture(pkg, frame) {
    return pkg.cubes[pkg.frames.indexOf(glintFrame(pkg, frame))];
}

// The baked lookup: the gamma-blended pseudonormal into the frame's cube (compensating
// three.js's x flip), onto the toon diffuse in the preset's map blend; highlightOnly shows
// the cube's value alone. The cubes were baked for the exported cameras: they hold for a
// shot whose camera stays as exported. Call updateGlintMaterial every frame (it picks the
// frame's cube and data block, and the light for the toon diffuse).
export class GlintBakedMaterial extends GlintMaterialBase {
    constructor(pkg, { highlightOnly = false } = {}) {
        super(pkg, glintBakedFragmentShader, highlightOnly, { glintCube: { value: pkg.cubes[0] } });
    }
}
)JS";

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
       << "// Model-space position and normal for the fragment shader.\n"
       << "export const glintVertexShader = `" << jsTemplate(kVertex) << "`;\n\n"
       << "// Glint's rule and lookup (the one source) in GLSL ES 3.00.\n"
       << "export const glintFragmentShader = `" << jsTemplate(fragment(pkg, "direct lookup", kDirectMain)) << "`;\n";
    if (baked)
        js << "\n// The baked lookup into the frame's cube (GlintBakedMaterial).\n"
           << "export const glintBakedFragmentShader = `" << jsTemplate(fragment(pkg, "baked cube lookup", kBakedMain)) << "`;\n";
    js << kModuleJs << (baked ? kBakedJs : kNoCubesJs);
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
