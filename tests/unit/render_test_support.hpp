#pragma once
// Helpers of the renderer tests: one headless GL context per test program, presets
// evaluated with their meshes, and a CPU ray caster that gives the surface point and
// interpolated normal under a pixel (the reference the GPU frames are checked against).

#include <cmath>
#include <filesystem>
#include <memory>
#include <optional>

#include <glm/geometric.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec4.hpp>

#include "glint/graph/evaluate.hpp"
#include "glint/graph/preset.hpp"
#include "glint/io/mesh.hpp"
#include "glint/render/headless.hpp"
#include "glint/render/renderer.hpp"

namespace glint::test {

// The context is made once and kept current for the whole program.
inline render::HeadlessContext& glContext() {
    static render::HeadlessContext ctx;
    return ctx;
}

struct LoadedPreset {
    Document doc;
    MeshData mesh;
    EvalContext ctx;
};

inline LoadedPreset loadPresetWithMesh(const std::filesystem::path& preset) {
    LoadedPreset p{loadPreset(preset), {}, {}};
    p.mesh = loadMesh(resolveMeshPath(p.doc, preset));
    p.ctx.defaultOrigin = boundingBox(p.mesh).centre();
    p.ctx.file = preset.string();
    return p;
}

struct SurfaceHit {
    glm::dvec3 p{0.0};
    glm::dvec3 n{0.0};   // interpolated vertex normal, normalized, facing the ray
    double t = 0.0;
};

// The nearest triangle hit by the ray through the centre of pixel (x, y) (rows from the
// top) of a width x height image drawn with clip = proj * view * p.
inline std::optional<SurfaceHit> castPixel(const MeshData& mesh, const glm::dmat4& proj, const glm::dmat4& view,
                                           int width, int height, double x, double y) {
    const glm::dmat4 inv = glm::inverse(proj * view);
    const double ndcX = (x + 0.5) / width * 2.0 - 1.0;
    const double ndcY = 1.0 - (y + 0.5) / height * 2.0;
    glm::dvec4 a = inv * glm::dvec4(ndcX, ndcY, -1.0, 1.0);
    glm::dvec4 b = inv * glm::dvec4(ndcX, ndcY, 1.0, 1.0);
    const glm::dvec3 o = glm::dvec3(a) / a.w;
    const glm::dvec3 d = glm::normalize(glm::dvec3(b) / b.w - o);
    std::optional<SurfaceHit> best;
    for (const glm::uvec3& tri : mesh.triangles) {
        const glm::dvec3 p0 = mesh.positions[tri.x], p1 = mesh.positions[tri.y], p2 = mesh.positions[tri.z];
        const glm::dvec3 e1 = p1 - p0, e2 = p2 - p0;
        const glm::dvec3 pv = glm::cross(d, e2);
        const double det = glm::dot(e1, pv);
        if (std::abs(det) < 1e-14) continue;
        const double invDet = 1.0 / det;
        const glm::dvec3 tv = o - p0;
        const double u = glm::dot(tv, pv) * invDet;
        if (u < 0.0 || u > 1.0) continue;
        const glm::dvec3 qv = glm::cross(tv, e1);
        const double v = glm::dot(d, qv) * invDet;
        if (v < 0.0 || u + v > 1.0) continue;
        const double t = glm::dot(e2, qv) * invDet;
        if (t <= 0.0 || (best && t >= best->t)) continue;
        SurfaceHit h;
        h.t = t;
        h.p = o + t * d;
        h.n = glm::normalize((1.0 - u - v) * glm::dvec3(mesh.normals[tri.x]) + u * glm::dvec3(mesh.normals[tri.y]) +
                             v * glm::dvec3(mesh.normals[tri.z]));
        // Seen from behind (det < 0 for a counter-clockwise triangle facing away): the
        // renderer is two-sided and flips the normal.
        if (det < 0.0) h.n = -h.n;
        best = h;
    }
    return best;
}

}  // namespace glint::test
