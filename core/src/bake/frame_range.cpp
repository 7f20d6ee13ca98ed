#include "glint/bake/frame_range.hpp"

#include <cstdint>
#include <cstdio>
#include <limits>
#include <optional>
#include <unordered_set>

#include "glint/error.hpp"

namespace glint {

namespace {

constexpr std::string_view kExpected = "expected frames such as 42, 1-240, 1-240x2 or 1,5,10-20";

std::string quoted(std::string_view s) { return "\"" + std::string(s) + "\""; }

std::string describeChar(char c) {
    const auto u = static_cast<unsigned char>(c);
    if (u >= 0x21 && u < 0x7f) return std::string("'") + c + "'";
    if (c == ' ') return "a space";
    char buf[16];
    std::snprintf(buf, sizeof buf, "byte 0x%02x", static_cast<unsigned>(u));
    return buf;
}

std::string_view trim(std::string_view s) {
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
    return s;
}

bool isDigit(char c) { return c >= '0' && c <= '9'; }

struct Item {
    std::int64_t first = 0, last = 0, step = 1;
    std::int64_t count() const { return (last - first) / step + 1; }
};

// Parses one item of `text`; throws with `fail(message)` on error.
class ItemParser {
public:
    ItemParser(std::string_view item, std::string_view option) : item_(item), option_(option) {}

    Item parse() {
        Item it;
        it.first = it.last = number("a frame number");
        if (atEnd()) return it;
        if (peek() == 'x') fail(quoted(item_) + ": a step needs a range (A-BxS, e.g. 1-240x2)");
        if (peek() != '-') unexpected();
        ++pos_;
        it.last = number("the last frame after '-'");
        if (!atEnd()) {
            if (peek() != 'x') unexpected();
            ++pos_;
            it.step = number("a step after 'x'");
            if (!atEnd()) unexpected();
        }
        if (it.step < 1)
            fail(quoted(item_) + ": the step must be 1 or more, got " + std::to_string(it.step) +
                 " (ranges always go upwards)");
        if (it.last < it.first)
            fail(quoted(item_) + " is descending: ranges go upwards, write " + std::to_string(it.last) + "-" +
                 std::to_string(it.first) + (it.step != 1 ? "x" + std::to_string(it.step) : std::string()));
        return it;
    }

private:
    bool atEnd() const { return pos_ >= item_.size(); }
    char peek() const { return item_[pos_]; }

    [[noreturn]] void fail(const std::string& message) const {
        throw InputError(Diagnostic{"", std::string(option_), message});
    }

    [[noreturn]] void unexpected() const {
        fail(quoted(item_) + ": unexpected " + describeChar(peek()) + " at character " + std::to_string(pos_ + 1) +
             "; " + std::string(kExpected));
    }

    // An optionally negative decimal integer that fits an int.
    std::int64_t number(std::string_view what) {
        const std::size_t start = pos_;
        bool negative = false;
        if (!atEnd() && peek() == '-') {
            negative = true;
            ++pos_;
        }
        if (atEnd()) fail(quoted(item_) + ": expected " + std::string(what) + " at the end");
        if (!isDigit(peek())) unexpected();
        constexpr std::int64_t kMax = std::numeric_limits<int>::max();
        constexpr std::int64_t kMin = std::numeric_limits<int>::min();
        std::int64_t v = 0;
        bool overflow = false;
        while (!atEnd() && isDigit(peek())) {
            if (!overflow) {
                v = v * 10 + (peek() - '0');
                if (v > -kMin) overflow = true;
            }
            ++pos_;
        }
        if (negative) v = -v;
        if (overflow || v > kMax || v < kMin)
            fail(quoted(item_) + ": " + quoted(item_.substr(start, pos_ - start)) +
                 " is out of range (frames and steps are between " + std::to_string(kMin) + " and " +
                 std::to_string(kMax) + ")");
        return v;
    }

    std::string_view item_;
    std::string_view option_;
    std::size_t pos_ = 0;
};

}  // namespace

std::vector<int> parseFrameRange(std::string_view text, std::string_view option) {
    const auto fail = [&](const std::string& message) {
        throw InputError(Diagnostic{"", std::string(option), message});
    };
    if (trim(text).empty()) fail("empty frame range: " + std::string(kExpected));

    // Split on commas; every item must be non-empty.
    std::vector<Item> items;
    std::int64_t listed = 0;
    std::size_t begin = 0;
    for (std::size_t index = 0;; ++index) {
        const std::size_t comma = text.find(',', begin);
        const std::size_t end = comma == std::string_view::npos ? text.size() : comma;
        const std::string_view item = trim(text.substr(begin, end - begin));
        if (item.empty()) {
            if (comma == std::string_view::npos) fail(quoted(text) + " ends with a comma: " + std::string(kExpected));
            if (index == 0) fail(quoted(text) + " starts with a comma: " + std::string(kExpected));
            fail(quoted(text) + " has an empty item between commas (item " + std::to_string(index + 1) + ")");
        }
        Item it = ItemParser(item, option).parse();
        listed += it.count();
        if (listed > static_cast<std::int64_t>(kMaxFrames))
            fail(quoted(item) + " brings the frame count to " + std::to_string(listed) + ", more than the " +
                 std::to_string(kMaxFrames) + " frames one run may list");
        items.push_back(it);
        if (comma == std::string_view::npos) break;
        begin = comma + 1;
    }

    std::vector<int> frames;
    frames.reserve(static_cast<std::size_t>(listed));
    std::unordered_set<int> seen;
    const bool single = items.size() == 1;   // one range has no repeats
    if (!single) seen.reserve(static_cast<std::size_t>(listed));
    for (const Item& it : items) {
        for (std::int64_t f = it.first; f <= it.last; f += it.step) {
            const int frame = static_cast<int>(f);
            if (single || seen.insert(frame).second) frames.push_back(frame);
        }
    }
    return frames;
}

std::string formatFrameRange(std::span<const int> frames) {
    std::string out;
    const auto append = [&](const std::string& s) {
        if (!out.empty()) out += ',';
        out += s;
    };
    std::size_t i = 0;
    while (i < frames.size()) {
        std::size_t j = i;
        std::int64_t step = 0;
        if (i + 1 < frames.size()) {
            step = static_cast<std::int64_t>(frames[i + 1]) - frames[i];
            if (step > 0) {
                j = i + 1;
                while (j + 1 < frames.size() && static_cast<std::int64_t>(frames[j + 1]) - frames[j] == step) ++j;
            }
        }
        if (j - i + 1 >= 3) {
            append(std::to_string(frames[i]) + "-" + std::to_string(frames[j]) +
                   (step != 1 ? "x" + std::to_string(step) : std::string()));
            i = j + 1;
        } else {
            append(std::to_string(frames[i]));
            ++i;
        }
    }
    return out;
}

}  // namespace glint
