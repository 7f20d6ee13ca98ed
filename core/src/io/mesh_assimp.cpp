// Mesh files through Assimp: glTF 2.0, FBX, Collada, DirectX .x, MD2 and MMD's PMX
// (docs/meshes.md). OpenMesh keeps OBJ/OFF/PLY/STL/OM (mesh.cpp).
//
// How the scene becomes one Character (glint/io/character.hpp; loadMesh takes its rest pose):
// - Post-processing: Triangulate, JoinIdenticalVertices, SortByPType with points and
//   lines removed, ValidateDataStructure. Not PreTransformVertices: it merges meshes
//   that share a material, which would lose the sub-mesh names the user picks the hair by.
//   Not LimitBoneWeights: up to kMaxInfluences (8) weights per vertex are kept.
// - The node tree becomes Character::nodes (depth first, in child order, parents first).
//   Every mesh reference of a node becomes one sub-mesh. Every sub-mesh's vertices are
//   stored in one frame, the world at the bind pose, which the inverse bind matrices map
//   from (CharacterRig reads the hair's bind-pose box and the head's bind frame there). A
//   rigid mesh gets its node's rest world transform (root included, so any axis or unit
//   conversion Assimp puts in the root node applies) baked into its positions and
//   (inverse-transpose) normals, and one influence: that node with the inverse of that
//   transform. A skinned mesh (one with bone weights) becomes palette entries of its
//   bones (aiBone: the joint node by name, the offset matrix as the inverse bind matrix):
//   in glTF its vertices are in the skeleton's bind space already (the mesh node's
//   transform is ignored); from Assimp's other readers (FBX, Collada, ...) they are in the
//   mesh node's frame, which the offsets map from, so they get that node's rest world
//   transform like a rigid mesh's and each offset its inverse on the right (the skinned
//   result is the same; sub-meshes no longer each have a frame of their own). A mirroring transform flips the triangle winding so that
//   counter-clockwise stays the front. Morph targets (aiAnimMesh, absolute in Assimp)
//   are stored as offsets in the same frame as the vertices.
// - Animations: node channels (aiNodeAnim) and morph weight channels (aiMeshMorphAnim,
//   named after the node in glTF) with key times in seconds.
// - glTF / GLB / VRM: the JSON the pre-scan read gives each node its glTF index and the
//   VRM humanoid's head (Assimp passes neither on).
// - Each sub-mesh gets its own copy of the vertices (an instanced mesh appears once per
//   node that uses it). Sub-mesh names: the aiMesh name, else the node name, else
//   "mesh_N" (N its index in the file); repeats get "_2", "_3", ... appended.
// - Assimp's DefaultLogger is left as it is by default, the NullLogger, so nothing is
//   printed; Assimp's error string goes into the InputError.
// - Hostile files (docs/security.md): loadMesh has checked the content against the
//   extension; glTF/GLB are pre-scanned (asset_scan.hpp) before Assimp sees them; every
//   file Assimp opens goes through ConfinedIOSystem (regular files inside the asset's
//   folder or the user's --asset-path folders only); Assimp runs on a thread with a
//   large stack, so that a deep node tree in a format without a pre-scan (FBX, Collada,
//   X) cannot overflow the caller's stack, and its exceptions come back as InputError.

#include <pthread.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <exception>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <memory>
#include <new>
#include <optional>
#include <set>
#include <string>
#include <string_view>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/mat4x4.hpp>

#include <assimp/DefaultIOSystem.h>
#include <assimp/Importer.hpp>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include "asset_scan.hpp"
#include "assimp_confined_io.hpp"
#include "assimp_process.hpp"
#include "glint/error.hpp"
#include "glint/io/asset_access.hpp"
#include "glint/io/character.hpp"
#include "glint/io/image.hpp"
#include "glint/io/mesh.hpp"
#include "node_animation.hpp"

