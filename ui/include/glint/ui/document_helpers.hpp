#pragma once
// Small questions about a document's graph that several Studio panels ask.

#include <optional>
#include <string>
#include <vector>

#include "glint/graph/document.hpp"

namespace glint::ui {

// The highlight nodes of the document, in document order.
std::vector<std::string> highlightLayers(const Document& doc);

// The guide sphere the document evaluates (the output's, else the only toon_shading's
// environment, else the only guide_sphere); empty when it can't tell.
std::optional<std::string> outputSphere(const Document& doc);
// The toon_shading node the document evaluates (the output, else the only one).
std::optional<std::string> outputShading(const Document& doc);

// Adds a highlight layer connected on top of the output sphere's layers; returns its id.
// Throws InputError when there is no guide sphere to connect to.
std::string addHighlightLayer(Document& doc, const std::string& base = "highlight");

}  // namespace glint::ui
