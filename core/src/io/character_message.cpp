// A Character as bytes and back (io/character_message.hpp).
#include "io/character_message.hpp"

#include <cmath>
#include <limits>
#include <memory>

namespace glint::detail {

namespace {

// Every field of these structs travels (or is named in the header as one that does not):
// a field added to one must be added here too. Each mirror lists the fields in order, so
// the size check fails to compile until it is.
struct SubMeshFields {
    std::string name;
    std::size_t firstTriangle, triangleCount;
    std::string material, baseColorTexture, node;
    glm::dvec4 baseColor;
    std::optional<std::size_t> baseColorImage;
};
static_assert(sizeof(SubMesh) == sizeof(SubMeshFields), "SubMesh changed: carry its new fields (character_message.cpp)");
struct EmbeddedImageFields {
    std::string file, where, format;
    std::shared_ptr<const std::string> bytes;
};
static_assert(sizeof(EmbeddedImage) == sizeof(EmbeddedImageFields), "EmbeddedImage changed: carry its new fields (character_message.cpp)");
static_assert(sizeof(MeshData) == 7 * sizeof(std::vector<int>), "MeshData changed: carry its new fields (character_message.cpp)");
struct SkinJointFields {
    std::size_t node;
    glm::dmat4 inverseBind;
    bool fromSkin;
};
static_assert(sizeof(SkinJoint) == sizeof(SkinJointFields), "SkinJoint changed: carry its new fields (character_message.cpp)");
struct MorphTargetFields {
    std::string name;
    std::size_t subMesh, firstVertex, vertexCount;
    std::vector<glm::vec3> positionDeltas, normalDeltas;
    std::size_t node, slot;
    float defaultWeight;
};
static_assert(sizeof(MorphTarget) == sizeof(MorphTargetFields), "MorphTarget changed: carry its new fields (character_message.cpp)");
static_assert(sizeof(Skin) == 5 * sizeof(std::vector<int>), "Skin changed: carry its new fields (character_message.cpp)");
struct CharacterNodeFields {
    std::string name;
    int parent;
    glm::dmat4 rest;
    std::optional<std::size_t> gltfIndex;
};
static_assert(sizeof(CharacterNode) == sizeof(CharacterNodeFields), "CharacterNode changed: carry its new fields (character_message.cpp)");
struct NodeChannelFields {
    std::size_t node;
    std::vector<VectorKey> position, scale;
    std::vector<RotationKey> rotation;
};
static_assert(sizeof(NodeChannel) == sizeof(NodeChannelFields), "NodeChannel changed: carry its new fields (character_message.cpp)");
struct MorphChannelFields {
    std::size_t node;
    std::vector<double> times;
    std::vector<std::vector<float>> weights;
};
static_assert(sizeof(MorphChannel) == sizeof(MorphChannelFields), "MorphChannel changed: carry its new fields (character_message.cpp)");
struct CharacterAnimationFields {
    std::string name;
    std::vector<NodeChannel> nodes;
    std::vector<MorphChannel> morphs;
};
static_assert(sizeof(CharacterAnimation) == sizeof(CharacterAnimationFields),
              "CharacterAnimation changed: carry its new fields (character_message.cpp)");
struct CharacterFields {
    std::filesystem::path file;
    MeshData mesh;
    Skin skin;
    std::vector<std::size_t> subMeshNodes;
    std::vector<CharacterNode> nodes;
    std::vector<CharacterAnimation> animations;
    std::optional<VrmInfo> vrm;
    std::vector<CharacterCamera> cameras;
    std::vector<CharacterLight> lights;
};
static_assert(sizeof(Character) == sizeof(CharacterFields), "Character changed: carry its new fields (character_message.cpp)");
struct CharacterCameraFields {
    std::string name;
    std::size_t node;
    glm::dvec3 lookAt, up;
    double horizontalFov, aspect, nearPlane, farPlane;
    bool orthographic;
};
static_assert(sizeof(CharacterCamera) == sizeof(CharacterCameraFields), "CharacterCamera changed: carry its new fields (character_message.cpp)");
struct CharacterLightFields {
    std::string name;
    std::size_t node;
    bool directional;
    glm::dvec3 direction;
};
static_assert(sizeof(CharacterLight) == sizeof(CharacterLightFields), "CharacterLight changed: carry its new fields (character_message.cpp)");

bool finite(double v) { return std::isfinite(v); }
bool finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
bool finite(const glm::dvec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
bool finite(const glm::dmat4& m) {
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            if (!std::isfinite(m[c][r])) return false;
    return true;
}

template <class Keys>
bool keysGood(const Keys& keys) {
    for (std::size_t k = 0; k < keys.size(); ++k) {
        if (!std::isfinite(keys[k].time) || (k > 0 && keys[k].time < keys[k - 1].time)) return false;
        const auto& v = keys[k].value;
        for (int i = 0; i < static_cast<int>(sizeof(v) / sizeof(double)); ++i)
            if (!std::isfinite(v[i])) return false;
    }
    return true;
}

}  // namespace

void writeCharacter(MessageWriter& w, const Character& c) {
    const MeshData& m = c.mesh;
    w.array(m.positions);
    w.array(m.normals);
    w.array(m.uvs);
    w.array(m.triangles);
    w.u64(m.subMeshes.size());
    for (const SubMesh& s : m.subMeshes) {
        w.str(s.name);
        w.u64(s.firstTriangle);
        w.u64(s.triangleCount);
        w.str(s.material);
        w.str(s.baseColorTexture);
        w.str(s.node);
        w.pod(s.baseColor);
        w.u64(s.baseColorImage ? *s.baseColorImage + 1 : 0);
    }
    w.u64(m.warnings.size());
    for (const std::string& s : m.warnings) w.str(s);
    // The embedded images' bytes as the file holds them (`file` does not travel).
    w.u64(m.images.size());
    for (const EmbeddedImage& img : m.images) {
        w.str(img.where);
        w.str(img.format);
        w.str(img.bytes ? *img.bytes : std::string());
    }

    w.u64(c.skin.joints.size());
    for (const SkinJoint& j : c.skin.joints) {
        w.u64(j.node);
        w.pod(j.inverseBind);
        w.u64(j.fromSkin ? 1 : 0);
    }
    w.array(c.skin.influences);
    w.u64(c.skin.morphs.size());
    for (const MorphTarget& t : c.skin.morphs) {
        w.str(t.name);
        w.u64(t.subMesh);
        w.u64(t.firstVertex);
        w.u64(t.vertexCount);
        w.array(t.positionDeltas);
        w.array(t.normalDeltas);
        w.u64(t.node);
        w.u64(t.slot);
        w.pod(t.defaultWeight);
    }
    w.array(c.subMeshNodes);
    w.u64(c.nodes.size());
    for (const CharacterNode& n : c.nodes) {
        w.str(n.name);
        w.pod(static_cast<std::int64_t>(n.parent));
        w.pod(n.rest);
    }
    w.u64(c.animations.size());
    for (const CharacterAnimation& a : c.animations) {
        w.str(a.name);
        w.u64(a.nodes.size());
        for (const NodeChannel& ch : a.nodes) {
            w.u64(ch.node);
            w.array(ch.position);
            w.array(ch.scale);
            w.array(ch.rotation);
        }
        w.u64(a.morphs.size());
        for (const MorphChannel& ch : a.morphs) {
            w.u64(ch.node);
            w.array(ch.times);
            w.u64(ch.weights.size());
            for (const std::vector<float>& k : ch.weights) w.array(k);
        }
    }
    w.u64(c.cameras.size());
    for (const CharacterCamera& k : c.cameras) {
        w.str(k.name);
        w.u64(k.node);
        w.pod(k.lookAt);
        w.pod(k.up);
        w.pod(k.horizontalFov);
        w.pod(k.aspect);
        w.pod(k.nearPlane);
        w.pod(k.farPlane);
        w.u64(k.orthographic ? 1 : 0);
    }
    w.u64(c.lights.size());
    for (const CharacterLight& l : c.lights) {
        w.str(l.name);
        w.u64(l.node);
        w.u64(l.directional ? 1 : 0);
        w.pod(l.direction);
    }
}

std::string readCharacter(MessageReader& r, Character& c) {
    c = Character{};
    MeshData& m = c.mesh;
    m.positions = r.array<glm::vec3>();
    m.normals = r.array<glm::vec3>();
    m.uvs = r.array<glm::vec2>();
    m.triangles = r.array<glm::uvec3>();
    // Each item's smallest encoding bounds its count: 8 bytes a length or value.
    for (std::uint64_t i = 0, n = r.count(7 * 8 + sizeof(glm::dvec4)); r.ok() && i < n; ++i) {
        SubMesh s;
        s.name = r.str();
        s.firstTriangle = r.u64();
        s.triangleCount = r.u64();
        s.material = r.str();
        s.baseColorTexture = r.str();
        s.node = r.str();
        s.baseColor = r.pod<glm::dvec4>();
        if (const std::uint64_t image = r.u64(); image != 0) s.baseColorImage = static_cast<std::size_t>(image - 1);
        m.subMeshes.push_back(std::move(s));
    }
    for (std::uint64_t i = 0, n = r.count(8); r.ok() && i < n; ++i) m.warnings.push_back(r.str());
    for (std::uint64_t i = 0, n = r.count(3 * 8); r.ok() && i < n; ++i) {
        EmbeddedImage img;
        img.where = r.str();
        img.format = r.str();
        img.bytes = std::make_shared<const std::string>(r.str());
        m.images.push_back(std::move(img));
    }

    for (std::uint64_t i = 0, n = r.count(16 + sizeof(glm::dmat4)); r.ok() && i < n; ++i) {
        SkinJoint j;
        j.node = r.u64();
        j.inverseBind = r.pod<glm::dmat4>();
        j.fromSkin = r.u64() != 0;
        c.skin.joints.push_back(j);
    }
    c.skin.influences = r.array<VertexInfluences>();
    for (std::uint64_t i = 0, n = r.count(8 * 8 + sizeof(float)); r.ok() && i < n; ++i) {
        MorphTarget t;
        t.name = r.str();
        t.subMesh = r.u64();
        t.firstVertex = r.u64();
        t.vertexCount = r.u64();
        t.positionDeltas = r.array<glm::vec3>();
        t.normalDeltas = r.array<glm::vec3>();
        t.node = r.u64();
        t.slot = r.u64();
        t.defaultWeight = r.pod<float>();
        c.skin.morphs.push_back(std::move(t));
    }
    c.subMeshNodes = r.array<std::size_t>();
    for (std::uint64_t i = 0, n = r.count(16 + sizeof(glm::dmat4)); r.ok() && i < n; ++i) {
        CharacterNode node;
        node.name = r.str();
        const auto parent = r.pod<std::int64_t>();
        node.parent = parent >= -1 && parent < std::numeric_limits<int>::max() ? static_cast<int>(parent) : -2;
        node.rest = r.pod<glm::dmat4>();
        c.nodes.push_back(std::move(node));
    }
    for (std::uint64_t i = 0, n = r.count(3 * 8); r.ok() && i < n; ++i) {
        CharacterAnimation a;
        a.name = r.str();
        for (std::uint64_t k = 0, nk = r.count(4 * 8); r.ok() && k < nk; ++k) {
            NodeChannel ch;
            ch.node = r.u64();
            ch.position = r.array<VectorKey>();
            ch.scale = r.array<VectorKey>();
            ch.rotation = r.array<RotationKey>();
            a.nodes.push_back(std::move(ch));
        }
        for (std::uint64_t k = 0, nk = r.count(3 * 8); r.ok() && k < nk; ++k) {
            MorphChannel ch;
            ch.node = r.u64();
            ch.times = r.array<double>();
            for (std::uint64_t q = 0, nq = r.count(8); r.ok() && q < nq; ++q) ch.weights.push_back(r.array<float>());
            a.morphs.push_back(std::move(ch));
        }
        c.animations.push_back(std::move(a));
    }
    for (std::uint64_t i = 0, n = r.count(4 * 8 + 2 * sizeof(glm::dvec3) + 4 * sizeof(double)); r.ok() && i < n; ++i) {
        CharacterCamera k;
        k.name = r.str();
        k.node = r.u64();
        k.lookAt = r.pod<glm::dvec3>();
        k.up = r.pod<glm::dvec3>();
        k.horizontalFov = r.pod<double>();
        k.aspect = r.pod<double>();
        k.nearPlane = r.pod<double>();
        k.farPlane = r.pod<double>();
        k.orthographic = r.u64() != 0;
        c.cameras.push_back(std::move(k));
    }
    for (std::uint64_t i = 0, n = r.count(3 * 8 + sizeof(glm::dvec3)); r.ok() && i < n; ++i) {
        CharacterLight l;
        l.name = r.str();
        l.node = r.u64();
        l.directional = r.u64() != 0;
        l.direction = r.pod<glm::dvec3>();
        c.lights.push_back(std::move(l));
    }
    if (!r.ok()) return "it ends before the character does";
    if (!r.atEnd()) return "it has bytes after the character";
    return characterShapeProblem(c);
}

std::string characterShapeProblem(const Character& c) {
    const MeshData& m = c.mesh;
    const std::size_t vertices = m.positions.size();
    if (vertices > 0xFFFFFFFFull) return "more than 2^32 vertices";
    if (m.normals.size() != vertices) return "the normals are not one per vertex";
    if (!m.uvs.empty() && m.uvs.size() != vertices) return "the UVs are not one per vertex";
    for (const glm::vec3& p : m.positions)
        if (!finite(p)) return "a vertex position is not finite";
    for (const glm::vec3& n : m.normals)
        if (!finite(n)) return "a normal is not finite";
    for (const glm::vec2& t : m.uvs)
        if (!std::isfinite(t.x) || !std::isfinite(t.y)) return "a UV is not finite";
    for (const glm::uvec3& t : m.triangles)
        if (t.x >= vertices || t.y >= vertices || t.z >= vertices) return "a triangle refers to a vertex past the last";
    if (!m.triangles.empty() && m.subMeshes.empty()) return "triangles without a sub-mesh";
    for (const SubMesh& s : m.subMeshes) {
        if (s.firstTriangle > m.triangles.size() || s.triangleCount > m.triangles.size() - s.firstTriangle)
            return "sub-mesh '" + s.name + "' runs past the last triangle";
        for (int k = 0; k < 4; ++k)
            if (!finite(s.baseColor[k])) return "sub-mesh '" + s.name + "' has a base colour that is not finite";
        if (s.baseColorImage && *s.baseColorImage >= m.images.size())
            return "sub-mesh '" + s.name + "' uses an embedded image past the last";
    }
    for (const EmbeddedImage& img : m.images)
        if (!img.bytes || img.bytes->empty()) return "an embedded image (" + img.where + ") has no bytes";

    const std::size_t nodes = c.nodes.size();
    if (nodes == 0) return "no nodes";
    if (nodes > 0xFFFF) return "more than 65535 nodes";
    std::vector<unsigned> depth(nodes, 0);
    for (std::size_t i = 0; i < nodes; ++i) {
        const int p = c.nodes[i].parent;
        if (p < -1 || (p >= 0 && static_cast<std::size_t>(p) >= i)) return "a node's parent does not come before it";
        if ((p == -1) != (i == 0)) return "the nodes do not form one tree from the first";
        if (p >= 0 && (depth[i] = depth[static_cast<std::size_t>(p)] + 1) > 1001) return "the node tree is deeper than 1000";
        if (!finite(c.nodes[i].rest)) return "a node's transform is not finite";
    }
    if (c.subMeshNodes.size() != m.subMeshes.size()) return "the sub-meshes' nodes are not one per sub-mesh";
    for (const std::size_t n : c.subMeshNodes)
        if (n >= nodes) return "a sub-mesh's node is past the last node";

    const Skin& s = c.skin;
    if (s.joints.size() > 0xFFFF) return "more than 65535 joints";
    for (const SkinJoint& j : s.joints) {
        if (j.node >= nodes) return "a joint's node is past the last node";
        if (!finite(j.inverseBind)) return "an inverse bind matrix is not finite";
    }
    if (!s.influences.empty() && s.influences.size() != vertices) return "the joint weights are not one set per vertex";
    for (const VertexInfluences& vi : s.influences)
        for (std::size_t k = 0; k < static_cast<std::size_t>(kMaxInfluences); ++k) {
            if (vi.joints[k] >= s.joints.size()) return "a vertex refers to a joint past the last";
            if (!std::isfinite(vi.weights[k]) || vi.weights[k] < 0.0f) return "a joint weight is not finite or is negative";
        }
    for (const MorphTarget& t : s.morphs) {
        const std::string tw = "morph target '" + t.name + "'";
        if (t.subMesh >= m.subMeshes.size()) return tw + " belongs to a sub-mesh past the last";
        if (t.firstVertex > vertices || t.vertexCount > vertices - t.firstVertex) return tw + " runs past the last vertex";
        if (t.positionDeltas.size() != t.vertexCount) return tw + " has not one offset per vertex";
        if (!t.normalDeltas.empty() && t.normalDeltas.size() != t.vertexCount) return tw + " has not one normal offset per vertex";
        if (t.node >= nodes) return tw + " is driven by a node past the last";
        if (!std::isfinite(t.defaultWeight)) return tw + " has a weight that is not finite";
        for (const glm::vec3& d : t.positionDeltas)
            if (!finite(d)) return tw + " has an offset that is not finite";
        for (const glm::vec3& d : t.normalDeltas)
            if (!finite(d)) return tw + " has an offset that is not finite";
    }

    for (const CharacterCamera& k : c.cameras) {
        if (k.node >= nodes) return "a camera's node is past the last node";
        if (!finite(k.lookAt) || !finite(k.up) || !std::isfinite(k.horizontalFov) || !std::isfinite(k.aspect) ||
            !std::isfinite(k.nearPlane) || !std::isfinite(k.farPlane))
            return "a camera's lens or axes are not finite";
    }
    for (const CharacterLight& l : c.lights) {
        if (l.node >= nodes) return "a light's node is past the last node";
        if (!finite(l.direction)) return "a light's direction is not finite";
    }

    for (const CharacterAnimation& a : c.animations) {
        const std::string aw = "animation '" + a.name + "'";
        for (const NodeChannel& ch : a.nodes) {
            if (ch.node >= nodes) return aw + " moves a node past the last";
            if (!keysGood(ch.position) || !keysGood(ch.scale) || !keysGood(ch.rotation))
                return aw + " has keys that are not finite or not in time order";
        }
        for (const MorphChannel& ch : a.morphs) {
            if (ch.node >= nodes) return aw + " weighs the morph targets of a node past the last";
            if (ch.weights.size() != ch.times.size()) return aw + " has morph weights that are not one set per key";
            for (std::size_t k = 0; k < ch.times.size(); ++k) {
                if (!std::isfinite(ch.times[k]) || (k > 0 && ch.times[k] < ch.times[k - 1]))
                    return aw + " has keys that are not finite or not in time order";
                for (const float w : ch.weights[k])
                    if (!std::isfinite(w)) return aw + " has a morph weight that is not finite";
            }
        }
    }
    return {};
}

}  // namespace glint::detail
