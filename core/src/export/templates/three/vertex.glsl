uniform vec3 glintEye;          // the camera position, model space
uniform vec4 glintLight;        // (position, 1) point light, (direction it travels, 0) directional; model space
// The mesh's local frame -> the model frame, set by updateGlintMaterial every frame:
// M^-1 * object.matrixWorld, with M = the head bone's matrixWorld * the front F when the
// package has a head (docs/engines/three.md, "On a skinned character"); exactly the
// identity without one (the mesh's local frame is the model frame).
uniform mat4 glintObjectToModel;
uniform mat3 glintObjectToModelNormal;   // its normal matrix (inverse transpose of the linear part)
out vec3 glintPosition;
out vec3 glintNormal;
flat out vec4 glintViewLight;   // the frame's view and light angles: the same at every vertex
#if defined(GLINT_DIRECT) && GLINT_LAYERS > 0
flat out vec2 glintLayerShifts[GLINT_LAYERS];   // each layer's shift for them (GlintHighlightMaterial's GLINT_LAYER_SHIFT)
#endif
#include <morphtarget_pars_vertex>
#include <skinning_pars_vertex>
void main() {
    // three.js's own morphing and skinning (USE_MORPHTARGETS, USE_SKINNING: set by three.js
    // for a SkinnedMesh or a geometry with morph targets): `transformed` and `objectNormal`
    // are the deformed position and normal in the mesh's local frame.
    #include <skinbase_vertex>
    #include <begin_vertex>
    #include <morphinstance_vertex>
    #include <morphtarget_vertex>
    #include <skinning_vertex>
    #include <beginnormal_vertex>
    #include <morphnormal_vertex>
    #include <skinnormal_vertex>
    glintPosition = (glintObjectToModel * vec4(transformed, 1.0)).xyz;   // model space
    glintNormal = glintObjectToModelNormal * objectNormal;
    glintViewLight = glintFrameAngles(glintEye, glintLight);   // once a vertex, not a pixel
#if defined(GLINT_DIRECT) && GLINT_LAYERS > 0
    for (int i = 0; i < GLINT_LAYERS; ++i) glintLayerShifts[i] = glintLayerShift(glintViewLight, i);
#endif
    gl_Position = projectionMatrix * modelViewMatrix * vec4(transformed, 1.0);
}
