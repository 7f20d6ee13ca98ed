#pragma once
// Errors about bad input: each names the file and the place in it (a JSON path such as
// `nodes[0].params.shape[0].points[3]`, a line number, a command-line option).

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace glint {

// A report lists at most this many problems, then one entry saying how many more there
// were (docs/security.md): a file with a million bad values gives 51 lines, not a million.
inline constexpr std::size_t kMaxListedProblems = 50;

struct Diagnostic {
    std::string file;      // path as the user gave it; empty when not about a file
    std::string where;     // JSON path, "line 12", "--frames", ...; may be empty
    std::string message;   // what is wrong and, where it helps, what was expected
    // Non-zero: this entry is not a problem itself but stands for `more` problems that
    // were found and not listed (see capProblems); format() says so.
    std::size_t more = 0;

    // "file: where: message" (parts that are empty are left out).
    std::string format() const;
};

// Keeps the first kMaxListedProblems problems of `list` and, if there were more (or if
// `unlisted` problems were already left out), ends it with one entry standing for the
// rest. Idempotent.
void capProblems(std::vector<Diagnostic>& list, std::size_t unlisted = 0);

// How many problems `list` reports: its entries, each capProblems entry counting for the
// problems it stands for.
std::size_t problemCount(const std::vector<Diagnostic>& list);

// Thrown for input the user can fix (bad file, bad option). Carries the problems found
// (at most kMaxListedProblems of them, then a capProblems entry), so that `glint
// validate` can print them all; what() is the first one.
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