namespace glint::detail {

Character loadCharacterWithAssimp(const std::filesystem::path& file, const AssetAccess& access);

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

[[noreturn]] void failAssimp(const fs::path& file, std::string where, std::string message) {
    throw InputError(Diagnostic{file.string(), std::move(where), std::move(message)});
}

// aiMatrix4x4 is row-major (a1..a4 is the first row); glm is column-major.
glm::dmat4 toGlm(const aiMatrix4x4& m) {
    glm::dmat4 r(1.0);
    for (unsigned row = 0; row < 4; ++row)
        for (unsigned col = 0; col < 4; ++col) r[static_cast<int>(col)][static_cast<int>(row)] = double(m[row][col]);
    return r;
}

bool finite(const glm::dvec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

std::string materialName(const aiMaterial* mat) {
    if (mat == nullptr) return {};
    aiString name;
    if (mat->Get(AI_MATKEY_NAME, name) == aiReturn_SUCCESS) return std::string(name.C_Str());
    return {};
}

// The base colour texture (glTF's baseColorTexture, else the classic diffuse map),
// resolved against the mesh file's folder; empty for none or an embedded texture. A
// path that the asset rules refuse (absolute, outside the folders, not a regular file,
// missing) is not kept: `refused` says why, and the sub-mesh has no texture. An embedded
// one ("*N", or for other formats than glTF a name Assimp's reader gave its embedded
// media) is `embedded`, with its index in the scene's textures.
std::string baseColorTexture(const fs::path& file, const aiScene& scene, const aiMaterial* mat, const AssetAccess& access,
                             bool gltf, std::string& refused, std::optional<unsigned>& embedded) {
    embedded.reset();
    if (mat == nullptr) return {};
    for (const aiTextureType type : {aiTextureType_BASE_COLOR, aiTextureType_DIFFUSE}) {
        if (mat->GetTextureCount(type) == 0) continue;
        aiString path;
        if (mat->GetTexture(type, 0, &path) != aiReturn_SUCCESS) continue;
        std::string p(path.C_Str());
        if (p.empty()) return {};
        // glTF's embedded images are "*N" only: a file that shares an image's name is a file.
        if (p.front() == '*' || !gltf) {
            const auto [texture, index] = scene.GetEmbeddedTextureAndIndex(p.c_str());
            if (texture != nullptr && index >= 0) {
                embedded = static_cast<unsigned>(index);
                return {};
            }
        }
        if (p.front() == '*') {
            refused = "base colour texture " + p + " names embedded texture " + p.substr(1) + " but the file has " +
                      std::to_string(scene.mNumTextures);
            return {};
        }
        if (p.front() == '$') return {};                // Assimp's placeholder ("$texture_dummy.bmp"): the file names none
        fs::path resolved;
        if (auto why = checkAssetReference(file, p, access, resolved)) {
            refused = "base colour texture " + *why;
            return {};
        }
        std::replace(p.begin(), p.end(), '\\', '/');
        const fs::path tex(p);
        return (tex.is_absolute() ? tex : (file.parent_path() / tex)).lexically_normal().string();
    }
    return {};
}

// Runs `work` on a thread with a 256 MiB stack (reserved, touched only as used) and
// rethrows what it threw. Falls back to the calling thread if no thread can be made.
void runWithLargeStack(const std::function<void()>& work) {
    struct Job {
        const std::function<void()>* work;
        std::exception_ptr error;
    } job{&work, nullptr};
    const auto body = [](void* arg) -> void* {
        auto* j = static_cast<Job*>(arg);
        try {
            (*j->work)();
        } catch (...) {
            j->error = std::current_exception();
        }
        return nullptr;
    };
    pthread_attr_t attr;
    pthread_t thread;
    bool started = false;
    if (pthread_attr_init(&attr) == 0) {
        if (pthread_attr_setstacksize(&attr, std::size_t{256} << 20) == 0)
            started = pthread_create(&thread, &attr, body, &job) == 0;
        pthread_attr_destroy(&attr);
    }
    if (started) pthread_join(thread, nullptr);
    else body(&job);
    if (job.error) std::rethrow_exception(job.error);
}

// Text DirectX files are checked for balanced braces before Assimp sees them: Assimp
// 5.2's X reader leaks its partial scene when a file ends inside a block.
void prescanTextX(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    if (text.size() < 16 || text.compare(0, 4, "xof ") != 0) return;   // Assimp reports it
    if (text.compare(8, 4, "txt ") != 0) return;                       // binary / compressed
    long depth = 0;
    bool inString = false, inComment = false;
    for (std::size_t i = 16; i < text.size(); ++i) {
        const char c = text[i];
        if (inComment) {
            if (c == '\n') inComment = false;
        } else if (inString) {
            if (c == '"') inString = false;
        } else if (c == '"') {
            inString = true;
        } else if (c == '#' || (c == '/' && i + 1 < text.size() && text[i + 1] == '/')) {
            inComment = true;
        } else if (c == '{') {
            ++depth;
        } else if (c == '}') {
            if (--depth < 0) failAssimp(file, "", "unbalanced '}' in the DirectX file");
        }
    }
    if (depth != 0 || inString) failAssimp(file, "", "the DirectX file ends inside a block (truncated?)");
}

// A node's name for messages: "'Head'" or "(unnamed)".
std::string nodeText(const aiNode& node) {
    const std::string n = node.mName.C_Str();
    return n.empty() ? std::string("(unnamed)") : "'" + n + "'";
}

double linearScale(const glm::dmat4& m) {
    double s = 0.0;
    for (int c = 0; c < 3; ++c) s = std::max(s, glm::length(glm::dvec3(m[c])));
    return s;
}

// Invertible enough to be a bind pose: finite, affine and with a determinant that is not
// lost in rounding against its scale.
bool invertible(const glm::dmat4& m) {
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            if (!std::isfinite(m[c][r])) return false;
    const double s = linearScale(m);
    return s > 0.0 && std::abs(glm::determinant(glm::dmat3(m))) > 1e-12 * s * s * s;
}

glm::dvec4 baseColorOf(const aiMaterial* mat) {
    if (mat == nullptr) return glm::dvec4(1.0);
    aiColor4D c;
    if (mat->Get(AI_MATKEY_BASE_COLOR, c) != aiReturn_SUCCESS && mat->Get(AI_MATKEY_COLOR_DIFFUSE, c) != aiReturn_SUCCESS)
        return glm::dvec4(1.0);
    glm::dvec4 out{double(c.r), double(c.g), double(c.b), double(c.a)};
    for (int k = 0; k < 4; ++k)
        if (!std::isfinite(out[k]) || out[k] < 0.0) out[k] = 1.0;
    return out;
}

struct Builder {
    const fs::path& file;
    const aiScene& scene;
    const AssetAccess& access;
    Character out;
    std::vector<bool> hasNormal;   // per output vertex: a usable normal from the file
    bool anyUvs = false;
    std::vector<bool> hasUv;
    std::set<std::string> names;
    std::vector<const aiNode*> aiNodes;            // Character::nodes order
    std::vector<glm::dmat4> restWorld;             // per node
    std::map<std::string, std::size_t> byName;     // the first node (depth first) of each name
    std::size_t unweighted = 0, overfull = 0;      // vertices without a weight / with more than 8
    bool gltf = false;                             // glTF 2.0 / GLB / VRM (skinned vertices in bind space)

    std::string uniqueName(std::string base) {
        if (names.insert(base).second) return base;
        for (std::size_t k = 2;; ++k) {
            std::string candidate = base + "_" + std::to_string(k);
            if (names.insert(candidate).second) return candidate;
        }
    }

    // Every node, parents before children (depth first, in child order).
    void collectNodes(const aiNode& node, int parent, unsigned depth) {
        if (depth > 1000) failAssimp(file, "node " + nodeText(node), "node tree is too deep");
        if (out.nodes.size() >= 0xFFFF) failAssimp(file, "node " + nodeText(node), "the file has more than 65535 nodes");
        CharacterNode n;
        n.name = node.mName.C_Str();
        n.parent = parent;
        n.rest = toGlm(node.mTransformation);
        const std::size_t index = out.nodes.size();
        restWorld.push_back(parent < 0 ? n.rest : restWorld[static_cast<std::size_t>(parent)] * n.rest);
        byName.emplace(n.name, index);
        out.nodes.push_back(std::move(n));
        aiNodes.push_back(&node);
        for (unsigned c = 0; c < node.mNumChildren; ++c)
            if (node.mChildren[c] != nullptr) collectNodes(*node.mChildren[c], static_cast<int>(index), depth + 1);
    }

    // The palette entry of (node, inverse bind matrix), added when new.
    std::uint16_t joint(std::size_t node, const glm::dmat4& inverseBind, bool fromSkin) {
        auto& joints = out.skin.joints;
        for (std::size_t j = 0; j < joints.size(); ++j)
            if (joints[j].node == node && joints[j].inverseBind == inverseBind && joints[j].fromSkin == fromSkin)
                return static_cast<std::uint16_t>(j);
        if (joints.size() >= 0xFFFF) failAssimp(file, "", "the file's skins have more than 65535 joints");
        joints.push_back(SkinJoint{node, inverseBind, fromSkin});
        return static_cast<std::uint16_t>(joints.size() - 1);
    }

    // The scene's embedded texture `index` as one of the mesh's images (each once): its
    // encoded bytes as the file holds them. Glint's process names it (glTF: its JSON path)
    // and checks it. Assimp's uncompressed texels (ARGB8888) are no file format: refused.
    std::map<unsigned, std::size_t> imageOf;   // scene texture -> MeshData::images
    std::optional<std::size_t> embeddedImage(unsigned index, std::string& refused) {
        if (const auto it = imageOf.find(index); it != imageOf.end()) return it->second;
        const aiTexture& t = *scene.mTextures[index];
        const std::string where = "embedded texture " + std::to_string(index);
        if (t.mHeight != 0) {
            refused = "base colour texture (" + where + ") is stored as raw texels, not as an image file";
            return std::nullopt;
        }
        if (t.pcData == nullptr || t.mWidth == 0) {
            refused = "base colour texture (" + where + ") is empty";
            return std::nullopt;
        }
        EmbeddedImage img;
        img.where = where;
        img.format = std::string(t.achFormatHint, strnlen(t.achFormatHint, sizeof t.achFormatHint));
        img.bytes = std::make_shared<const std::string>(reinterpret_cast<const char*>(t.pcData), t.mWidth);
        out.mesh.images.push_back(std::move(img));
        imageOf.emplace(index, out.mesh.images.size() - 1);
        return out.mesh.images.size() - 1;
    }

    void addMesh(unsigned meshIndex, std::size_t nodeIndex) {
        const aiMesh& mesh = *scene.mMeshes[meshIndex];
        const aiNode& node = *aiNodes[nodeIndex];
        const std::string where = "mesh " + std::to_string(meshIndex);
        std::size_t faces = 0;
        for (unsigned f = 0; f < mesh.mNumFaces; ++f)
            if (mesh.mFaces[f].mNumIndices == 3) ++faces;
        if (faces == 0 || mesh.mNumVertices == 0 || mesh.mVertices == nullptr) return;
        if (out.mesh.positions.size() + mesh.mNumVertices > 0xFFFFFFFFull) failAssimp(file, where, "too many vertices");

        // The vertices go to the world at the bind pose. A glTF skinned mesh's are there
        // already (the joints place them; glTF ignores the mesh node's transform). Any
        // other mesh's are in its node's frame: a rigid one's are put at the node's rest
        // world transform, and it follows that node; a skinned one's (FBX, Collada: the
        // bones' offsets map from the mesh node's frame) too, the offsets taking the
        // inverse (influences()). A node whose rest transform can't be inverted (scaled
        // to 0 until animated) keeps the file's vertices.
        bool skinned = false;
        for (unsigned b = 0; b < mesh.mNumBones; ++b)
            if (mesh.mBones[b] != nullptr && mesh.mBones[b]->mNumWeights > 0) skinned = true;
        const glm::dmat4 storage =
            (skinned && gltf) || !invertible(restWorld[nodeIndex]) ? glm::dmat4(1.0) : restWorld[nodeIndex];
        const auto base = static_cast<unsigned>(out.mesh.positions.size());
        const glm::dmat3 linear(storage);
        const glm::dmat3 normalMatrix = glm::transpose(glm::inverse(linear));
        const bool mirrored = glm::determinant(linear) < 0.0;
        for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
            const aiVector3D& p = mesh.mVertices[v];
            const glm::dvec3 local{double(p.x), double(p.y), double(p.z)};
            if (!finite(local))
                failAssimp(file, where + ", vertex " + std::to_string(v), "non-finite coordinate");
            const glm::dvec3 q = glm::dvec3(storage * glm::dvec4(local, 1.0));
            if (!finite(q)) failAssimp(file, where + ", vertex " + std::to_string(v), "non-finite coordinate after the node transform");
            out.mesh.positions.emplace_back(q);

            glm::vec3 n(0.0f);
            bool good = false;
            if (mesh.mNormals != nullptr) {
                const aiVector3D& a = mesh.mNormals[v];
                const glm::dvec3 m = normalMatrix * glm::dvec3(double(a.x), double(a.y), double(a.z));
                const double len = glm::length(m);
                if (finite(m) && std::isfinite(len) && len > 1e-20) {
                    n = glm::vec3(m / len);
                    good = true;
                }
            }
            out.mesh.normals.push_back(n);
            hasNormal.push_back(good);

            glm::vec2 uv(0.0f);
            bool uvGood = false;
            if (mesh.mTextureCoords[0] != nullptr) {
                const aiVector3D& t = mesh.mTextureCoords[0][v];
                if (std::isfinite(t.x) && std::isfinite(t.y)) {
                    uv = glm::vec2(t.x, t.y);
                    uvGood = true;
                }
                anyUvs = true;
            }
            out.mesh.uvs.push_back(uv);
            hasUv.push_back(uvGood);
        }

        SubMesh sub;
        sub.firstTriangle = out.mesh.triangles.size();
        for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
            const aiFace& face = mesh.mFaces[f];
            if (face.mNumIndices != 3 || face.mIndices == nullptr) continue;
            for (unsigned k = 0; k < 3; ++k)
                if (face.mIndices[k] >= mesh.mNumVertices)
                    failAssimp(file, where + ", face " + std::to_string(f),
                               "refers to vertex " + std::to_string(face.mIndices[k]) + " but the mesh has " +
                                   std::to_string(mesh.mNumVertices) + " (index out of range)");
            const glm::uvec3 t{base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]};
            out.mesh.triangles.push_back(mirrored ? glm::uvec3(t.x, t.z, t.y) : t);
        }
        sub.triangleCount = out.mesh.triangles.size() - sub.firstTriangle;

