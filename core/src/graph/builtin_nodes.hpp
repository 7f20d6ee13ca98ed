#pragma once
// The built-in node types (internal): the method's three steps (builtin_nodes.cpp) and
// the shape operations (operation_nodes.cpp).

#include "glint/graph/document.hpp"
#include "glint/graph/node_type.hpp"

namespace glint::detail {

// highlight, guide_sphere, toon_shading, then the operations.
void registerBuiltinTypes(NodeTypeRegistry& registry);
void registerOperationTypes(NodeTypeRegistry& registry);

// The one Layer input of a Layer -> Layer node, with a clear error otherwise.
LayerSpec layerInput(const NodeEval& node, std::string_view port = "layer");

}  // namespace glint::detail
