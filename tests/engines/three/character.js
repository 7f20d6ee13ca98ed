// The head shot of tests/characters/character_kit.hpp in three.js: the character's GLB
// loaded with GLTFLoader (its skinned meshes, skeleton and animations as three.js makes
// them), each package's GlintHighlightMaterial (a baked package's GlintBakedMaterial;
// highlight term alone) on the hair and black on every other mesh, every clip played by
// an AnimationMixer at frame / fps, the camera and the light from the package's frame
// (applyGlintShot; the character stays where the GLB and its animation put it), on black.
// run_page.py --script character.js opens it in shots.html. Query: glb (the character),
// pkgs (package folders, comma-separated), names (one per package: the pictures' stems),
// frames (Glint's frames, comma-separated; the animation at frame / fps), fps (24), hair
// (the hair node's name, Hair), w, h, world (names whose shot is drawn again moved, turned
// and scaled in the world: NAME-world), bad (packages whose loading must fail). Pictures:
// <pre id="glint-frame-NAME.NNNN">, notes <pre id="glint-note-NAME">; <pre
// id="glint-status"> says done or the error.
import * as THREE from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
import { makeRenderer, put } from './page.js';

const status = document.getElementById('glint-status');
const q = new URLSearchParams(location.search);

function list(key) {
    const v = q.get(key);
    if (!v) throw new Error(`the query has no ${key}`);
    return v.split(',');
}

async function main() {
    const width = Number(q.get('w') || 256), height = Number(q.get('h') || 192);
    const fps = Number(q.get('fps') || 24);
    const hairName = q.get('hair') || 'Hair';
    const pkgUrls = list('pkgs'), names = list('names'), frames = list('frames').map(Number);
    if (names.length !== pkgUrls.length) throw new Error(`pkgs has ${pkgUrls.length} packages, names ${names.length} names`);
    const { canvas, renderer } = makeRenderer(width, height);

    for (let i = 0; i < pkgUrls.length; ++i) {
        const glint = await import(new URL('glint_highlight.js', new URL(pkgUrls[i], location.href)).href);
        const pkg = await glint.loadGlintPackage(pkgUrls[i]);
        // A fresh character for each package: its own mixer and skeleton, nothing shared.
        const gltf = await new GLTFLoader().loadAsync(q.get('glb'));
        const character = gltf.scene;
        const hairRoot = character.getObjectByName(hairName);
        if (!hairRoot) throw new Error(`${q.get('glb')}: no node named ${hairName}`);
        const hair = [];
        hairRoot.traverse((o) => { if (o.isMesh) hair.push(o); });
        if (hair.length === 0) throw new Error(`${q.get('glb')}: ${hairName} has no mesh`);
        const material = pkg.params.mode === 'baked' ? new glint.GlintBakedMaterial(pkg, { highlightOnly: true })
                                                     : new glint.GlintHighlightMaterial(pkg, { highlightOnly: true });
        const black = new THREE.MeshBasicMaterial({ color: 0x000000, side: THREE.DoubleSide });   // hides what it covers, as glint render's
        character.traverse((o) => {
            if (!o.isMesh) return;
            o.material = hair.includes(o) ? material : black;
            o.frustumCulled = false;   // a skinned mesh's bind-pose sphere is not where the animation puts it
        });

        const scene = new THREE.Scene();
        scene.add(character);
        const camera = new THREE.PerspectiveCamera(30, width / height, 0.05, 100);
        const light = glint.createGlintLight(pkg);
        scene.add(light);
        if (light.target) scene.add(light.target);

        const mixer = new THREE.AnimationMixer(character);
        for (const clip of gltf.animations) mixer.clipAction(clip).play();
        if (gltf.animations.length === 0) throw new Error(`${q.get('glb')}: no animations`);

        const clip = {};
        for (const frame of frames) {
            mixer.setTime(frame / fps);
            character.updateMatrixWorld(true);
            // The shot's camera and light; the character is not moved (place: false), only
            // the camera's near and far fitted to it.
            glint.applyGlintShot(pkg, frame, { camera, light, object: character, place: false });
            clip[frame] = [camera.near, camera.far];
            for (const mesh of hair) glint.updateGlintMaterial(material, { object: mesh, camera, light, frame });
            renderer.render(scene, camera);
            put(`glint-frame-${names[i]}.${String(frame).padStart(4, '0')}`, canvas.toDataURL('image/png'));
        }
        // world: the whole shot (character, camera, light) again under one parent that moves,
        // turns and scales it non-uniformly (a shear, seen from the camera's frame). The head
        // frame is three.js's skeleton's, so M carries the parent too and the pictures stay.
        if (q.get('world') && q.get('world').split(',').includes(names[i])) {
            const world = new THREE.Group();
            world.matrixAutoUpdate = false;
            world.matrix.compose(new THREE.Vector3(0.7, -0.3, 2.0), new THREE.Quaternion().setFromEuler(new THREE.Euler(0.3, 1.2, -0.2)),
                                 new THREE.Vector3(1.5, 0.8, 1.2));
            scene.add(world);
            world.add(character, light);
            if (light.target) world.add(light.target);
            for (const frame of frames) {
                mixer.setTime(frame / fps);
                // applyGlintShot places a camera at the scene's top level: there, then under the
                // parent with the same local transform; near and far as the unmoved shot's.
                scene.add(camera);
                glint.applyGlintShot(pkg, frame, { camera, light });
                world.add(camera);
                [camera.near, camera.far] = clip[frame];
                camera.updateProjectionMatrix();
                scene.updateMatrixWorld(true);
                for (const mesh of hair) glint.updateGlintMaterial(material, { object: mesh, camera, light, frame });
                renderer.render(scene, camera);
                put(`glint-frame-${names[i]}-world.${String(frame).padStart(4, '0')}`, canvas.toDataURL('image/png'));
            }
        }
        put(`glint-note-${names[i]}`, `clips ${gltf.animations.map((c) => c.name).join(' ')}; hair ${hair.map((m) => m.type).join(' ')}` +
                                      (pkg.head ? `; ${headBindCheck(glint, pkg, hair[0])}` : '; no head'));
        if (pkg.head) put(`glint-note-${names[i]}-errors`, headErrors(glint, pkg, hair[0], camera, light, material));
        material.dispose();
        black.dispose();
    }
    // bad: packages whose loading must fail; what loadGlintPackage says of each.
    const bad = q.get('bad') ? q.get('bad').split(',') : [];
    for (let i = 0; i < bad.length; ++i) {
        const glint = await import(new URL('glint_highlight.js', new URL(bad[i], location.href)).href);
        put(`glint-note-bad${i}`, await glint.loadGlintPackage(bad[i]).then(() => 'loaded', (e) => e.message));
    }
    status.textContent = 'done';
}

