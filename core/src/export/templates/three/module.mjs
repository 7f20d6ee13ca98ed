
// The package: glint_params.json and the masks as a texture. `url` is the package folder
// (or its glint_params.json); by default the folder this module was loaded from (an npm
// install of the package, or the folder served next to the page).
export async function loadGlintPackage(url = new URL('./', import.meta.url)) {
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
    const masks = await loadMasks(params, paramsUrl);
    const pkg = { url: paramsUrl.href, params, frames: params.frames, masks, head: readHead(params) };
    await loadBakedCubes(pkg, paramsUrl);
    return pkg;
}

// The masks as Glint samples them, from glint_masks.f32 (raw little-endian float32, the
// atlas's layout: the layers top to bottom, each upright, row 0 = its top row): a
// one-channel half-float texture that the direct material reads in one linearly filtered
// tap a layer (browsers decode PNGs to 8 bits, which moves a soft edge by several /255;
// half floats filter linearly on every WebGL2 device, float32 only with an extension).
// Its layout is the one templates/three/direct_inputs.glsl reads: each layer's stored rows
// from the bottom up (v rising with the texture's t), a zero row on either side of them,
// repeating in u. Baked packages, whose shader reads no masks, take the 16-bit PNG atlas.
async function loadMasks(params, paramsUrl) {
    const width = params.mask.width, layerRows = params.mask.rows, layers = params.layers.length;
    const rows = layerRows * layers;
    if (params.mask.floats) {
        const url = new URL(params.mask.floats, paramsUrl);
        const response = await fetch(url);
        if (!response.ok) throw new Error(`${url.href}: cannot read the masks (HTTP ${response.status})`);
        const bytes = await response.arrayBuffer();
        if (bytes.byteLength !== 4 * width * rows)
            throw new Error(`${url.href}: expected ${width} x ${rows} float32 texels, found ${bytes.byteLength} bytes`);
        const atlas = new Float32Array(bytes);
        const padded = layerRows + 2;
        const texels = new Uint16Array(width * Math.max(1, padded * layers));   // 0 is half-float +0
        for (let layer = 0; layer < layers; ++layer)
            for (let r = 0; r < layerRows; ++r) {
                const from = (layer * layerRows + layerRows - 1 - r) * width;   // the file's row of stored row r
                const to = (layer * padded + 1 + r) * width;
                for (let c = 0; c < width; ++c) texels[to + c] = halfFloatNearest(atlas[from + c]);
            }
        const masks = new THREE.DataTexture(texels, width, Math.max(1, padded * layers), THREE.RedFormat, THREE.HalfFloatType);
        masks.wrapS = THREE.RepeatWrapping;
        return setupMaskTexture(masks, THREE.LinearFilter);
    }
    const atlasUrl = new URL(params.mask.atlas, paramsUrl);
    const masks = await new THREE.TextureLoader().loadAsync(atlasUrl.href).catch(() => {
        throw new Error(`${atlasUrl.href}: cannot load the mask atlas`);
    });
    return setupMaskTexture(masks);
}

// The half float nearest to v (THREE.DataUtils.toHalfFloat truncates its mantissa, up to a
// 1/1024 step off; this is half of that at most).
function halfFloatNearest(v) {
    const h = THREE.DataUtils.toHalfFloat(v);
    const below = THREE.DataUtils.fromHalfFloat(h), above = THREE.DataUtils.fromHalfFloat(h + 1);
    return Math.abs(above - v) < Math.abs(below - v) ? h + 1 : h;
}

// Texel row 0 = the data's first row; values as stored (linear), no mipmaps; `filter` both ways.
function setupMaskTexture(masks, filter = THREE.NearestFilter) {
    masks.flipY = false;
    masks.colorSpace = THREE.NoColorSpace;
    masks.magFilter = filter;
    masks.minFilter = filter;
    masks.generateMipmaps = false;
    masks.needsUpdate = true;
    return masks;
}

