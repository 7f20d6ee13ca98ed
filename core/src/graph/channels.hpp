#pragma once
// Internal: channel names of nodes and of the scene, and where their values live
// (shared by the document, the evaluator and the preset reader).
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "glint/graph/document.hpp"

namespace glint::detail {

// Levenshtein distance, for "did you mean" suggestions.
std::size_t editDistance(std::string_view a, std::string_view b);

// The known name closest to `word` (a few edits at most, fewer for short words), or "".
template <class Names>
std::string nearestName(std::string_view word, const Names& known) {
    const std::size_t limit = word.size() <= 3 ? 1 : word.size() <= 6 ? 2 : 3;
    std::string best;
    std::size_t bestD = limit + 1;
    for (const auto& k : known) {
        const std::string_view kv(k);
        // Lengths further apart than `limit` can't be within it (and a long word costs nothing).
        if (kv.size() + limit < word.size() || word.size() + limit < kv.size()) continue;
        const std::size_t d = editDistance(word, kv);
        if (d < bestD && d < kv.size()) {
            bestD = d;
            best = std::string(kv);
        }
    }
    return best;
}

// A node channel resolved against its type: which parameter and which scalar of it.
struct NodeChannel {
    const ParamSpec* spec = nullptr;
    enum class Part { Whole, Component, Point } part = Part::Whole;
    int index = 0;             // Component: 0..2 (x/y/z or r/g/b); Point: 0 u, 1 v, 2 weight
    std::size_t outline = 0;   // Point only: where the point is in the shape now,
    std::size_t point = 0;
    std::uint32_t pointId = 0;   // and its id (what the channel's name refers to)
};

// The name the document keeps a resolved channel under: point channels by id (a name
// given by position, "shape[0].points[3].u", becomes "shape#<id>.u"), others unchanged.
std::string canonicalName(const NodeChannel& c, std::string_view channel);
// The positional name of a point channel in `shape` ("shape[0].points[3].u"), for presets
// whose shapes need no ids.
std::string positionalName(const NodeChannel& c);

// The channel, or why it isn't one (`why` gets the reason, with the closest name).
// `shape` is the node's current value of its shape parameter, if it has one.
std::optional<NodeChannel> resolveNodeChannel(const NodeType& type, const Node& node, const Shape* shape,
                                              std::string_view channel, std::string* why);

// Every channel of the node, in parameter order.
std::vector<std::string> nodeChannelNames(const NodeType& type, const Shape* shape);

// The scalar of `value` a channel addresses (value holds the parameter's alternative).
double* slot(ParamValue& value, const NodeChannel& c);

// The node's current shape (its value or the default), if its type has a "shape" parameter
// of kind Shape.
const Shape* currentShape(const NodeType& type, const Node& node);

// Scene channels: null when `channel` is not one of the scene as it is set up now.
double* sceneSlot(Scene& scene, std::string_view channel);
std::vector<std::string> sceneChannelNames(const Scene& scene);
// Why `channel` is not a scene channel now, with a hint.
std::string sceneChannelProblem(const Scene& scene, std::string_view channel);
// A problem of one scene value (an orbit distance <= 0, a zero scale), if any.
std::optional<std::string> checkSceneValue(std::string_view channel, double value);

// A problem of one value of a channel that exists (outside the parameter's range, a
// shape coordinate beyond the limits, an orbit distance <= 0, ...), if any.
std::optional<std::string> checkChannelValue(const Document& doc, std::string_view owner, std::string_view channel,
                                             double value);

// " (did you mean 'x'?)" when a name in `known` is close to `word`, else "".
std::string closestName(std::string_view word, const std::vector<std::string>& known);

}  // namespace glint::detail
