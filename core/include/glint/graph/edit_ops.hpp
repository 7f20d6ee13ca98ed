#pragma once
// Document edits that are made of several core operations: renaming a node (its id is
// referenced by connections and the output), and copying a set of nodes out of one
// document into another (the node editor's copy, paste and duplicate).
//
// Like Document's own operations they are all or nothing: a refused edit throws
// glint::InputError and leaves the document as it was.

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec2.hpp>

#include "glint/graph/document.hpp"

namespace glint {

// Why `from` can't be renamed to `to` (no such node, invalid or taken id); empty when it
// can. Renaming a node to its own id is fine (and changes nothing).
std::optional<std::string> checkRenameNode(const Document& doc, std::string_view from, std::string_view to);

// Renames node `from` to `to`: its connections and the document's output follow, its
// place in the node order, parameters, position and curves are kept.
void renameNode(Document& doc, std::string_view from, std::string_view to);

// A document holding only the nodes `ids` of `doc` (in doc's node order; unknown ids are
// skipped) and the connections between them; time settings (fps, frame range) are copied,
// the scene, mesh and output are not.
Document extractNodes(const Document& doc, std::span<const std::string> ids);

// Adds every node of `source` to `target` with the connections between them: each keeps
// its id when free in `target`, else gets target.uniqueNodeId(id); positions are moved by
// `offset` (nodes without a position stay without). Returns the new ids in source's order.
// Both documents must use node types `target`'s registry knows.
std::vector<std::string> mergeNodes(Document& target, const Document& source,
                                    glm::dvec2 offset = glm::dvec2(0.0));

// Whether nodes of this type take a layer in and give a layer out (an operation such as
// rotate or split, docs/operations.md).
bool isLayerOperation(const NodeType& type);

// Puts the layer operation `op` (already in the document, its layer input unconnected)
// into the chain right after `after` (a node with a layer output): every connection out
// of `after`'s layer output now comes out of `op`'s, at the same place among its target's
// inputs, and `after` feeds `op`. Where `op` has pivot_u/pivot_v parameters they are set
// to the centre of the rectangle around the control points of the highlight the chain
// starts from, as drawn. Returns false (and changes nothing) when either node isn't what
// that needs.
bool insertLayerOperation(Document& doc, std::string_view op, std::string_view after);

// A shape edited as it shows at a frame (its points' curves applied, shapeAt), split into
// what the edit means for the document (docs/animation.md, "Editing an animated shape"):
// `staticShape` is the node's shape parameter with the edit applied to everything that
// isn't animated (structure, smooth flags, unanimated coordinates and weights, new
// points), animated coordinates keeping their static values; `animated` holds the
// animated channels ("shape#7.u") whose value at the frame the edit changed, with the
// new value, for the key rule (a key at the frame moves; else "changed, not keyed").
// `before` is the shape as shown before the edit; points are matched by id (a point with
// id 0 is new).
struct ShapeEditAtFrame {
    Shape staticShape;
    std::vector<std::pair<std::string, double>> animated;
};
ShapeEditAtFrame splitShapeEdit(const Document& doc, std::string_view node, const Shape& before, const Shape& edited);

}  // namespace glint