        std::string name(mesh.mName.C_Str());
        if (name.empty()) name = node.mName.C_Str();
        if (name.empty()) name = "mesh_" + std::to_string(meshIndex);
        sub.name = uniqueName(std::move(name));
        sub.node = node.mName.C_Str();
        const aiMaterial* mat = mesh.mMaterialIndex < scene.mNumMaterials ? scene.mMaterials[mesh.mMaterialIndex] : nullptr;
        sub.material = materialName(mat);
        sub.baseColor = baseColorOf(mat);
        std::string refused;
        std::optional<unsigned> embedded;
        sub.baseColorTexture = baseColorTexture(file, scene, mat, access, gltf, refused, embedded);
        if (embedded) sub.baseColorImage = embeddedImage(*embedded, refused);
        if (!refused.empty()) out.mesh.warnings.push_back("sub-mesh '" + sub.name + "': " + refused + "; not used");
        const std::size_t subIndex = out.mesh.subMeshes.size();
        out.mesh.subMeshes.push_back(std::move(sub));
        out.subMeshNodes.push_back(nodeIndex);

        influences(mesh, where, nodeIndex, skinned, storage);
        morphTargets(mesh, where, nodeIndex, subIndex, base, storage);
    }

    void influences(const aiMesh& mesh, const std::string& where, std::size_t nodeIndex, bool skinned,
                    const glm::dmat4& storage) {
        const std::size_t count = mesh.mNumVertices;
        if (!skinned) {
            VertexInfluences one;
            one.joints[0] = joint(nodeIndex, glm::inverse(storage), false);
            one.weights[0] = 1.0f;
            out.skin.influences.insert(out.skin.influences.end(), count, one);
            return;
        }
        std::vector<std::vector<std::pair<float, std::uint16_t>>> per(count);
        // The mesh's own node, for vertices no bone moves (added to the palette when needed).
        // Stored = storage * file's: the palette takes storage's inverse on the right.
        const glm::dmat4 fromStored = glm::inverse(storage);
        std::optional<std::uint16_t> ownJoint;
        const auto own = [&] {
            if (!ownJoint) ownJoint = joint(nodeIndex, fromStored, false);
            return *ownJoint;
        };
        for (unsigned b = 0; b < mesh.mNumBones; ++b) {
            const aiBone* bone = mesh.mBones[b];
            if (bone == nullptr || bone->mNumWeights == 0) continue;
            const std::string bw = where + ", bone '" + std::string(bone->mName.C_Str()) + "'";
            const auto found = byName.find(bone->mName.C_Str());
            const glm::dmat4 offset = toGlm(bone->mOffsetMatrix);
            if (found != byName.end() && !invertible(offset))
                failAssimp(file, bw, "its inverse bind (offset) matrix is singular or not finite");
            // glTF's joints are checked in the JSON (a joint outside the scene is refused
            // there); a bone of another format without its node follows the mesh's node.
            if (found == byName.end())
                out.mesh.warnings.push_back(bw + " names no node of the scene; its vertices follow the mesh's node");
            const std::uint16_t j = found == byName.end() ? own() : joint(found->second, offset * fromStored, true);
            for (unsigned k = 0; k < bone->mNumWeights; ++k) {
                const aiVertexWeight& w = bone->mWeights[k];
                if (w.mVertexId >= count)
                    failAssimp(file, bw, "weight " + std::to_string(k) + " refers to vertex " + std::to_string(w.mVertexId) +
                                             " but the mesh has " + std::to_string(count) + " (index out of range)");
                if (!std::isfinite(w.mWeight))
                    failAssimp(file, bw + ", vertex " + std::to_string(w.mVertexId), "the weight is not finite");
                if (w.mWeight < 0.0f)
                    failAssimp(file, bw + ", vertex " + std::to_string(w.mVertexId), "the weight is negative");
                if (w.mWeight == 0.0f) continue;
                auto& list = per[w.mVertexId];
                const auto same = std::find_if(list.begin(), list.end(), [&](const auto& e) { return e.second == j; });
                if (same != list.end()) same->first += w.mWeight;
                else list.emplace_back(w.mWeight, j);
            }
        }
        for (std::size_t v = 0; v < count; ++v) {
            auto& list = per[v];
            std::sort(list.begin(), list.end(), [](const auto& a, const auto& b) {
                return a.first != b.first ? a.first > b.first : a.second < b.second;
            });
            if (list.size() > static_cast<std::size_t>(kMaxInfluences)) {
                ++overfull;
                list.resize(kMaxInfluences);
            }
            double sum = 0.0;
            for (const auto& e : list) sum += double(e.first);
            VertexInfluences vi;
            if (!(sum > 0.0) || !std::isfinite(sum)) {
                // No weight (FBX meshes skinned in part): the vertex follows the mesh's node.
                ++unweighted;
                vi.joints[0] = own();
                vi.weights[0] = 1.0f;
            } else {
                for (std::size_t k = 0; k < list.size(); ++k) {
                    vi.joints[k] = list[k].second;
                    vi.weights[k] = static_cast<float>(double(list[k].first) / sum);
                }
            }
            out.skin.influences.push_back(vi);
        }
    }

    void morphTargets(const aiMesh& mesh, const std::string& where, std::size_t nodeIndex, std::size_t subIndex,
                      std::size_t firstVertex, const glm::dmat4& storage) {
        const glm::dmat3 linear(storage);
        const glm::dmat3 normalMatrix = glm::transpose(glm::inverse(linear));
        for (unsigned k = 0; k < mesh.mNumAnimMeshes; ++k) {
            const aiAnimMesh* anim = mesh.mAnimMeshes[k];
            if (anim == nullptr) continue;
            const std::string tw = where + ", morph target " + std::to_string(k);
            if (anim->mNumVertices != mesh.mNumVertices)
                failAssimp(file, tw, "has " + std::to_string(anim->mNumVertices) + " vertices but the mesh has " +
                                         std::to_string(mesh.mNumVertices) + " (the counts do not match)");
            MorphTarget t;
            t.name = anim->mName.length > 0 ? std::string(anim->mName.C_Str()) : "target_" + std::to_string(k);
            t.subMesh = subIndex;
            t.firstVertex = firstVertex;
            t.vertexCount = mesh.mNumVertices;
            t.node = nodeIndex;
            t.slot = k;
            t.defaultWeight = std::isfinite(anim->mWeight) ? anim->mWeight : 0.0f;
            t.positionDeltas.assign(mesh.mNumVertices, glm::vec3(0.0f));
            const bool normals = anim->mNormals != nullptr && mesh.mNormals != nullptr;
            if (normals) t.normalDeltas.assign(mesh.mNumVertices, glm::vec3(0.0f));
            for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
                if (anim->mVertices != nullptr) {
                    const aiVector3D d = anim->mVertices[v] - mesh.mVertices[v];
                    const glm::dvec3 dp = linear * glm::dvec3(double(d.x), double(d.y), double(d.z));
                    if (!finite(dp)) failAssimp(file, tw + ", vertex " + std::to_string(v), "non-finite position offset");
                    t.positionDeltas[v] = glm::vec3(dp);
                }
                if (normals) {
                    const aiVector3D& n0 = mesh.mNormals[v];
                    const aiVector3D d = anim->mNormals[v] - n0;
                    const double len = glm::length(normalMatrix * glm::dvec3(double(n0.x), double(n0.y), double(n0.z)));
                    const glm::dvec3 dn = normalMatrix * glm::dvec3(double(d.x), double(d.y), double(d.z)) / (len > 1e-20 ? len : 1.0);
                    if (finite(dn)) t.normalDeltas[v] = glm::vec3(dn);
                }
            }
            out.skin.morphs.push_back(std::move(t));
        }
    }

    void walk() {
        for (std::size_t n = 0; n < aiNodes.size(); ++n) {
            const aiNode& node = *aiNodes[n];
            for (unsigned i = 0; i < node.mNumMeshes; ++i) {
                const unsigned m = node.mMeshes[i];
                if (m >= scene.mNumMeshes || scene.mMeshes[m] == nullptr)
                    failAssimp(file, "node " + nodeText(node), "refers to a mesh that does not exist");
                addMesh(m, n);
            }
        }
    }

    // The node a morph channel names: a node of that name, else the node carrying a mesh
    // of that name.
    std::optional<std::size_t> morphNode(std::string name) const {
        if (const auto it = byName.find(name); it != byName.end()) return it->second;
        // Assimp's FBX reader names the channel "MESH*K" (the blend shape channel K).
        if (const auto star = name.rfind('*'); star != std::string::npos) name.resize(star);
        if (const auto it = byName.find(name); it != byName.end()) return it->second;
        for (std::size_t n = 0; n < aiNodes.size(); ++n)
            for (unsigned i = 0; i < aiNodes[n]->mNumMeshes; ++i) {
                const unsigned m = aiNodes[n]->mMeshes[i];
                if (m < scene.mNumMeshes && name == scene.mMeshes[m]->mName.C_Str()) return n;
            }
        return std::nullopt;
    }

    // The file's cameras and lights at their nodes (Assimp names them after their nodes;
    // one whose node is not in the tree is left out). Clip planes from the file's unit to
    // metres by `metres`, as the nodes were.
    void shotObjects(double metres) {
        const auto vec = [](const aiVector3D& v) { return glm::dvec3(double(v.x), double(v.y), double(v.z)); };
        for (unsigned i = 0; i < scene.mNumCameras; ++i) {
            const aiCamera* c = scene.mCameras[i];
            if (c == nullptr) continue;
            const auto it = byName.find(c->mName.C_Str());
            if (it == byName.end()) continue;
            CharacterCamera k;
            k.name = c->mName.C_Str();
            k.node = it->second;
            k.lookAt = vec(c->mLookAt);
            k.up = vec(c->mUp);
            k.horizontalFov = double(c->mHorizontalFOV);
            k.aspect = double(c->mAspect);
            k.nearPlane = double(c->mClipPlaneNear) * metres;
            k.farPlane = double(c->mClipPlaneFar) * metres;
            k.orthographic = c->mOrthographicWidth > 0.0f;
            out.cameras.push_back(std::move(k));
        }
        for (unsigned i = 0; i < scene.mNumLights; ++i) {
            const aiLight* l = scene.mLights[i];
            if (l == nullptr) continue;
            const auto it = byName.find(l->mName.C_Str());
            if (it == byName.end()) continue;
            if (l->mType != aiLightSource_DIRECTIONAL && l->mType != aiLightSource_POINT && l->mType != aiLightSource_SPOT) continue;
            CharacterLight k;
            k.name = l->mName.C_Str();
            k.node = it->second;
            k.directional = l->mType == aiLightSource_DIRECTIONAL;
            k.direction = vec(l->mDirection);
            out.lights.push_back(std::move(k));
        }
    }

    void animations() {
        for (unsigned a = 0; a < scene.mNumAnimations; ++a) {
            const aiAnimation* anim = scene.mAnimations[a];
            if (anim == nullptr) continue;
            CharacterAnimation ca;
            ca.name = anim->mName.C_Str();
            if (ca.name.empty()) ca.name = "animation_" + std::to_string(a);
            const double tps = anim->mTicksPerSecond > 0.0 ? anim->mTicksPerSecond : 25.0;
            const std::string aw = "animation '" + ca.name + "'";
            for (unsigned c = 0; c < anim->mNumChannels; ++c) {
                const aiNodeAnim* ch = anim->mChannels[c];
                if (ch == nullptr) continue;
                const auto node = byName.find(ch->mNodeName.C_Str());
                if (node == byName.end()) {
                    out.mesh.warnings.push_back(aw + " animates '" + std::string(ch->mNodeName.C_Str()) +
                                                "', which is not a node of the scene; that channel is left out");
                    continue;
                }
                NodeChannel nc = channelFromAssimp(*ch, tps, node->second);
                if (!channelFinite(nc))
                    failAssimp(file, aw + ", node '" + std::string(ch->mNodeName.C_Str()) + "'", "a key is not finite");
                ca.nodes.push_back(std::move(nc));
            }
            for (unsigned c = 0; c < anim->mNumMorphMeshChannels; ++c) {
                const aiMeshMorphAnim* ch = anim->mMorphMeshChannels[c];
                if (ch == nullptr || ch->mNumKeys == 0) continue;
                const std::string name = ch->mName.C_Str();
                const auto node = morphNode(name);
                if (!node) {
                    out.mesh.warnings.push_back(aw + " weighs the morph targets of '" + name +
                                                "', which is not a node of the scene; that channel is left out");
                    continue;
                }
                MorphChannel mc;
                mc.node = *node;
                for (unsigned k = 0; k < ch->mNumKeys; ++k) {
                    const aiMeshMorphKey& key = ch->mKeys[k];
                    const double t = key.mTime / tps;
                    if (!std::isfinite(t)) failAssimp(file, aw + ", morph weights of '" + name + "'", "a key time is not finite");
                    std::vector<float> w;
                    for (unsigned q = 0; q < key.mNumValuesAndWeights; ++q) {
                        const unsigned slot = key.mValues[q];
                        if (slot >= 4096) continue;
                        if (w.size() <= slot) w.resize(slot + 1, 0.0f);
                        const double x = key.mWeights[q];
                        if (!std::isfinite(x)) failAssimp(file, aw + ", morph weights of '" + name + "'", "a weight is not finite");
                        w[slot] = static_cast<float>(x);
                    }
                    mc.times.push_back(t);
                    mc.weights.push_back(std::move(w));
                }
                // Keys in time order, as the node channels' (channelFromAssimp).
                std::vector<std::size_t> order(mc.times.size());
                for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
                std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) { return mc.times[x] < mc.times[y]; });
                MorphChannel sorted;
                sorted.node = mc.node;
                for (const std::size_t k : order) {
                    sorted.times.push_back(mc.times[k]);
                    sorted.weights.push_back(std::move(mc.weights[k]));
                }
                ca.morphs.push_back(std::move(sorted));
            }
            out.animations.push_back(std::move(ca));
        }
    }
};

