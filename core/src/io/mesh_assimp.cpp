// Mesh files through Assimp: glTF 2.0, FBX, Collada, DirectX .x, MD2 and MMD's PMX
// (docs/meshes.md). OpenMesh keeps OBJ/OFF/PLY/STL/OM (mesh.cpp).
//
// How the scene becomes one MeshData:
// - Post-processing: Triangulate, JoinIdenticalVertices, SortByPType with points and
//   lines removed, ValidateDataStructure. Not PreTransformVertices: it merges meshes
//   that share a material, which would lose the sub-mesh names the user picks the hair by.
// - Instead the node tree is walked from the root, depth first in child order; every
//   mesh reference of a node becomes one sub-mesh, with the node's world transform
//   (root included, so any axis or unit conversion Assimp puts in the root node applies)
//   baked into its positions and (inverse-transpose) normals. A mirroring transform
//   flips the triangle winding so that counter-clockwise stays the front.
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
#include <new>
#include <set>
#include <string>
#include <string_view>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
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
#include "glint/io/mesh.hpp"

namespace glint::detail {

MeshData loadMeshWithAssimp(const std::filesystem::path& file, const AssetAccess& access);

namespace {

namespace fs = std::filesystem;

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
// missing) is not kept: `refused` says why, and the sub-mesh has no texture.
std::string baseColorTexture(const fs::path& file, const aiMaterial* mat, const AssetAccess& access,
                             std::string& refused) {
    if (mat == nullptr) return {};
    for (const aiTextureType type : {aiTextureType_BASE_COLOR, aiTextureType_DIFFUSE}) {
        if (mat->GetTextureCount(type) == 0) continue;
        aiString path;
        if (mat->GetTexture(type, 0, &path) != aiReturn_SUCCESS) continue;
        std::string p(path.C_Str());
        if (p.empty() || p.front() == '*') return {};   // embedded ("*N"): no file to point at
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

struct Builder {
    const fs::path& file;
    const aiScene& scene;
    const AssetAccess& access;
    MeshData out;
    std::vector<bool> hasNormal;   // per output vertex: a usable normal from the file
    bool anyUvs = false;
    std::vector<bool> hasUv;
    std::set<std::string> names;

    std::string uniqueName(std::string base) {
        if (names.insert(base).second) return base;
        for (std::size_t k = 2;; ++k) {
            std::string candidate = base + "_" + std::to_string(k);
            if (names.insert(candidate).second) return candidate;
        }
    }

    void addMesh(unsigned meshIndex, const aiNode& node, const glm::dmat4& world) {
        const aiMesh& mesh = *scene.mMeshes[meshIndex];
        const std::string where = "mesh " + std::to_string(meshIndex);
        std::size_t faces = 0;
        for (unsigned f = 0; f < mesh.mNumFaces; ++f)
            if (mesh.mFaces[f].mNumIndices == 3) ++faces;
        if (faces == 0 || mesh.mNumVertices == 0 || mesh.mVertices == nullptr) return;
        if (out.positions.size() + mesh.mNumVertices > 0xFFFFFFFFull) failAssimp(file, where, "too many vertices");

        const auto base = static_cast<unsigned>(out.positions.size());
        const glm::dmat3 linear(world);
        const glm::dmat3 normalMatrix = glm::transpose(glm::inverse(linear));
        const bool mirrored = glm::determinant(linear) < 0.0;
        for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
            const aiVector3D& p = mesh.mVertices[v];
            const glm::dvec3 local{double(p.x), double(p.y), double(p.z)};
            if (!finite(local))
                failAssimp(file, where + ", vertex " + std::to_string(v), "non-finite coordinate");
            const glm::dvec3 q = glm::dvec3(world * glm::dvec4(local, 1.0));
            if (!finite(q)) failAssimp(file, where + ", vertex " + std::to_string(v), "non-finite coordinate after the node transform");
            out.positions.emplace_back(q);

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
            out.normals.push_back(n);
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
            out.uvs.push_back(uv);
            hasUv.push_back(uvGood);
        }

        SubMesh sub;
        sub.firstTriangle = out.triangles.size();
        for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
            const aiFace& face = mesh.mFaces[f];
            if (face.mNumIndices != 3 || face.mIndices == nullptr) continue;
            for (unsigned k = 0; k < 3; ++k)
                if (face.mIndices[k] >= mesh.mNumVertices)
                    failAssimp(file, where + ", face " + std::to_string(f),
                               "refers to vertex " + std::to_string(face.mIndices[k]) + " but the mesh has " +
                                   std::to_string(mesh.mNumVertices) + " (index out of range)");
            const glm::uvec3 t{base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]};
            out.triangles.push_back(mirrored ? glm::uvec3(t.x, t.z, t.y) : t);
        }
        sub.triangleCount = out.triangles.size() - sub.firstTriangle;

        std::string name(mesh.mName.C_Str());
        if (name.empty()) name = node.mName.C_Str();
        if (name.empty()) name = "mesh_" + std::to_string(meshIndex);
        sub.name = uniqueName(std::move(name));
        const aiMaterial* mat = mesh.mMaterialIndex < scene.mNumMaterials ? scene.mMaterials[mesh.mMaterialIndex] : nullptr;
        sub.material = materialName(mat);
        std::string refused;
        sub.baseColorTexture = baseColorTexture(file, mat, access, refused);
        if (!refused.empty()) out.warnings.push_back("sub-mesh '" + sub.name + "': " + refused + "; not used");
        out.subMeshes.push_back(std::move(sub));
    }

