
// Every frame's six faces (OpenEXR, half float: values above 1 of a bright layer kept) as a
// THREE.CubeTexture of DataTextures, bilinear without mipmaps (as glint render samples
// its cube map), linear and premultiplied as Glint bakes it.
async function loadBakedCubes(pkg, paramsUrl) {
    const loader = new EXRLoader().setDataType(THREE.HalfFloatType);
    pkg.cubes = await Promise.all(pkg.frames.map(async (f, i) => {
        const faces = await Promise.all(f.cube.map((name) => {
            const url = new URL(name, paramsUrl).href;
            return loader.loadAsync(url).catch(() => {
                throw new Error(`${paramsUrl.href}: frames[${i}].cube: cannot load ${url}`);
            });
        }));
        for (const face of faces) topRowFirst(face);
        const cube = new THREE.CubeTexture(faces, THREE.CubeReflectionMapping, undefined, undefined, THREE.LinearFilter,
                                           THREE.LinearFilter, THREE.RGBAFormat, THREE.HalfFloatType);
        cube.colorSpace = THREE.LinearSRGBColorSpace;
        cube.generateMipmaps = false;
        cube.flipY = false;
        cube.needsUpdate = true;
        return cube;
    }));
}

// EXRLoader puts the file's bottom row first (for flipY-less 2D textures); a cube face's
// texel row 0 is the file's top row, as CubeTextureLoader's images have it.
function topRowFirst(texture) {
    const { data, width, height } = texture.image;
    const stride = data.length / height;
    const row = new data.constructor(stride);
    for (let y = 0; y < height >> 1; ++y) {
        const a = y * stride, b = (height - 1 - y) * stride;
        row.set(data.subarray(a, a + stride));
        data.copyWithin(a, b, b + stride);
        data.set(row, b);
    }
    return texture;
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
