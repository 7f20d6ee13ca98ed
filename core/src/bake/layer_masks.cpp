#include "glint/bake/layer_masks.hpp"

namespace glint {

const LayerMaskCache::Slot& LayerMaskCache::maskFor(std::size_t slot, const Shape& shape, double softness,
                                                    int height) {
    Slot& s = slots_.at(slot);
    if (s.height != height || s.softness != softness || !(s.shape == shape)) {
        MaskOptions mo;
        mo.height = height;
        mo.width = 2 * height;
        mo.softness = softness;
        s.mask = rasterizeMask(shape, mo);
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
        p.shifted = layer.shape.allWeightsOne();
        const Slot& s = p.shifted ? maskFor(i, layer.shape, layer.softness, maskHeight)
                                  : maskFor(i, displaceShape(layer.shape, {p.offset.du, p.offset.dv}),
                                            layer.softness, maskHeight);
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
