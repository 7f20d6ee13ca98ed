// The shot's scene data from glTF 2.0 / GLB through Assimp (docs/scene-import.md).
//
// Assimp 5.2's glTF2 importer, as this file relies on it (checked by the unit tests):
// - aiCamera/aiLight are named after the node that carries them, not after the glTF
//   camera/light object; the node with that name places them in the scene.
// - aiCamera::mLookAt is (0,0,-1) and mUp (0,1,0): glTF cameras look down -Z of their
//   node. aiCamera::mPosition, however, is a copy of the node's *static* translation, so
//   adding it to the node's transform would count the translation twice (and ignore its
//   animation). glTF cameras and lights sit at their node's origin, so the origin is used.
// - Animations have mTicksPerSecond = 1000 (key times in milliseconds); each channel gets
//   at least one key of every kind (the node's static value when the glTF animates only
//   some paths). STEP samplers come through as plain keys and are interpolated linearly
//   here; CUBICSPLINE keeps only the key values (tangents dropped).
// - With several root nodes a "ROOT" node is added above them.

#include "glint/io/scene_import.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <map>
#include <string_view>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/mat3x3.hpp>

#include <assimp/Importer.hpp>
#include <assimp/scene.h>

#include "asset_scan.hpp"
#include "assimp_confined_io.hpp"
#include "glint/error.hpp"