// glTF node index -> Character node, by walking the file's scene beside Assimp's tree
// (Assimp keeps the hierarchy and child order; with several root nodes it adds "ROOT"
// above them). Where the two trees differ, nodes are matched by name.
void mapGltfNodes(const json& root, Character& c) {
    std::map<std::string, std::size_t> byName;   // the first node (depth first) of each name
    for (std::size_t k = 0; k < c.nodes.size(); ++k) byName.emplace(c.nodes[k].name, k);
    const auto nodesIt = root.find("nodes");
    if (nodesIt == root.end() || !nodesIt->is_array()) return;
    const json& nodes = *nodesIt;
    const auto nameOf = [&](std::size_t i) {
        const auto n = nodes[i].find("name");
        return n != nodes[i].end() && n->is_string() ? n->get<std::string>() : std::string();
    };
    bool exact = true;
    std::function<void(std::size_t, std::size_t)> pair = [&](std::size_t ours, std::size_t gltf) {
        CharacterNode& n = c.nodes[ours];
        const std::string name = nameOf(gltf);
        if (!name.empty() && name != n.name) exact = false;
        n.gltfIndex = gltf;
        std::vector<std::size_t> children;
        if (const auto kids = nodes[gltf].find("children"); kids != nodes[gltf].end())
            for (const json& x : *kids) children.push_back(x.get<std::size_t>());
        std::vector<std::size_t> mine;
        for (std::size_t k = ours + 1; k < c.nodes.size(); ++k)
            if (c.nodes[k].parent == static_cast<int>(ours)) mine.push_back(k);
        if (mine.size() != children.size()) {
            exact = false;
            return;
        }
        for (std::size_t k = 0; k < mine.size(); ++k) pair(mine[k], children[k]);
    };
    std::vector<std::size_t> roots;
    const auto scenes = root.find("scenes");
    if (scenes != root.end() && scenes->is_array() && !scenes->empty()) {
        const std::size_t which = root.contains("scene") ? root["scene"].get<std::size_t>() : 0;
        if (const auto r = (*scenes)[which].find("nodes"); r != (*scenes)[which].end())
            for (const json& x : *r) roots.push_back(x.get<std::size_t>());
    }
    if (c.nodes.empty() || roots.empty()) return;
    if (roots.size() == 1) {
        pair(0, roots[0]);
    } else {
        std::vector<std::size_t> top;
        for (std::size_t k = 1; k < c.nodes.size(); ++k)
            if (c.nodes[k].parent == 0) top.push_back(k);
        if (top.size() == roots.size())
            for (std::size_t k = 0; k < top.size(); ++k) pair(top[k], roots[k]);
        else
            exact = false;
    }
    if (exact) return;
    for (CharacterNode& n : c.nodes) n.gltfIndex.reset();
    for (std::size_t i = 0; i < nodes.size(); ++i) {
        const auto it = byName.find(nameOf(i));
        if (it != byName.end() && !c.nodes[it->second].gltfIndex) c.nodes[it->second].gltfIndex = i;
    }
}

