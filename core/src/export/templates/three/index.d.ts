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
    /** Model-local -> world, 16 numbers, column-major (Matrix4.fromArray); with a head, the head's frame at this frame. */
    model_matrix: number[];
    /** Baked packages: the six face files, +X -X +Y -Y +Z -Z. */
    cube?: string[];
}

/** glint_params.json's "head" (a preset with scene.head): the model frame is the joint's world transform times `front`. */
export interface GlintHeadParams {
    joint: string;
    /** The front rotation F, 16 numbers, column-major. */
    front: number[];
    /** The joint's world transform at the bind pose in the exported file's world, 16 numbers, column-major. */
    bind_world: number[];
}

/** A head package's head, read from glint_params.json. */
export interface GlintHead {
    joint: string;
    front: THREE.Matrix4;
    bindWorld: THREE.Matrix4;
}

export interface GlintPackage {
    url: string;
    params: Record<string, unknown> & { frames: GlintFrame[]; head?: GlintHeadParams };
    frames: GlintFrame[];
    /** Direct packages: the masks as the direct material samples them (half floats, each layer's rows between two zero rows); baked: the PNG atlas. */
    masks: THREE.Texture;
    /** The head the package follows (the model frame is its bone's matrixWorld times front), or null. */
    head: GlintHead | null;
    /** Baked packages: one CubeTexture per frame. */
    cubes?: THREE.CubeTexture[];
}

export interface GlintFrameInputs {
    /** The mesh the material is on (a head package: the SkinnedMesh, or an object whose skeleton has the head bone). */
    object: THREE.Object3D;
    camera: THREE.Camera;
    light: THREE.PointLight | THREE.DirectionalLight | GlintLight;
    frame: number;
    /** A head package: the bone to follow instead of the skeleton's bone named as the package's head joint. */
    head?: THREE.Object3D;
}

/** Reads glint_params.json and the masks; `url` defaults to the folder of this module. */
export declare function loadGlintPackage(url?: string | URL): Promise<GlintPackage>;
/** The exported frame nearest to `frame`. */
export declare function glintFrame(pkg: GlintPackage, frame: number): GlintFrame;
/** A head package's bone on `object`: `head` if given, else the skeleton's bone named as the package's head joint; throws naming the bones if none. */
export declare function glintHeadBone(pkg: GlintPackage, object: THREE.Object3D, head?: THREE.Object3D): THREE.Object3D;
/** The model frame now (model-local -> world): the head bone's matrixWorld times front, or (no head) object.matrixWorld. */
export declare function glintModelMatrix(pkg: GlintPackage, object: THREE.Object3D, target?: THREE.Matrix4,
                                         head?: THREE.Object3D): THREE.Matrix4;
/** The camera position and the light in the model frame: a model-local -> world matrix, or an object's local frame (the shader's per-frame inputs). */
export declare function glintLocalEyeAndLight(model: THREE.Object3D | THREE.Matrix4, camera: THREE.Camera,
                                              light: THREE.PointLight | THREE.DirectionalLight | GlintLight,
                                              eye: THREE.Vector3, light4: THREE.Vector4): void;
/** A PointLight or a DirectionalLight, the kind of the package's light. */
export declare function createGlintLight(pkg: GlintPackage, frame?: number): THREE.PointLight | THREE.DirectionalLight;
/** Per frame before rendering: the eye, the light and the frame's data block (and a baked package's cube). */
export declare function updateGlintMaterial(material: THREE.ShaderMaterial & { readonly glintPackage: GlintPackage },
                                            inputs: GlintFrameInputs): GlintFrame;
/** The exported shot on three.js objects: the model matrix on the mesh (`place`, default: no head), the camera, the light (of the shot's kind). */
export declare function applyGlintShot(pkg: GlintPackage, frame: number,
                                       objects: { camera?: THREE.PerspectiveCamera; light?: THREE.PointLight | THREE.DirectionalLight;
                                                  object?: THREE.Object3D; place?: boolean }): GlintFrame;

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
