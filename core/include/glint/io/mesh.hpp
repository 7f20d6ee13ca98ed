#pragma once
// Triangle meshes from files, as plain data (no OpenMesh types in this header).
//
// loadMesh reads OBJ, OFF, PLY (ASCII and binary), STL (ASCII and binary) and OpenMesh's
// OM format. Everything is in the file's own frame, which Glint takes as the model-local
// frame of DESIGN.md (+Y up, the character faces +Z). Bad input throws glint::InputError
// naming the file, and the line for the text formats where the problem is found there.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "glint/io/asset_access.hpp"

namespace glint {

// Axis-aligned bounding box. A default-constructed box is empty (min > max).
struct Aabb {
    glm::dvec3 min{std::numeric_limits<double>::infinity()};
    glm::dvec3 max{-std::numeric_limits<double>::infinity()};

    bool empty() const { return !(min.x <= max.x && min.y <= max.y && min.z <= max.z); }
    glm::dvec3 centre() const { return 0.5 * (min + max); }
    glm::dvec3 size() const { return max - min; }
    void extend(const glm::dvec3& p);
};

// A named part of a mesh: the triangles [firstTriangle, firstTriangle + triangleCount)
// of MeshData::triangles. Sub-meshes are contiguous, in order and cover every triangle.
// Their triangles may use any vertex (sub-meshes of one file may share vertices).
struct SubMesh {
    std::string name;
    std::size_t firstTriangle = 0;
    std::size_t triangleCount = 0;
    std::string material;           // the file's material name for it; empty when none
    std::string baseColorTexture;   // base colour / diffuse texture file, resolved against the
                                    // mesh file's folder; empty when none or embedded
    std::string node;               // the name of the node that carries it; empty when none
    glm::dvec4 baseColor{1.0};      // the material's base colour factor (linear RGBA; glTF
                                    // baseColorFactor, else the diffuse colour), 1 when none
    std::optional<std::size_t> baseColorImage;   // an embedded base colour texture: its index
                                                 // in MeshData::images (baseColorTexture empty)
};

// An image stored inside the mesh file rather than beside it: a glTF/GLB/VRM image in a
// bufferView or a data: URI, an FBX's embedded media. Its encoded bytes (PNG, JPEG, ...) as
// the file holds them; they are checked and decoded as a texture file is
// (readStoredImage's in-memory variant, glint/io/image.hpp), named in messages by the mesh
// file and `where`.
struct EmbeddedImage {
    std::string file;    // the mesh file
    std::string where;   // its place there: "images[2].bufferView", "images[0].uri" (glTF),
                         // "embedded texture 3" (other formats: Assimp's index)
    std::string format;  // what the file says it is ("png", "jpg": glTF mimeType, FBX extension), may be empty
    std::shared_ptr<const std::string> bytes;   // never null; shared by the mesh's copies
};

struct MeshData {
    std::vector<glm::vec3> positions;    // model-local
    std::vector<glm::vec3> normals;      // one per position, unit length
    std::vector<glm::vec2> uvs;          // empty, or one per position
    std::vector<glm::uvec3> triangles;   // indices into positions, counter-clockwise = front
    std::vector<SubMesh> subMeshes;      // at least one when triangles is not empty
    std::vector<std::string> warnings;   // what was left out while loading (a texture the
                                         // asset rules refused, ...); for the user to see
    std::vector<EmbeddedImage> images;   // the embedded textures the sub-meshes use