// VRM 1.0: extensions.VRMC_vrm.humanoid.humanBones.head.node; VRM 0.x:
// extensions.VRM.humanoid.humanBones[k] with "bone": "head".
void readVrm(const fs::path& file, const json& root, Character& c) {
    const auto ext = root.find("extensions");
    if (ext == root.end() || !ext->is_object()) return;
    const auto v1 = ext->find("VRMC_vrm");
    const auto v0 = ext->find("VRM");
    if (v1 == ext->end() && v0 == ext->end()) return;
    VrmInfo info;
    info.version = v1 != ext->end() ? 1 : 0;
    const std::string base = info.version == 1 ? "extensions.VRMC_vrm" : "extensions.VRM";
    const json& vrm = info.version == 1 ? *v1 : *v0;
    const auto bad = [&](const std::string& where, const std::string& why) { failAssimp(file, where, why); };
    if (!vrm.is_object()) bad(base, "must be an object");
    const auto humanoid = vrm.find("humanoid");
    if (humanoid == vrm.end()) {
        c.mesh.warnings.push_back(base + " has no humanoid: no head bone is chosen automatically (--head)");
        c.vrm = info;
        return;
    }
    if (!humanoid->is_object()) bad(base + ".humanoid", "must be an object");
    const auto bones = humanoid->find("humanBones");
    const std::string bw = base + ".humanoid.humanBones";
    std::optional<std::pair<std::string, const json*>> head;   // path, node value
    if (bones == humanoid->end()) {
        bad(bw, "missing (a VRM humanoid lists its bones)");
    } else if (info.version == 1) {
        if (!bones->is_object()) bad(bw, "must be an object (VRM 1.0: bone name -> {\"node\": index})");
        if (const auto h = bones->find("head"); h != bones->end()) {
            if (!h->is_object() || !h->contains("node")) bad(bw + ".head", "must be an object with a \"node\"");
            head.emplace(bw + ".head.node", &(*h)["node"]);
        }
    } else {
        if (!bones->is_array()) bad(bw, "must be an array (VRM 0.x: [{\"bone\": name, \"node\": index}, ...])");
        for (std::size_t k = 0; k < bones->size() && !head; ++k) {
            const json& e = (*bones)[k];
            const std::string ew = bw + "[" + std::to_string(k) + "]";
            if (!e.is_object()) bad(ew, "must be an object");
            const auto bone = e.find("bone");
            if (bone == e.end() || !bone->is_string()) bad(ew + ".bone", "must be a bone name");
            if (*bone != "head") continue;
            if (!e.contains("node")) bad(ew, "has no \"node\"");
            head.emplace(ew + ".node", &e["node"]);
        }
    }
    if (!head) {
        c.mesh.warnings.push_back(bw + " has no head bone: none is chosen automatically (--head)");
    } else {
        const json& n = *head->second;
        const std::size_t count = root.contains("nodes") ? root["nodes"].size() : 0;
        if (!n.is_number_unsigned() && !n.is_number_integer()) bad(head->first, "must be an index into nodes");
        const std::int64_t idx = n.is_number_unsigned() ? static_cast<std::int64_t>(std::min<std::uint64_t>(n.get<std::uint64_t>(), INT64_MAX))
                                                         : n.get<std::int64_t>();
        if (idx < 0 || static_cast<std::uint64_t>(idx) >= count)
            bad(head->first, "refers to nodes[" + std::to_string(idx) + "] but the file has " + std::to_string(count) +
                                 " (index out of range)");
        for (std::size_t k = 0; k < c.nodes.size(); ++k)
            if (c.nodes[k].gltfIndex == static_cast<std::size_t>(idx)) info.headNode = k;
        if (!info.headNode) bad(head->first, "nodes[" + std::to_string(idx) + "] is not in the scene");
        info.headPath = head->first;
    }
    c.vrm = info;
}

