// Scene tracks: model transforms, evaluation at a frame, import of sampled scenes.
#include "glint/graph/scene.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

#include "glint/graph/preset.hpp"
#include "graph/channels.hpp"

namespace glint {

namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

// A 3x3 matrix from its rows (glm stores columns).
glm::dmat3 fromRows(const glm::dvec3& r0, const glm::dvec3& r1, const glm::dvec3& r2) {
    return glm::transpose(glm::dmat3(r0, r1, r2));
}

[[noreturn]] void refuse(const std::string& file, const std::string& where, const std::string& message) {
    throw InputError(Diagnostic{file, where, message});
}

}  // namespace

glm::dmat3 eulerXyzMatrix(const glm::dvec3& degrees) {
    const glm::dvec3 a = degrees * kDegree;
    const double cx = std::cos(a.x), sx = std::sin(a.x);
    const double cy = std::cos(a.y), sy = std::sin(a.y);
    const double cz = std::cos(a.z), sz = std::sin(a.z);
    const glm::dmat3 rx = fromRows({1, 0, 0}, {0, cx, -sx}, {0, sx, cx});
    const glm::dmat3 ry = fromRows({cy, 0, sy}, {0, 1, 0}, {-sy, 0, cy});
    const glm::dmat3 rz = fromRows({cz, -sz, 0}, {sz, cz, 0}, {0, 0, 1});
    return rz * ry * rx;
}

glm::dmat4 modelMatrix(const ModelTransform& t) {
    const glm::dmat3 r = eulerXyzMatrix(t.rotation);
    glm::dmat4 m(1.0);
    for (int c = 0; c < 3; ++c) m[c] = glm::dvec4(r[c] * t.scale[c], 0.0);
    m[3] = glm::dvec4(t.translation, 1.0);
    return m;
}

ModelTransform decomposeModelMatrix(const glm::dmat4& m, const std::string& where, double shearTolerance) {
    auto fail = [&](const std::string& why) { refuse({}, where, "model matrix: " + why); };
    for (int c = 0; c < 4; ++c) {
        for (int r = 0; r < 4; ++r) {
            if (!std::isfinite(m[c][r])) fail("not finite");
        }
    }
    if (std::fabs(m[0][3]) > 1e-9 || std::fabs(m[1][3]) > 1e-9 || std::fabs(m[2][3]) > 1e-9 ||
        std::fabs(m[3][3] - 1.0) > 1e-9) {
        fail("not affine (its last row must be 0, 0, 0, 1)");
    }
    ModelTransform t;
    t.translation = glm::dvec3(m[3]);
    glm::dvec3 cols[3];
    for (int c = 0; c < 3; ++c) {
        cols[c] = glm::dvec3(m[c]);
        t.scale[c] = glm::length(cols[c]);
        if (!(t.scale[c] > 0.0)) fail("scale " + std::string(1, "xyz"[c]) + " is 0");
        cols[c] /= t.scale[c];
    }
    for (int a = 0; a < 3; ++a) {
        for (int b = a + 1; b < 3; ++b) {
            const double cosine = glm::dot(cols[a], cols[b]);
            if (std::fabs(cosine) > shearTolerance) {
                fail("has shear (axes " + std::string(1, "xyz"[a]) + " and " + std::string(1, "xyz"[b]) +
                     " are not perpendicular: cosine " + formatNumber(cosine) + ")");
            }
        }
    }
    if (glm::dot(glm::cross(cols[0], cols[1]), cols[2]) < 0.0) {   // a mirror: put it in x
        t.scale.x = -t.scale.x;
        cols[0] = -cols[0];
    }
    const glm::dmat3 r(cols[0], cols[1], cols[2]);   // r[col][row]
    const double r20 = r[0][2];
    if (std::fabs(r20) < 1.0 - 1e-12) {
        t.rotation = {std::atan2(r[1][2], r[2][2]), std::asin(-r20), std::atan2(r[0][1], r[0][0])};
    } else {   // gimbal lock: y = +-90 degrees, z taken as 0
        t.rotation = {std::atan2(-r[2][1], r[1][1]), r20 < 0.0 ? std::numbers::pi / 2 : -std::numbers::pi / 2, 0.0};
    }
    t.rotation /= kDegree;
    return t;
}

glm::dvec3 orbitEye(const glm::dvec3& target, const Orbit& o) {
    const double az = o.azimuth * kDegree;
    const double el = o.elevation * kDegree;
    return target + o.distance * glm::dvec3(std::cos(el) * std::sin(az), std::sin(el), std::cos(el) * std::cos(az));
}

