// Picking the highlight on the surface (glint/render/highlight_pick.hpp).
#include "glint/render/highlight_pick.hpp"

#include <cmath>
#include <limits>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>
#include <glm/vec4.hpp>

#include "glint/bake/baker.hpp"
#include "glint/bake/layer_ops.hpp"
#include "glint/math/ray.hpp"
#include "glint/math/texture_space.hpp"
#include "glint/render/renderer.hpp"
#include "rule/lookup.hpp"

namespace glint::render {

namespace {

// u brought within half a turn of `ref`.
double unwrapNear(double u, double ref) { return ref + (u - ref) - std::floor(u - ref + 0.5); }

}  // namespace

Ray rayThroughPixel(const glm::dmat4& projection, const glm::dmat4& view, const glm::dvec2& ndc) {
    const glm::dmat4 inv = glm::inverse(projection * view);
    glm::dvec4 nearPoint = inv * glm::dvec4(ndc.x, ndc.y, -1.0, 1.0);
    glm::dvec4 farPoint = inv * glm::dvec4(ndc.x, ndc.y, 1.0, 1.0);
    nearPoint /= nearPoint.w;
    farPoint /= farPoint.w;
    Ray r;
    r.origin = glm::dvec3(nearPoint);
    r.direction = glm::normalize(glm::dvec3(farPoint) - glm::dvec3(nearPoint));
    return r;
}

std::optional<SurfaceHit> intersectMesh(const MeshData& mesh, const Ray& ray) {
    std::optional<SurfaceHit> best;
    double bestT = std::numeric_limits<double>::infinity();
    double bestU = 0.0, bestV = 0.0;
    std::size_t bestTri = 0;
    const glm::dvec3 o = ray.origin, d = ray.direction;
    // Every triangle (glint/math/ray.hpp), in double: a pick per mouse event, not per pixel.
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
        const glm::uvec3& tri = mesh.triangles[t];
        const auto hit = intersectTriangle(o, d, glm::dvec3(mesh.positions[tri.x]), glm::dvec3(mesh.positions[tri.y]),
                                           glm::dvec3(mesh.positions[tri.z]));
        if (!hit || hit->t >= bestT) continue;
        bestT = hit->t;
        bestU = hit->u;
        bestV = hit->v;
        bestTri = t;
        best = SurfaceHit{};
    }
    if (!best) return best;
    const glm::uvec3& tri = mesh.triangles[bestTri];
    const glm::dvec3 a(mesh.positions[tri.x]), b(mesh.positions[tri.y]), c(mesh.positions[tri.z]);
    best->point = o + bestT * d;
    best->distance = bestT;
    best->triangle = bestTri;
    for (std::size_t s = 0; s < mesh.subMeshes.size(); ++s) {
        const SubMesh& sm = mesh.subMeshes[s];
        if (bestTri >= sm.firstTriangle && bestTri < sm.firstTriangle + sm.triangleCount) best->subMesh = s;
    }
    glm::dvec3 n = (1.0 - bestU - bestV) * glm::dvec3(mesh.normals[tri.x]) + bestU * glm::dvec3(mesh.normals[tri.y]) +
                   bestV * glm::dvec3(mesh.normals[tri.z]);
    if (!(glm::length(n) > 0.0)) n = glm::cross(b - a, c - a);
    n = glm::normalize(n);
    // Two-sided, as the renderer shades: a face seen from behind shows its normal flipped.
    if (glm::dot(glm::cross(b - a, c - a), d) > 0.0) n = -n;
    best->normal = n;
    return best;
}

HighlightPick lookupUnderRay(const PickInputs& in, const Ray& ray) {
    HighlightPick out;
    const glm::dvec3 origin = in.sphere.origin;
    if (in.mesh) out.hit = intersectMesh(*in.mesh, ray);
    out.onHighlightSurface = out.hit && carriesHighlight(out.hit->subMesh, in.highlightSubMeshes, in.highlightSubMesh);
    if (out.onHighlightSurface) {
        // The lookup's own direction (core/src/rule/lookup.glsl, compiled in float as the
        // renderer's passes run it): the pick finds what the frame drew.
        out.direction = glm::dvec3(rule::glintLookupDirection(glm::vec3(out.hit->point), glm::vec3(out.hit->normal),
                                                              glm::vec3(origin), static_cast<float>(in.gamma)));
    } else {
        // Off the hair: towards the ray's closest approach to O, so the canvas point moves on
        // smoothly past the silhouette.
        const double t = std::max(0.0, glm::dot(origin - ray.origin, ray.direction));
        const glm::dvec3 r = ray.origin + t * ray.direction - origin;
        out.direction = glm::length(r) > 1e-12 ? glm::normalize(r) : -ray.direction;
    }
    out.uv = uvFromDirection(out.direction);
    return out;
}

HighlightPick pickHighlight(const PickInputs& in, const Ray& ray, LayerMaskCache& masks) {
    HighlightPick out = lookupUnderRay(in, ray);
    if (!out.onHighlightSurface) return out;
    const std::vector<PreparedLayer> prepared = masks.prepare(in.sphere, in.scene, in.maskHeight);
    // The topmost layer first: the layers are composed bottom first.
    for (auto it = prepared.rbegin(); it != prepared.rend(); ++it) {
        const float coverage = sampleLayer(*it, out.uv);
        if (coverage < in.minCoverage) continue;
        const LayerSpec& spec = in.sphere.layers[it->layer];
        HighlightPick::Layer layer;
        layer.index = it->layer;
        layer.name = spec.name;
        layer.coverage = coverage;
        layer.offset = it->offset;
        // Back through the operations (as sampleLayer went), then the shift: where the spot
        // is in the drawn shape. With motion weights other than 1 the mask is the displaced
        // shape: the spot moved with the weight of the point nearest it.
        glm::vec2 q(static_cast<float>(out.uv.x), static_cast<float>(out.uv.y));
        if (!it->ops.empty()) inverseLookup(it->ops, q);
        const glm::dvec2 at(q);
        const glm::dvec2 shift(it->offset.du, it->offset.dv);
        double weight = 1.0;
        if (!it->shifted) {
            double best = std::numeric_limits<double>::infinity();
            for (const Outline& o : spec.shape.outlines)
                for (const ControlPoint& p : o.points) {
                    const glm::dvec2 moved = p.uv + p.weight * shift;
                    const double du = unwrapNear(moved.x, at.x) - at.x;
                    const double dist = std::hypot(2.0 * du, moved.y - at.y);
                    if (dist < best) {
                        best = dist;
                        weight = p.weight;
                    }
                }
        }
        glm::dvec2 anchor = at - weight * shift;
        // Across the seam: the anchor's turn nearest the drawn shape.
        double lo = std::numeric_limits<double>::infinity(), hi = -lo;
        for (const Outline& o : spec.shape.outlines)
            for (const ControlPoint& p : o.points) {
                lo = std::min(lo, p.uv.x);
                hi = std::max(hi, p.uv.x);
            }
        if (lo <= hi) anchor.x = unwrapNear(anchor.x, 0.5 * (lo + hi));
        layer.anchor = anchor;
        out.layer = layer;
        break;
    }
    return out;
}

}  // namespace glint::render