function checkParams(p, file) {
    const fail = (where, what) => { throw new Error(`${file}: ${where}: ${what}`); };
    if (p === null || typeof p !== 'object') fail('(top)', 'not an object');
    if (p.format !== 'glint-engine-export') fail('format', `expected "glint-engine-export", found ${JSON.stringify(p.format)}`);
    if (p.version !== 1) fail('version', `expected 1, found ${JSON.stringify(p.version)}`);
    if (p.target !== 'three') fail('target', `expected "three", found ${JSON.stringify(p.target)}`);
    if (p.data_vec4s !== GLINT_DATA_VEC4S) fail('data_vec4s', `expected ${GLINT_DATA_VEC4S} (this module's shader), found ${JSON.stringify(p.data_vec4s)}`);
    if (!p.mask || p.mask.width !== GLINT_MASK_WIDTH || p.mask.height !== GLINT_MASK_HEIGHT || p.mask.row0 !== GLINT_MASK_ROW0 ||
        p.mask.rows !== GLINT_MASK_ROWS || typeof p.mask.atlas !== 'string')
        fail('mask', `expected ${GLINT_MASK_WIDTH}x${GLINT_MASK_HEIGHT}, rows ${GLINT_MASK_ROW0} + ${GLINT_MASK_ROWS} and an atlas file name`);
    if (!Array.isArray(p.layers) || p.layers.length !== GLINT_LAYERS) fail('layers', `expected ${GLINT_LAYERS} layers`);
    if (!Array.isArray(p.frames) || p.frames.length === 0) fail('frames', 'expected a non-empty array');
    if (p.head !== undefined) {
        const h = p.head;
        if (h === null || typeof h !== 'object') fail('head', 'expected an object {joint, front, bind_world}');
        if (typeof h.joint !== 'string' || h.joint === '') fail('head.joint', `expected the head joint's name, found ${JSON.stringify(h.joint)}`);
        for (const k of ['front', 'bind_world'])
            if (!Array.isArray(h[k]) || h[k].length !== 16 || h[k].some((x) => typeof x !== 'number' || !Number.isFinite(x)))
                fail(`head.${k}`, 'expected 16 finite numbers (a column-major 4x4 matrix)');
        if (Math.abs(new THREE.Matrix4().fromArray(h.front).determinant()) < 1e-9) fail('head.front', 'is singular');
    }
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

const scratch = { inverse: new THREE.Matrix4(), model: new THREE.Matrix4(), a: new THREE.Vector3(), b: new THREE.Vector3() };

// The package's head (glint_params.json "head", written by glint export for a preset with
// scene.head; docs/characters.md, "The head frame"): the joint's name, the front rotation F
// (the model frame is the joint's world transform times F) and the joint's world transform
// at the bind pose, in the exported file's world. null without one.
function readHead(params) {
    const h = params.head;
    if (h === undefined) return null;
    return { joint: h.joint, front: new THREE.Matrix4().fromArray(h.front), bindWorld: new THREE.Matrix4().fromArray(h.bind_world) };
}

function describe(object) {
    return `${object.type} '${object.name}'`;
}

// The bone a head package follows on `object`: `head` when given (a THREE.Bone, or any
// Object3D the head moves), else the bone named as the package's head joint on the skeleton
// of `object` (a SkinnedMesh, or the first one below it), else the ancestor of that name
// (a rigid mesh parented to the head bone). GLTFLoader names a bone after its glTF node
// through PropertyBinding.sanitizeNodeName (spaces become underscores, [ ] . : / are
// dropped: Mixamo's 'mixamorig:Head' is 'mixamorigHead'): both spellings are tried.
export function glintHeadBone(pkg, object, head = undefined) {
    if (!pkg.head) throw new Error(`glint: ${pkg.url}: has no "head" (exported without scene.head): its model frame is the mesh's own`);
    if (head !== undefined && head !== null) {
        if (!head.isObject3D) throw new Error(`glint: head: expected a THREE.Bone (or another THREE.Object3D), found ${String(head)}`);
        return head;
    }
    if (!object || !object.isObject3D) throw new Error('glint: object: expected the THREE.SkinnedMesh the material is on');
    const sanitized = THREE.PropertyBinding.sanitizeNodeName(pkg.head.joint);
    let skinned = null;
    object.traverse((o) => { if (!skinned && o.isSkinnedMesh) skinned = o; });
    if (!skinned) {
        for (let o = object.parent; o; o = o.parent)
            if (o.name === pkg.head.joint || o.name === sanitized) return o;
        throw new Error(`glint: ${pkg.url}: head.joint: the package follows the joint '${pkg.head.joint}', but ${describe(object)} ` +
                        'is not a THREE.SkinnedMesh, has none below it and no ancestor of that name: pass the head bone as { head }');
    }
    const bone = skinned.skeleton.getBoneByName(pkg.head.joint) || skinned.skeleton.getBoneByName(sanitized);
    if (bone) return bone;
    const names = skinned.skeleton.bones.map((b) => `'${b.name}'`).join(', ');
    throw new Error(`glint: ${pkg.url}: head.joint: no bone named '${pkg.head.joint}'` +
                    (sanitized !== pkg.head.joint ? ` (or '${sanitized}')` : '') +
                    ` on the skeleton of ${describe(skinned)}; its bones are ${names || '(none)'}`);
}

// The model frame (model-local -> world) of the package on `object` now: a head package's is
// the head bone's matrixWorld times the front F (M = head · F, as glint render takes it;
// three.js's skeleton, posed by an AnimationMixer or by hand), any other's the object's
// matrixWorld (the mesh's local frame is the model frame).
export function glintModelMatrix(pkg, object, target = new THREE.Matrix4(), head = undefined) {
    if (!pkg.head) {
        object.updateWorldMatrix(true, false);
        return target.copy(object.matrixWorld);
    }
    const bone = glintHeadBone(pkg, object, head);
    bone.updateWorldMatrix(true, false);
    return target.multiplyMatrices(bone.matrixWorld, pkg.head.front);
}

// THE PER-FRAME INPUTS of the shader, in one place: the camera position and the light in
// the model frame `model`: a THREE.Matrix4 (model-local -> world, glintModelMatrix), or an
// Object3D whose local frame is the model frame (the inverse of object.matrixWorld, the
// model matrix and any transform above it; docs/conventions.md, "The model transform"):
// eye (Vector3) and the light as (position, 1) for a PointLight, (direction it travels, 0)
// for a DirectionalLight (position towards target). `light` may also be a model-space
// light as glint_params.json writes it ({type: 'directional', direction} or
// {type: 'point', position}).
export function glintLocalEyeAndLight(model, camera, light, eye, lightVec) {
    let toWorld = model;
    if (!model.isMatrix4) {
        model.updateWorldMatrix(true, false);
        toWorld = model.matrixWorld;
    }
    camera.updateWorldMatrix(true, false);
    const inv = scratch.inverse.copy(toWorld).invert();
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

// A three.js light of the kind the package's shot has: a PointLight for a point light, a
// DirectionalLight (add its `target` to the scene too) for a directional one.
export function createGlintLight(pkg, frame = pkg.frames[0].frame) {
    const l = glintFrame(pkg, frame).light;
    return l.type === 'point' ? new THREE.PointLight(0xffffff, 1) : new THREE.DirectionalLight(0xffffff, 1);
}

// Per frame, before rendering (after the animation has posed the skeleton): the camera and
// the light in the model frame, that frame's data block (keyed parameters play, sampled per
// frame) and, for a head package, the mesh's local frame -> the model frame for the vertex
// stage (the skinned position and normal go there: p_model = M^-1 · p_world). `object` is
// the mesh the material is on; `head` optionally the bone to follow (glintHeadBone).
export function updateGlintMaterial(material, { object, camera, light, frame, head }) {
    const u = material.uniforms, pkg = material.glintPackage;
    if (pkg.head) {
        const m = glintModelMatrix(pkg, object, scratch.model, head);
        object.updateWorldMatrix(true, false);
        u.glintObjectToModel.value.copy(m).invert().multiply(object.matrixWorld);
        u.glintObjectToModelNormal.value.getNormalMatrix(u.glintObjectToModel.value);
        glintLocalEyeAndLight(m, camera, light, u.glintEye.value, u.glintLight.value);
    } else {
        // The mesh's local frame is the model frame: glintObjectToModel stays the identity.
        glintLocalEyeAndLight(object, camera, light, u.glintEye.value, u.glintLight.value);
    }
    const f = glintFrame(pkg, frame);
    u.glintData.value.set(f.data);
    if (u.glintCube) u.glintCube.value = pkg.cubes[pkg.frames.indexOf(f)];
    return f;
}

// The exported shot of `frame` on a three.js camera, light and mesh: the model matrix
// (model-local -> world: a non-uniform scale stretches the mesh, as Glint draws it), and
// the camera and light (model-local in the file) put in world. The light must be of the
// shot's kind (createGlintLight). `place` (default: true without a head) puts the model
// matrix on `object`; a head package's model matrix is the head's frame at that frame, not
// a transform for the mesh: its character stays where its file and animation put it, and
// `object` (the character, or its mesh) only fits the camera's near and far to its bounds.
export function applyGlintShot(pkg, frame, { camera, light, object, place = !pkg.head }) {
    const f = glintFrame(pkg, frame);
    const m = new THREE.Matrix4().fromArray(f.model_matrix);   // column-major, like three.js
    if (object && place) {
        if (pkg.head)
            throw new Error(`glint: ${pkg.url}: place: the package follows the head joint '${pkg.head.joint}': its model_matrix ` +
                            'is the head\'s frame, not a transform for the mesh');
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
        // The object's own box, in the world where the shot put it, or where it is.
        let box = null;
        if (object && place && object.geometry) {
            const geometry = object.geometry;
            if (!geometry.boundingBox) geometry.computeBoundingBox();
            box = geometry.boundingBox.clone().applyMatrix4(m);
        } else if (object && !place) {
            box = new THREE.Box3().setFromObject(object);
            if (box.isEmpty()) box = null;
        }
        if (box) {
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
        // The light's kind is the shot's: a DirectionalLight given a point light's position
        // would be read as a direction from there to its target (createGlintLight).
        if (l.type === 'point' && !light.isPointLight)
            throw new Error(`glint: frame ${f.frame}'s light is a point light: pass a THREE.PointLight (createGlintLight(pkg) makes one)`);
        if (l.type === 'directional' && !light.isDirectionalLight)
            throw new Error(`glint: frame ${f.frame}'s light is directional: pass a THREE.DirectionalLight (createGlintLight(pkg) makes one)`);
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
// frame 0's data block, the eye, the light, the highlight-only switch) and `extra` ones,
// and `defines` (the direct material's GLINT_DIRECT: its vertex stage hands on the layers'
// shifts, which the baked one does not read).
class GlintMaterialBase extends THREE.ShaderMaterial {
    constructor(pkg, fragmentShader, highlightOnly, extra, defines = {}) {
        super({
            glslVersion: THREE.GLSL3,
            vertexShader: glintVertexShader,
            fragmentShader,
            defines,
            side: THREE.DoubleSide,
            uniforms: {
                ...extra,
                glintMasks: { value: pkg.masks },
                glintData: { value: new Float32Array(pkg.frames[0].data) },
                glintEye: { value: new THREE.Vector3(0, 0, 5) },
                glintLight: { value: new THREE.Vector4(0, -1, -1, 0) },
                glintObjectToModel: { value: new THREE.Matrix4() },         // the identity until a head package's update
                glintObjectToModelNormal: { value: new THREE.Matrix3() },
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
        super(pkg, glintFragmentShader, highlightOnly, {}, { GLINT_DIRECT: 1 });
    }
}

