#pragma once
// The real-time renderer (step II on the GPU and step III): cel-shaded diffuse plus the
// parametric highlight looked up with the blended pseudonormal, on a caller's mesh.
//
// OpenGL 4.1 core. The GL function loader is private to core/render: no GL header or GL
// type appears here, so Qt, GLFW and the CLI can each bring their own context. The caller
// creates the context, makes it current before every call (constructor and destructor
// included) and names the framebuffer to draw into (RenderTarget). Everything is drawn in
// the model-local frame of DESIGN.md: the caller passes the evaluated, model-local scene.
//
// Colour: shading runs in linear RGB in a multisampled half-float buffer; the last pass
// writes sRGB-encoded 8-bit values into the target framebuffer (whatever its format),
// so the picture is the same in a Qt FBO, a GLFW window and an offscreen target.
//
// The highlight on the surface (docs/rendering.md): the layers are composed into one
// premultiplied RGBA map C(d) exactly as the CPU baker does (the map equals the bake),
// and the map is put on top of the toon diffuse in the sphere's map mode. The
// direct-lookup mode composes the same layers from the shifted masks at (u(b), v(b))
// without the cube map. Both run Glint's lookup of core/src/rule/ (one text with the CPU
// reference and the exported shaders; docs/operations.md, "One source").

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "glint/bake/baker.hpp"
#include "glint/bake/spec.hpp"
#include "glint/graph/frame_inputs.hpp"
#include "glint/io/character.hpp"
#include "glint/io/mesh.hpp"

namespace glint {
class MaskStore;   // glint/bake/layer_masks.hpp
}

namespace glint::render {

enum class HighlightLookup { CubeMap, Direct };
std::string_view lookupName(HighlightLookup lookup);            // "cube", "direct"
std::optional<HighlightLookup> lookupFromName(std::string_view name);

enum class DebugView {
    Final,            // toon diffuse with the highlight
    HighlightOnly,    // the highlight map's colour on black
    DiffuseOnly,      // toon diffuse without the highlight
    TrueNormals,      // n * 0.5 + 0.5
    PseudoNormals,    // normalize(p - O) * 0.5 + 0.5
    BlendedNormals,   // b * 0.5 + 0.5
};
std::string_view debugViewName(DebugView view);   // "final", "highlight", "diffuse", "normals", "pseudonormals", "blended"
std::optional<DebugView> debugViewFromName(std::string_view name);
const std::vector<DebugView>& allDebugViews();

// What the model pass computes. Glint is the method; the other two are the baselines its
// cost is measured against (tests/bench): a plain toon shader, and the toon shader plus a
// matcap lookup (a 2D texture indexed by the view-space normal), the way popular toon
// shaders draw hair highlights.
enum class ShadingModel { Glint, PlainToon, Matcap };

// A frame's camera and inputs and how an evaluated document gives them are the graph's
// (glint/graph/frame_inputs.hpp: glint export takes them too); the renderer draws them.
using glint::FrameInputs;
using glint::frameInputs;
using glint::ViewCamera;

struct RenderSettings {
    HighlightLookup lookup = HighlightLookup::CubeMap;
    DebugView view = DebugView::Final;
    int cubeSize = 512;      // N of the guide sphere's cube map faces
    int maskHeight = 0;      // mask raster height H (W = 2H); 0: 2 * cubeSize, as the baker
    int samples = 4;         // MSAA samples; 1 = off (clamped to what the GL offers)
    bool outline = true;     // inverted-hull outline
    double outlineWidth = 0.006;                 // as a fraction of the mesh's bounding-box diagonal
    glm::dvec3 outlineColor{0.09, 0.07, 0.10};   // linear RGB
    bool guideSphere = false;                    // guide sphere wireframe
    double guideSphereRadius = 0.0;              // 0: the mean distance of the mesh's vertices from its box centre
    ShadingModel shading = ShadingModel::Glint;
    glm::dvec3 background{0.20, 0.21, 0.24};     // linear RGB
    // Apply the highlight to these sub-meshes only (the hair); empty: to every sub-mesh
    // (highlightSubMesh, when set, is one more).
    std::vector<std::size_t> highlightSubMeshes;
    std::optional<std::size_t> highlightSubMesh;
};

// Whether sub-mesh `i` carries the highlight when these are chosen
// (RenderSettings::highlightSubMeshes and ::highlightSubMesh): the frame and the highlight
// pick (glint/render/highlight_pick.hpp) ask the same.
inline bool carriesHighlight(std::size_t i, const std::vector<std::size_t>& chosen, std::optional<std::size_t> one) {
    if (chosen.empty() && !one) return true;
    if (one == i) return true;
    for (const std::size_t c : chosen)
        if (c == i) return true;
    return false;
}

// The framebuffer to draw into (0 = the window's default framebuffer) and its size in
// pixels. The renderer leaves it bound when it returns.
struct RenderTarget {
    unsigned framebuffer = 0;
    int width = 0;
    int height = 0;
};

struct FrameStats {
    bool cubeRebuilt = false;   // the cube map was rebuilt this frame
    int masksUploaded = 0;      // layer masks rasterized and uploaded this frame
    int maskRowsUploaded = 0;   // rows of mask texels (W each) uploaded this frame
};

class Renderer {
public:
    // Needs a current OpenGL 4.1 (or newer) core context. Throws RuntimeFailure saying
    // what is missing (version, extension) or which shader failed to build.
    Renderer();
    ~Renderer();
    Renderer(const Renderer&) = delete;
    Renderer& operator=(const Renderer&) = delete;

