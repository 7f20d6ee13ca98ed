// The engines' shot matrix, written once for every client test (engine_matrix.hpp): the
// CTest fixture engine_matrix_setup (tests/CMakeLists.txt). It writes, under the scratch
// folder's engines/matrix/: presets/ (engine_matrix.hpp lists them, and beside them their
// meshes: an analytic sphere and a head-like mesh, with their normals), one package per preset and target
// (glsl/, hlsl/, godot/, blender/, three/), and ref/: glint render of every shot at
// 320x240, the highlight term alone. Exit 0 when all of it is there.
#include <cmath>
#include <cstdio>
#include <numbers>

#include <glm/geometric.hpp>

#include "engine_matrix.hpp"
#include "glint/io/mesh.hpp"

namespace glint::engines_test {
namespace {

using nlohmann::json;

constexpr double kPi = std::numbers::pi;

// A closed mesh from a radius function r(d) of the unit direction d, on a latitude and
// longitude grid, with Glint's own vertex normals (computeVertexNormals) written out, so
// that every client reads the same normals.
MeshData radialMesh(int rings, int segments, double (*radius)(const glm::dvec3&)) {
    MeshData m;
    const auto vertex = [&](const glm::dvec3& d) { m.positions.push_back(glm::vec3(d * radius(d))); };
    vertex({0.0, 1.0, 0.0});   // the poles once, the rings between them once each round
    for (int i = 1; i < rings; ++i) {
        const double lat = kPi * (0.5 - static_cast<double>(i) / rings);
        for (int j = 0; j < segments; ++j) {
            const double lon = 2.0 * kPi * static_cast<double>(j) / segments;
            vertex({std::cos(lat) * std::sin(lon), std::sin(lat), std::cos(lat) * std::cos(lon)});
        }
    }
    vertex({0.0, -1.0, 0.0});
    const unsigned south = static_cast<unsigned>(m.positions.size() - 1);
    const auto at = [&](int i, int j) {   // ring i in 1 .. rings - 1
        return static_cast<unsigned>(1 + (i - 1) * segments + (j % segments));
    };
    for (int j = 0; j < segments; ++j) {   // counter-clockwise seen from outside
        m.triangles.push_back({0u, at(1, j), at(1, j + 1)});
        m.triangles.push_back({at(rings - 1, j), south, at(rings - 1, j + 1)});
    }
    for (int i = 1; i < rings - 1; ++i)
        for (int j = 0; j < segments; ++j) {
            m.triangles.push_back({at(i, j), at(i + 1, j), at(i, j + 1)});
            m.triangles.push_back({at(i, j + 1), at(i + 1, j), at(i + 1, j + 1)});
        }
    m.normals = computeVertexNormals(m.positions, m.triangles);
    SubMesh all;
    all.name = "mesh";
    all.triangleCount = m.triangles.size();
    m.subMeshes.push_back(all);
    return m;
}

double sphereRadius(const glm::dvec3&) { return 1.0; }

// A head: an ellipsoid, the back flattened a little, a nose and a chin in front (+Z), ears
// at +-X; smooth bumps (Gaussians of the angle from their centres).
double headRadius(const glm::dvec3& d) {
    const glm::dvec3 e(d.x / 0.86, d.y / 1.05, d.z / 0.95);
    double r = 1.0 / glm::length(e);
    const auto bump = [&](const glm::dvec3& c, double height, double width) {
        const double a = std::acos(std::clamp(glm::dot(d, glm::normalize(c)), -1.0, 1.0));
        return height * std::exp(-(a * a) / (width * width));
    };
    r += bump({0.0, -0.12, 1.0}, 0.16, 0.17);    // nose
    r += bump({0.0, -0.62, 0.78}, 0.07, 0.25);   // chin
    r += bump({1.0, 0.0, -0.05}, 0.09, 0.16) + bump({-1.0, 0.0, -0.05}, 0.09, 0.16);   // ears
    r -= bump({0.0, 0.1, -1.0}, 0.06, 0.6);      // the back of the head flatter
    return r;
}

json point(double u, double v, double weight = 1.0, bool smooth = false) {
    if (weight == 1.0 && !smooth) return json::array({u, v});
    json p = {{"u", u}, {"v", v}};
    if (smooth) p["smooth"] = true;
    if (weight != 1.0) p["weight"] = weight;
    return p;
}

json constantKeys(const std::vector<double>& values) {
    json keys = json::array();
    for (std::size_t i = 0; i < values.size(); ++i)
        keys.push_back({{"time", static_cast<double>(i + 1)}, {"value", values[i]}, {"interpolation", "constant"}});
    return {{"keys", keys}};
}

json highlight(const std::string& id, const json& outline, const json& params) {
    json p = params;
    p["shape"] = json::array({{{"points", outline}}});
    return {{"id", id}, {"type", "highlight"}, {"params", p}};
}

json operation(const std::string& id, const std::string& type, const std::string& input, const json& params) {
    return {{"id", id}, {"type", type}, {"params", params}, {"inputs", {{"layer", input}}}};
}

// The six shots: camera orbit (azimuth, elevation, distance) round the model's place,
// the model transform, gamma, and the light.
struct Shot {
    double azimuth, elevation, distance;
    glm::dvec3 translation, rotation, scale;
    double gamma;
    glm::dvec3 lightDirection, lightPosition;
};

const Shot kShots[kMatrixFrames] = {
    {0, 5, 4.4, {0, 0, 0}, {0, 0, 0}, {1, 1, 1}, 1.0, {-0.4, -0.6, -0.7}, {2, 3, 3}},
    {80, 12, 4.4, {0, 0, 0}, {0, 25, 10}, {1, 1, 1}, 0.5, {0.5, -0.5, -0.6}, {-3, 1, 2}},
    {180, 15, 4.4, {0.4, -0.2, 0.3}, {0, 0, 0}, {1, 1, 1}, 0.0, {0.2, -0.8, 0.5}, {1, 2, -3}},
    {25, 70, 6.4, {0, 0, 0}, {0, 0, 0}, {1.3, 1.3, 1.3}, 1.0, {-0.6, -0.3, -0.7}, {0, 4, 1}},
    {-50, 10, 6.8, {0, 0, 0}, {0, 0, 0}, {1.0, 1.5, 0.8}, 0.5, {0.7, -0.2, -0.6}, {3, -1, 2}},
    {200, -35, 5.8, {-0.2, 0.1, 0}, {15, -30, 0}, {1.3, 1, 1}, 1.0, {-0.3, 0.4, -0.8}, {-2, -2, 3}},
};

json scene(bool pointLight) {
    json anim = json::object();
    const char* xyz[] = {"x", "y", "z"};
    const auto track = [&](const std::string& channel, auto value) {
        std::vector<double> v;
        for (const Shot& s : kShots) v.push_back(value(s));
        anim[channel] = constantKeys(v);
    };
    track("camera.orbit.azimuth", [](const Shot& s) { return s.azimuth; });
    track("camera.orbit.elevation", [](const Shot& s) { return s.elevation; });
    track("camera.orbit.distance", [](const Shot& s) { return s.distance; });
    for (int c = 0; c < 3; ++c) {
        track(std::string("camera.target.") + xyz[c], [c](const Shot& s) { return s.translation[c]; });
        track(std::string("model.translation.") + xyz[c], [c](const Shot& s) { return s.translation[c]; });
        track(std::string("model.rotation.") + xyz[c], [c](const Shot& s) { return s.rotation[c]; });
        track(std::string("model.scale.") + xyz[c], [c](const Shot& s) { return s.scale[c]; });
        if (pointLight)
            track(std::string("light.position.") + xyz[c], [c](const Shot& s) { return s.lightPosition[c]; });
        else
            track(std::string("light.direction.") + xyz[c], [c](const Shot& s) { return s.lightDirection[c]; });
    }
    json sc = {{"camera", {{"target", {0, 0, 0}}, {"orbit", {{"azimuth", 0}, {"elevation", 5}, {"distance", 4.4}}}}},
               {"model", {{"translation", {0, 0, 0}}, {"rotation", {0, 0, 0}}, {"scale", {1, 1, 1}}}},
               {"animation", anim}};
    sc["light"] = pointLight ? json{{"type", "point"}, {"position", {2, 3, 3}}}
                             : json{{"type", "directional"}, {"direction", {-0.4, -0.6, -0.7}}};
    return sc;
}

json preset(const MatrixPackage& p) {
    json nodes = json::array();
    std::vector<std::string> top;
    if (p.kind == "dir") {
        // A: a band with a zigzag edge at the front, following the view, dv clamped at +-0.25.
        json band = json::array();
        for (int k = 0; k <= 12; ++k) band.push_back(point(0.38 + 0.02 * k, 0.6 + (k % 2 ? 0.014 : 0.0)));
        band.push_back(point(0.6, 0.655, 1.0, true));
        band.push_back(point(0.5, 0.668, 1.0, true));
        band.push_back(point(0.4, 0.655, 1.0, true));
        nodes.push_back(highlight("band", band, {{"alpha_view", 1}, {"beta_view", 1}, {"dv_min", -0.25}, {"dv_max", 0.25},
                                                 {"color", {1.0, 0.95, 0.85}}, {"intensity", 1}, {"softness", 0.006},
                                                 {"blend", "add"}}));
        nodes.push_back(operation("band_turn", "rotate", "band", {{"pivot_u", 0.5}, {"pivot_v", 0.63}, {"angle", 20}}));
        nodes.push_back(operation("band_cut", "split", "band_turn",
                                  {{"pivot_u", 0.5}, {"pivot_v", 0.63}, {"angle", 90}, {"gap", 0.03}}));
        top.push_back("band_cut");
        // B: a spark following the light mostly, intensity 2.5, screened, stretched along 30 degrees.
        json spark = json::array({point(0.55, 0.41, 1, true), point(0.585, 0.45, 1, true), point(0.55, 0.49, 1, true),
                                  point(0.515, 0.45, 1, true)});
        nodes.push_back(highlight("spark", spark, {{"alpha_view", 0.3}, {"alpha_light", 0.7}, {"beta_view", 0.2},
                                                   {"beta_light", 0.5}, {"dv_min", -0.4}, {"dv_max", 0.4},
                                                   {"color", {0.5, 0.7, 1.0}}, {"intensity", 2.5}, {"softness", 0.01},
                                                   {"blend", "screen"}}));
        nodes.push_back(operation("spark_wide", "scale", "spark",
                                  {{"pivot_u", 0.55}, {"pivot_v", 0.45}, {"angle", 30}, {"scale", 1.5}}));
        top.push_back("spark_wide");
        // C: drawn below the sphere (v -0.12 .. 0.06), brought up by dv (beta_view 1.4).
        json below = json::array({point(0.44, -0.12), point(0.58, -0.12), point(0.58, 0.06), point(0.44, 0.06)});
        nodes.push_back(highlight("below", below, {{"alpha_view", 1}, {"beta_view", 1.4}, {"dv_min", -0.6}, {"dv_max", 0.6},
                                                   {"color", {1.0, 0.5, 0.3}}, {"intensity", 1.2}, {"softness", 0.004},
                                                   {"blend", "over"}}));
        nodes.push_back(operation("below_move", "translate", "below", {{"du", 0.03}, {"dv", 0.02}}));
        top.push_back("below_move");
    } else if (p.kind == "point") {
        // D: a ring following the view, pulled towards its bounding rectangle (square)
        json ring = json::array({point(0.4, 0.6, 1, true), point(0.5, 0.585, 1, true), point(0.6, 0.6, 1, true),
                                 point(0.6, 0.64, 1, true), point(0.5, 0.625, 1, true), point(0.4, 0.64, 1, true)});
        nodes.push_back(highlight("ring", ring, {{"alpha_view", 1}, {"beta_view", 1}, {"dv_min", -0.2}, {"dv_max", 0.2},
                                                 {"color", {1.0, 1.0, 0.8}}, {"intensity", 1}, {"softness", 0.005},
                                                 {"blend", "add"}}));
        nodes.push_back(operation("ring_square", "square", "ring", {{"amount", 0.8}}));
        // ... and bent along u by an amount keyed per shot, both ways (bend).
        json bend = operation("ring_bend", "bend", "ring_square", {{"pivot_u", 0.5}, {"pivot_v", 0.61}, {"angle", 0}});
        std::vector<double> bends;
        const double amounts[] = {2.5, -2.0, 3.5, 1.0, -3.0, 2.0};
        for (int i = 0; i < kMatrixFrames; ++i) bends.push_back(amounts[i % 6]);
        bend["animation"] = {{"amount", constantKeys(bends)}};
        nodes.push_back(bend);
        top.push_back("ring_bend");
        // E: across the u seam (u 0.9 .. 1.12), fixed on the model: seen from behind.
        json seam = json::array({point(0.9, 0.5), point(1.12, 0.5), point(1.12, 0.56), point(0.9, 0.56)});
        nodes.push_back(highlight("seam", seam, {{"dv_min", -0.2}, {"dv_max", 0.2}, {"color", {0.9, 0.6, 1.0}},
                                                 {"intensity", 1}, {"softness", 0.004}, {"blend", "add"}}));
        top.push_back("seam");
        // F: drawn above the sphere (v 0.9 .. 1.08), soft, bright, over, brought down by dv
        // from below.
        json above = json::array({point(0.42, 0.9, 1, true), point(0.58, 0.9, 1, true), point(0.6, 1.08, 1, true),
                                  point(0.4, 1.08, 1, true)});
        nodes.push_back(highlight("above", above, {{"alpha_view", 1}, {"beta_view", 1.2}, {"dv_min", -0.6}, {"dv_max", 0.3},
                                                   {"color", {1.0, 0.8, 0.9}}, {"intensity", 1.8}, {"softness", 0.02},
                                                   {"blend", "over"}}));
        top.push_back("above");
        // G: following the light only.
        json lamp = json::array({point(0.47, 0.47), point(0.53, 0.47), point(0.53, 0.53), point(0.47, 0.53)});
        nodes.push_back(highlight("lamp", lamp, {{"alpha_light", 1}, {"beta_light", 1}, {"dv_min", -0.5}, {"dv_max", 0.5},
                                                 {"color", {0.6, 1.0, 0.6}}, {"intensity", 1}, {"softness", 0.008},
                                                 {"blend", "screen"}}));
        top.push_back("lamp");
    } else {
        // G: points that move with weights other than 1 (the shape changes with du, dv).
        json bend = json::array({point(0.36, 0.6), point(0.5, 0.58, 0.4), point(0.64, 0.6), point(0.64, 0.66),
                                 point(0.5, 0.64, 0.4), point(0.36, 0.66)});
        nodes.push_back(highlight("bend", bend, {{"alpha_view", 1}, {"beta_view", 1}, {"dv_min", -0.25}, {"dv_max", 0.25},
                                                 {"color", {1.0, 0.95, 0.85}}, {"intensity", 1}, {"softness", 0.006},
                                                 {"blend", "add"}}));
        top.push_back("bend");
        // H: bright (2.2), following the light, screened.
        json glow = json::array({point(0.5, 0.42, 1, true), point(0.56, 0.47, 1, true), point(0.5, 0.52, 1, true),
                                 point(0.44, 0.47, 1, true)});
        nodes.push_back(highlight("glow", glow, {{"alpha_view", 0.5}, {"alpha_light", 0.5}, {"beta_light", 0.6},
                                                 {"dv_min", -0.4}, {"dv_max", 0.4}, {"color", {1.0, 0.7, 0.4}},
                                                 {"intensity", 2.2}, {"softness", 0.01}, {"blend", "screen"}}));
        top.push_back("glow");
    }
    const glm::dvec3 origin = p.mesh == "sphere" ? glm::dvec3(0.1, 0.05, 0.0) : glm::dvec3(0.0, 0.08, 0.0);
    nodes.push_back({{"id", "sphere"}, {"type", "guide_sphere"}, {"params", {{"center", {origin.x, origin.y, origin.z}}}},
                     {"inputs", {{"layers", top}}}});
    std::vector<double> gammas;
    for (const Shot& s : kShots) gammas.push_back(s.gamma);
    nodes.push_back({{"id", "shade"}, {"type", "toon_shading"}, {"params", {{"gamma", 1}, {"base_color", {0.36, 0.24, 0.2}}}},
                     {"inputs", {{"environment", "sphere"}}}, {"animation", {{"gamma", constantKeys(gammas)}}}});
    return {{"format", "glint-preset"}, {"version", 2}, {"name", "engine matrix " + p.name},
            {"mesh", p.mesh + ".obj"}, {"scene", scene(p.kind == "point")},
            {"fps", 24}, {"frame_range", {1, kMatrixFrames}}, {"nodes", nodes}};
}

int runLogged(const std::string& command, const fs::path& log) {
    const int rc = run(command, log);
    if (rc != 0) std::fprintf(stderr, "engine_matrix: failed (%d): %s\n%s\n", rc, command.c_str(), readText(log).c_str());
    return rc;
}

}  // namespace
}  // namespace glint::engines_test