    void walk(const aiNode& node, const glm::dmat4& parent, unsigned depth) {
        if (depth > 1000) failAssimp(file, "node " + std::string(node.mName.C_Str()), "node tree is too deep");
        const glm::dmat4 world = parent * toGlm(node.mTransformation);
        for (unsigned i = 0; i < node.mNumMeshes; ++i) {
            const unsigned m = node.mMeshes[i];
            if (m >= scene.mNumMeshes || scene.mMeshes[m] == nullptr)
                failAssimp(file, "node " + std::string(node.mName.C_Str()), "refers to a mesh that does not exist");
            addMesh(m, node, world);
        }
        for (unsigned c = 0; c < node.mNumChildren; ++c)
            if (node.mChildren[c] != nullptr) walk(*node.mChildren[c], world, depth + 1);
    }
};

}  // namespace

MeshData loadMeshWithAssimp(const std::filesystem::path& file, const AssetAccess& access) {
    std::string ext = file.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (ext == ".x") prescanTextX(file);
    if (ext == ".gltf" || ext == ".glb") prescanGltf(file, access);
    if (ext == ".pmx") prescanPmx(file);
    if (ext == ".fbx") prescanFbx(file);

    // Assimp runs in a process of its own (assimp_process.hpp): its readers crash on
    // damaged files in ways no pre-scan above rules out.
    std::error_code ec;
    const ChildLimits limits = assimpChildLimits(std::filesystem::file_size(file, ec));
    return readMeshInChildProcess(file, limits, [&] {
        MeshData result;
        runWithLargeStack([&] {
            std::vector<std::string> refusals;
            Assimp::Importer importer;
            importer.SetIOHandler(new ConfinedIOSystem(file, access, refusals));
            // Points and lines are dropped: only triangles are kept.
            importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
            const unsigned flags = aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_SortByPType |
                                   aiProcess_ValidateDataStructure;
            const aiScene* scene = nullptr;
            try {
                scene = importer.ReadFile(file.string(), flags);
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

            Builder b{file, *scene, access, {}, {}, false, {}, {}};
            b.walk(*scene->mRootNode, glm::dmat4(1.0), 0);
            if (b.out.triangles.empty()) failAssimp(file, "", "mesh has no faces");

            if (std::find(b.hasNormal.begin(), b.hasNormal.end(), false) != b.hasNormal.end()) {
                const auto computed = computeVertexNormals(b.out.positions, b.out.triangles);
                for (std::size_t i = 0; i < b.out.normals.size(); ++i)
                    if (!b.hasNormal[i]) b.out.normals[i] = computed[i];
            }
            if (!b.anyUvs) b.out.uvs.clear();
            for (const std::string& r : refusals) b.out.warnings.push_back(r + "; not read");
            result = std::move(b.out);
        });
        return result;
    });
}

}  // namespace glint::detail
