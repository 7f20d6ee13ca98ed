#include "glint/error.hpp"

namespace glint {

std::string Diagnostic::format() const {
    std::string out;
    for (const std::string* part : {&file, &where}) {
        if (part->empty()) continue;
        out += *part;
        out += ": ";
    }
    out += message;
    return out;
}

namespace {
std::string firstMessage(const std::vector<Diagnostic>& all) {
    return all.empty() ? std::string("invalid input") : all.front().format();
}
}  // namespace

InputError::InputError(Diagnostic d) : InputError(std::vector<Diagnostic>{std::move(d)}) {}

InputError::InputError(std::vector<Diagnostic> all)
    : std::runtime_error(firstMessage(all)), diagnostics_(std::move(all)) {}

}  // namespace glint
