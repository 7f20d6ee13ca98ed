// The operations' registry (glint/bake/operation.hpp): one entry per file of
// core/src/bake/operations/, listed by the build in bake/operation_list.inc.
#include "glint/bake/operation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace glint {

namespace operations {
#define GLINT_OPERATION(name) const OperationType& name();
#include "bake/operation_list.inc"
#undef GLINT_OPERATION
}  // namespace operations

const std::vector<const OperationType*>& operationTypes() {
    static const std::vector<const OperationType*> all = [] {
        std::vector<const OperationType*> v;
#define GLINT_OPERATION(name) v.push_back(&operations::name());
#include "bake/operation_list.inc"
#undef GLINT_OPERATION
        std::sort(v.begin(), v.end(), [](const OperationType* a, const OperationType* b) { return a->kind < b->kind; });
        for (std::size_t i = 1; i < v.size(); ++i)
            if (v[i]->kind == v[i - 1]->kind || v[i]->name == v[i - 1]->name)
                throw std::logic_error("two operations share the kind or name of '" + v[i]->name + "'");
        return v;
    }();
    return all;
}

const OperationType* findOperationType(LayerOpKind kind) {
    for (const OperationType* t : operationTypes())
        if (t->kind == kind) return t;
    return nullptr;
}

const OperationType* findOperationType(std::string_view name) {
    for (const OperationType* t : operationTypes())
        if (t->name == name) return t;
    return nullptr;
}

const OperationType& operationType(LayerOpKind kind) {
    if (const OperationType* t = findOperationType(kind)) return *t;
    throw std::logic_error("no shape operation has kind " + std::to_string(static_cast<int>(kind)));
}

namespace operation_detail {

double unwrapNear(double u, double ref) {
    const double t = u - ref + 0.5;
    return ref + (t - std::floor(t)) - 0.5;
}

glm::vec4 packed(double x, double y, double z, double w) {
    return {static_cast<float>(x), static_cast<float>(y), static_cast<float>(z), static_cast<float>(w)};
}

glm::dvec2 isoFromPivot(const ResolvedOp& op, glm::dvec2 q) {
    return {2.0 * (q.x - static_cast<double>(op.a.x)), q.y - static_cast<double>(op.a.y)};
}

glm::dvec2 fromIso(const ResolvedOp& op, glm::dvec2 s) {
    return {static_cast<double>(op.a.x) + 0.5 * s.x, static_cast<double>(op.a.y) + s.y};
}

OperationParam pivotParam(char axis) {
    OperationParam p;
    p.name = std::string("pivot_") + axis;
    p.value = 0.5;
    p.min = -kMaxCanvasCoordinate;
    p.max = kMaxCanvasCoordinate;
    p.label = std::string("pivot ") + axis;
    p.uiMin = 0.0;
    p.uiMax = 1.0;
    p.unit = axis == 'u' ? "u" : "v units";
    p.description = std::string("the pivot's ") + axis + " on the canvas, where the shape is drawn; it moves with the layer's shift";
    if (axis == 'u') p.set = [](LayerOp& op, double v) { op.pivot.x = v; };
    else p.set = [](LayerOp& op, double v) { op.pivot.y = v; };
    return p;
}

OperationParam angleParam(std::string description, double uiLimit, std::uint32_t colour) {
    OperationParam p;
    p.name = "angle";
    p.min = -3600.0;
    p.max = 3600.0;
    p.label = "angle";
    p.uiMin = -uiLimit;
    p.uiMax = uiLimit;
    p.unit = "deg";
    p.colour = colour;
    p.description = std::move(description);
    p.set = [](LayerOp& op, double v) { op.angle = v; };
    return p;
}

glm::dvec2 direction(double degrees) { return {std::cos(degrees * kDegree), std::sin(degrees * kDegree)}; }

std::string readoutText(const char* format, double value) {
    char text[64];
    std::snprintf(text, sizeof text, format, value);
    return text;
}

}  // namespace operation_detail

}  // namespace glint
