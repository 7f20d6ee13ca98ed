// What the test pages' modules share (shots.js, character.js, opened through shots.html by
// run_page.py): a picture or a note into the DOM, where run_page.py reads it, and the
// renderer every picture is drawn with.
import * as THREE from 'three';

// <pre id="ID">TEXT</pre> into the page's frames (glint-frame-NAME: a PNG data URL,
// glint-note-NAME: a text, glint-renderer: the GL's name).
export function put(id, text) {
    const pre = document.createElement('pre');
    pre.id = id;
    pre.textContent = text;
    document.getElementById('glint-frames').appendChild(pre);
}

// The canvas and renderer every picture is drawn with: an opaque drawing buffer (alpha:
// false: the picture as shown, whatever alpha the material writes; three.js's background
// writes the cube's alpha), no antialiasing, black; the GL's name into the DOM.
export function makeRenderer(width, height) {
    const canvas = document.createElement('canvas');
    canvas.width = width;
    canvas.height = height;
    const context = canvas.getContext('webgl2', { alpha: false, antialias: false, preserveDrawingBuffer: true });
    if (!context) throw new Error('no WebGL2 context');
    const renderer = new THREE.WebGLRenderer({ canvas, context, antialias: false, preserveDrawingBuffer: true });
    renderer.setPixelRatio(1);
    renderer.setSize(width, height, false);
    renderer.setClearColor(0x000000, 1);
    put('glint-renderer', `${renderer.outputColorSpace} ${glRenderer(renderer.getContext())}`);
    return { canvas, renderer };
}

function glRenderer(gl) {
    const info = gl.getExtension('WEBGL_debug_renderer_info');
    return gl.getParameter(info ? info.UNMASKED_RENDERER_WEBGL : gl.RENDERER);
}
