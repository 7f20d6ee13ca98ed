#include "glint/bake/pattern.hpp"

#include <cstdlib>

#include "glint/error.hpp"

namespace glint {
namespace {

std::string replaceAll(std::string s, std::string_view what, std::string_view with) {
    for (std::size_t at = s.find(what); at != std::string::npos; at = s.find(what, at + with.size()))
        s.replace(at, what.size(), with);
    return s;
}

}  // namespace

std::string padFrame(int frame, int digits) {
    const long long magnitude = std::llabs(static_cast<long long>(frame));
    std::string d = std::to_string(magnitude);
    if (static_cast<int>(d.size()) < digits) d.insert(0, static_cast<std::size_t>(digits) - d.size(), '0');
    return frame < 0 ? "-" + d : d;
}

OutputPattern OutputPattern::parse(std::string_view text, std::string_view option) {
    const auto bad = [&](const std::string& why) {
        return InputError(Diagnostic{"", std::string(option), why + " in pattern '" + std::string(text) + "'"});
    };
    if (text.empty()) throw InputError(Diagnostic{"", std::string(option), "the output pattern is empty"});
    OutputPattern p;
    p.text_ = std::string(text);
    std::size_t frameAt = std::string::npos, frameLen = 0;
    for (std::size_t i = 0; i < text.size();) {
        const char c = text[i];
        if (c == '#') {
            std::size_t j = i;
            while (j < text.size() && text[j] == '#') ++j;
            if (frameAt != std::string::npos) throw bad("more than one frame number token");
            frameAt = i;
            frameLen = j - i;
            p.padding_ = static_cast<int>(j - i);
            i = j;
        } else if (c == '%') {
            std::size_t j = i + 1;
            if (j < text.size() && text[j] == '%') {   // "%%" is a literal percent sign
                i = j + 1;
                continue;
            }
            int digits = 0;
            if (j < text.size() && text[j] == '0') ++j;
            while (j < text.size() && text[j] >= '0' && text[j] <= '9') digits = digits * 10 + (text[j++] - '0');
            if (j >= text.size() || text[j] != 'd') throw bad("'%' must start a frame token like %04d");
            if (digits > 12) throw bad("frame padding over 12 digits");
            if (frameAt != std::string::npos) throw bad("more than one frame number token");
            frameAt = i;
            frameLen = j + 1 - i;
            p.padding_ = digits == 0 ? 1 : digits;
            i = j + 1;
        } else if (c == '{') {
            const std::size_t close = text.find('}', i);
            if (close == std::string::npos) throw bad("unclosed '{'");
            const std::string_view token = text.substr(i + 1, close - i - 1);
            if (token != "face") throw bad("unknown token {" + std::string(token) + "} (the known one is {face})");
            ++p.faceCount_;
            i = close + 1;
        } else {
            ++i;
        }
    }
    if (frameAt == std::string::npos) {
        p.before_ = p.text_;
    } else {
        p.before_ = p.text_.substr(0, frameAt);
        p.after_ = p.text_.substr(frameAt + frameLen);
    }
    p.before_ = replaceAll(p.before_, "%%", "%");
    p.after_ = replaceAll(p.after_, "%%", "%");
    return p;
}

std::string OutputPattern::expand(int frame, std::optional<CubeFace> face) const {
    std::string s = before_;
    if (hasFrame()) s += padFrame(frame, padding_);
    s += after_;
    if (face) s = replaceAll(std::move(s), "{face}", faceToken(*face));
    return s;
}

}  // namespace glint