// The embedded images that came back from Assimp's process: each named by the file and
// (glTF) the JSON path of the stored image whose bytes it is, and checked as a texture file
// is (imageBytesProblem: what it is, its size, its header) before any decoder sees it. One
// refused is left out with a warning; its sub-meshes are drawn without it.
void checkEmbeddedImages(const fs::path& file, const std::vector<GltfStoredImage>& stored, MeshData& m) {
    std::vector<std::string> refused(m.images.size());
    for (std::size_t i = 0; i < m.images.size(); ++i) {
        EmbeddedImage& img = m.images[i];
        img.file = file.string();
        const std::uint64_t fingerprint = imageFingerprint(*img.bytes);
        for (const GltfStoredImage& g : stored)
            if (g.size == img.bytes->size() && g.fingerprint == fingerprint) {
                img.where = g.where;
                break;
            }
        refused[i] = imageBytesProblem(*img.bytes, img.format);
    }
    for (SubMesh& sub : m.subMeshes) {
        if (!sub.baseColorImage || refused[*sub.baseColorImage].empty()) continue;
        const EmbeddedImage& img = m.images[*sub.baseColorImage];
        m.warnings.push_back("sub-mesh '" + sub.name + "': base colour texture " + img.where + " of " + file.filename().string() +
                             ": " + refused[*sub.baseColorImage] + "; not used");
        sub.baseColorImage.reset();
    }
}

}  // namespace