namespace glint {

namespace {

namespace fs = std::filesystem;

[[noreturn]] void fail(const fs::path& file, std::string where, std::string message) {
    throw InputError(Diagnostic{file.string(), std::move(where), std::move(message)});
}

std::string lowerExtension(const fs::path& file) {
    std::string ext = file.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return ext;
}

std::string inQuotes(std::string_view s) { return "\"" + std::string(s) + "\""; }

// `"a", "b", "c"`, cut after a few dozen names.
std::string nameList(const std::vector<std::string>& names) {
    constexpr std::size_t kMax = 40;
    std::string out;
    for (std::size_t i = 0; i < names.size() && i < kMax; ++i) {
        if (i > 0) out += ", ";
        out += inQuotes(names[i]);
    }
    if (names.size() > kMax) out += ", ... (" + std::to_string(names.size() - kMax) + " more)";
    return out;
}

glm::dvec3 toGlm(const aiVector3D& v) { return {double(v.x), double(v.y), double(v.z)}; }

glm::dquat toGlm(const aiQuaternion& q) {
    glm::dquat r;
    r.w = double(q.w);
    r.x = double(q.x);
    r.y = double(q.y);
    r.z = double(q.z);
    return r;
}

// aiMatrix4x4 is row-major (a1..a4 is the first row); glm is column-major.
glm::dmat4 toGlm(const aiMatrix4x4& m) {
    glm::dmat4 r(1.0);
    for (unsigned row = 0; row < 4; ++row)
        for (unsigned col = 0; col < 4; ++col)
            r[static_cast<glm::length_t>(col)][static_cast<glm::length_t>(row)] = double(m[row][col]);
    return r;
}

bool finite(const glm::dvec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

bool finite(const glm::dmat4& m) {
    for (glm::length_t c = 0; c < 4; ++c)
        for (glm::length_t r = 0; r < 4; ++r)
            if (!std::isfinite(m[c][r])) return false;
    return true;
}

// Shortest-path spherical interpolation of unit quaternions.
glm::dquat slerp(glm::dquat a, glm::dquat b, double t) {
    double d = glm::dot(a, b);
    if (d < 0.0) {
        b = -b;
        d = -d;
    }
    if (d > 0.9995) return glm::normalize(a * (1.0 - t) + b * t);
    const double angle = std::acos(std::min(d, 1.0));
    const double s = std::sin(angle);
    return a * (std::sin((1.0 - t) * angle) / s) + b * (std::sin(t * angle) / s);
}

// The segment of `keys` around `ticks`: index i and weight w in [0,1] between keys i and
// i+1 (w = 0 and i = first/last outside the keyed range: glTF clamps).
template <class Key>
std::pair<unsigned, double> segment(const Key* keys, unsigned count, double ticks) {
    if (count <= 1 || ticks <= keys[0].mTime) return {0u, 0.0};
    if (ticks >= keys[count - 1].mTime) return {count - 1, 0.0};
    const Key* next = std::upper_bound(keys, keys + count, ticks,
                                       [](double t, const Key& k) { return t < k.mTime; });
    const auto i = static_cast<unsigned>(next - keys - 1);
    const double dt = keys[i + 1].mTime - keys[i].mTime;
    const double w = dt > 0.0 ? (ticks - keys[i].mTime) / dt : 0.0;
    return {i, std::clamp(w, 0.0, 1.0)};
}

glm::dvec3 sampleVector(const aiVectorKey* keys, unsigned count, double ticks) {
    const auto [i, w] = segment(keys, count, ticks);
    const glm::dvec3 a = toGlm(keys[i].mValue);
    if (w == 0.0) return a;
    return glm::mix(a, toGlm(keys[i + 1].mValue), w);
}

glm::dquat sampleRotation(const aiQuatKey* keys, unsigned count, double ticks) {
    const auto [i, w] = segment(keys, count, ticks);
    const glm::dquat a = glm::normalize(toGlm(keys[i].mValue));
    if (w == 0.0) return a;
    return glm::normalize(slerp(a, glm::normalize(toGlm(keys[i + 1].mValue)), w));
}

// One node's animation: the channel and its animation's ticks per second.
struct Track {
    const aiNodeAnim* channel = nullptr;
    double ticksPerSecond = 25.0;
};

glm::dmat4 localTransform(const aiNode* node, const Track* track, double seconds) {
    if (track == nullptr) return toGlm(node->mTransformation);
    const aiNodeAnim* ch = track->channel;
    const double ticks = seconds * track->ticksPerSecond;

    aiVector3D staticScale(1.0f, 1.0f, 1.0f), staticPosition(0.0f, 0.0f, 0.0f);
    aiQuaternion staticRotation;
    if (ch->mNumPositionKeys == 0 || ch->mNumRotationKeys == 0 || ch->mNumScalingKeys == 0)
        node->mTransformation.Decompose(staticScale, staticRotation, staticPosition);

    const glm::dvec3 t = ch->mNumPositionKeys > 0
                             ? sampleVector(ch->mPositionKeys, ch->mNumPositionKeys, ticks)
                             : toGlm(staticPosition);
    const glm::dquat r = ch->mNumRotationKeys > 0
                             ? sampleRotation(ch->mRotationKeys, ch->mNumRotationKeys, ticks)
                             : glm::normalize(toGlm(staticRotation));
    const glm::dvec3 s = ch->mNumScalingKeys > 0
                             ? sampleVector(ch->mScalingKeys, ch->mNumScalingKeys, ticks)
                             : toGlm(staticScale);
    return glm::translate(glm::dmat4(1.0), t) * glm::dmat4(glm::mat3_cast(r)) *
           glm::scale(glm::dmat4(1.0), s);
}

void collectNodeNames(const aiNode* node, std::vector<std::string>& out) {
    out.emplace_back(node->mName.C_Str());
    for (unsigned i = 0; i < node->mNumChildren; ++i) collectNodeNames(node->mChildren[i], out);
}

// Root first, `node` last.
std::vector<const aiNode*> pathTo(const aiNode* node) {
    std::vector<const aiNode*> path;
    for (const aiNode* n = node; n != nullptr; n = n->mParent) path.push_back(n);
    std::reverse(path.begin(), path.end());
    return path;
}

// A unit vector, or `fallback` when `v` is (nearly) zero or not finite.
glm::dvec3 unitOr(const glm::dvec3& v, const glm::dvec3& fallback) {
    const double len = glm::length(v);
    if (!std::isfinite(len) || len < 1e-12) return fallback;
    return v / len;
}

// The shot file through the checks of docs/security.md, then Assimp: a regular file
// within the size limit whose content is glTF / GLB, the glTF pre-scan (asset_scan.hpp),
// and an IOSystem that opens only files the asset rules allow. Never null.
const aiScene* readCheckedShot(Assimp::Importer& importer, const fs::path& file, const AssetAccess& access) {
    (void)checkedAssetFileSize(file);
    detail::checkContentMatchesExtension(file, lowerExtension(file));
    detail::prescanGltf(file, access);
    std::vector<std::string> refusals;
    importer.SetIOHandler(new detail::ConfinedIOSystem(file, access, refusals));
    const aiScene* scene = nullptr;
    try {
        // No post-processing: only the node tree, cameras, lights and animations are used.
        scene = importer.ReadFile(file.string(), 0u);
    } catch (const std::bad_alloc&) {
        fail(file, "", "the file announces more data than fits in memory");
    } catch (const std::exception& e) {
        fail(file, "", std::string("cannot read the scene: ") + e.what());
    } catch (...) {
        fail(file, "", "cannot read the scene (Assimp failed without a message)");
    }
    if (scene == nullptr && !refusals.empty()) fail(file, "", refusals.front());
    if (scene == nullptr)
        fail(file, "", std::string("cannot read the scene (Assimp: ") + importer.GetErrorString() + ")");
    if (scene->mRootNode == nullptr) fail(file, "", "the scene has no nodes");
    return scene;
}

}  // namespace

ImportedScene importScene(const std::filesystem::path& file, const SceneImportOptions& options) {
    // ---- the options ------------------------------------------------------------------
    if (!(std::isfinite(options.fps) && options.fps > 0.0))
        fail(file, "", "the frame rate must be a positive number (got " + std::to_string(options.fps) + ")");
    if (options.lastFrame < options.firstFrame)
        fail(file, "",
             "the last frame (" + std::to_string(options.lastFrame) + ") comes before the first (" +
                 std::to_string(options.firstFrame) + ")");
    constexpr long long kMaxFrames = 1'000'000;
    if (static_cast<long long>(options.lastFrame) - options.firstFrame + 1 > kMaxFrames)
        fail(file, "", "too many frames to sample (" +
                           std::to_string(static_cast<long long>(options.lastFrame) - options.firstFrame + 1) +
                           ", at most " + std::to_string(kMaxFrames) + ")");
    if (options.startTime && !std::isfinite(*options.startTime))
        fail(file, "", "the start time must be a finite number of seconds");
    if (!(std::isfinite(options.startFrame) && std::abs(options.startFrame) <= 1e9))
        fail(file, "", "the start frame must be a finite number within +-1e9");

    // ---- the file ---------------------------------------------------------------------
    const std::string ext = lowerExtension(file);
    if (ext != ".gltf" && ext != ".glb")
        fail(file, "", "expected a glTF 2.0 scene (.gltf or .glb), got a \"" + ext + "\" file");
    Assimp::Importer importer;
    const aiScene* scene = readCheckedShot(importer, file, options.assets);

    ImportedScene result;

    // ---- the camera -------------------------------------------------------------------
    std::vector<std::string> cameraNames;
    for (unsigned i = 0; i < scene->mNumCameras; ++i) cameraNames.emplace_back(scene->mCameras[i]->mName.C_Str());
    if (cameraNames.empty()) fail(file, "", "the scene has no camera");
    const aiCamera* camera = nullptr;
    if (options.camera.empty()) {
        camera = scene->mCameras[0];
    } else {
        for (unsigned i = 0; i < scene->mNumCameras && camera == nullptr; ++i)
            if (options.camera == scene->mCameras[i]->mName.C_Str()) camera = scene->mCameras[i];
        if (camera == nullptr)
            fail(file, "", "no camera named " + inQuotes(options.camera) + "; the scene has " + nameList(cameraNames));
    }
    result.cameraName = camera->mName.C_Str();
    const aiNode* cameraNode = scene->mRootNode->FindNode(camera->mName);

    // ---- the light --------------------------------------------------------------------
    std::vector<std::string> lightNames;
    for (unsigned i = 0; i < scene->mNumLights; ++i) lightNames.emplace_back(scene->mLights[i]->mName.C_Str());
    const aiLight* light = nullptr;
    if (options.light.empty()) {
        if (scene->mNumLights > 0) light = scene->mLights[0];
    } else {
        for (unsigned i = 0; i < scene->mNumLights && light == nullptr; ++i)
            if (options.light == scene->mLights[i]->mName.C_Str()) light = scene->mLights[i];
        if (light == nullptr)
            fail(file, "",
                 "no light named " + inQuotes(options.light) + "; " +
                     (lightNames.empty() ? std::string("the scene has no lights")
                                         : "the scene has " + nameList(lightNames)));
    }
    const aiNode* lightNode = nullptr;
    if (light != nullptr) {
        result.lightName = light->mName.C_Str();
        lightNode = scene->mRootNode->FindNode(light->mName);
    }

    // ---- the model node ---------------------------------------------------------------
    const aiNode* modelNode = nullptr;
    if (!options.node.empty()) {
        modelNode = scene->mRootNode->FindNode(options.node.c_str());
        if (modelNode == nullptr) {
            std::vector<std::string> nodeNames;
            collectNodeNames(scene->mRootNode, nodeNames);
            fail(file, "", "no node named " + inQuotes(options.node) + "; the scene has " + nameList(nodeNames));
        }
        result.nodeName = modelNode->mName.C_Str();
    }

    // ---- the animation channels of every node on the three paths ----------------------
    std::vector<const aiAnimation*> animations;
    if (!options.animation.empty()) {
        std::vector<std::string> animationNames;
        for (unsigned i = 0; i < scene->mNumAnimations; ++i) {
            animationNames.emplace_back(scene->mAnimations[i]->mName.C_Str());
            if (animations.empty() && options.animation == scene->mAnimations[i]->mName.C_Str())
                animations.push_back(scene->mAnimations[i]);
        }
        if (animations.empty())
            fail(file, "",
                 "no animation named " + inQuotes(options.animation) + "; " +
                     (animationNames.empty() ? std::string("the scene has no animations")
                                             : "the scene has " + nameList(animationNames)));
    } else {
        for (unsigned i = 0; i < scene->mNumAnimations; ++i) animations.push_back(scene->mAnimations[i]);
    }

    std::vector<std::vector<const aiNode*>> paths;
    if (cameraNode != nullptr) paths.push_back(pathTo(cameraNode));
    if (lightNode != nullptr) paths.push_back(pathTo(lightNode));
    if (modelNode != nullptr) paths.push_back(pathTo(modelNode));

    std::map<const aiNode*, Track> tracks;
    double firstKey = std::numeric_limits<double>::infinity();
    double lastKey = -std::numeric_limits<double>::infinity();
    std::vector<double> keyTimes;   // seconds of every key of the channels used
    double keySpacing = std::numeric_limits<double>::infinity();
    for (const auto& path : paths) {
        for (const aiNode* node : path) {
            if (tracks.count(node) != 0) continue;
            for (const aiAnimation* anim : animations) {
                const aiNodeAnim* found = nullptr;
                for (unsigned c = 0; c < anim->mNumChannels && found == nullptr; ++c)
                    if (anim->mChannels[c]->mNodeName == node->mName) found = anim->mChannels[c];
                if (found == nullptr) continue;
                Track track{found, anim->mTicksPerSecond > 0.0 ? anim->mTicksPerSecond : 25.0};
                // Every key's time; single keys are the static values Assimp fills in for
                // unanimated paths and are left out.
                const auto extend = [&](const auto* keys, unsigned count) {
                    if (count <= 1) return;
                    for (unsigned k = 0; k < count; ++k) {
                        const double seconds = keys[k].mTime / track.ticksPerSecond;
                        if (!std::isfinite(seconds)) fail(file, "", "an animation key has a time that is not finite");
                        firstKey = std::min(firstKey, seconds);
                        lastKey = std::max(lastKey, seconds);
                        keyTimes.push_back(seconds);
                        if (k > 0) {
                            const double gap = seconds - keys[k - 1].mTime / track.ticksPerSecond;
                            if (gap > 0.0) keySpacing = std::min(keySpacing, gap);
                        }
                    }
                };
                extend(found->mPositionKeys, found->mNumPositionKeys);
                extend(found->mRotationKeys, found->mNumRotationKeys);
                extend(found->mScalingKeys, found->mNumScalingKeys);
                tracks.emplace(node, track);
                const std::string animName = anim->mName.C_Str();
                if (std::find(result.animations.begin(), result.animations.end(), animName) ==
                    result.animations.end())
                    result.animations.push_back(animName);
                break;
            }
        }
    }
    if (std::isfinite(firstKey)) {
        result.animationStart = firstKey;
        result.animationEnd = lastKey;
    }
    result.startTime = options.startTime.value_or(result.animationStart);
    if (std::isfinite(keySpacing)) result.keySpacing = keySpacing;

    // ---- timing: frame f <-> t(f) = startTime + (f - startFrame) / fps -------------------
    const auto frameAt = [&](double seconds) { return options.startFrame + (seconds - result.startTime) * options.fps; };
    const auto secondsAt = [&](int frame) {
        return result.startTime + (static_cast<double>(frame) - options.startFrame) / options.fps;
    };
    // Frames are whole: a key closer than this (in frames) to a frame is on it (key times
    // are stored as 32-bit floats in glTF).
    constexpr double kOnFrame = 1e-3;
    const auto toFrame = [&](double f, bool up) {
        const double r = up ? std::ceil(f - kOnFrame) : std::floor(f + kOnFrame);
        if (!(std::abs(r) <= 1e9)) fail(file, "", "the shot's keys map to frames beyond +-1e9 (check the frame rate and offset)");
        return static_cast<int>(r);
    };
    result.shotFirstFrame = result.shotLastFrame = toFrame(options.startFrame, false);
    if (std::isfinite(firstKey)) {
        result.shotFirstFrame = toFrame(frameAt(firstKey), false);
        result.shotLastFrame = toFrame(frameAt(lastKey), true);
    }
    const auto fpsText = [](double fps) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.6g", fps);
        return std::string(buf);
    };
    std::size_t offFrame = 0;
    double firstOff = 0.0;
    for (const double t : keyTimes) {
        const double f = frameAt(t);
        if (std::abs(f - std::round(f)) > kOnFrame && offFrame++ == 0) firstOff = t;
    }
    if (offFrame > 0) {
        std::string why = std::to_string(offFrame) + " of the " + std::to_string(keyTimes.size()) +
                          " animation keys fall between frames at " + fpsText(options.fps) + " fps (the first at " +
                          fpsText(firstOff) + " s, frame " + fpsText(frameAt(firstOff)) + ")";
        if (result.keySpacing > 0.0)
            why += "; the keys are " + fpsText(result.keySpacing) + " s apart, which is " +
                   fpsText(1.0 / result.keySpacing) + " fps: set the preset's \"fps\" to the shot's frame rate";
        result.warnings.push_back(Diagnostic{file.string(), "", why});
    }
    if (std::isfinite(firstKey) && (options.firstFrame < result.shotFirstFrame || options.lastFrame > result.shotLastFrame))
        result.warnings.push_back(Diagnostic{
            file.string(), "",
            "frames " + std::to_string(options.firstFrame) + "-" + std::to_string(options.lastFrame) +
                " reach outside the shot's keyed frames " + std::to_string(result.shotFirstFrame) + "-" +
                std::to_string(result.shotLastFrame) + " (its first key is frame " + fpsText(frameAt(firstKey)) +
                "); the scene holds still there"});