    // "renderer / version" of the current context, for status bars and logs.
    static std::string contextDescription();

    // Uploads the mesh (positions, normals, UVs, sub-meshes), its sub-meshes' base colours
    // and base-colour textures (OpenImageIO) and, with `skin`, the joint weights and morph
    // targets that FrameInputs::deformation moves it by (linear blend skinning in the
    // vertex stage, docs/rendering.md). A texture that can't be read is skipped and
    // reported in warnings(). Replaces the previous mesh. Throws InputError when the skin
    // does not fit the mesh (another vertex count, a target past its vertices).
    void setMesh(const MeshData& mesh, const Skin* skin = nullptr);
    bool hasMesh() const;
    const Aabb& meshBounds() const;
    // Problems that didn't stop the renderer (an unreadable texture, ...), from setMesh.
    const std::vector<std::string>& warnings() const;

    // Draws one frame into the target. Layer masks are rasterized and uploaded only when
    // a layer's shape, softness or the mask size changed, and then only that layer's
    // (all of them when the layer count or mask size changed or a mask outgrew the rows
    // kept for it); the cube map is rebuilt on the GPU only in cube-map lookup mode and
    // when a mask, an offset or a colour changed.
    void render(const FrameInputs& frame, const RenderSettings& settings, const RenderTarget& target);

    // Step II alone: rebuilds the renderer's cube map (the one render() samples in
    // cube-map mode) for the sphere and scene, without reading it back.
    void rebuildCubeMap(const SphereSpec& sphere, const SceneSpec& scene, int faceSize, int maskHeight = 0);

    // Step II alone: rebuilds the cube map for the sphere and scene on the GPU and reads
    // it back (premultiplied linear RGBA, faces in OpenGL order, rows from the top), to
    // hold it to the CPU bake.
    CubeMapImage bakeCubeOnGpu(const SphereSpec& sphere, const SceneSpec& scene, int faceSize,
                               int maskHeight = 0);

    const FrameStats& lastFrameStats() const;

    // Takes the layer masks from `store` (shared with other users of the same masks, such
    // as the Studio's UV canvas; glint/bake/layer_masks.hpp); null: a store of its own.
    void setMaskStore(std::shared_ptr<MaskStore> store);

    // The matrices render() uses for a camera, the mesh's bounds and an aspect ratio
    // (width / height): clip = projection * view * model-local position. The view matrix
    // includes the camera's model transform (world view * model), and the near and far
    // planes are fitted to the mesh's bounds placed by it.
    glm::dmat4 viewMatrix(const ViewCamera& camera) const;
    glm::dmat4 projectionMatrix(const ViewCamera& camera, double aspect) const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace glint::render
