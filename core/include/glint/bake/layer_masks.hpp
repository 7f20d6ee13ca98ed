#pragma once
// The layers of a guide sphere at one instant, ready to be sampled: each layer's mask
// (rasterized only when its shape, softness or the mask size changed), the shift to
// sample it with and its colour. The CPU baker and the GPU renderer both go through
// this, so they rasterize the same masks.
//
// With all motion weights 1 a layer's mask is the drawn shape, sampled shifted by
// (du, dv); otherwise the displaced shape c_i + w_i (du, dv) is rasterized for the frame
// and sampled unshifted (glint/bake/baker.hpp).
//
// The masks themselves live in a MaskStore, which several users can share: the Studio's
// UV canvas and its preview draw from one store, so a shape edited while dragging is
// rasterized once for both (docs/studio.md, "What a change redraws").

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "glint/bake/layer_ops.hpp"
#include "glint/bake/spec.hpp"
#include "glint/math/angles.hpp"
#include "glint/shape/mask.hpp"

namespace glint {

// Rasterized masks by (shape, softness, height), each with a revision that identifies its
// content (the same content fetched again keeps its revision, so an uploaded texture
// stays valid). Masks a caller still holds are never dropped; of the others, the least
// recently used go once the store holds more than its byte budget (0: keep none that no
// one holds). Not thread-safe: one thread uses a store.
class MaskStore {
public:
    explicit MaskStore(std::size_t byteBudget = 0) : budget_(byteBudget) {}
    struct Held {
        std::shared_ptr<const MaskRaster> mask;
        std::uint64_t revision = 0;
    };
    // The shape's mask at height `height` (width 2 * height); rasterized when not in the
    // store. Throws MaskTooLarge as rasterizeMask does.
    Held get(const Shape& shape, double softness, int height);
    // Masks rasterized since the store was made.
    std::uint64_t rasterizations() const { return rasterizations_; }
    std::size_t bytesHeld() const;
    std::size_t size() const { return entries_.size(); }

private:
    struct Entry {
        Shape shape;
        double softness = 0.0;
        int height = 0;
        Held held;
        std::uint64_t lastUse = 0;
    };
    void evict();

    std::size_t budget_;
    std::vector<Entry> entries_;
    std::uint64_t clock_ = 0;
    std::uint64_t nextRevision_ = 0;
    std::uint64_t rasterizations_ = 0;
};

struct PreparedLayer {
    std::size_t layer = 0;               // index in SphereSpec::layers
    const MaskRaster* mask = nullptr;    // held by the cache; valid until the next prepare()
    bool shifted = true;                 // sampled at (u - du, v - dv); else at (u, v)
    Offset offset;                       // the layer's (du, dv) at this instant
    glm::dvec3 color{1.0};               // colour * intensity
    BlendMode blend = BlendMode::Add;
    std::uint64_t revision = 0;          // changes whenever this layer's mask is re-rasterized
    std::vector<ResolvedOp> ops;         // the layer's operations (glint/bake/layer_ops.hpp)
};

class LayerMaskCache {
public:
    // Masks come from `store` (null: a store of this cache's own that keeps only the masks
    // of its last prepare()).
    explicit LayerMaskCache(std::shared_ptr<MaskStore> store = nullptr);
    // Takes masks from another store from now on (null: a private one again).
    void setStore(std::shared_ptr<MaskStore> store);
    const std::shared_ptr<MaskStore>& store() const { return store_; }

    // The sphere's non-empty layers in order, their masks rasterized at height
    // `maskHeight` (width 2 * maskHeight).
    std::vector<PreparedLayer> prepare(const SphereSpec& sphere, const SceneSpec& scene, int maskHeight);
    // The first layer whose mask prepare() could not rasterize at `maskHeight` (too large:
    // glint/shape/mask.hpp checkMaskSize), as "highlight 'id': why"; nothing when all fit.
    // prepare() throws InputError with the same message for such a layer.
    static std::optional<std::string> checkMasks(const SphereSpec& sphere, const SceneSpec& scene, int maskHeight);
    // How many masks the last prepare() rasterized.
    int rasterizedLastCall() const { return rasterized_; }

private:
    struct Slot {
        Shape shape;   // the shape rasterized (displaced when weights differ from 1)
        double softness = -1.0;
        int height = 0;
        MaskStore::Held held;
    };
    const Slot& maskFor(std::size_t slot, const Shape& shape, double softness, int height);

    std::shared_ptr<MaskStore> store_;
    std::vector<Slot> slots_;   // one per layer position
    int rasterized_ = 0;
};

}  // namespace glint
