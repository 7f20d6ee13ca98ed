uniform vec3 glintEye;          // the camera position, model space
uniform vec4 glintLight;        // (position, 1) point light, (direction it travels, 0) directional; model space
out vec3 glintPosition;
out vec3 glintNormal;
flat out vec4 glintViewLight;   // the frame's view and light angles: the same at every vertex
void main() {
    glintPosition = position;   // model space (the mesh's local frame)
    glintNormal = normal;
    glintViewLight = glintFrameAngles(glintEye, glintLight);   // once a vertex, not a pixel
    gl_Position = projectionMatrix * modelViewMatrix * vec4(position, 1.0);
}
