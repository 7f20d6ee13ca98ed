#pragma once
// The layers of a guide sphere at one instant, ready to be sampled: each layer's mask
// (rasterized only when its shape, softness or the mask size changed), the shift to
// sample it with and its colour. The CPU baker and the GPU renderer both go through
// this, so they rasterize the same masks.
//
// With all motion weights 1 a layer's mask is the drawn shape, sampled shifted by
// (du, dv); otherwise the displaced shape c_i + w_i (du, dv) is rasterized for the frame
// and sampled unshifted (glint/bake/baker.hpp).

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "glint/bake/spec.hpp"
#include "glint/math/angles.hpp"
#include "glint/shape/mask.hpp"

namespace glint {

struct PreparedLayer {
    std::size_t layer = 0;               // index in SphereSpec::layers
    const MaskRaster* mask = nullptr;    // owned by the cache; valid until the next prepare()
    bool shifted = true;                 // sampled at (u - du, v - dv); else at (u, v)
    Offset offset;                       // the layer's (du, dv) at this instant
    glm::dvec3 color{1.0};               // colour * intensity
    BlendMode blend = BlendMode::Add;
    std::uint64_t revision = 0;          // changes whenever this layer's mask is re-rasterized
};

class LayerMaskCache {
public:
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
        MaskRaster mask;
        std::uint64_t revision = 0;
    };
    const Slot& maskFor(std::size_t slot, const Shape& shape, double softness, int height);

    std::vector<Slot> slots_;   // one per layer position
    std::uint64_t nextRevision_ = 0;
    int rasterized_ = 0;
};

}  // namespace glint
