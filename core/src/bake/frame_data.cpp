// A frame's data block for the lookup (glint/bake/frame_data.hpp).
#include "glint/bake/frame_data.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "rule/texture_space.hpp"

namespace glint {

namespace {

void put(std::vector<float>& d, int at, double x, double y, double z, double w) {
    const auto i = static_cast<std::size_t>(at) * 4;
    d[i] = static_cast<float>(x);
    d[i + 1] = static_cast<float>(y);
    d[i + 2] = static_cast<float>(z);
    d[i + 3] = static_cast<float>(w);
}

std::vector<ResolvedOp> opsOf(const FrameDataLayer& l) { return resolveOps(*l.layer, l.shifted ? Offset{} : l.offset); }

}  // namespace

std::vector<float> packFrameData(const SphereSpec& sphere, const ShadingSpec& shading,
                                 const std::vector<FrameDataLayer>& layers, int maxOps) {
    using namespace rule;
    const int count = frameDataVec4s(static_cast<int>(layers.size()), maxOps);
    std::vector<float> d(static_cast<std::size_t>(count) * 4, 0.0f);
    const ToonParams& t = shading.toon;
    put(d, GLINT_ORIGIN_GAMMA, sphere.origin.x, sphere.origin.y, sphere.origin.z, shading.gamma);
    put(d, GLINT_LIT_THRESHOLD, t.litColor.x, t.litColor.y, t.litColor.z, t.threshold);
    put(d, GLINT_SHADOW_SOFTNESS, t.shadowColor.x, t.shadowColor.y, t.shadowColor.z, t.softness);
    put(d, GLINT_BASE_MAP_MODE, shading.baseColor.x, shading.baseColor.y, shading.baseColor.z,
        static_cast<double>(static_cast<int>(mapBlendMode(sphere))));
    for (std::size_t i = 0; i < layers.size(); ++i) {
        const FrameDataLayer& fl = layers[i];
        const LayerSpec& l = *fl.layer;
        const std::vector<ResolvedOp> ops = opsOf(fl);
        if (static_cast<int>(ops.size()) > maxOps)
            throw std::invalid_argument("frame data: layer '" + l.name + "' has " + std::to_string(ops.size()) +
                                        " operations, more than the block's " + std::to_string(maxOps));
        const int base = glintLayerBase(static_cast<int>(i), maxOps);
        const MotionParams& m = l.motion;
        if (fl.shifted) {
            put(d, base + GLINT_LAYER_MOTION, m.alphaView, m.alphaLight, m.betaView, m.betaLight);
            put(d, base + GLINT_LAYER_LIMITS, m.dvMin, m.dvMax, static_cast<double>(static_cast<int>(l.blend)),
                static_cast<double>(ops.size()));
        } else {
            put(d, base + GLINT_LAYER_MOTION, 0.0, 0.0, 0.0, 0.0);
            put(d, base + GLINT_LAYER_LIMITS, 0.0, 0.0, static_cast<double>(static_cast<int>(l.blend)),
                static_cast<double>(ops.size()));
        }
        const glm::dvec3 c = l.color * l.intensity;
        put(d, base + GLINT_LAYER_COLOR, c.x, c.y, c.z, 0.0);
        // The reach at zero shift (at shift s it is this plus s: the pivots travel with
        // the shift).
        const UvBox reach = ops.empty() ? fl.extent : forwardBox(ops, fl.extent);
        const double half = 0.5 * (reach.uMax - reach.uMin);
        put(d, base + GLINT_LAYER_REACH, 0.5 * (reach.uMin + reach.uMax), half < 0.5 ? half : 1.0, reach.vMin, reach.vMax);
        for (std::size_t k = 0; k < ops.size(); ++k) {
            const int at = base + GLINT_LAYER_OPS + GLINT_OP_VEC4S * static_cast<int>(k);
            const ResolvedOp& op = ops[k];
            put(d, at + GLINT_OP_A, op.a.x, op.a.y, op.a.z, op.a.w);
            put(d, at + GLINT_OP_B, op.b.x, op.b.y, op.b.z, op.b.w);
            put(d, at + GLINT_OP_KIND, op.kind, 0.0, 0.0, 0.0);
        }
    }
    return d;
}

std::vector<FrameDataLayer> frameDataLayers(const SphereSpec& sphere, const std::vector<PreparedLayer>& prepared) {
    std::vector<FrameDataLayer> out;
    out.reserve(prepared.size());
    for (const PreparedLayer& p : prepared) {
        const MaskRaster& m = *p.mask;
        const double mu = 2.0 / m.width, mv = 2.0 / m.height;   // bilinear reach, and then some
        out.push_back({&sphere.layers.at(p.layer), {m.uMin - mu, m.uMax + mu, m.vMin - mv, m.vMax + mv}, p.shifted, p.offset});
    }
    return out;
}

int frameDataMaxOps(const std::vector<FrameDataLayer>& layers) {
    std::size_t most = 0;
    for (const FrameDataLayer& l : layers) most = std::max(most, opsOf(l).size());
    return static_cast<int>(most);
}

rule::LookupInputs lookupInputs(const SphereSpec& sphere, const ShadingSpec& shading,
                                const std::vector<PreparedLayer>& prepared, int maskHeight) {
    const std::vector<FrameDataLayer> layers = frameDataLayers(sphere, prepared);
    rule::LookupInputs in;
    in.layers = static_cast<int>(layers.size());
    in.maxOps = frameDataMaxOps(layers);
    in.maskWidth = 2 * maskHeight;
    in.maskHeight = maskHeight;
    const std::vector<float> d = packFrameData(sphere, shading, layers, in.maxOps);
    for (std::size_t i = 0; i + 3 < d.size(); i += 4) in.data.emplace_back(d[i], d[i + 1], d[i + 2], d[i + 3]);
    for (const PreparedLayer& p : prepared)
        in.masks.push_back({p.mask->values.data(), p.mask->width, p.mask->height, p.mask->rowBegin, p.mask->rowCount});
    return in;
}

glm::vec4 frameAngles(const SphereSpec& sphere, const SceneSpec& scene) {
    const glm::dvec2 ve = rule::precise::glintAngles(scene.eye - sphere.origin);
    const glm::dvec2 li = rule::precise::glintAngles(lightVector(scene.light, sphere.origin));
    return {static_cast<float>(ve.x), static_cast<float>(ve.y), static_cast<float>(li.x), static_cast<float>(li.y)};
}

}  // namespace glint