    bool hasUvs() const { return !uvs.empty() && uvs.size() == positions.size(); }
    std::size_t vertexCount() const { return positions.size(); }
    std::size_t triangleCount() const { return triangles.size(); }
};

// Which extensions loadMesh accepts (lower case, with the dot): ".obj", ".off", ...
const std::vector<std::string>& supportedMeshExtensions();

// Reads a mesh file; the format comes from the extension (case-insensitive). OBJ, OFF,
// PLY, STL and OM go through OpenMesh; glTF 2.0 (.gltf/.glb), FBX, Collada (.dae),
// DirectX (.x), MD2 and MMD's PMX through Assimp (docs/meshes.md): there every mesh of
// the file becomes a named sub-mesh (mesh name, else node name, else "mesh_N"; made
// unique), with its node's transform applied so positions are in the file's model frame,
// and its material name and base colour texture kept. Polygons
// are triangulated. Normals are the file's where it has them, otherwise (and for
// any vertex whose stored normal is zero or not finite) area-and-angle weighted vertex
// normals. OpenMesh files give a single sub-mesh named after the file stem.
// Throws InputError: missing or unreadable file, not a regular file, larger than
// asset_limits::kMaxFileBytes, unknown extension, content that is not the extension's
// format, truncated or malformed content, counts the file's size cannot hold, no faces,
// non-finite coordinates, face indices out of range, and references (OBJ material
// libraries, glTF buffers, files Assimp opens) that the asset rules of asset_access.hpp
// refuse; `access` names the folders besides the mesh's own that references may use.
// A base colour texture the rules refuse is left out, with a MeshData::warnings entry.
// An embedded base colour texture (a glTF image in a bufferView or a data: URI, FBX
// embedded media) comes as its encoded bytes in MeshData::images; one that is not a PNG,
// JPEG, TIFF, OpenEXR, BMP or Radiance image, or whose header the texture checks refuse,
// is left out with a warning naming the file and its place ("images[2].bufferView").
// Hostile files are handled as docs/security.md describes.
MeshData loadMesh(const std::filesystem::path& file, const AssetAccess& access = {});

// Writes positions, normals and (when present) UVs; the format comes from the extension
// (".obj", ".off", ".ply", ".stl", ".om"; PLY, STL and OM are written binary).
// Throws InputError for an unknown extension or an inconsistent mesh (indices out of
// range, normal/uv count not matching the positions), RuntimeFailure when writing fails.
void saveMesh(const MeshData& mesh, const std::filesystem::path& file);

// Area-and-angle weighted vertex normals: each triangle adds its unit normal, weighted
// by its area times its corner angle at the vertex, to each of its three vertices.
// (With that weight a quad split into two triangles counts the same at every corner.)
// Vertices without a non-degenerate triangle get the direction from the bounding-box
// centre, or +Y.
std::vector<glm::vec3> computeVertexNormals(const std::vector<glm::vec3>& positions,
                                            const std::vector<glm::uvec3>& triangles);

// Bounding box of the vertices used by triangles (all positions when there are none).
// Its centre is the default guide-sphere centre O (DESIGN.md section 1).
Aabb boundingBox(const MeshData& mesh);
// Bounding box of one sub-mesh's triangles (empty for an index out of range). For the
// hair sub-mesh its centre is the default guide-sphere centre when the highlight is
// applied to that sub-mesh only.
Aabb boundingBox(const MeshData& mesh, std::size_t subMesh);

// Where meshBounds keeps the boxes it has computed (docs/meshes.md, "The bounds cache").
struct MeshBoundsCache {
    std::filesystem::path folder;   // empty: no cache, every call loads the mesh
    std::string version;            // the Glint build's version: part of the key
};

// boundingBox(loadMesh(file, access)) without loading the mesh when this Glint version has
// loaded the same bytes (same extension) before: the box is kept in `cache.folder` under
// the file's SHA-256. A miss loads the mesh (its errors are loadMesh's) and stores the box
// atomically; a cache that can't be read or written is passed over. A hit still checks
// what loadMesh checks first (a regular file within the size limit, a known extension,
// content that matches it) but reads nothing the mesh refers to.
Aabb meshBounds(const std::filesystem::path& file, const AssetAccess& access, const MeshBoundsCache& cache);

// The index of the first sub-mesh called `name` (exact match), if any.
std::optional<std::size_t> findSubMesh(const MeshData& mesh, std::string_view name);

}  // namespace glint
