// Renders every frame of a glint export --target three package with the package's own
// module (glint_highlight.js): the shot's camera, light and model matrix, the mesh loaded
// with three.js's OBJLoader, on black. See shots.html for the query. With `pkgs` (the
// matrix, tests/engines/test_three.cpp): several packages by their npm names, imported
// through the page's import map as an app imports an installed package, each on its mesh.
import * as THREE from 'three';
import { OBJLoader } from 'three/addons/loaders/OBJLoader.js';
import { makeRenderer, put } from './page.js';

const status = document.getElementById('glint-status');
const q = new URLSearchParams(location.search);

async function main() {
    const width = Number(q.get('w') || 160), height = Number(q.get('h') || 120);
    if (q.get('pkgs')) {
        await renderMatrix(width, height);
        status.textContent = 'done';
        return;
    }
    const pkgUrl = q.get('pkg');
    const view = q.get('view') || 'highlight';
    const glint = await import(new URL('glint_highlight.js', new URL(pkgUrl, location.href)).href);
    const pkg = await glint.loadGlintPackage(pkgUrl);

    const { canvas, renderer } = makeRenderer(width, height);

    const scene = new THREE.Scene();
    const camera = new THREE.PerspectiveCamera(30, width / height, 0.05, 100);
    const light = glint.createGlintLight(pkg);   // a PointLight or a DirectionalLight, as the shot's
    scene.add(light);
    if (light.target) scene.add(light.target);

    let mesh = null, material = null;
    if (view !== 'background') {
        const obj = await new OBJLoader().loadAsync(q.get('obj'));
        const geometries = [];
        obj.traverse((o) => { if (o.isMesh) geometries.push(o.geometry); });
        if (geometries.length !== 1) throw new Error(`${q.get('obj')}: expected one mesh, found ${geometries.length}`);
        const baked = view.startsWith('baked');
        material = baked ? new glint.GlintBakedMaterial(pkg) : new glint.GlintHighlightMaterial(pkg);
        material.highlightOnly = view.endsWith('highlight');
        mesh = new THREE.Mesh(geometries[0], material);
        scene.add(mesh);
    }

    // world=1: a transform on top of every shot (see below).
    const world = q.get('world') === '1'
        ? new THREE.Matrix4().compose(new THREE.Vector3(0.7, -0.3, 2.0),
                                      new THREE.Quaternion().setFromEuler(new THREE.Euler(0.3, 1.2, -0.2)),
                                      new THREE.Vector3(1.5, 1.5, 1.5))
        : null;
    for (const f of pkg.frames) {
        if (view === 'background') {
            // The frame's cube as three.js's own skybox, seen from a fixed camera at the
            // origin: look = the view direction, fov = the vertical field of view.
            const look = (q.get('look') || '0,0,-1').split(',').map(Number);
            camera.fov = Number(q.get('fov') || 40);
            camera.position.set(0, 0, 0);
            camera.up.set(0, 1, 0);
            camera.lookAt(look[0], look[1], look[2]);
            camera.updateProjectionMatrix();
            camera.updateMatrixWorld(true);
            scene.background = glint.glintCubeTexture(pkg, f.frame);
        } else {
            glint.applyGlintShot(pkg, f.frame, { camera, light, object: mesh });
            if (world) {
                // The whole shot moved, turned and scaled in the world: the picture must not
                // change (updateGlintMaterial works in the mesh's local frame).
                for (const o of [mesh, camera, light, light.target]) if (o) o.applyMatrix4(world);
                scene.updateMatrixWorld(true);
            }
            glint.updateGlintMaterial(material, { object: mesh, camera, light, frame: f.frame });
        }
        renderer.render(scene, camera);
        put(`glint-frame-${String(f.frame).padStart(4, '0')}`, canvas.toDataURL('image/png'));
    }
    status.textContent = 'done';
}

// The matrix: for each package `pkgs[i]` (an npm name the import map resolves) on the mesh
// `objs[i]`, every frame with the package's highlight-only material (baked packages:
// GlintBakedMaterial), the shot put on the camera, the light of the shot's kind and the
// mesh by applyGlintShot. For a point-light package also what applyGlintShot says when
// given a DirectionalLight, and the picture of the old behaviour (issue 27, defect 1): a
// DirectionalLight standing where the point light is, aimed at the origin.
async function renderMatrix(width, height) {
    const names = q.get('pkgs').split(','), objs = q.get('objs').split(',');
    const { canvas, renderer } = makeRenderer(width, height);
    const meshes = {};
    for (let i = 0; i < names.length; ++i) {
        const glint = await import(names[i]);
        const pkg = await glint.loadGlintPackage();   // its files next to the module
        if (!meshes[objs[i]]) {
            const obj = await new OBJLoader().loadAsync(objs[i]);
            obj.traverse((o) => { if (o.isMesh) meshes[objs[i]] = o.geometry; });
        }
        const baked = pkg.params.mode === 'baked';
        const material = baked ? new glint.GlintBakedMaterial(pkg, { highlightOnly: true })
                               : new glint.GlintHighlightMaterial(pkg, { highlightOnly: true });
        const scene = new THREE.Scene();
        const camera = new THREE.PerspectiveCamera(30, width / height, 0.05, 100);
        const mesh = new THREE.Mesh(meshes[objs[i]], material);
        const light = glint.createGlintLight(pkg);
        scene.add(mesh, light);
        if (light.target) scene.add(light.target);
        const point = pkg.frames[0].light.type === 'point';
        if (point) {
            try {
                glint.applyGlintShot(pkg, pkg.frames[0].frame, { light: new THREE.DirectionalLight() });
                put(`glint-note-${names[i]}`, 'no error');
            } catch (e) {
                put(`glint-note-${names[i]}`, e.message);
            }
        }
        for (const f of pkg.frames) {
            glint.applyGlintShot(pkg, f.frame, { camera, light, object: mesh });
            glint.updateGlintMaterial(material, { object: mesh, camera, light, frame: f.frame });
            renderer.render(scene, camera);
            put(`glint-frame-${names[i]}.${String(f.frame).padStart(4, '0')}`, canvas.toDataURL('image/png'));
            if (point) {
                const old = new THREE.DirectionalLight();
                old.position.copy(light.position);   // where the old applyGlintShot put it
                old.updateMatrixWorld(true);
                old.target.updateMatrixWorld(true);
                glint.updateGlintMaterial(material, { object: mesh, camera, light: old, frame: f.frame });
                renderer.render(scene, camera);
                put(`glint-frame-${names[i]}-old.${String(f.frame).padStart(4, '0')}`, canvas.toDataURL('image/png'));
            }
        }
        material.dispose();
    }
}

main().catch((e) => { status.textContent = `error: ${e && e.stack ? e.stack : e}`; });