    int first = options.firstFrame, last = options.lastFrame;
    if (options.wholeShot) {
        first = std::min(first, result.shotFirstFrame);
        last = std::max(last, result.shotLastFrame);
    }
    const long long frameCount = static_cast<long long>(last) - first + 1;
    if (frameCount > kMaxFrames)
        fail(file, "", "too many frames to sample (" + std::to_string(frameCount) + " with the shot's frames " +
                           std::to_string(result.shotFirstFrame) + "-" + std::to_string(result.shotLastFrame) +
                           ", at most " + std::to_string(kMaxFrames) + ")");

    // ---- sampling -----------------------------------------------------------------------
    const auto worldTransform = [&](const aiNode* node, double seconds) {
        glm::dmat4 world(1.0);
        if (node == nullptr) return world;
        for (const aiNode* n : pathTo(node)) {
            const auto it = tracks.find(n);
            world = world * localTransform(n, it == tracks.end() ? nullptr : &it->second, seconds);
        }
        return world;
    };

    result.samples.reserve(static_cast<std::size_t>(frameCount));
    for (long long k = 0; k < frameCount; ++k) {
        SceneSample sample;
        sample.frame = static_cast<int>(first + k);
        const double seconds = secondsAt(sample.frame);   // from the frame alone: the same in every chunk

        // Camera: at its node's origin (see the note on mPosition above), looking along
        // mLookAt, (0,0,-1) for glTF, of its node.
        const glm::dmat4 camWorld = worldTransform(cameraNode, seconds);
        const glm::dmat3 camAxes(camWorld);
        sample.eye = glm::dvec3(camWorld[3]);
        const glm::dvec3 forward = unitOr(camAxes * unitOr(toGlm(camera->mLookAt), {0.0, 0.0, -1.0}), {0.0, 0.0, -1.0});
        glm::dvec3 up = camAxes * unitOr(toGlm(camera->mUp), {0.0, 1.0, 0.0});
        up -= glm::dot(up, forward) * forward;
        glm::dvec3 fallbackUp = std::abs(forward.y) < 0.9 ? glm::dvec3(0.0, 1.0, 0.0) : glm::dvec3(0.0, 0.0, 1.0);
        fallbackUp = glm::normalize(fallbackUp - glm::dot(fallbackUp, forward) * forward);
        sample.up = unitOr(up, fallbackUp);
        sample.target = sample.eye + forward;

        if (light != nullptr) {
            const glm::dmat4 lightWorld = worldTransform(lightNode, seconds);
            if (light->mType == aiLightSource_DIRECTIONAL) {
                const glm::dvec3 d = glm::dmat3(lightWorld) * unitOr(toGlm(light->mDirection), {0.0, 0.0, -1.0});
                sample.light = Light::directional(unitOr(d, {0.0, 0.0, -1.0}));
            } else {
                // Point and spot lights (a spot is used as a point), at the node's origin.
                sample.light = Light::point(glm::dvec3(lightWorld[3]));
            }
        }

        sample.model = worldTransform(modelNode, seconds);

        if (!finite(sample.eye) || !finite(sample.target) || !finite(sample.up) || !finite(sample.model) ||
            (sample.light && (!finite(sample.light->position) || !finite(sample.light->direction))))
            fail(file, "", "the scene's transforms are not finite at frame " + std::to_string(sample.frame));
        result.samples.push_back(sample);
    }
    return result;
}

}  // namespace glint
