#pragma once
// A character from one file: its meshes with their materials, the node tree, the skins
// (joints, inverse bind matrices, up to kMaxInfluences weights per vertex), the morph
// targets, and the animations of nodes and morph weights (docs/characters.md,
// docs/meshes.md). Read through Assimp (glTF 2.0 / GLB, VRM, FBX, Collada, PMX, ...) or
// OpenMesh (OBJ, OFF, PLY, STL, OM: one rigid mesh, no nodes to animate).
//
// How a vertex moves (linear blend skinning, morph targets first):
//     p' = sum_i w_i J_i (p + sum_k m_k dp_k)        n' = cof(sum_i w_i J_i) (n + sum_k m_k dn_k)
// with J_i = worldToModel * world(joint node, t) * inverseBind (the palette, one matrix per
// Skin::joints entry), m_k the morph weights at t, and cof the cofactor matrix of the
// linear part (the inverse transpose up to a positive factor, so non-uniform scale keeps
// normals perpendicular). Every sub-mesh is skinned: a mesh without a skin in the file
// gets one influence, the node that carries it, whose inverse bind matrix is the inverse
// of that node's rest world transform (its vertices are stored at that transform), so a
// rigid hat under the head bone moves with the head. deformMesh (the CPU reference) and
// the renderer's vertex stage compute the same thing.

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "glint/io/asset_access.hpp"
#include "glint/io/mesh.hpp"

namespace glint {

// Influences per vertex (glTF JOINTS_0/WEIGHTS_0 and JOINTS_1/WEIGHTS_1).
inline constexpr int kMaxInfluences = 8;

struct CharacterNode {
    std::string name;
    int parent = -1;                 // index into Character::nodes; -1 for the root
    glm::dmat4 rest{1.0};            // local transform without animation (parent <- node)
    std::optional<std::size_t> gltfIndex;   // the node's index in a glTF file's "nodes"
};

// One entry of the skinning palette: a node and the inverse bind matrix it is used with.
struct SkinJoint {
    std::size_t node = 0;
    glm::dmat4 inverseBind{1.0};
    bool fromSkin = false;           // a joint of a skin in the file (else a rigid mesh's own node)
};

// A vertex's influences: palette indices and weights, the largest first; unused slots
// have weight 0. The weights of a vertex sum to 1.
struct VertexInfluences {
    std::array<std::uint16_t, kMaxInfluences> joints{};
    std::array<float, kMaxInfluences> weights{};
};

// A morph target (glTF primitive target, VRM expression target, FBX blend shape) of one
// sub-mesh: position (and normal) offsets of the sub-mesh's vertices
// [firstVertex, firstVertex + vertexCount), in the same frame as the stored positions.
struct MorphTarget {
    std::string name;                // glTF extras.targetNames, else "target_K"
    std::size_t subMesh = 0;
    std::size_t firstVertex = 0;
    std::size_t vertexCount = 0;
    std::vector<glm::vec3> positionDeltas;   // vertexCount
    std::vector<glm::vec3> normalDeltas;     // vertexCount, or empty
    std::size_t node = 0;            // the node whose weights drive it (animations)
    std::size_t slot = 0;            // its index among that node's mesh's targets
    float defaultWeight = 0.0f;      // glTF mesh.weights
};

// Everything the renderer needs besides MeshData to deform it.
struct Skin {
    std::vector<SkinJoint> joints;              // the palette
    std::vector<VertexInfluences> influences;   // one per MeshData vertex
    std::vector<MorphTarget> morphs;
    // For deformation()'s bounds (computeSkinBounds): per palette entry the box of the
    // vertices it moves (stored frame), per morph target its largest offset.
    std::vector<Aabb> jointBounds;
    std::vector<float> morphReach;

    bool empty() const { return influences.empty(); }
};

// Fills Skin::jointBounds and Skin::morphReach from the mesh (loadCharacter does; an
// engine that fills a Skin itself calls it once).
void computeSkinBounds(const MeshData& mesh, Skin& skin);

// The per-frame values that deform a skinned mesh: one model-local matrix per palette
// entry (J_i above) and one weight per morph target; `bounds` holds every deformed vertex
// (a conservative box, model-local).
struct MeshDeformation {
    std::vector<glm::mat4> joints;
    std::vector<float> morphWeights;
    Aabb bounds;

