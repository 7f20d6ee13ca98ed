#pragma once
// Output file patterns (DESIGN.md section 2, "Image sequences"):
//   {face}      the cube face token: px nx py ny pz nz
//   ####        the frame number, zero-padded to the number of '#'
//   %04d, %d    the same in printf style
// e.g. "out/hair_{face}.####.png" -> "out/hair_px.0001.png".

#include <optional>
#include <string>
#include <string_view>

#include "glint/math/cube.hpp"

namespace glint {

class OutputPattern {
public:
    // Throws InputError (where = `option`, e.g. "--out") for an empty pattern, more than
    // one frame token, an unknown {token} or a malformed %d.
    static OutputPattern parse(std::string_view text, std::string_view option = "--out");

    const std::string& text() const { return text_; }
    bool hasFace() const { return faceCount_ > 0; }
    bool hasFrame() const { return padding_ >= 0; }
    int padding() const { return padding_; }   // digits; -1 without a frame token

    // The file name for a frame and face (face ignored when the pattern has none).
    std::string expand(int frame, std::optional<CubeFace> face = std::nullopt) const;

private:
    std::string text_;
    std::string before_, after_;   // around the frame token (face tokens still inside)
    int padding_ = -1;
    int faceCount_ = 0;
};

// Zero-padded frame number; negative frames keep their sign before the digits.
std::string padFrame(int frame, int digits);

}  // namespace glint
