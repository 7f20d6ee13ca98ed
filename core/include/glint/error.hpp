#pragma once
// Errors about bad input: each names the file and the place in it (a JSON path such as
// `nodes[0].params.shape[0].points[3]`, a line number, a command-line option).

#include <stdexcept>
#include <string>
#include <vector>

namespace glint {

struct Diagnostic {
    std::string file;      // path as the user gave it; empty when not about a file
    std::string where;     // JSON path, "line 12", "--frames", ...; may be empty
    std::string message;   // what is wrong and, where it helps, what was expected

    // "file: where: message" (parts that are empty are left out).
    std::string format() const;
};

// Thrown for input the user can fix (bad file, bad option). Carries every problem
// found, so that `glint validate` can print them all; what() is the first one.
class InputError : public std::runtime_error {
public:
    explicit InputError(Diagnostic d);
    explicit InputError(std::vector<Diagnostic> all);
    const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }

private:
    std::vector<Diagnostic> diagnostics_;
};

// Thrown when the input was fine but the work failed (disk full, write refused).
class RuntimeFailure : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

}  // namespace glint