SceneState evaluateScene(const Scene& scene, double frame, const std::string& file) {
    SceneState st;
    st.frame = frame;
    st.scene = scene;
    st.scene.animation.clear();
    Scene& s = st.scene;
    const std::string at = " at frame " + formatNumber(frame);
    for (const auto& [channel, curve] : scene.animation) {
        const std::string where = "scene.animation." + channel;
        double* x = detail::sceneSlot(s, channel);
        if (!x) refuse(file, where, detail::sceneChannelProblem(scene, channel));
        *x = curve.evaluate(frame);
        if (auto why = detail::checkSceneValue(channel, *x)) refuse(file, where, channel + at + ": " + *why);
    }
    auto whereOf = [&](const std::string& prefix, const std::string& staticPath) {
        for (const char* c : {".x", ".y", ".z"}) {
            if (scene.animation.contains(prefix + c)) return "scene.animation." + prefix + c;
        }
        return staticPath;
    };
    if (s.light.kind == Light::Kind::Directional && s.light.direction == glm::dvec3(0.0)) {
        refuse(file, whereOf("light.direction", "scene.light.direction"), "the light direction is [0, 0, 0]" + at);
    }
    if (s.camera.up && *s.camera.up == glm::dvec3(0.0)) {
        refuse(file, whereOf("camera.up", "scene.camera.up"), "camera up is [0, 0, 0]" + at);
    }
    st.worldEye = s.camera.orbit ? orbitEye(s.camera.target.value_or(glm::dvec3(0.0)), *s.camera.orbit) : s.camera.eye;
    st.worldLight = s.light;
    const glm::dvec3 worldUp = s.camera.up.value_or(glm::dvec3(0.0, 1.0, 0.0));
    if (s.model == ModelTransform{}) {   // the identity: values pass through exactly
        st.eye = st.worldEye;
        st.light = st.worldLight;
        st.target = s.camera.target;
        st.up = glm::normalize(worldUp);
        return st;
    }
    st.model = modelMatrix(s.model);
    const glm::dmat4 inv = glm::inverse(st.model);
    const glm::dmat3 invLinear = glm::inverse(glm::dmat3(st.model));
    auto toLocal = [&](const glm::dvec3& p) { return glm::dvec3(inv * glm::dvec4(p, 1.0)); };
    st.eye = toLocal(st.worldEye);
    st.light = st.worldLight;
    if (s.light.kind == Light::Kind::Point) {
        st.light.position = toLocal(s.light.position);
    } else {   // inverse linear part, renormalised to the world direction's length
        st.light.direction = glm::normalize(invLinear * s.light.direction) * glm::length(s.light.direction);
    }
    if (s.camera.target) st.target = toLocal(*s.camera.target);
    st.up = glm::normalize(invLinear * worldUp);
    // A transform whose determinant leaves the doubles (a scale of 1e155 on two axes, or
    // 1e308) cannot be inverted: the camera and the light would come out as NaN, and the
    // bake would fail far from the preset. Refused here, where validate sees it too.
    const auto finite = [](const glm::dvec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); };
    const bool lightFinite = finite(s.light.kind == Light::Kind::Point ? st.light.position : st.light.direction);
    if (!finite(st.eye) || !lightFinite || !finite(st.up) || (st.target && !finite(*st.target))) {
        // The animated model channel (a scale first) or the static transform.
        std::string where;
        for (const char* prefix : {"model.scale.", "model."})
            for (const auto& [channel, curve] : scene.animation)
                if (where.empty() && channel.rfind(prefix, 0) == 0) where = "scene.animation." + channel;
        if (where.empty()) where = "scene.model";
        const auto shown = [](const glm::dvec3& v) {
            return "[" + formatNumber(v.x) + ", " + formatNumber(v.y) + ", " + formatNumber(v.z) + "]";
        };
        refuse(file, where,
               "the model transform" + at + " (translation " + shown(s.model.translation) + ", rotation " +
                   shown(s.model.rotation) + ", scale " + shown(s.model.scale) +
                   ") cannot be inverted in double precision: the camera and light would have no model-local "
                   "position (use scales nearer 1)");
    }
    return st;
}

void setShotTiming(SceneImportOptions& options, const Document& doc, std::optional<double> frameOffset) {
    options.fps = doc.fps();
    if (frameOffset) {
        options.startTime = 0.0;
        options.startFrame = *frameOffset;
    } else {
        options.startTime.reset();
        options.startFrame = doc.frameRange().start;
    }
}