    bool empty() const { return joints.empty(); }
};

// Keys in seconds. Between keys: translation and scale linear, rotation shortest-path
// slerp; before the first and after the last the end values hold (glTF's clamping).
struct VectorKey {
    double time = 0.0;
    glm::dvec3 value{0.0};
};
struct RotationKey {
    double time = 0.0;
    glm::dquat value{1.0, 0.0, 0.0, 0.0};
};
// A node's animation: each path with keys replaces that part of the rest transform.
struct NodeChannel {
    std::size_t node = 0;
    std::vector<VectorKey> position, scale;
    std::vector<RotationKey> rotation;
};
// Morph weights of one node's mesh over time: weights[k][slot] at times[k].
struct MorphChannel {
    std::size_t node = 0;
    std::vector<double> times;
    std::vector<std::vector<float>> weights;
};

struct CharacterAnimation {
    std::string name;
    std::vector<NodeChannel> nodes;
    std::vector<MorphChannel> morphs;
};

// What the file says about the humanoid (VRM's extensions), when it has one.
struct VrmInfo {
    int version = 0;                      // 0 (the "VRM" extension, 0.x) or 1 ("VRMC_vrm", 1.0)
    std::optional<std::size_t> headNode;  // index into Character::nodes
    std::string headPath;                 // JSON path of the head entry, for messages
};

// A camera the file places at one of its nodes, as Assimp reads it (FBX, Collada; a glTF
// shot's cameras are read by importScene from the JSON): the shot's lens and the axes it
// looks along in its node's frame. Lengths in metres, as the nodes' (FBX converted).
struct CharacterCamera {
    std::string name;                     // Assimp's: the node's name
    std::size_t node = 0;                 // index into Character::nodes
    glm::dvec3 lookAt{0.0, 0.0, -1.0};    // node frame (FBX: +X)
    glm::dvec3 up{0.0, 1.0, 0.0};
    double horizontalFov = 0.0;           // the whole horizontal angle, radians (FBX FieldOfView); 0: none
    double aspect = 0.0;                  // width / height; 0: unknown
    double nearPlane = 0.0, farPlane = 0.0;   // 0: unknown
    bool orthographic = false;
};

// A light the file places at one of its nodes (as CharacterCamera).
struct CharacterLight {
    std::string name;
    std::size_t node = 0;
    bool directional = true;              // else a point light (spots are used as points)
    glm::dvec3 direction{0.0, 0.0, -1.0}; // node frame, the way the light travels
};

struct Character {
    std::filesystem::path file;
    MeshData mesh;                        // every sub-mesh, vertices at their bind pose
    Skin skin;                            // one influence set per vertex (empty for OpenMesh files)
    std::vector<std::size_t> subMeshNodes;   // the node carrying each sub-mesh
    std::vector<CharacterNode> nodes;     // parents before children; empty for OpenMesh files
    std::vector<CharacterAnimation> animations;
    std::optional<VrmInfo> vrm;           // what was left out while loading: mesh.warnings
    std::vector<CharacterCamera> cameras; // Assimp's (every format but glTF, whose shot importScene reads)
    std::vector<CharacterLight> lights;

    std::optional<std::size_t> findNode(std::string_view name) const;
    // The names of the nodes that are joints of a skin, in node order (every node's name
    // when no skin names any joint).
    std::vector<std::string> jointNames() const;
    bool isSkinned() const;               // some vertex moves with a joint of a skin
};

// Which animation moves what: empty = each node (and morph set) takes its channel from the
// first animation in the file that animates it (as importScene does, docs/scene-import.md);
// else only the animation of that name.
struct AnimationChoice {
    std::string animation;
};

struct CharacterPose {
    std::vector<glm::dmat4> world;        // per node: node -> world at that time
    std::vector<float> morphWeights;      // per Skin::morphs entry
};

// Reads a character (the extension picks the reader, as loadMesh does; ".vrm" is read
// as glTF binary). The checks of docs/security.md run first. Throws InputError naming
// the file and the place (a glTF JSON path where the problem is in the JSON): unreadable
// or unknown files, joint indices out of range, weights that are not finite or sum to 0,
// joints that are not in the scene, missing or singular inverse bind matrices, morph
// targets whose vertex counts don't match, bad VRM humanoid entries, and whatever
// loadMesh refuses.
Character loadCharacter(const std::filesystem::path& file, const AssetAccess& access = {});

// Which of the file's animations exist and the time span of their keys (seconds).
struct AnimationSpan {
    double start = 0.0, end = 0.0;        // earliest / latest key; 0, 0 without animation
    double keySpacing = 0.0;              // the smallest gap between two keys (0 when static)
    bool animated = false;
};
// The span of the channels `choice` uses (every node's and morph set's).
AnimationSpan animationSpan(const Character& character, const AnimationChoice& choice = {});
// Throws InputError (naming the file) when `choice` names an animation the file lacks,
// listing the ones it has.
void checkAnimationChoice(const Character& character, const AnimationChoice& choice);

// The world transform of every node and the morph weights at `seconds` (the rest pose
// for a file without animation).
CharacterPose poseAt(const Character& character, double seconds, const AnimationChoice& choice = {});
// The rest pose: every node at its rest transform, the morphs at their default weights.
CharacterPose restPose(const Character& character);
// The world transform of one node at `seconds` (the product down its path only).
glm::dmat4 nodeWorldAt(const Character& character, std::size_t node, double seconds,
                       const AnimationChoice& choice = {});
// The node's world transform at the bind pose: the inverse of its inverse bind matrix in
// the skin that `subMeshes` use (the first skin joint of that node otherwise), else its
// rest world transform.
glm::dmat4 bindWorld(const Character& character, std::size_t node);

// The palette and weights of a pose in a model frame (model -> world = `modelToWorld`).
MeshDeformation deformation(const Character& character, const CharacterPose& pose,
                            const glm::dmat4& modelToWorld = glm::dmat4(1.0));

// The CPU reference of the deformation (the renderer's vertex stage computes the same):
// morph targets, then linear blend skinning; normals by the cofactor matrix of the blended
// transform, renormalised. Returns the mesh with positions and normals replaced.
MeshData deformMesh(const MeshData& mesh, const Skin& skin, const MeshDeformation& deformation);

// The character at its rest pose as one mesh, world space: what loadMesh returns.
MeshData restMesh(const Character& character);

}  // namespace glint
