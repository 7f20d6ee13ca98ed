#include "glint/math/shading.hpp"

#include <array>

namespace glint {

namespace {
constexpr std::array<std::string_view, 3> kBlendNames{"add", "screen", "over"};
}

std::string_view blendModeName(BlendMode mode) {
    return kBlendNames[static_cast<std::size_t>(mode)];
}

std::optional<BlendMode> blendModeFromName(std::string_view name) {
    for (std::size_t i = 0; i < kBlendNames.size(); ++i)
        if (kBlendNames[i] == name) return static_cast<BlendMode>(i);
    return std::nullopt;
}

}  // namespace glint
