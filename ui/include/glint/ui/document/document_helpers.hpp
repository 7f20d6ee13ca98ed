#pragma once
// Small questions about a document's graph that several Studio panels ask.

#include <optional>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "glint/graph/document.hpp"

namespace glint::ui {

// The highlight nodes of the document, in document order.
std::vector<std::string> highlightLayers(const Document& doc);

// The highlight the panels edit for the current node `current`: the node itself when it
// is a highlight, the highlight its chain starts from when it is a layer operation, else
// the document's first highlight; empty when there is none.
std::string editedLayer(const Document& doc, const std::string& current);

// The guide sphere the document evaluates (the output's, else the only toon_shading's
// environment, else the only guide_sphere); empty when it can't tell.
std::optional<std::string> outputSphere(const Document& doc);
// The toon_shading node the document evaluates (the output, else the only one).
std::optional<std::string> outputShading(const Document& doc);

// Where a new highlight layer's motion weights (alpha_view, alpha_light, beta_view,
// beta_light, dv_min, dv_max) come from: the layer `from` when it is a highlight, else the
// paper's view-following (1, 0, 1, 0) with dv limits +-0.25 (docs/studio.md, "Layers").
// Writes them into the node `id`; returns a sentence for the inspector and status bar.
std::string initNewHighlight(Document& doc, const std::string& id, const std::string& from = {});

// Adds a highlight layer connected on top of the output sphere's layers, its motion
// weights from initNewHighlight(from); returns its id. Throws InputError when there is no
// guide sphere to connect to.
std::string addHighlightLayer(Document& doc, const std::string& base = "highlight", const std::string& from = {},
                              std::string* origin = nullptr);

// The mesh path a preset written to `presetPath` should name for the mesh file
// `meshFile`: relative to the preset's folder when possible, else absolute.
std::string meshPathFor(const std::string& meshFile, const std::string& presetPath);

// Writes a view (eye and target, model-local, as the preview shows them) into the
// document's scene camera at `frame`: brought into world space by the model transform at
// that frame; an eye/target camera gets camera.eye (and camera.target when it has one),
// an orbit camera the orbit angles and distance around its target. `key`: every channel
// gets a key at `frame` ("Key View into Shot"); otherwise static values change and only
// channels that are already animated are keyed. Returns the channels keyed.
std::vector<std::string> writeViewIntoScene(Document& doc, double frame, const glm::dvec3& eye,
                                            const glm::dvec3& target, bool key);

}  // namespace glint::ui
