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
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <string_view>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/mat3x3.hpp>

#include <assimp/Importer.hpp>
#include <assimp/scene.h>
#include <nlohmann/json.hpp>

#include "asset_scan.hpp"
#include "assimp_confined_io.hpp"
#include "glint/error.hpp"
#include "glint/io/character.hpp"
#include "node_animation.hpp"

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

// One node's animation, key times in seconds.
struct Track {
    NodeChannel channel;
};

glm::dmat4 localTransform(const aiNode* node, const Track* track, double seconds) {
    if (track == nullptr) return toGlm(node->mTransformation);
    return detail::sampleNodeLocal(track->channel, toGlm(node->mTransformation), seconds);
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
const aiScene* readCheckedShot(Assimp::Importer& importer, const fs::path& file, const AssetAccess& access,
                               nlohmann::json& gltf) {
    (void)checkedAssetFileSize(file);
    const std::string ext = lowerExtension(file);
    detail::checkContentMatchesExtension(file, ext);
    gltf = detail::prescanGltfJson(file, access);
    std::vector<std::string> refusals;
    // A .vrm is glTF binary: Assimp reads it under a name ending in .glb (the same file).
    const fs::path readAs = ext == ".vrm" ? fs::path(file.string() + ".glb") : file;
    importer.SetIOHandler(new detail::ConfinedIOSystem(file, access, refusals, readAs));
    const aiScene* scene = nullptr;
    try {
        // No post-processing: only the node tree, cameras, lights and animations are used.
        scene = importer.ReadFile(readAs.string(), 0u);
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

// The lens of the glTF camera on the node called `nodeName` (Assimp names its cameras after
// their nodes): cameras[i].perspective, read from the JSON; absent for an orthographic one.
std::optional<CameraLens> gltfLens(const fs::path& file, const nlohmann::json& gltf, const std::string& nodeName) {
    const auto nodes = gltf.find("nodes");
    const auto cameras = gltf.find("cameras");
    if (nodes == gltf.end() || cameras == gltf.end()) return std::nullopt;
    for (std::size_t i = 0; i < nodes->size(); ++i) {
        const nlohmann::json& n = (*nodes)[i];
        const auto cam = n.find("camera");
        if (cam == n.end() || n.value("name", std::string()) != nodeName) continue;
        const auto index = cam->get<std::size_t>();
        const nlohmann::json& c = (*cameras)[index];
        const std::string where = "cameras[" + std::to_string(index) + "].perspective";
        const auto p = c.find("perspective");
        if (p == c.end()) return std::nullopt;
        if (!p->is_object()) fail(file, where, "must be an object");
        const auto number = [&](const char* key, bool required) -> std::optional<double> {
            const auto v = p->find(key);
            if (v == p->end()) {
                if (required) fail(file, where + "." + key, "missing (a perspective camera has a vertical field of view)");
                return std::nullopt;
            }
            if (!v->is_number() || !std::isfinite(v->get<double>()) || !(v->get<double>() > 0.0))
                fail(file, where + "." + key, "must be a positive number");
            return v->get<double>();
        };
        CameraLens lens;
        const double yfov = *number("yfov", true);
        if (!(yfov < kPi)) fail(file, where + ".yfov", "must be below pi radians (180 degrees)");
        lens.fovYDegrees = yfov * 180.0 / kPi;
        lens.aspect = number("aspectRatio", false);
        lens.nearPlane = number("znear", false);
        lens.farPlane = number("zfar", false);
        if (lens.nearPlane && lens.farPlane && !(*lens.farPlane > *lens.nearPlane))
            fail(file, where + ".zfar", "must be greater than znear");
        return lens;
    }
    return std::nullopt;
}

// What sampling a shot needs from its reader: the world transforms of the camera's, the
// light's and the model's nodes at a time (the model's identity without one), the axes the
// camera looks along in its node's frame, the light's kind and direction, and the times of
// every key of the channels on those nodes' paths (single keys, the static values Assimp
// fills in, left out).
struct ShotSource {
    std::function<glm::dmat4(double)> cameraWorld, lightWorld, modelWorld;
    glm::dvec3 lookAt{0.0, 0.0, -1.0}, up{0.0, 1.0, 0.0};
    bool hasLight = false, directional = true;
    glm::dvec3 lightDirection{0.0, 0.0, -1.0};
    std::vector<double> keyTimes;
    double keySpacing = std::numeric_limits<double>::infinity();

    // A channel's keys, in seconds (`time` of each).
    template <class Keys>
    void addKeys(const Keys& keys) {
        if (keys.size() <= 1) return;
        for (std::size_t k = 0; k < keys.size(); ++k) {
            keyTimes.push_back(keys[k].time);
            if (k > 0) {
                const double gap = keys[k].time - keys[k - 1].time;
                if (gap > 0.0) keySpacing = std::min(keySpacing, gap);
            }
        }
    }
};

// The frames of `options` sampled from `src` with the shot's timing rules
// (docs/scene-import.md, "Frames and time") into `result`, whose names, lens and
// animations the reader has filled.
ImportedScene sampleShot(const fs::path& file, const SceneImportOptions& options, const ShotSource& src, ImportedScene result) {
    constexpr long long kMaxFrames = 1'000'000;
    double firstKey = std::numeric_limits<double>::infinity();
    double lastKey = -std::numeric_limits<double>::infinity();
    for (const double t : src.keyTimes) {
        firstKey = std::min(firstKey, t);
        lastKey = std::max(lastKey, t);
    }
    const std::vector<double>& keyTimes = src.keyTimes;
    if (std::isfinite(firstKey)) {
        result.animationStart = firstKey;
        result.animationEnd = lastKey;
    }
    result.startTime = options.startTime.value_or(result.animationStart);
    if (std::isfinite(src.keySpacing)) result.keySpacing = src.keySpacing;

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
    result.samples.reserve(static_cast<std::size_t>(frameCount));
    for (long long k = 0; k < frameCount; ++k) {
        SceneSample sample;
        sample.frame = static_cast<int>(first + k);
        const double seconds = secondsAt(sample.frame);   // from the frame alone: the same in every chunk

        // Camera: at its node's origin, looking along the reader's axes of its node.
        const glm::dmat4 camWorld = src.cameraWorld(seconds);
        const glm::dmat3 camAxes(camWorld);
        sample.eye = glm::dvec3(camWorld[3]);
        const glm::dvec3 forward = unitOr(camAxes * unitOr(src.lookAt, {0.0, 0.0, -1.0}), {0.0, 0.0, -1.0});
        glm::dvec3 up = camAxes * unitOr(src.up, {0.0, 1.0, 0.0});
        up -= glm::dot(up, forward) * forward;
        glm::dvec3 fallbackUp = std::abs(forward.y) < 0.9 ? glm::dvec3(0.0, 1.0, 0.0) : glm::dvec3(0.0, 0.0, 1.0);
        fallbackUp = glm::normalize(fallbackUp - glm::dot(fallbackUp, forward) * forward);
        sample.up = unitOr(up, fallbackUp);
        sample.target = sample.eye + forward;

        if (src.hasLight) {
            const glm::dmat4 lightWorld = src.lightWorld(seconds);
            if (src.directional) {
                const glm::dvec3 d = glm::dmat3(lightWorld) * unitOr(src.lightDirection, {0.0, 0.0, -1.0});
                sample.light = Light::directional(unitOr(d, {0.0, 0.0, -1.0}));
            } else {
                // Point and spot lights (a spot is used as a point), at the node's origin.
                sample.light = Light::point(glm::dvec3(lightWorld[3]));
            }
        }

        sample.model = src.modelWorld(seconds);

        if (!finite(sample.eye) || !finite(sample.target) || !finite(sample.up) || !finite(sample.model) ||
            (sample.light && (!finite(sample.light->position) || !finite(sample.light->direction))))
            fail(file, "", "the scene's transforms are not finite at frame " + std::to_string(sample.frame));
        result.samples.push_back(sample);
    }
    return result;
}

// A glTF 2.0 / GLB / VRM shot through Assimp (its JSON for the lens).
ImportedScene importGltfShot(const fs::path& file, const SceneImportOptions& options) {
    // ---- the file ---------------------------------------------------------------------
    Assimp::Importer importer;
    nlohmann::json gltf;
    const aiScene* scene = readCheckedShot(importer, file, options.assets, gltf);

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
    result.lens = gltfLens(file, gltf, result.cameraName);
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
    ShotSource src;
    for (const auto& path : paths) {
        for (const aiNode* node : path) {
            if (tracks.count(node) != 0) continue;
            for (const aiAnimation* anim : animations) {
                const aiNodeAnim* found = nullptr;
                for (unsigned c = 0; c < anim->mNumChannels && found == nullptr; ++c)
                    if (anim->mChannels[c]->mNodeName == node->mName) found = anim->mChannels[c];
                if (found == nullptr) continue;
                Track track{detail::channelFromAssimp(*found, anim->mTicksPerSecond > 0.0 ? anim->mTicksPerSecond : 25.0, 0)};
                if (!detail::channelFinite(track.channel)) fail(file, "", "an animation key is not finite");
                src.addKeys(track.channel.position);
                src.addKeys(track.channel.rotation);
                src.addKeys(track.channel.scale);
                tracks.emplace(node, track);
                const std::string animName = anim->mName.C_Str();
                if (std::find(result.animations.begin(), result.animations.end(), animName) ==
                    result.animations.end())
                    result.animations.push_back(animName);
                break;
            }
        }
    }

    // The nodes' world transforms: the product of the local transforms down the path, each
    // animated where a channel was found for it.
    const auto worldTransform = [tracks](const aiNode* node, double seconds) {
        glm::dmat4 world(1.0);
        if (node == nullptr) return world;
        for (const aiNode* n : pathTo(node)) {
            const auto it = tracks.find(n);
            world = world * localTransform(n, it == tracks.end() ? nullptr : &it->second, seconds);
        }
        return world;
    };
    src.cameraWorld = [=](double t) { return worldTransform(cameraNode, t); };
    src.lightWorld = [=](double t) { return worldTransform(lightNode, t); };
    src.modelWorld = [=](double t) { return worldTransform(modelNode, t); };
    // Cameras and lights sit at their node's origin (see the note on mPosition above),
    // looking along mLookAt, (0,0,-1) for glTF, of their node.
    src.lookAt = toGlm(camera->mLookAt);
    src.up = toGlm(camera->mUp);
    if (light != nullptr) {
        src.hasLight = true;
        src.directional = light->mType == aiLightSource_DIRECTIONAL;   // a spot is used as a point
        src.lightDirection = toGlm(light->mDirection);
    }
    return sampleShot(file, options, src, std::move(result));
}

// Any other shot file the character loader reads (FBX): its nodes, cameras, lights and
// animations through loadCharacter (Assimp in a process of its own, lengths in metres),
// the lens from Assimp's camera (docs/scene-import.md, "FBX").
ImportedScene importCharacterShot(const fs::path& file, const SceneImportOptions& options) {
    const auto character = std::make_shared<const Character>(loadCharacter(file, options.assets));
    const Character& c = *character;
    const AnimationChoice choice{options.animation};
    checkAnimationChoice(c, choice);
    ImportedScene result;

    std::vector<std::string> cameraNames;
    for (const CharacterCamera& k : c.cameras) cameraNames.push_back(k.name);
    if (cameraNames.empty()) fail(file, "", "the scene has no camera");
    const CharacterCamera* camera = nullptr;
    for (const CharacterCamera& k : c.cameras)
        if (camera == nullptr && (options.camera.empty() || options.camera == k.name)) camera = &k;
    if (camera == nullptr) fail(file, "", "no camera named " + inQuotes(options.camera) + "; the scene has " + nameList(cameraNames));
    result.cameraName = camera->name;
    // Assimp's FBX camera: the whole horizontal field of view (FBX FieldOfView, which
    // Blender and Maya write from the focal length and the film width) and the aspect.
    if (!camera->orthographic && camera->horizontalFov > 0.0 && camera->horizontalFov < kPi && camera->aspect > 0.0) {
        CameraLens lens;
        lens.fovYDegrees = 2.0 * std::atan(std::tan(0.5 * camera->horizontalFov) / camera->aspect) * 180.0 / kPi;
        lens.aspect = camera->aspect;
        if (camera->nearPlane > 0.0 && camera->farPlane > camera->nearPlane) {
            lens.nearPlane = camera->nearPlane;
            lens.farPlane = camera->farPlane;
        }
        result.lens = lens;
    }

    std::vector<std::string> lightNames;
    for (const CharacterLight& l : c.lights) lightNames.push_back(l.name);
    const CharacterLight* light = nullptr;
    for (const CharacterLight& l : c.lights)
        if (light == nullptr && (options.light.empty() || options.light == l.name)) light = &l;
    if (!options.light.empty() && light == nullptr)
        fail(file, "",
             "no light named " + inQuotes(options.light) + "; " +
                 (lightNames.empty() ? std::string("the scene has no lights") : "the scene has " + nameList(lightNames)));
    if (light != nullptr) result.lightName = light->name;

    std::optional<std::size_t> model;
    if (!options.node.empty()) {
        model = c.findNode(options.node);
        if (!model) {
            std::vector<std::string> nodeNames;
            for (const CharacterNode& n : c.nodes) nodeNames.push_back(n.name);
            fail(file, "", "no node named " + inQuotes(options.node) + "; the scene has " + nameList(nodeNames));
        }
        result.nodeName = c.nodes[*model].name;
    }

    // The keys of the channels on the three nodes' paths, each node's from the first
    // animation that animates it (the one `choice` names), as for glTF.
    ShotSource src;
    std::vector<bool> onPath(c.nodes.size(), false);
    const std::optional<std::size_t> lightNode = light ? std::optional<std::size_t>(light->node) : std::nullopt;
    for (const std::optional<std::size_t>& n : {std::optional<std::size_t>(camera->node), lightNode, model})
        for (int k = n ? static_cast<int>(*n) : -1; k >= 0; k = c.nodes[static_cast<std::size_t>(k)].parent)
            onPath[static_cast<std::size_t>(k)] = true;
    std::vector<bool> taken(c.nodes.size(), false);
    for (const CharacterAnimation& a : c.animations) {
        if (!choice.animation.empty() && a.name != choice.animation) continue;
        bool used = false;
        for (const NodeChannel& ch : a.nodes) {
            if (ch.node >= c.nodes.size() || !onPath[ch.node] || taken[ch.node]) continue;
            taken[ch.node] = true;
            used = true;
            src.addKeys(ch.position);
            src.addKeys(ch.rotation);
            src.addKeys(ch.scale);
        }
        if (used && std::find(result.animations.begin(), result.animations.end(), a.name) == result.animations.end())
            result.animations.push_back(a.name);
    }
    src.cameraWorld = [character, choice, n = camera->node](double t) { return nodeWorldAt(*character, n, t, choice); };
    src.lookAt = camera->lookAt;
    src.up = camera->up;
    if (light != nullptr) {
        src.hasLight = true;
        src.directional = light->directional;
        src.lightDirection = light->direction;
        src.lightWorld = [character, choice, n = light->node](double t) { return nodeWorldAt(*character, n, t, choice); };
    }
    src.modelWorld = [character, choice, model](double t) {
        return model ? nodeWorldAt(*character, *model, t, choice) : glm::dmat4(1.0);
    };
    return sampleShot(file, options, src, std::move(result));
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

    const std::string ext = lowerExtension(file);
    if (ext == ".gltf" || ext == ".glb" || ext == ".vrm") return importGltfShot(file, options);
    if (ext == ".fbx") return importCharacterShot(file, options);
    fail(file, "", "expected a glTF 2.0 scene (.gltf, .glb or .vrm) or an FBX file (.fbx), got a \"" + ext + "\" file");
}

}  // namespace glint
