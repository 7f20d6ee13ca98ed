// glint_make_hair_sample OUTPUT.obj
//
// Writes Glint's bundled sample: an anime-style hair mesh built from formulas (no
// randomness), in Glint's model-local frame (+Y up, the character faces +Z, +X is the
// character's left). It is made for a head of radius 1 centred at (0, 1.55, 0):
//   - a cap that hugs the head, its strands radiating from a crown whorl a little behind
//     the top, with grooves running along them, and its lower edge tucked in;
//   - locks, each a closed, lens-shaped tube that starts on the cap, follows the head
//     along the strands and falls off it, ending in a pointed tip: bangs over the
//     forehead, long locks framing the face at the sides and locks over the back;
//     their outer faces carry ridges and grooves along the strand.
// Triangles are counter-clockwise seen from outside; the normals are smooth vertex
// normals of that surface, so they show the grooves that a sphere pseudonormal lacks.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/System/omstream.hh>

namespace {

using glm::dvec3;
constexpr double kPi = 3.14159265358979323846;
double rad(double deg) { return deg * kPi / 180.0; }
double smoothstep(double a, double b, double x) {
    const double t = std::clamp((x - a) / (b - a), 0.0, 1.0);
    return t * t * (3.0 - 2.0 * t);
}

const dvec3 kHeadCentre{0.0, 1.55, 0.0};
constexpr double kCapRadius = 1.07;

// The crown frame: strands radiate from the whorl direction `axis`; omega = 0 runs over
// the front (+Z), omega = +90 degrees over the character's left (+X).
struct CrownFrame {
    dvec3 axis, front, left;
    CrownFrame() {
        axis = glm::normalize(dvec3(0.0, 1.0, -0.35));
        left = dvec3(1.0, 0.0, 0.0);
        front = glm::normalize(glm::cross(left, axis));   // points to +Z, tilted up
    }
    dvec3 dir(double psi, double omega) const {
        return std::cos(psi) * axis + std::sin(psi) * (std::cos(omega) * front + std::sin(omega) * left);
    }
};
const CrownFrame kCrown;

// Where the cap ends, as an angle from the crown: high at the forehead, low at the nape.
double hairline(double omega) { return rad(95.0) - rad(11.0) * std::cos(omega); }

struct Builder {
    std::vector<dvec3> points;
    std::vector<std::array<int, 3>> triangles;
    int add(const dvec3& p) {
        points.push_back(p);
        return static_cast<int>(points.size()) - 1;
    }
    void tri(int a, int b, int c) { triangles.push_back({a, b, c}); }
    // Quad a-b-c-d, counter-clockwise.
    void quad(int a, int b, int c, int d) {
        tri(a, b, c);
        tri(a, c, d);
    }
};

// ---- The cap -------------------------------------------------------------------------

void buildCap(Builder& b) {
    constexpr int kRings = 34;
    constexpr int kGrooves = 44;
    constexpr int kAround = kGrooves * 4;
    const int pole = b.add(kHeadCentre + (kCapRadius + 0.004) * kCrown.axis);
    std::vector<int> prev(kAround, pole);
    for (int i = 1; i <= kRings; ++i) {
        std::vector<int> ring(kAround);
        const double t = static_cast<double>(i) / kRings;
        for (int j = 0; j < kAround; ++j) {
            const double omega = 2.0 * kPi * j / kAround;
            const double psi = t * hairline(omega);
            // Grooves along the strands, fading towards the whorl where strands converge.
            const double groove = 0.014 * smoothstep(0.0, 0.45, t) * std::cos(kGrooves * omega + 3.0 * t);
            // The lower edge tucks in under the head surface.
            const double tuck = 0.11 * smoothstep(0.86, 1.0, t);
            ring[static_cast<std::size_t>(j)] = b.add(kHeadCentre + (kCapRadius + groove - tuck) * kCrown.dir(psi, omega));
        }
        for (int j = 0; j < kAround; ++j) {
            const auto j0 = static_cast<std::size_t>(j), j1 = static_cast<std::size_t>((j + 1) % kAround);
            if (i == 1) b.tri(pole, ring[j0], ring[j1]);
            else b.quad(prev[j0], ring[j0], ring[j1], prev[j1]);
        }
        prev = std::move(ring);
    }
}

// ---- Locks ---------------------------------------------------------------------------

struct Lock {
    double omegaDeg;     // where around the crown
    double spreadDeg;    // its angular width on the head
    double startDeg;     // angle from the crown where it leaves the cap
    double bendElevDeg;  // elevation (from the head centre) where it leaves the head
    double tipY;         // height of the tip
    double flare;        // how much the free part leans away from the head axis
    double curl;         // tip curl: + towards the face (+Z), - away
    int ridges;          // ridges across its outer face
};

// A lock's centre line: along the head, then falling with gravity.
std::vector<dvec3> centreLine(const Lock& l) {
    std::vector<dvec3> pts;
    const double omega = rad(l.omegaDeg);
    const double psiEnd = rad(150.0);
    const double step = rad(0.5);
    double psi = rad(l.startDeg);
    double psiBend = psi;
    for (; psi < psiEnd; psi += step) {
        const dvec3 d = kCrown.dir(psi, omega);
        // The root starts under the cap and rises out of it; near the hairline the lock
        // lifts off a little more.
        const double emerge = 0.065 * smoothstep(rad(l.startDeg), rad(l.startDeg + 22.0), psi);
        const double lift = 0.035 * smoothstep(hairline(omega) - rad(25.0), hairline(omega) + rad(10.0), psi);
        pts.push_back(kHeadCentre + (kCapRadius - 0.03 + emerge + lift) * d);
        psiBend = psi;
        if (std::asin(d.y) * 180.0 / kPi <= l.bendElevDeg) break;
    }
    (void)psiBend;
    // Free part: start along the head's tangent, turn towards gravity (leaning out a
    // little), curl at the tip.
    dvec3 p = pts.back();
    dvec3 dir = glm::normalize(pts.back() - pts[pts.size() - 2]);
    const double ds = 0.005;
    const double startY = p.y;
    for (int k = 0; k < 2000 && p.y > l.tipY; ++k) {
        dvec3 out = p - dvec3(0.0, p.y, 0.0);
        out = glm::length(out) > 1e-9 ? glm::normalize(out) : dvec3(0.0, 0.0, 1.0);
        const double fall = std::clamp((startY - p.y) / std::max(1e-6, startY - l.tipY), 0.0, 1.0);
        dvec3 target = glm::normalize(dvec3(0.0, -1.0, 0.0) + l.flare * out);
        // Curl: tip bends towards +Z (or away), and a little towards the head axis.
        target = glm::normalize(target + smoothstep(0.55, 1.0, fall) * l.curl * dvec3(0.0, 0.0, 1.0));
        dir = glm::normalize(dir + 0.06 * (target - dir));
        p += ds * dir;
        pts.push_back(p);
    }
    return pts;
}

// Resamples a polyline into n points evenly spaced along its length.
std::vector<dvec3> resample(const std::vector<dvec3>& in, int n) {
    std::vector<double> acc(in.size(), 0.0);
    for (std::size_t i = 1; i < in.size(); ++i) acc[i] = acc[i - 1] + glm::length(in[i] - in[i - 1]);
    std::vector<dvec3> out;
    std::size_t seg = 1;
    for (int k = 0; k < n; ++k) {
        const double s = acc.back() * k / (n - 1);
        while (seg + 1 < in.size() && acc[seg] < s) ++seg;
        const double len = acc[seg] - acc[seg - 1];
        const double t = len > 0.0 ? std::clamp((s - acc[seg - 1]) / len, 0.0, 1.0) : 0.0;
        out.push_back(in[seg - 1] + t * (in[seg] - in[seg - 1]));
    }
    return out;
}

void buildLock(Builder& b, const Lock& l) {
    constexpr int kRings = 34;        // rings between the two apexes
    constexpr int kOuter = 18;        // segments across the grooved outer face
    constexpr int kInner = 6;         // segments across the smooth inner face
    const std::vector<dvec3> line = resample(centreLine(l), kRings + 2);
    const std::size_t first = b.points.size();
    const std::size_t firstTri = b.triangles.size();

    // Width on the head follows the spacing of the strands; the free part keeps the
    // width it left the head with, then tapers to a point.
    double bendWidth = 0.0;
    std::vector<double> width(line.size()), onHead(line.size());
    for (std::size_t i = 0; i < line.size(); ++i) {
        const dvec3 r = line[i] - kHeadCentre;
        const double sinPsi = glm::length(glm::cross(glm::normalize(r), kCrown.axis));
        const double w = glm::length(r) * sinPsi * rad(l.spreadDeg);
        const bool head = i == 0 || glm::length(r) < kCapRadius + 0.08;
        onHead[i] = head ? 1.0 : 0.0;
        if (head) bendWidth = w;
        width[i] = head ? w : bendWidth;
    }
    const double n1 = static_cast<double>(line.size() - 1);
    const double taperFrom = l.tipY > 1.3 ? 0.7 : 0.66;
    for (std::size_t i = 0; i < line.size(); ++i) {
        const double s = static_cast<double>(i) / n1;
        const double x = std::clamp((s - taperFrom) / (1.0 - taperFrom), 0.0, 1.0);
        width[i] *= (1.0 - std::pow(x, 1.5)) * smoothstep(0.0, 0.1, s);
    }

    std::vector<std::vector<int>> rings;
    for (std::size_t i = 1; i + 1 < line.size(); ++i) {
        const dvec3 tangent = glm::normalize(line[i + 1] - line[i - 1]);
        dvec3 out = line[i] - kHeadCentre;
        if (out.y < 0.0) out.y *= 0.3;
        dvec3 normal = glm::normalize(out - glm::dot(out, tangent) * tangent);
        const dvec3 side = glm::cross(tangent, normal);
        const double w = width[i];
        const double t = std::clamp(0.34 * w, 0.0, 0.085);
        std::vector<int> ring;
        // Outer face from -side to +side, then the inner face back.
        for (int j = 0; j <= kOuter; ++j) {
            const double c = static_cast<double>(j) / kOuter;
            const double x = 2.0 * c - 1.0;
            const double dome = std::sqrt(std::max(0.0, 1.0 - x * x));
            const double ridge = 1.0 + 0.32 * std::cos(2.0 * kPi * l.ridges * c);
            ring.push_back(b.add(line[i] + 0.5 * w * x * side + 0.5 * t * dome * ridge * normal));
        }
        for (int j = 1; j < kInner; ++j) {
            const double c = 1.0 - static_cast<double>(j) / kInner;
            const double x = 2.0 * c - 1.0;
            const double dome = std::sqrt(std::max(0.0, 1.0 - x * x));
            ring.push_back(b.add(line[i] + 0.5 * w * x * side - 0.22 * t * dome * normal));
        }
        rings.push_back(std::move(ring));
    }
    const int root = b.add(line.front());
    const int tip = b.add(line.back());
    const std::size_t m = rings.front().size();
    for (std::size_t j = 0; j < m; ++j) {
        const std::size_t k = (j + 1) % m;
        b.tri(root, rings.front()[k], rings.front()[j]);
        b.tri(tip, rings.back()[j], rings.back()[k]);
        for (std::size_t i = 0; i + 1 < rings.size(); ++i)
            b.quad(rings[i][j], rings[i][k], rings[i + 1][k], rings[i + 1][j]);
    }
    // Make it face outwards: a closed surface with outward faces has positive volume.
    double volume = 0.0;
    for (std::size_t f = firstTri; f < b.triangles.size(); ++f) {
        const auto& tr = b.triangles[f];
        const auto ia = static_cast<std::size_t>(tr[0]), ib = static_cast<std::size_t>(tr[1]),
                   ic = static_cast<std::size_t>(tr[2]);
        volume += glm::dot(b.points[ia], glm::cross(b.points[ib], b.points[ic]));
    }
    if (volume < 0.0)
        for (std::size_t f = firstTri; f < b.triangles.size(); ++f) std::swap(b.triangles[f][1], b.triangles[f][2]);
    (void)first;
}

std::vector<Lock> locks() {
    std::vector<Lock> all;
    // Bangs over the forehead: pointed, of uneven lengths, the middle ones longest.
    const std::array<double, 7> bangOmega{-46.0, -31.0, -15.5, 0.0, 15.0, 30.0, 45.0};
    const std::array<double, 7> bangElev{14.0, 5.0, -1.0, -5.0, 1.0, 7.0, 15.0};
    const std::array<double, 7> bangTip{1.62, 1.52, 1.44, 1.38, 1.46, 1.54, 1.64};
    for (std::size_t i = 0; i < bangOmega.size(); ++i)
        all.push_back({bangOmega[i], 20.5, 12.0, bangElev[i], bangTip[i], 0.45, 0.0, i % 2 == 0 ? 3 : 2});
    // Long locks framing the face, their tips curling forward.
    for (double sgn : {-1.0, 1.0}) {
        all.push_back({sgn * 63.0, 21.0, 14.0, -2.0, 0.78, 0.18, 0.35, 3});
        all.push_back({sgn * 81.0, 21.0, 16.0, -6.0, 0.88, 0.22, 0.2, 3});
    }
    // The back: long locks falling over the nape, flaring out a little at the tips.
    const std::array<double, 6> backOmega{99.0, 115.0, 131.0, 147.0, 163.0, 180.0};
    const std::array<double, 6> backTip{0.82, 0.70, 0.62, 0.58, 0.64, 0.56};
    for (std::size_t i = 0; i < backOmega.size(); ++i)
        for (double sgn : {-1.0, 1.0}) {
            if (backOmega[i] == 180.0 && sgn < 0.0) continue;
            all.push_back({sgn * backOmega[i], 19.5, 8.0 + 3.0 * static_cast<double>(i % 3), -24.0 - 4.0 * static_cast<double>(i % 2), backTip[i],
                           0.32, -0.12, i % 2 == 0 ? 3 : 4});
        }
    return all;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: glint_make_hair_sample OUTPUT.obj\n");
        return 2;
    }
    omlog().disable();   // OpenMesh's writer logs "write file" there
    Builder b;
    buildCap(b);
    for (const Lock& l : locks()) buildLock(b, l);

