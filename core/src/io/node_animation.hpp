#pragma once
// Sampling node animations (glint/io/character.hpp's NodeChannel), shared by the character
// (character.cpp) and the shot importer (scene_import.cpp), and the conversion from
// Assimp's channels. Internal to core.

#include <cstddef>

#include <glm/mat4x4.hpp>

#include "glint/io/character.hpp"

struct aiNodeAnim;

namespace glint::detail {

// The node's local transform at `seconds`: each path with keys sampled (translation and
// scale linear, rotation shortest-path slerp, the end values held outside the keys), the
// paths without keys taken from `rest`.
glm::dmat4 sampleNodeLocal(const NodeChannel& channel, const glm::dmat4& rest, double seconds);

// Assimp's channel with key times in seconds (mTime / ticksPerSecond).
NodeChannel channelFromAssimp(const aiNodeAnim& channel, double ticksPerSecond, std::size_t node);

// Every key value and time finite.
bool channelFinite(const NodeChannel& channel);

}  // namespace glint::detail
