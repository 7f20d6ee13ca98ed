#pragma once
// Warnings of the glint subcommands: problems that do not stop the work (a shot whose
// keys fall between frames, frames outside the shot), printed on stderr.

#include <iostream>
#include <vector>

#include "glint/error.hpp"

namespace glint::cli {

// "glint: warning: FILE: WHERE: MESSAGE", one line each.
inline void printWarnings(const std::vector<Diagnostic>& warnings) {
    for (const Diagnostic& d : warnings) std::cerr << "glint: warning: " << d.format() << "\n";
}

}  // namespace glint::cli
