// Types of glint_highlight.js (glint export --target three; docs/engines/three.md). Generated: do not edit.
import * as THREE from 'three';

export declare const GLINT_LAYERS: number;
export declare const GLINT_DATA_VEC4S: number;
export declare const GLINT_MASK_WIDTH: number;
export declare const GLINT_MASK_HEIGHT: number;
export declare const GLINT_MASK_ROW0: number;
export declare const GLINT_MASK_ROWS: number;
export declare const glintVertexShader: string;
export declare const glintFragmentShader: string;

/** A light as glint_params.json writes it, model-local. */
export type GlintLight =
    | { type: 'point'; position: [number, number, number] }
    | { type: 'directional'; direction: [number, number, number] };

/** One exported frame of glint_params.json. */
export interface GlintFrame {
    frame: number;
    /** The shader's data block (GLINT_DATA_VEC4S vec4s). */
    data: number[];
    camera: { eye: [number, number, number]; target: [number, number, number]; up: [number, number, number]; fov_y_deg: number };
    light: GlintLight;
    /** Model-local -> world, 16 numbers, column-major (Matrix4.fromArray). */
    model_matrix: number[];
    /** Baked packages: the six face files, +X -X +Y -Y +Z -Z. */
    cube?: string[];
}

export interface GlintPackage {
    url: string;
    params: Record<string, unknown> & { frames: GlintFrame[] };
    frames: GlintFrame[];
    masks: THREE.Texture;
    /** Baked packages: one CubeTexture per frame. */
    cubes?: THREE.CubeTexture[];
}

export interface GlintFrameInputs {
    object: THREE.Object3D;
    camera: THREE.Camera;
    light: THREE.PointLight | THREE.DirectionalLight | GlintLight;
    frame: number;
}

/** Reads glint_params.json and the masks; `url` defaults to the folder of this module. */
export declare function loadGlintPackage(url?: string | URL): Promise<GlintPackage>;
/** The exported frame nearest to `frame`. */
export declare function glintFrame(pkg: GlintPackage, frame: number): GlintFrame;
/** The camera position and the light in `object`'s local frame (the shader's per-frame inputs). */
export declare function glintLocalEyeAndLight(object: THREE.Object3D, camera: THREE.Camera,
                                              light: THREE.PointLight | THREE.DirectionalLight | GlintLight,
                                              eye: THREE.Vector3, light4: THREE.Vector4): void;
/** A PointLight or a DirectionalLight, the kind of the package's light. */
export declare function createGlintLight(pkg: GlintPackage, frame?: number): THREE.PointLight | THREE.DirectionalLight;
/** Per frame before rendering: the eye, the light and the frame's data block (and a baked package's cube). */
export declare function updateGlintMaterial(material: THREE.ShaderMaterial & { readonly glintPackage: GlintPackage },
                                            inputs: GlintFrameInputs): GlintFrame;
/** The exported shot on three.js objects: the model matrix on the mesh, the camera, the light (of the shot's kind). */
export declare function applyGlintShot(pkg: GlintPackage, frame: number,
                                       objects: { camera?: THREE.PerspectiveCamera; light?: THREE.PointLight | THREE.DirectionalLight; object?: THREE.Mesh }): GlintFrame;

/** Toon diffuse + highlight (highlightOnly: the highlight term alone). */
export declare class GlintHighlightMaterial extends THREE.ShaderMaterial {
    constructor(pkg: GlintPackage, options?: { highlightOnly?: boolean });
    highlightOnly: boolean;
    readonly glintPackage: GlintPackage;
    update(inputs: GlintFrameInputs): GlintFrame;
}
// GLINT_TEMPLATE_BEGIN_BAKED

export declare const glintBakedFragmentShader: string;
/** The frame's baked cube map looked up at the gamma-blended pseudonormal, on the toon diffuse. */
export declare class GlintBakedMaterial extends THREE.ShaderMaterial {
    constructor(pkg: GlintPackage, options?: { highlightOnly?: boolean });
    highlightOnly: boolean;
    readonly glintPackage: GlintPackage;
    update(inputs: GlintFrameInputs): GlintFrame;
}
/** The frame's CubeTexture (scene.background or envMap show Glint's cube unmirrored). */
export declare function glintCubeTexture(pkg: GlintPackage, frame: number): THREE.CubeTexture;
// GLINT_TEMPLATE_END_BAKED