Character loadCharacterWithAssimp(const std::filesystem::path& file, const AssetAccess& access) {
    std::string ext = file.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (ext == ".x") prescanTextX(file);
    if (ext == ".pmx") prescanPmx(file);
    if (ext == ".fbx") prescanFbx(file);
    json gltf;
    std::vector<GltfStoredImage> storedImages;
    const bool isGltf = ext == ".gltf" || ext == ".glb" || ext == ".vrm";
    if (isGltf) gltf = prescanGltfJson(file, access, &storedImages);

    // Assimp runs in a process of its own (assimp_process.hpp): its readers crash on
    // damaged files in ways no pre-scan above rules out. What comes back is checked there
    // (every index against what it indexes) before anything here uses it.
    std::error_code ec;
    const ChildLimits limits = assimpChildLimits(std::filesystem::file_size(file, ec));
    Character character = readCharacterInChildProcess(file, limits, [&] {
        Character result;
        runWithLargeStack([&] {
            std::vector<std::string> refusals;
            Assimp::Importer importer;
            // A .vrm is glTF binary: Assimp reads it under a name ending in .glb (the same file).
            const fs::path readAs = ext == ".vrm" ? fs::path(file.string() + ".glb") : file;
            importer.SetIOHandler(new ConfinedIOSystem(file, access, refusals, readAs));
            // Points and lines are dropped: only triangles are kept.
            importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
            // FBX: no "$AssimpFbx$" helper nodes for pivots; the joints are the file's nodes.
            importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_PRESERVE_PIVOTS, false);
            const unsigned flags = aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_SortByPType |
                                   aiProcess_ValidateDataStructure;
            const aiScene* scene = nullptr;
            try {
                scene = importer.ReadFile(readAs.string(), flags);
            } catch (const std::bad_alloc&) {
                failAssimp(file, "", "the file announces more data than fits in memory");
            } catch (const std::exception& e) {
                failAssimp(file, "", std::string("cannot read the mesh (Assimp: ") + e.what() + ")");
            } catch (...) {
                failAssimp(file, "", "cannot read the mesh (Assimp failed without a message)");
            }
            if (!refusals.empty() && scene == nullptr) failAssimp(file, "", refusals.front());
            if (scene == nullptr) {
                const std::string err = importer.GetErrorString();
                failAssimp(file, "", "cannot read the mesh (Assimp: " + (err.empty() ? std::string("unknown error") : err) + ")");
            }
            if ((scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) != 0 || scene->mRootNode == nullptr)
                failAssimp(file, "", "the file has no complete scene (Assimp flags it incomplete)");

            Builder b{file, *scene, access, {}, {}, false, {}, {}, {}, {}, {}, 0, 0, isGltf, {}};
            b.out.file = file;
            b.collectNodes(*scene->mRootNode, -1, 0);
            // FBX lengths are in the file's unit (UnitScaleFactor centimetres; Blender and Maya
            // write 1, centimetres): the root is scaled to metres, glTF's unit, so a character
            // from FBX and one from glTF share a scene (Assimp 5.2 does not convert them).
            double metres = 1.0;   // the file's length unit in metres (FBX), for the cameras' clip planes
            if (ext == ".fbx" && scene->mMetaData != nullptr) {
                double unit = 0.0;
                float unitF = 0.0f;
                if (scene->mMetaData->Get("UnitScaleFactor", unitF)) unit = double(unitF);
                else if (!scene->mMetaData->Get("UnitScaleFactor", unit)) unit = 0.0;
                if (std::isfinite(unit) && unit > 0.0 && unit != 100.0) {
                    const glm::dmat4 toMetres = glm::scale(glm::dmat4(1.0), glm::dvec3(unit / 100.0));
                    b.out.nodes[0].rest = toMetres * b.out.nodes[0].rest;
                    for (glm::dmat4& w : b.restWorld) w = toMetres * w;
                    metres = unit / 100.0;
                }
            }
            b.walk();
            if (!isGltf) b.shotObjects(metres);
            if (b.out.mesh.triangles.empty()) failAssimp(file, "", "mesh has no faces");
            b.animations();

            MeshData& m = b.out.mesh;
            if (std::find(b.hasNormal.begin(), b.hasNormal.end(), false) != b.hasNormal.end()) {
                const auto computed = computeVertexNormals(m.positions, m.triangles);
                for (std::size_t i = 0; i < m.normals.size(); ++i)
                    if (!b.hasNormal[i]) m.normals[i] = computed[i];
            }
            if (!b.anyUvs) m.uvs.clear();
            for (const std::string& r : refusals) m.warnings.push_back(r + "; not read");
            if (b.overfull > 0)
                m.warnings.push_back(std::to_string(b.overfull) + " vertices have more than " + std::to_string(kMaxInfluences) +
                                     " joint weights; the " + std::to_string(kMaxInfluences) + " largest are kept, renormalised");
            if (b.unweighted > 0)
                m.warnings.push_back(std::to_string(b.unweighted) +
                                     " vertices of skinned meshes have no joint weight; they follow their mesh's node");
            result = std::move(b.out);
        });
        return result;
    });
    // The glTF JSON (read and checked here, by the pre-scan) gives each node its glTF index
    // and a VRM its humanoid's head: Assimp passes neither on.
    if (isGltf) {
        mapGltfNodes(gltf, character);
        readVrm(file, gltf, character);
    }
    checkEmbeddedImages(file, storedImages, character.mesh);
    return character;
}

}  // namespace glint::detail