int main() {
    using namespace glint;
    using namespace glint::engines_test;
    const fs::path dir = matrixDir();
    fs::remove_all(dir);
    for (const char* sub : {"presets", "ref", "logs"}) fs::create_directories(dir / sub);
    saveMesh(radialMesh(64, 128, sphereRadius), dir / "presets" / "sphere.obj");
    saveMesh(radialMesh(64, 128, headRadius), dir / "presets" / "head.obj");
    const std::string glint = std::string("'") + GLINT_CLI_PATH + "'";
    int failed = 0;
    for (const MatrixPackage& p : matrixPackages()) {
        writeText(p.preset(), preset(p).dump(1));
        const fs::path log = dir / "logs" / (p.name + ".log");
        char frames[32];
        std::snprintf(frames, sizeof frames, "1-%d", kMatrixFrames);
        const std::string size = std::to_string(kMatrixWidth) + "x" + std::to_string(kMatrixHeight);
        // glint render's masks are 2 x --cube-size tall: as tall as the packages' (direct);
        // baked, its cube as the packages' cubes.
        const std::string lookup = p.baked() ? " --lookup cube --cube-size " + std::to_string(kMatrixCubeSize)
                                             : " --lookup direct --cube-size " + std::to_string(kMatrixMaskHeight / 2);
        failed += runLogged(glint + " render '" + p.preset().string() + "' --frames " + frames + " --size " + size +
                                " --view highlight" + lookup + " --samples 1 --no-outline --background 0,0,0 -q --out '" +
                                (dir / "ref" / (p.name + ".####.png")).string() + "'",
                            log) != 0;
        for (const char* target : {"glsl", "hlsl", "godot", "blender", "three"}) {
            const std::string mode = p.baked() ? " --mode baked" : "";
            failed += runLogged(glint + " export '" + p.preset().string() + "' --target " + target + mode + " --frames " +
                                    frames + " --force -q --out '" + p.package(target).string() + "'",
                                dir / "logs" / (p.name + "_" + target + ".log")) != 0;
        }
    }
    std::printf("engine_matrix: %zu presets, %d shots each, in %s%s\n", matrixPackages().size(), kMatrixFrames,
                dir.string().c_str(), failed ? " (with failures)" : "");
    return failed ? 1 : 0;
}
