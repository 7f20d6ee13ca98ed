out vec3 glintPosition;
out vec3 glintNormal;
void main() {
    glintPosition = position;   // model space (the mesh's local frame)
    glintNormal = normal;
    gl_Position = projectionMatrix * modelViewMatrix * vec4(position, 1.0);
}
