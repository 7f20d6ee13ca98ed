#pragma once
// Layer operations for tests (glint/bake/spec.hpp LayerOp; docs/operations.md), shared by
// tests/unit/test_layer_ops.cpp (CPU) and test_render_ops.cpp (GPU).

#include <glm/vec2.hpp>

#include "glint/bake/operation.hpp"
#include "glint/bake/spec.hpp"

namespace glint::test {

inline LayerOp translateOp(double du, double dv) {
    LayerOp op;
    op.kind = LayerOpKind::Translate;
    op.offset = {du, dv};
    return op;
}
inline LayerOp rotateOp(glm::dvec2 pivot, double angle) {
    LayerOp op;
    op.kind = LayerOpKind::Rotate;
    op.pivot = pivot;
    op.angle = angle;
    return op;
}
inline LayerOp scaleOp(glm::dvec2 pivot, double angle, double s) {
    LayerOp op;
    op.kind = LayerOpKind::Scale;
    op.pivot = pivot;
    op.angle = angle;
    op.scale = s;
    return op;
}
inline LayerOp splitOp(glm::dvec2 pivot, double angle, double gap) {
    LayerOp op;
    op.kind = LayerOpKind::Split;
    op.pivot = pivot;
    op.angle = angle;
    op.gap = gap;
    return op;
}
// Bend has no LayerOpKind name (glint/bake/spec.hpp): its kind is its operation's.
inline LayerOpKind bendKind() { return findOperationType("bend")->kind; }
inline LayerOp bendOp(glm::dvec2 pivot, double angle, double amount) {
    LayerOp op;
    op.kind = bendKind();
    op.pivot = pivot;
    op.angle = angle;
    op.amount = amount;
    return op;
}
inline LayerOp squareOp(double amount) {
    LayerOp op;
    op.kind = LayerOpKind::Square;
    op.amount = amount;
    return op;
}

}  // namespace glint::test
