#pragma once
// What an edit changed in a document, for editors that redraw only what an edit touched
// (the Studio's panels: docs/studio.md, "What a change redraws"). Computed by comparing
// the documents before and after, so it is right for every edit, undo and redo, whoever
// made it, without each edit having to declare what it touches.

#include <set>
#include <string>
#include <utility>

#include "glint/graph/document.hpp"

namespace glint {

struct DocumentChange {
    // Nodes added, removed, reordered or of another type; connections; the output node.
    bool structure = false;
    bool scene = false;      // the scene camera, light or model transform, static or animated
    bool timing = false;     // fps, the explicit frame range, the document's current frame
    bool metadata = false;   // name, mesh path
    // Not a difference of the documents: set by editors when what the document is
    // evaluated with changed (another mesh, sub-mesh or file) or a new one was opened.
    bool context = false;
    // Nodes (of both documents) whose parameters, position or curves differ; for nodes
    // added or removed, their ids too.
    std::set<std::string> nodes;
    std::set<std::pair<std::string, std::string>> params;   // (node, parameter) set, reset or changed
    std::set<std::string> moved;                            // nodes whose editor position changed
    std::set<std::string> poses;                            // nodes whose poses changed (no pixel changes)
    // (owner, channel) whose curve was added, removed or changed; the scene's owner is
    // kSceneOwner ("").
    std::set<std::pair<std::string, std::string>> curves;

    bool empty() const {
        return !structure && !scene && !timing && !metadata && !context && nodes.empty();
    }
    bool touchesNode(const std::string& id) const { return structure || context || nodes.count(id) != 0; }
    // A change of some node's parameters or curves, of the scene or of the structure: what
    // the highlight is computed from (a moved node or a renamed document changes no pixel).
    bool changesHighlight() const { return structure || scene || timing || context || !params.empty() || !curves.empty(); }
    bool changesCurves() const { return structure || timing || context || !curves.empty(); }
    // Everything: a new document.
    static DocumentChange everything();
    // Only what the document is evaluated with (another mesh or sub-mesh).
    static DocumentChange contextOnly();
    // Only editor positions changed (a node dragged in the node editor).
    bool onlyMoved() const;
};

DocumentChange diffDocuments(const Document& before, const Document& after);

}  // namespace glint
