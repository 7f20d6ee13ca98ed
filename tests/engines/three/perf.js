// Times three.js drawing the hair with MeshBasicMaterial (unlit), MeshToonMaterial (plain
// toon, one directional light), MToon (@pixiv/three-vrm-materials-mtoon: the VRM toon
// material, what a three.js user would pick for a toon character, with its defaults: lit and
// shade colours, rim and matcap terms), the package's GlintHighlightMaterial (toon +
// highlight) and, for a baked package, its GlintBakedMaterial, from frame 1's shot,
// interleaved in rounds; posts the result as JSON to /result. `more` (name=/url/,...) adds
// other packages to the same rounds: a baked one's GlintBakedMaterial, a direct one's
// GlintHighlightMaterial, under `name` (a direct and a baked package measured together).
// `indexed=1` draws the mesh indexed (mergeVertices), as glTF and VRM meshes are.
import * as THREE from 'three';
import { OBJLoader } from 'three/addons/loaders/OBJLoader.js';
import { mergeVertices } from 'three/addons/utils/BufferGeometryUtils.js';
import { MToonMaterial } from '@pixiv/three-vrm-materials-mtoon';

const q = new URLSearchParams(location.search);

async function main() {
    const width = Number(q.get('w') || 640), height = Number(q.get('h') || 480);
    const frames = Number(q.get('frames') || 60), rounds = Number(q.get('rounds') || 7);
    const glint = await import(new URL('glint_highlight.js', new URL(q.get('pkg'), location.href)).href);
    const pkg = await glint.loadGlintPackage(q.get('pkg'));
    const canvas = document.createElement('canvas');
    canvas.width = width;
    canvas.height = height;
    const context = canvas.getContext('webgl2', { alpha: false, antialias: false });
    const renderer = new THREE.WebGLRenderer({ canvas, context, antialias: false });
    renderer.setPixelRatio(1);
    renderer.setSize(width, height, false);
    const gl = renderer.getContext();
    const info = gl.getExtension('WEBGL_debug_renderer_info');
    const scene = new THREE.Scene();
    const camera = new THREE.PerspectiveCamera(30, width / height, 0.05, 100);
    const light = new THREE.DirectionalLight(0xffffff, 3);
    scene.add(light, light.target);
    const obj = await new OBJLoader().loadAsync(q.get('obj'));
    let geometry = null;
    obj.traverse((o) => { if (o.isMesh) geometry = o.geometry; });
    if (q.get('indexed') === '1') geometry = mergeVertices(geometry);
    const mesh = new THREE.Mesh(geometry);
    scene.add(mesh);
    const frame = pkg.frames[0].frame;
    glint.applyGlintShot(pkg, frame, { camera, light, object: mesh });
    const materials = {
        basic: new THREE.MeshBasicMaterial({ color: 0x5c3d33, side: THREE.DoubleSide }),
        toon: new THREE.MeshToonMaterial({ color: 0x5c3d33, side: THREE.DoubleSide }),
        mtoon: new MToonMaterial({ color: new THREE.Color(0x5c3d33), shadeColorFactor: new THREE.Color(0x2e1f1a),
                                   side: THREE.DoubleSide }),
        glint: new glint.GlintHighlightMaterial(pkg),
    };
    if (pkg.cubes) materials.baked = new glint.GlintBakedMaterial(pkg);   // a --mode baked package
    const modules = { glint, baked: glint };   // the package module whose updateGlintMaterial a material takes
    for (const entry of (q.get('more') || '').split(',').filter(Boolean)) {
        const [name, url] = entry.split('=');
        const mod = await import(new URL('glint_highlight.js', new URL(url, location.href)).href);
        const p = await mod.loadGlintPackage(url);
        materials[name] = p.cubes ? new mod.GlintBakedMaterial(p) : new mod.GlintHighlightMaterial(p);
        modules[name] = mod;
    }
    const pixel = new Uint8Array(4);
    const sync = () => gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, pixel);
    const times = Object.fromEntries(Object.keys(materials).map((k) => [k, []]));
    for (const [name, m] of Object.entries(materials)) {   // compile and warm up
        mesh.material = m;
        if (modules[name]) modules[name].updateGlintMaterial(m, { object: mesh, camera, light, frame });
        for (let i = 0; i < 5; ++i) renderer.render(scene, camera);
        sync();
    }
    for (let r = 0; r < rounds; ++r)
        for (const [name, m] of Object.entries(materials)) {
            mesh.material = m;
            const t0 = performance.now();
            for (let i = 0; i < frames; ++i) {
                if (modules[name]) modules[name].updateGlintMaterial(m, { object: mesh, camera, light, frame });
                renderer.render(scene, camera);
                sync();
            }
            times[name].push((performance.now() - t0) / frames);
        }
    const median = (a) => [...a].sort((x, y) => x - y)[Math.floor(a.length / 2)];
    return {
        renderer: gl.getParameter(info ? info.UNMASKED_RENDERER_WEBGL : gl.RENDERER),
        size: [width, height], frames, rounds, vertices: geometry.attributes.position.count,
        ms: Object.fromEntries(Object.entries(times).map(([k, t]) => [k, median(t)])),
        all: times,
    };
}

main().then((r) => r, (e) => ({ error: String(e && e.stack ? e.stack : e) }))
    .then((r) => fetch('/result', { method: 'POST', body: JSON.stringify(r) }));
