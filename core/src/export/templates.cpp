// Filling the engine templates (templates.hpp).
#include "templates.hpp"

#include <set>
#include <stdexcept>

namespace glint::export_detail {

namespace {

constexpr std::string_view kToken = "GLINT_TEMPLATE_";
constexpr std::string_view kBegin = "GLINT_TEMPLATE_BEGIN_";
constexpr std::string_view kEnd = "GLINT_TEMPLATE_END_";

bool tokenChar(char c) { return (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_'; }

// The name after `prefix` at `at` (letters, digits, '_').
std::string nameAt(std::string_view s, std::size_t at) {
    std::size_t end = at;
    while (end < s.size() && tokenChar(s[end])) ++end;
    return std::string(s.substr(at, end - at));
}

}  // namespace

std::string chomp(std::string_view text) {
    if (!text.empty() && text.back() == '\n') text.remove_suffix(1);
    return std::string(text);
}

std::string fillTemplate(std::string_view name, std::string_view text, const std::map<std::string, std::string>& values,
                         const std::map<std::string, bool>& sections) {
    const auto fail = [&](const std::string& what) { throw std::logic_error("engine template " + std::string(name) + ": " + what); };
    // Sections first, line by line.
    std::string kept;
    std::set<std::string> usedSections, usedValues;
    std::string open;   // the section being read, if any
    bool keep = true;
    for (std::size_t at = 0; at < text.size();) {
        std::size_t end = text.find('\n', at);
        end = end == std::string_view::npos ? text.size() : end + 1;
        const std::string_view line = text.substr(at, end - at);
        at = end;
        if (const std::size_t b = line.find(kBegin); b != std::string_view::npos) {
            if (!open.empty()) fail("section " + open + " is not closed before another begins");
            open = nameAt(line, b + kBegin.size());
            const auto it = sections.find(open);
            if (it == sections.end()) fail("section " + open + " is not given");
            usedSections.insert(open);
            keep = it->second;
            continue;
        }
        if (const std::size_t e = line.find(kEnd); e != std::string_view::npos) {
            if (nameAt(line, e + kEnd.size()) != open) fail("an end marker without its begin");
            open.clear();
            keep = true;
            continue;
        }
        if (keep) {
            kept.append(line);
        } else {
            // A dropped section's values count as used: the other mode uses them.
            for (std::size_t t = line.find(kToken); t != std::string_view::npos; t = line.find(kToken, t + kToken.size()))
                usedValues.insert(nameAt(line, t + kToken.size()));
        }
    }
    if (!open.empty()) fail("section " + open + " is not closed");
    // Then the tokens.
    std::string out;
    out.reserve(kept.size());
    for (std::size_t at = 0;;) {
        const std::size_t t = kept.find(kToken, at);
        if (t == std::string::npos) {
            out.append(kept, at, std::string::npos);
            break;
        }
        out.append(kept, at, t - at);
        const std::string key = nameAt(kept, t + kToken.size());
        const auto it = values.find(key);
        if (it == values.end()) fail("no value for " + std::string(kToken) + key);
        usedValues.insert(key);
        out += it->second;
        at = t + kToken.size() + key.size();
    }
    for (const auto& [key, value] : values)
        if (!usedValues.count(key)) fail("the value " + key + " is not used");
    for (const auto& [key, value] : sections)
        if (!usedSections.count(key)) fail("the section " + key + " is not in it");
    return out;
}

}  // namespace glint::export_detail
