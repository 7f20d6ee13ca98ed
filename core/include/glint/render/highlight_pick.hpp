#pragma once
// Picking the highlight on the surface: the renderer's lookup run backwards for one pixel
// (docs/studio.md, "Poses and Fit"). A ray through the pixel meets the mesh at p with
// the interpolated normal n (flipped on a back face, as the renderer shades both sides);
// the blended normal b = normalize(γ (p − O)/|p − O| + (1 − γ) n) (blendedNormal,
// glint/math/shading.hpp) gives the guide sphere's canvas point (u(b), v(b))
// (uvFromDirection, glint/math/texture_space.hpp); there the sphere's layers are sampled
// as the baker and the direct lookup sample them (LayerMaskCache, sampleLayer,
// glint/bake/baker.hpp), the topmost that covers it is the layer under the pixel, and the
// spot is taken back through the layer's operations and shift to where it is in the
// drawn shape (the anchor a pose keeps, glint/graph/pose.hpp).
//
// Everything is model-local, like the renderer's frame (glint/render/renderer.hpp).

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "glint/bake/layer_masks.hpp"
#include "glint/bake/spec.hpp"
#include "glint/io/mesh.hpp"

namespace glint::render {

struct Ray {
    glm::dvec3 origin{0.0};
    glm::dvec3 direction{0.0, 0.0, -1.0};   // unit length
};

// The ray through a point of the image in normalized device coordinates ([-1, 1]², y
// up) for clip = projection * view * position (Renderer::projectionMatrix, viewMatrix).
Ray rayThroughPixel(const glm::dmat4& projection, const glm::dmat4& view, const glm::dvec2& ndc);

struct SurfaceHit {
    glm::dvec3 point{0.0};
    glm::dvec3 normal{0.0, 0.0, 1.0};   // unit, interpolated; towards the ray's origin side as shaded
    double distance = 0.0;              // along the ray
    std::size_t triangle = 0;
    std::size_t subMesh = 0;
};

// The nearest triangle the ray meets (both sides), or nothing.
std::optional<SurfaceHit> intersectMesh(const MeshData& mesh, const Ray& ray);

struct HighlightPick {
    std::optional<SurfaceHit> hit;   // the surface under the pixel; absent: the ray misses the mesh
    // The lookup direction: the blended normal at the hit; off the mesh, or on a sub-mesh
    // that doesn't carry the highlight, the direction from O to the ray's closest point
    // (so a drag goes on past the silhouette).
    glm::dvec3 direction{0.0, 0.0, 1.0};
    glm::dvec2 uv{0.5, 0.5};          // (u(b), v(b)) on the guide sphere's canvas
    bool onHighlightSurface = false;  // the hit is on the sub-mesh the highlight is applied to
    // The topmost layer covering uv (only when onHighlightSurface), as the lookup samples it.
    struct Layer {
        std::size_t index = 0;      // in SphereSpec::layers
        std::string name;           // its highlight node
        float coverage = 0.0f;      // the mask's value there, (0, 1]
        Offset offset;              // the layer's (du, dv) now
        glm::dvec2 anchor{0.0};     // the spot in the drawn shape (zero shift)
    };
    std::optional<Layer> layer;
};

struct PickInputs {
    const MeshData* mesh = nullptr;   // as drawn: a character posed at the frame (deformMesh)
    // The sub-meshes that carry the highlight, as RenderSettings chooses them
    // (carriesHighlight, glint/render/renderer.hpp): a character's hair, or one sub-mesh.
    std::vector<std::size_t> highlightSubMeshes;
    std::optional<std::size_t> highlightSubMesh;
    SphereSpec sphere;
    SceneSpec scene;    // the eye and light that drive du, dv
    double gamma = 1.0;
    int maskHeight = 512;   // as the frame samples them
    float minCoverage = 0.1f;   // a layer this faint there is not picked
};

// `masks` supplies the layers' masks (the preview passes a cache on the session's store,
// so the masks it draws are the ones picked from).
HighlightPick pickHighlight(const PickInputs& in, const Ray& ray, LayerMaskCache& masks);

// The lookup direction and canvas point for a ray without sampling the layers (a drag
// in progress only needs where the cursor is on the canvas).
HighlightPick lookupUnderRay(const PickInputs& in, const Ray& ray);

}  // namespace glint::render