void applyImportedScene(Document& doc, const ImportedScene& imported) {
    const auto& samples = imported.samples;
    if (samples.empty()) refuse({}, "scene", "the imported scene has no samples");
    for (std::size_t i = 1; i < samples.size(); ++i) {
        if (samples[i].frame <= samples[i - 1].frame) {
            refuse({}, "frame " + std::to_string(samples[i].frame),
                   "imported samples must have increasing frames (frame " + std::to_string(samples[i].frame) +
                       " comes after frame " + std::to_string(samples[i - 1].frame) + ")");
        }
    }
    const bool hasLight = samples.front().light.has_value();
    for (const auto& s : samples) {
        const std::string where = "frame " + std::to_string(s.frame);
        if (s.light.has_value() != hasLight) refuse({}, where, "the light is in some samples and not in others");
        if (hasLight && s.light->kind != samples.front().light->kind) {
            refuse({}, where, "the light changes type between samples");
        }
    }
    std::vector<ModelTransform> models;
    models.reserve(samples.size());
    for (const auto& s : samples) {
        ModelTransform t = decomposeModelMatrix(s.model, "frame " + std::to_string(s.frame));
        if (!models.empty()) {   // unwrap: each angle within 180 degrees of the previous frame's
            for (int k = 0; k < 3; ++k) {
                const double prev = models.back().rotation[k];
                t.rotation[k] -= 360.0 * std::round((t.rotation[k] - prev) / 360.0);
            }
        }
        models.push_back(t);
    }

    // The scene as the first sample has it; tracks that no longer apply go.
    Scene& scene = doc.scene;
    std::erase_if(scene.animation, [&](const auto& entry) {
        return entry.first.rfind("camera.", 0) == 0 || entry.first.rfind("model.", 0) == 0 ||
               (hasLight && entry.first.rfind("light.", 0) == 0);
    });
    const SceneSample& first = samples.front();
    scene.camera.orbit.reset();
    scene.camera.eye = first.eye;
    scene.camera.target = first.target;
    scene.camera.up = first.up;
    if (hasLight) scene.light = *first.light;
    scene.model = models.front();

    auto track = [&](const std::string& channel, auto&& valueOf) {
        std::vector<Key> keys;
        keys.reserve(samples.size());
        for (std::size_t i = 0; i < samples.size(); ++i) {
            Key k;
            k.time = samples[i].frame;
            k.value = valueOf(i);
            k.interpolation = Interpolation::Linear;
            keys.push_back(k);
        }
        doc.setCurve(kSceneOwner, channel, Curve::fromKeys(std::move(keys)));
    };
    const char* xyz[] = {"x", "y", "z"};
    for (int c = 0; c < 3; ++c) {
        const std::string x = xyz[c];
        track("camera.eye." + x, [&](std::size_t i) { return samples[i].eye[c]; });
        track("camera.target." + x, [&](std::size_t i) { return samples[i].target[c]; });
        track("camera.up." + x, [&](std::size_t i) { return samples[i].up[c]; });
        if (hasLight) {
            const bool point = first.light->kind == Light::Kind::Point;
            track((point ? "light.position." : "light.direction.") + x, [&](std::size_t i) {
                return point ? samples[i].light->position[c] : samples[i].light->direction[c];
            });
        }
        track("model.translation." + x, [&](std::size_t i) { return models[i].translation[c]; });
        track("model.rotation." + x, [&](std::size_t i) { return models[i].rotation[c]; });
        track("model.scale." + x, [&](std::size_t i) { return models[i].scale[c]; });
    }
    doc.setFrameRange(FrameRange{first.frame, samples.back().frame});
    doc.frame = first.frame;
}

int maxImportedSceneFrames(const Document& doc) {
    constexpr int kCurves = 21;   // 3 x (eye, target, up, light, translation, rotation, scale)
    Document base = doc;
    std::erase_if(base.scene.animation, [](const auto& entry) {
        return entry.first.rfind("camera.", 0) == 0 || entry.first.rfind("model.", 0) == 0 ||
               entry.first.rfind("light.", 0) == 0;
    });
    const auto withTrack = [&](int keys) {
        Document d = base;
        std::vector<Key> k;
        for (int i = 0; i < keys; ++i) {
            Key key;
            key.time = -1'000'000'000.0 + i;
            key.value = -1.2345678901234567e-300;
            key.interpolation = Interpolation::Linear;
            k.push_back(key);
        }
        d.setCurve(kSceneOwner, "camera.eye.x", Curve::fromKeys(std::move(k)));
        return static_cast<double>(presetToJson(d).size());
    };
    const double baseBytes = static_cast<double>(presetToJson(base).size());
    const double one = withTrack(1), two = withTrack(2);
    const double perKey = two - one, perCurve = one - baseBytes - perKey;   // a curve's own lines
    const double room = static_cast<double>(limits::kMaxPresetFileBytes) - baseBytes - kCurves * perCurve;
    if (room <= 0.0 || perKey <= 0.0) return 0;
    const double frames = std::floor(room / (kCurves * perKey));
    return static_cast<int>(std::min(frames, static_cast<double>(limits::kMaxFrameRangeLength)));
}

}  // namespace glint
