#include "glint/bake/layer_masks.hpp"

#include <algorithm>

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

MaskStore::Held MaskStore::get(const Shape& shape, double softness, int height) {
    ++clock_;
    for (Entry& e : entries_) {
        if (e.height == height && e.softness == softness && e.shape == shape) {
            e.lastUse = clock_;
            return e.held;
        }
    }
    Entry e;
    e.held.mask = std::make_shared<const MaskRaster>(rasterizeMask(shape, maskOptions(softness, height)));
    e.held.revision = ++nextRevision_;
    e.shape = shape;
    e.softness = softness;
    e.height = height;
    e.lastUse = clock_;
    ++rasterizations_;
    Held out = e.held;   // held while evicting: the new mask stays
    entries_.push_back(std::move(e));
    evict();
    return out;
}

std::size_t MaskStore::bytesHeld() const {
    std::size_t bytes = 0;
    for (const Entry& e : entries_) bytes += e.held.mask->values.size() * sizeof(float);
    return bytes;
}

void MaskStore::evict() {
    std::size_t bytes = bytesHeld();
    while (bytes > budget_) {
        // The least recently used mask that only the store holds.
        auto victim = entries_.end();
        for (auto it = entries_.begin(); it != entries_.end(); ++it)
            if (it->held.mask.use_count() == 1 && (victim == entries_.end() || it->lastUse < victim->lastUse)) victim = it;
        if (victim == entries_.end()) return;   // all in use
        bytes -= victim->held.mask->values.size() * sizeof(float);
        entries_.erase(victim);
    }
}

LayerMaskCache::LayerMaskCache(std::shared_ptr<MaskStore> store) { setStore(std::move(store)); }

void LayerMaskCache::setStore(std::shared_ptr<MaskStore> store) {
    store_ = store ? std::move(store) : std::make_shared<MaskStore>();
    slots_.clear();
}

const LayerMaskCache::Slot& LayerMaskCache::maskFor(std::size_t slot, const Shape& shape, double softness,
                                                    int height) {
    Slot& s = slots_.at(slot);
    if (!s.held.mask || s.height != height || s.softness != softness || !(s.shape == shape)) {
        const std::uint64_t before = store_->rasterizations();
        s.held = store_->get(shape, softness, height);
        s.shape = shape;
        s.softness = softness;
        s.height = height;
        rasterized_ += static_cast<int>(store_->rasterizations() - before);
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
        if (s.held.mask->empty()) continue;
        p.mask = s.held.mask.get();
        p.revision = s.held.revision;
        p.color = layer.color * layer.intensity;
        p.blend = layer.blend;
        p.ops = resolveOps(layer, p.offset);
        out.push_back(p);
    }
    return out;
}

}  // namespace glint
