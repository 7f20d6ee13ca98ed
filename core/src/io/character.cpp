// Characters: the pose at a time, the skinning palette, the CPU reference of the
// deformation (glint/io/character.hpp, docs/characters.md). The file is read in
// mesh_assimp.cpp (Assimp formats) or by loadMesh (OpenMesh formats).

#include "glint/io/character.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

#include <assimp/anim.h>

#include "glint/error.hpp"
#include "node_animation.hpp"

namespace glint {

namespace detail {
Character loadCharacterWithAssimp(const std::filesystem::path& file, const AssetAccess& access);
bool isAssimpMeshExtension(const std::string& ext);
void checkMeshFileForCharacter(const std::filesystem::path& file);   // mesh.cpp: what loadMesh checks first
}  // namespace detail

namespace {

namespace fs = std::filesystem;

glm::dvec3 toGlm(const aiVector3D& v) { return {double(v.x), double(v.y), double(v.z)}; }

glm::dquat toGlm(const aiQuaternion& q) {
    glm::dquat r;
    r.w = double(q.w);
    r.x = double(q.x);
    r.y = double(q.y);
    r.z = double(q.z);
    return r;
}

bool finite(const glm::dvec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// Shortest-path spherical interpolation of unit quaternions.
glm::dquat slerp(glm::dquat a, glm::dquat b, double t) {
    double d = glm::dot(a, b);
    if (d < 0.0) {
        b = -b;
        d = -d;
    }
    if (d > 0.9995) return glm::normalize(a * (1.0 - t) + b * t);
    const double angle = std::acos(std::min(d, 1.0));
    const double s = std::sin(angle);
    return a * (std::sin((1.0 - t) * angle) / s) + b * (std::sin(t * angle) / s);
}

// The segment of keys (sorted by time) around `t`: index i and weight w in [0,1] between
// keys i and i+1 (w = 0 and i = first/last outside the keyed range: glTF clamps).
template <class Times>
std::pair<std::size_t, double> segment(const Times& timeOf, std::size_t count, double t) {
    if (count <= 1 || t <= timeOf(0)) return {0, 0.0};
    if (t >= timeOf(count - 1)) return {count - 1, 0.0};
    std::size_t lo = 0, hi = count - 1;   // timeOf(lo) < t < timeOf(hi)
    while (hi - lo > 1) {
        const std::size_t mid = (lo + hi) / 2;
        if (timeOf(mid) <= t) lo = mid;
        else hi = mid;
    }
    const double dt = timeOf(hi) - timeOf(lo);
    const double w = dt > 0.0 ? (t - timeOf(lo)) / dt : 0.0;
    return {lo, std::clamp(w, 0.0, 1.0)};
}

glm::dvec3 sampleVector(const std::vector<VectorKey>& keys, double t) {
    const auto [i, w] = segment([&](std::size_t k) { return keys[k].time; }, keys.size(), t);
    if (w == 0.0) return keys[i].value;
    return glm::mix(keys[i].value, keys[i + 1].value, w);
}

glm::dquat sampleRotation(const std::vector<RotationKey>& keys, double t) {
    const auto [i, w] = segment([&](std::size_t k) { return keys[k].time; }, keys.size(), t);
    const glm::dquat a = glm::normalize(keys[i].value);
    if (w == 0.0) return a;
    return glm::normalize(slerp(a, glm::normalize(keys[i + 1].value), w));
}

// Translation, rotation and scale of an affine matrix (a mirror goes into the x scale).
void decompose(const glm::dmat4& m, glm::dvec3& t, glm::dquat& r, glm::dvec3& s) {
    t = glm::dvec3(m[3]);
    glm::dmat3 l(m);
    for (int c = 0; c < 3; ++c) s[c] = glm::length(l[c]);
    if (glm::determinant(l) < 0.0) s.x = -s.x;
    for (int c = 0; c < 3; ++c)
        if (s[c] != 0.0) l[c] /= s[c];
    r = glm::normalize(glm::quat_cast(l));
}

// For every node, the channel that moves it (null: its rest transform), and for every
// node the morph channel that weighs its mesh's targets.
struct Channels {
    std::vector<const NodeChannel*> node;
    std::vector<const MorphChannel*> morph;
};

Channels channelsFor(const Character& c, const AnimationChoice& choice) {
    Channels out;
    out.node.assign(c.nodes.size(), nullptr);
    out.morph.assign(c.nodes.size(), nullptr);
    for (const CharacterAnimation& a : c.animations) {
        if (!choice.animation.empty() && a.name != choice.animation) continue;
        for (const NodeChannel& ch : a.nodes)
            if (ch.node < out.node.size() && out.node[ch.node] == nullptr) out.node[ch.node] = &ch;
        for (const MorphChannel& ch : a.morphs)
            if (ch.node < out.morph.size() && out.morph[ch.node] == nullptr) out.morph[ch.node] = &ch;
        if (!choice.animation.empty()) break;
    }
    return out;
}

glm::dmat4 localAt(const Character& c, const Channels& ch, std::size_t n, double seconds) {
    const NodeChannel* channel = ch.node[n];
    return channel == nullptr ? c.nodes[n].rest : detail::sampleNodeLocal(*channel, c.nodes[n].rest, seconds);
}

float morphWeightAt(const MorphChannel& ch, std::size_t slot, double t) {
    const auto value = [&](std::size_t k) { return slot < ch.weights[k].size() ? double(ch.weights[k][slot]) : 0.0; };
    const auto [i, w] = segment([&](std::size_t k) { return ch.times[k]; }, ch.times.size(), t);
    if (ch.times.empty()) return 0.0f;
    if (w == 0.0) return static_cast<float>(value(i));
    return static_cast<float>(value(i) + w * (value(i + 1) - value(i)));
}

// The cofactor matrix of the linear part, signed so that it equals the inverse transpose
// times |det|: normals stay outward under mirrors, perpendicular under non-uniform scale.
glm::dmat3 normalTransform(const glm::dmat3& a) {
    const glm::dmat3 c(glm::cross(a[1], a[2]), glm::cross(a[2], a[0]), glm::cross(a[0], a[1]));
    return glm::determinant(a) < 0.0 ? -c : c;
}

}  // namespace

namespace detail {

glm::dmat4 sampleNodeLocal(const NodeChannel& ch, const glm::dmat4& rest, double seconds) {
    glm::dvec3 t(0.0), s(1.0);
    glm::dquat r(1.0, 0.0, 0.0, 0.0);
    if (ch.position.empty() || ch.rotation.empty() || ch.scale.empty()) decompose(rest, t, r, s);
    if (!ch.position.empty()) t = sampleVector(ch.position, seconds);
    if (!ch.rotation.empty()) r = sampleRotation(ch.rotation, seconds);
    if (!ch.scale.empty()) s = sampleVector(ch.scale, seconds);
    return glm::translate(glm::dmat4(1.0), t) * glm::dmat4(glm::mat3_cast(r)) * glm::scale(glm::dmat4(1.0), s);
}

NodeChannel channelFromAssimp(const aiNodeAnim& ch, double ticksPerSecond, std::size_t node) {
    NodeChannel out;
    out.node = node;
    for (unsigned k = 0; k < ch.mNumPositionKeys; ++k)
        out.position.push_back(VectorKey{ch.mPositionKeys[k].mTime / ticksPerSecond, toGlm(ch.mPositionKeys[k].mValue)});
    for (unsigned k = 0; k < ch.mNumRotationKeys; ++k)
        out.rotation.push_back(RotationKey{ch.mRotationKeys[k].mTime / ticksPerSecond, toGlm(ch.mRotationKeys[k].mValue)});
    for (unsigned k = 0; k < ch.mNumScalingKeys; ++k)
        out.scale.push_back(VectorKey{ch.mScalingKeys[k].mTime / ticksPerSecond, toGlm(ch.mScalingKeys[k].mValue)});
    const auto byTime = [](const auto& a, const auto& b) { return a.time < b.time; };
    std::stable_sort(out.position.begin(), out.position.end(), byTime);
    std::stable_sort(out.rotation.begin(), out.rotation.end(), byTime);
    std::stable_sort(out.scale.begin(), out.scale.end(), byTime);
    return out;
}

bool channelFinite(const NodeChannel& ch) {
    for (const VectorKey& k : ch.position)
        if (!std::isfinite(k.time) || !finite(k.value)) return false;
    for (const VectorKey& k : ch.scale)
        if (!std::isfinite(k.time) || !finite(k.value)) return false;
    for (const RotationKey& k : ch.rotation)
        if (!std::isfinite(k.time) || !std::isfinite(k.value.w) || !std::isfinite(k.value.x) ||
            !std::isfinite(k.value.y) || !std::isfinite(k.value.z) || glm::length(k.value) == 0.0)
            return false;
    return true;
}

}  // namespace detail

// ---- the character ---------------------------------------------------------------------

std::optional<std::size_t> Character::findNode(std::string_view name) const {
    for (std::size_t i = 0; i < nodes.size(); ++i)
        if (nodes[i].name == name) return i;
    return std::nullopt;
}

std::vector<std::string> Character::jointNames() const {
    std::vector<bool> joint(nodes.size(), false);
    bool any = false;
    for (const SkinJoint& j : skin.joints)
        if (j.fromSkin && j.node < joint.size()) any = joint[j.node] = true;
    std::vector<std::string> out;
    for (std::size_t i = 0; i < nodes.size(); ++i)
        if (!any || joint[i]) out.push_back(nodes[i].name);
    return out;
}

bool Character::isSkinned() const {
    return std::any_of(skin.joints.begin(), skin.joints.end(), [](const SkinJoint& j) { return j.fromSkin; });
}

void computeSkinBounds(const MeshData& mesh, Skin& skin) {
    skin.jointBounds.assign(skin.joints.size(), Aabb{});
    const std::size_t n = std::min(mesh.positions.size(), skin.influences.size());
    for (std::size_t v = 0; v < n; ++v)
        for (int k = 0; k < kMaxInfluences; ++k) {
            const VertexInfluences& vi = skin.influences[v];
            if (vi.weights[static_cast<std::size_t>(k)] > 0.0f && vi.joints[static_cast<std::size_t>(k)] < skin.jointBounds.size())
                skin.jointBounds[vi.joints[static_cast<std::size_t>(k)]].extend(glm::dvec3(mesh.positions[v]));
        }
    skin.morphReach.assign(skin.morphs.size(), 0.0f);
    for (std::size_t t = 0; t < skin.morphs.size(); ++t)
        for (const glm::vec3& d : skin.morphs[t].positionDeltas)
            skin.morphReach[t] = std::max(skin.morphReach[t], glm::length(d));
}

Character loadCharacter(const std::filesystem::path& file, const AssetAccess& access) {
    // loadMesh checks the file (size, extension, content) before any reader sees it.
    std::string ext = file.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    Character c;
    if (detail::isAssimpMeshExtension(ext)) {
        detail::checkMeshFileForCharacter(file);
        c = detail::loadCharacterWithAssimp(file, access);
    } else {
        c.file = file;
        c.mesh = loadMesh(file, access);
        c.subMeshNodes.assign(c.mesh.subMeshes.size(), 0);
    }
    computeSkinBounds(c.mesh, c.skin);
    return c;
}

void checkAnimationChoice(const Character& c, const AnimationChoice& choice) {
    if (choice.animation.empty()) return;
    std::string names;
    for (const CharacterAnimation& a : c.animations) {
        if (a.name == choice.animation) return;
        names += (names.empty() ? "\"" : ", \"") + a.name + "\"";
    }
    throw InputError(Diagnostic{c.file.string(), "",
                                "no animation named \"" + choice.animation + "\"; " +
                                    (names.empty() ? std::string("the file has no animations") : "the file has " + names)});
}

AnimationSpan animationSpan(const Character& c, const AnimationChoice& choice) {
    const Channels ch = channelsFor(c, choice);
    AnimationSpan span;
    double first = std::numeric_limits<double>::infinity(), last = -first, gap = first;
    const auto extend = [&](const auto& timeOf, std::size_t count) {
        if (count <= 1) return;   // a single key is a static value
        for (std::size_t k = 0; k < count; ++k) {
            first = std::min(first, timeOf(k));
            last = std::max(last, timeOf(k));
            if (k > 0 && timeOf(k) - timeOf(k - 1) > 0.0) gap = std::min(gap, timeOf(k) - timeOf(k - 1));
        }
    };
    for (const NodeChannel* n : ch.node) {
        if (n == nullptr) continue;
        extend([&](std::size_t k) { return n->position[k].time; }, n->position.size());
        extend([&](std::size_t k) { return n->rotation[k].time; }, n->rotation.size());
        extend([&](std::size_t k) { return n->scale[k].time; }, n->scale.size());
    }
    for (const MorphChannel* m : ch.morph)
        if (m != nullptr) extend([&](std::size_t k) { return m->times[k]; }, m->times.size());
    if (std::isfinite(first)) {
        span.start = first;
        span.end = last;
        span.animated = true;
    }
    if (std::isfinite(gap)) span.keySpacing = gap;
    return span;
}

CharacterPose poseAt(const Character& c, double seconds, const AnimationChoice& choice) {
    const Channels ch = channelsFor(c, choice);
    CharacterPose pose;
    pose.world.resize(c.nodes.size());
    for (std::size_t n = 0; n < c.nodes.size(); ++n) {
        const glm::dmat4 local = localAt(c, ch, n, seconds);
        const int p = c.nodes[n].parent;
        pose.world[n] = p < 0 ? local : pose.world[static_cast<std::size_t>(p)] * local;
    }
    pose.morphWeights.resize(c.skin.morphs.size());
    for (std::size_t t = 0; t < c.skin.morphs.size(); ++t) {
        const MorphTarget& m = c.skin.morphs[t];
        const MorphChannel* mc = m.node < ch.morph.size() ? ch.morph[m.node] : nullptr;
        pose.morphWeights[t] = mc != nullptr ? morphWeightAt(*mc, m.slot, seconds) : m.defaultWeight;
    }
    return pose;
}

CharacterPose restPose(const Character& c) {
    CharacterPose pose;
    pose.world.resize(c.nodes.size());
    for (std::size_t n = 0; n < c.nodes.size(); ++n) {
        const int p = c.nodes[n].parent;
        pose.world[n] = p < 0 ? c.nodes[n].rest : pose.world[static_cast<std::size_t>(p)] * c.nodes[n].rest;
    }
    for (const MorphTarget& m : c.skin.morphs) pose.morphWeights.push_back(m.defaultWeight);
    return pose;
}

glm::dmat4 nodeWorldAt(const Character& c, std::size_t node, double seconds, const AnimationChoice& choice) {
    if (node >= c.nodes.size()) return glm::dmat4(1.0);
    const Channels ch = channelsFor(c, choice);
    std::vector<std::size_t> path;
    for (int n = static_cast<int>(node); n >= 0; n = c.nodes[static_cast<std::size_t>(n)].parent)
        path.push_back(static_cast<std::size_t>(n));
    glm::dmat4 world(1.0);
    for (auto it = path.rbegin(); it != path.rend(); ++it) world = world * localAt(c, ch, *it, seconds);
    return world;
}

glm::dmat4 bindWorld(const Character& c, std::size_t node) {
    for (const SkinJoint& j : c.skin.joints)
        if (j.fromSkin && j.node == node) return glm::inverse(j.inverseBind);
    if (node >= c.nodes.size()) return glm::dmat4(1.0);
    glm::dmat4 world(1.0);
    std::vector<std::size_t> path;
    for (int n = static_cast<int>(node); n >= 0; n = c.nodes[static_cast<std::size_t>(n)].parent)
        path.push_back(static_cast<std::size_t>(n));
    for (auto it = path.rbegin(); it != path.rend(); ++it) world = world * c.nodes[*it].rest;
    return world;
}

MeshDeformation deformation(const Character& c, const CharacterPose& pose, const glm::dmat4& modelToWorld) {
    MeshDeformation d;
    if (c.skin.empty()) return d;
    const glm::dmat4 toModel = glm::inverse(modelToWorld);
    d.joints.reserve(c.skin.joints.size());
    std::vector<glm::dmat4> exact;
    exact.reserve(c.skin.joints.size());
    for (const SkinJoint& j : c.skin.joints) {
        const glm::dmat4 world = j.node < pose.world.size() ? pose.world[j.node] : glm::dmat4(1.0);
        exact.push_back(toModel * world * j.inverseBind);
        d.joints.emplace_back(exact.back());
    }
    d.morphWeights = pose.morphWeights;
    d.morphWeights.resize(c.skin.morphs.size(), 0.0f);
    // Bounds: a skinned vertex is a convex combination of its joints' transforms of it, each
    // inside that joint's transformed box (grown by how far the morphs can move it).
    double reach = 0.0;
    for (std::size_t t = 0; t < c.skin.morphs.size() && t < c.skin.morphReach.size(); ++t)
        reach += std::abs(double(d.morphWeights[t])) * double(c.skin.morphReach[t]);
    for (std::size_t j = 0; j < exact.size() && j < c.skin.jointBounds.size(); ++j) {
        const Aabb& b = c.skin.jointBounds[j];
        if (b.empty()) continue;
        for (int k = 0; k < 8; ++k) {
            const glm::dvec3 corner{(k & 1) ? b.max.x + reach : b.min.x - reach, (k & 2) ? b.max.y + reach : b.min.y - reach,
                                    (k & 4) ? b.max.z + reach : b.min.z - reach};
            d.bounds.extend(glm::dvec3(exact[j] * glm::dvec4(corner, 1.0)));
        }
    }
    return d;
}

MeshData deformMesh(const MeshData& mesh, const Skin& skin, const MeshDeformation& def) {
    MeshData out = mesh;
    const std::size_t n = mesh.positions.size();
    if (skin.influences.size() != n) return out;
    std::vector<glm::dvec3> p(n), nn(n);
    for (std::size_t v = 0; v < n; ++v) {
        p[v] = glm::dvec3(mesh.positions[v]);
        nn[v] = v < mesh.normals.size() ? glm::dvec3(mesh.normals[v]) : glm::dvec3(0.0);
    }
    for (std::size_t t = 0; t < skin.morphs.size() && t < def.morphWeights.size(); ++t) {
        const double w = def.morphWeights[t];
        if (w == 0.0) continue;
        const MorphTarget& m = skin.morphs[t];
        for (std::size_t k = 0; k < m.vertexCount && m.firstVertex + k < n; ++k) {
            if (k < m.positionDeltas.size()) p[m.firstVertex + k] += w * glm::dvec3(m.positionDeltas[k]);
            if (k < m.normalDeltas.size()) nn[m.firstVertex + k] += w * glm::dvec3(m.normalDeltas[k]);
        }
    }
    for (std::size_t v = 0; v < n; ++v) {
        const VertexInfluences& vi = skin.influences[v];
        glm::dmat4 blend(0.0);
        for (std::size_t k = 0; k < static_cast<std::size_t>(kMaxInfluences); ++k) {
            const double w = vi.weights[k];
            if (w == 0.0 || vi.joints[k] >= def.joints.size()) continue;
            blend += w * glm::dmat4(def.joints[vi.joints[k]]);
        }
        out.positions[v] = glm::vec3(blend * glm::dvec4(p[v], 1.0));
        if (v < out.normals.size()) {
            const glm::dvec3 m = normalTransform(glm::dmat3(blend)) * nn[v];
            const double len = glm::length(m);
            out.normals[v] = len > 1e-30 && std::isfinite(len) ? glm::vec3(m / len) : mesh.normals[v];
        }
    }
    return out;
}

MeshData restMesh(const Character& c) {
    // Without a skin in the file every palette matrix is the identity at rest: the mesh as stored.
    if (!c.isSkinned() && c.skin.morphs.empty()) return c.mesh;
    return deformMesh(c.mesh, c.skin, deformation(c, restPose(c)));
}

}  // namespace glint
