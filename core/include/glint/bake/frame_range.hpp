#pragma once
// Frame ranges in the OpenImageIO / render-farm syntax (DESIGN.md section 2), as given
// to --frames: comma-separated items, each
//     F          one frame                      42, -3, 1001
//     A-B        every frame from A to B        1-240, -10-10, -5--1
//     A-BxS      every S-th frame from A        1-240x2 (1, 3, ..., 239)
// Frames are ints and may be negative (a '-' right after a number separates the range
// ends, so -5--1 is -5 to -1). Ranges go upwards: B >= A, S >= 1; B need not be on the
// step (1-10x4 is 1, 5, 9). Spaces and tabs around an item are ignored.
// The frames come in the order written; a frame listed again is dropped (its first
// place is kept): "10-12,1-3,11" is 10, 11, 12, 1, 2, 3.
// At most kMaxFrames frames may be listed (counted as written, repeats included).

#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace glint {

inline constexpr std::size_t kMaxFrames = 1'000'000;

// Throws InputError{"", option, message quoting the bad part} for a malformed range.
std::vector<int> parseFrameRange(std::string_view text, std::string_view option = "--frames");

// A compact form of a list of frames, in the syntax above and in the list's order
// (runs of 3 or more frames with a constant upward step become A-B or A-BxS):
// {1,2,3,4,7,9,11,20} -> "1-4,7-11x2,20". Empty list -> "". For lists without repeats,
// parseFrameRange(formatFrameRange(f)) == f.
std::string formatFrameRange(std::span<const int> frames);

}  // namespace glint