    using Mesh = OpenMesh::TriMesh_ArrayKernelT<>;
    Mesh mesh;
    mesh.request_vertex_normals();
    std::vector<Mesh::VertexHandle> vh;
    vh.reserve(b.points.size());
    for (const dvec3& p : b.points)
        vh.push_back(mesh.add_vertex(Mesh::Point(static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z))));
    std::size_t failed = 0;
    for (const auto& t : b.triangles) {
        const auto f = mesh.add_face(vh[static_cast<std::size_t>(t[0])], vh[static_cast<std::size_t>(t[1])],
                                     vh[static_cast<std::size_t>(t[2])]);
        if (!f.is_valid()) ++failed;
    }
    if (failed != 0) {
        std::fprintf(stderr, "glint_make_hair_sample: %zu triangles were not manifold\n", failed);
        return 1;
    }
    // Area-and-angle weighted vertex normals (as glint::computeVertexNormals).
    std::vector<dvec3> normals(b.points.size(), dvec3(0.0));
    for (const auto& t : b.triangles) {
        std::array<dvec3, 3> p;
        for (std::size_t k = 0; k < 3; ++k) p[k] = b.points[static_cast<std::size_t>(t[k])];
        const dvec3 cr = glm::cross(p[1] - p[0], p[2] - p[0]);
        const double twiceArea = glm::length(cr);
        if (!(twiceArea > 0.0)) continue;
        for (std::size_t k = 0; k < 3; ++k) {
            const dvec3 e1 = p[(k + 1) % 3] - p[k], e2 = p[(k + 2) % 3] - p[k];
            const double l1 = glm::length(e1), l2 = glm::length(e2);
            if (!(l1 > 0.0) || !(l2 > 0.0)) continue;
            const double angle = std::acos(std::clamp(glm::dot(e1, e2) / (l1 * l2), -1.0, 1.0));
            normals[static_cast<std::size_t>(t[k])] += cr * (0.5 * angle);
        }
    }
    for (std::size_t i = 0; i < normals.size(); ++i) {
        const double len = glm::length(normals[i]);
        const dvec3 n = len > 0.0 ? normals[i] / len : dvec3(0.0, 1.0, 0.0);
        mesh.set_normal(vh[i], Mesh::Normal(static_cast<float>(n.x), static_cast<float>(n.y), static_cast<float>(n.z)));
    }
    OpenMesh::IO::Options opt = OpenMesh::IO::Options::VertexNormal;
    if (!OpenMesh::IO::write_mesh(mesh, argv[1], opt, 7)) {
        std::fprintf(stderr, "glint_make_hair_sample: cannot write %s\n", argv[1]);
        return 1;
    }
    std::printf("hair sample: %zu vertices, %zu triangles -> %s\n", mesh.n_vertices(), mesh.n_faces(), argv[1]);
    return 0;
}
