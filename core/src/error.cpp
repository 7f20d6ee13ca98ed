#include "glint/error.hpp"

namespace glint {

std::string Diagnostic::format() const {
    if (more > 0) {
        return (file.empty() ? std::string() : file + ": ") + "... and " + std::to_string(more) + " more problem" +
               (more == 1 ? "" : "s") + " (only the first " + std::to_string(kMaxListedProblems) + " are listed)";
    }
    std::string out;
    for (const std::string* part : {&file, &where}) {
        if (part->empty()) continue;
        out += *part;
        out += ": ";
    }
    out += message;
    return out;
}

void capProblems(std::vector<Diagnostic>& list, std::size_t unlisted) {
    std::size_t listed = 0;
    std::string file;
    std::vector<Diagnostic> kept;
    for (Diagnostic& d : list) {
        if (d.more > 0) {
            unlisted += d.more;
        } else if (listed < kMaxListedProblems) {
            ++listed;
            if (file.empty()) file = d.file;
            kept.push_back(std::move(d));
        } else {
            ++unlisted;
        }
    }
    if (unlisted > 0) kept.push_back(Diagnostic{file, "", "", unlisted});
    list = std::move(kept);
}

std::size_t problemCount(const std::vector<Diagnostic>& list) {
    std::size_t n = 0;
    for (const Diagnostic& d : list) n += d.more > 0 ? d.more : 1;
    return n;
}

namespace {
std::string firstMessage(const std::vector<Diagnostic>& all) {
    return all.empty() ? std::string("invalid input") : all.front().format();
}
}  // namespace

InputError::InputError(Diagnostic d) : InputError(std::vector<Diagnostic>{std::move(d)}) {}

InputError::InputError(std::vector<Diagnostic> all)
    : std::runtime_error(firstMessage(all)), diagnostics_(std::move(all)) {
    capProblems(diagnostics_);
}

}  // namespace glint