// The head bone three.js made, at the bind pose (the mesh's bindMatrix times the inverse of
// the bone's inverse bind matrix: where the skeleton puts it with no animation), against the
// package's head.bind_world (Glint's, in the file's world): GLTFLoader keeps the glTF nodes'
// transforms, so they agree without a turn or a scale between them. Its largest difference.
function headBindCheck(glint, pkg, mesh) {
    const bone = glint.glintHeadBone(pkg, mesh);
    const i = mesh.skeleton.bones.indexOf(bone);
    if (i < 0) return `head ${bone.name}: not on the mesh's skeleton`;
    const bind = new THREE.Matrix4().copy(mesh.skeleton.boneInverses[i]).invert().premultiply(mesh.bindMatrix);
    const d = Math.max(...bind.elements.map((x, k) => Math.abs(x - pkg.head.bindWorld.elements[k])));
    return `head ${bone.name}; bind pose differs from head.bind_world by ${d.toExponential(2)}`;
}

// What a head package says on a mesh without its bone: a plain Mesh, and the character with
// the head bone renamed. One message a line.
function headErrors(glint, pkg, mesh, camera, light, material) {
    const said = [];
    const attempt = (what) => {
        try {
            what();
            said.push('no error');
        } catch (e) {
            said.push(e.message);
        }
    };
    attempt(() => glint.updateGlintMaterial(material, { object: new THREE.Mesh(mesh.geometry), camera, light, frame: 1 }));
    const bone = glint.glintHeadBone(pkg, mesh);
    const name = bone.name;
    bone.name = 'NotTheHead';
    attempt(() => glint.updateGlintMaterial(material, { object: mesh, camera, light, frame: 1 }));
    attempt(() => glint.applyGlintShot(pkg, 1, { camera, object: mesh, place: true }));
    // The bone passed by hand is followed whatever its name.
    attempt(() => glint.updateGlintMaterial(material, { object: mesh, camera, light, frame: 1, head: bone }));
    bone.name = name;
    // A rigid mesh parented to the head bone (a hat, hair not skinned) finds it among its ancestors.
    const hat = new THREE.Mesh(mesh.geometry);
    bone.add(hat);
    said.push(glint.glintHeadBone(pkg, hat) === bone ? `a mesh under the bone follows '${name}'` : 'a mesh under the bone: wrong bone');
    bone.remove(hat);
    return said.join('\n');
}

main().catch((e) => { status.textContent = `error: ${e && e.stack ? e.stack : e}`; });
