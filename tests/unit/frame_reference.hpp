#pragma once
// The CPU reference of a frame for the renderer's and the exported shaders' tests: Glint's
// lookup (core/src/rule/texture_space.glsl and lookup.glsl) compiled as C++
// (rule/lookup.hpp), reading the frame's data block and masks as the shaders read them.
#include <vector>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "glint/bake/frame_data.hpp"
#include "glint/bake/layer_masks.hpp"
#include "rule/lookup.hpp"

namespace glint::test {

class FrameReference {
public:
    // The frame of `sphere` and `shading` seen from `scene`, masks `maskHeight` tall.
    FrameReference(const SphereSpec& sphere, const ShadingSpec& shading, const SceneSpec& scene, int maskHeight)
        : prepared_(masks_.prepare(sphere, scene, maskHeight)),
          inputs_(lookupInputs(sphere, shading, prepared_, maskHeight)),
          angles_(frameAngles(sphere, scene)) {
        const Light& l = scene.light;
        const bool point = l.kind == Light::Kind::Point;
        light_ = glm::vec4(glm::vec3(point ? l.position : l.direction), point ? 1.0f : 0.0f);
    }

    // The composed highlight map (premultiplied RGBA) at surface point p with unit normal n.
    glm::vec4 highlight(const glm::dvec3& p, const glm::dvec3& n) const {
        return rule::glintHighlightAngles(inputs_, glm::vec3(p), glm::vec3(n), angles_);
    }
    // The final linear colour there: the map on the toon diffuse.
    glm::vec3 shade(const glm::dvec3& p, const glm::dvec3& n) const {
        return rule::glintShadeMap(inputs_, glm::vec3(p), glm::vec3(n), light_, highlight(p, n));
    }
    // The lookup direction there.
    glm::vec3 direction(const glm::dvec3& p, const glm::dvec3& n) const {
        const glm::vec4 og = inputs_.data[rule::GLINT_ORIGIN_GAMMA];
        return rule::glintLookupDirection(glm::vec3(p), glm::vec3(n), glm::vec3(og), og.w);
    }
    const rule::LookupInputs& inputs() const { return inputs_; }

private:
    LayerMaskCache masks_;
    std::vector<PreparedLayer> prepared_;
    rule::LookupInputs inputs_;
    glm::vec4 angles_;
    glm::vec4 light_{0.0f};
};

}  // namespace glint::test
