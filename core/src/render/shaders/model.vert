// A skinned mesh is drawn from the skinning pass's output (shaders/skinning.vert) through
// the same attributes, as a rigid one.
layout(location = 0) in vec3 aPos;
layout(location = 1) in vec3 aNormal;
layout(location = 2) in vec2 aUv;
uniform mat4 uMvp;
uniform float uInflate;   // > 0 for the outline hull
out vec3 vPos;
out vec3 vNormal;
out vec2 vUv;

void main() {
    vPos = aPos;
    vNormal = aNormal;
    vUv = aUv;
    gl_Position = uMvp * vec4(aPos + aNormal * uInflate, 1.0);
}
