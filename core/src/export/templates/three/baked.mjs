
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
