#include "glint/bake/layer_masks.hpp"

#include "glint/error.hpp"

namespace glint {

namespace {

MaskOptions maskOptions(double softness, int height) {
    MaskOptions mo;
    mo.height = height;
    mo.width = 2 * height;
    mo.softness = softness;
    return mo;
}

// The shape a layer's mask is rasterized from: as drawn when all weights are 1 (sampled
// shifted), else displaced by the offset.
bool shiftedLayer(const LayerSpec& layer) { return layer.shape.allWeightsOne(); }

std::string layerProblem(const LayerSpec& layer, const std::string& why) {
    return "highlight '" + layer.name + "': " + why + "; bake with a smaller --mask-height or --size";
}

}  // namespace

std::optional<std::string> LayerMaskCache::checkMasks(const SphereSpec& sphere, const SceneSpec& scene, int maskHeight) {
    for (const LayerSpec& layer : sphere.layers) {
        const Offset o = computeOffset(layer.motion, scene.eye, scene.light, sphere.origin);
        const MaskOptions mo = maskOptions(layer.softness, maskHeight);
        const auto why = shiftedLayer(layer) ? checkMaskSize(layer.shape, mo)
                                             : checkMaskSize(displaceShape(layer.shape, {o.du, o.dv}), mo);
        if (why) return layerProblem(layer, *why);
    }
    return std::nullopt;
}

const LayerMaskCache::Slot& LayerMaskCache::maskFor(std::size_t slot, const Shape& shape, double softness,
                                                    int height) {
    Slot& s = slots_.at(slot);
    if (s.height != height || s.softness != softness || !(s.shape == shape)) {
        s.mask = rasterizeMask(shape, maskOptions(softness, height));
        s.shape = shape;
        s.softness = softness;
        s.height = height;
        s.revision = ++nextRevision_;
        ++rasterized_;
    }
    return s;
}

std::vector<PreparedLayer> LayerMaskCache::prepare(const SphereSpec& sphere, const SceneSpec& scene,
                                                   int maskHeight) {
    rasterized_ = 0;
    // All slots exist before any mask pointer is taken: growing the vector later would
    // move the masks the pointers point at.
    if (slots_.size() < sphere.layers.size()) slots_.resize(sphere.layers.size());
    std::vector<PreparedLayer> out;
    out.reserve(sphere.layers.size());
    for (std::size_t i = 0; i < sphere.layers.size(); ++i) {
        const LayerSpec& layer = sphere.layers[i];
        PreparedLayer p;
        p.layer = i;
        p.offset = computeOffset(layer.motion, scene.eye, scene.light, sphere.origin);
        p.shifted = shiftedLayer(layer);
        const Slot* slot = nullptr;
        try {
            slot = p.shifted ? &maskFor(i, layer.shape, layer.softness, maskHeight)
                             : &maskFor(i, displaceShape(layer.shape, {p.offset.du, p.offset.dv}), layer.softness,
                                        maskHeight);
        } catch (const MaskTooLarge& e) {
            throw InputError(Diagnostic{"", "", layerProblem(layer, e.what())});
        }
        const Slot& s = *slot;
        if (s.mask.empty()) continue;
        p.mask = &s.mask;
        p.revision = s.revision;
        p.color = layer.color * layer.intensity;
        p.blend = layer.blend;
        out.push_back(p);
    }
    return out;
}

}  // namespace glint
