#pragma once
// The shape operations of a layer (docs/operations.md; each one's maps in its own file,
// glint/bake/operation.hpp) made ready for the per-texel rule, and their forward maps.
//
// Every operation is applied as an inverse map on the lookup coordinates
// (core/src/rule/highlight_rule.glsl inverseOp), so a layer's mask is never rasterized
// again for an operation: the same cached mask is sampled at the moved coordinates. The
// CPU baker and the GPU renderer both take their operations from resolveOps().

#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

#include "glint/bake/spec.hpp"
#include "glint/math/angles.hpp"

namespace glint {

// One operation with its parameters packed as inverseOp() reads them: pivots and the
// square's rectangle already moved by the layer's shift, angles as cosine and sine.
struct ResolvedOp {
    int kind = 0;   // the operation's LayerOpKind (its rule constant)
    glm::vec4 a{0.0f};
    glm::vec4 b{0.0f};

    bool operator==(const ResolvedOp&) const = default;
};

// The layer's operations at shift `shift` (its (du, dv) at this instant), in order.
// Operations that change nothing (a zero turn, scale 1, gap 0, amount 0, a zero
// translation) are left out, so a layer whose operations are all at rest samples its
// mask exactly as a layer without operations.
std::vector<ResolvedOp> resolveOps(const LayerSpec& layer, const Offset& shift);

// Where a point of the shifted shape goes through the operations, in order (the forward
// maps; a point on a split's cut line goes with the half its normal points to).
glm::dvec2 forwardPoint(const std::vector<ResolvedOp>& ops, glm::dvec2 uv);

// An axis-aligned rectangle in (u, v), u unwrapped.
struct UvBox {
    double uMin = 0.0, uMax = 0.0, vMin = 0.0, vMax = 0.0;
};

// A rectangle that holds the image of `box` through the operations (conservative). The
// baker and the renderer use it to skip texels no layer can reach.
UvBox forwardBox(const std::vector<ResolvedOp>& ops, UvBox box);

// The texel (u, v) taken back through the operations, last to first: the point of the
// shifted shape that lands there; false when it lies in a split's gap or comes from more
// than half a turn from a pivot (docs/operations.md, "Wrap in u").
bool inverseLookup(const std::vector<ResolvedOp>& ops, glm::vec2& uv);

}  // namespace glint
