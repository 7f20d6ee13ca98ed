// The skinning pass: morph targets, then linear blend skinning, once per vertex and frame
// (glint/io/character.hpp has the formula; deformMesh in core/src/io/character.cpp is its
// CPU reference and computes the same in double precision). A vertex shader alone, drawn
// as points with rasterization off; transform feedback writes tfPosition and tfNormal,
// which the model pass draws like a rigid mesh's (the outline and the surface share one
// skinning). Built in with the other shaders (render/shader_files.hpp).

layout(location = 0) in vec3 aPos;
layout(location = 1) in vec3 aNormal;
layout(location = 3) in uvec4 aJoints0;    // palette indices, largest weight first
layout(location = 4) in uvec4 aJoints1;
layout(location = 5) in vec4 aWeights0;    // their weights (sum 1; 0 for unused slots)
layout(location = 6) in vec4 aWeights1;

uniform sampler2D uJointMatrices;      // RGBA32F: matrix i's columns in texels 4i .. 4i + 3
uniform sampler2D uMorphDeltas;        // RGBA32F: per target and vertex, (dp, 0) then (dn, 0)
uniform sampler2D uMorphActive;        // RGBA32F, one row: per target with a weight, 2 texels
uniform int uMorphCount;               // targets in uMorphActive

const int JOINT_TEXELS_PER_ROW = 1024;   // kJointTexelsPerRow (renderer.cpp)
const int MORPH_TEXELS_PER_ROW = 4096;   // kMorphTexelsPerRow

ivec2 rowMajor(int texel, int perRow) { return ivec2(texel % perRow, texel / perRow); }

mat4 jointMatrix(uint joint) {
    int t = int(joint) * 4;
    return mat4(texelFetch(uJointMatrices, rowMajor(t, JOINT_TEXELS_PER_ROW), 0),
                texelFetch(uJointMatrices, rowMajor(t + 1, JOINT_TEXELS_PER_ROW), 0),
                texelFetch(uJointMatrices, rowMajor(t + 2, JOINT_TEXELS_PER_ROW), 0),
                texelFetch(uJointMatrices, rowMajor(t + 3, JOINT_TEXELS_PER_ROW), 0));
}

// The cofactor matrix of the linear part, signed like |det| times the inverse transpose:
// normals stay perpendicular under non-uniform scale and outward under mirrors.
mat3 normalTransform(mat3 a) {
    mat3 c = mat3(cross(a[1], a[2]), cross(a[2], a[0]), cross(a[0], a[1]));
    return determinant(a) < 0.0 ? -c : c;
}

out vec3 tfPosition;
out vec3 tfNormal;

void main() {
    vec3 p = aPos;
    vec3 n = aNormal;
    int v = gl_VertexID;
    for (int k = 0; k < uMorphCount; ++k) {
        vec4 target = texelFetch(uMorphActive, ivec2(2 * k, 0), 0);   // (first texel, first vertex, count, weight)
        int first = int(target.y);
        if (v < first || v >= first + int(target.z)) continue;
        int at = int(target.x) + 2 * (v - first);
        p += target.w * texelFetch(uMorphDeltas, rowMajor(at, MORPH_TEXELS_PER_ROW), 0).xyz;
        n += target.w * texelFetch(uMorphDeltas, rowMajor(at + 1, MORPH_TEXELS_PER_ROW), 0).xyz;
    }
    mat4 m = aWeights0.x * jointMatrix(aJoints0.x);
    for (int i = 1; i < 8; ++i) {
        float w = i < 4 ? aWeights0[i] : aWeights1[i - 4];
        if (w == 0.0) break;
        m += w * jointMatrix(i < 4 ? aJoints0[i] : aJoints1[i - 4]);
    }
    tfPosition = (m * vec4(p, 1.0)).xyz;
    vec3 q = normalTransform(mat3(m)) * n;
    float len = length(q);
    tfNormal = len > 0.0 ? q / len : n;
    gl_Position = vec4(0.0, 0.0, 0.0, 1.0);
}
