#pragma once
// Helpers shared by the glint subcommands: usage errors, option parsing, output
// folders, and stopping between images on SIGINT / SIGTERM.

#include <atomic>
#include <filesystem>
#include <string>

#include <glm/vec3.hpp>
#include <signal.h>

#include "glint/error.hpp"

namespace glint::cli {

// A bad option value: InputError with `where` = the option.
InputError usage(const std::string& option, const std::string& message);

// "X,Y,Z" -> three finite numbers, else usage(option, ...).
glm::dvec3 parseVec3(const std::string& text, const std::string& option);

// Set by SIGINT / SIGTERM while a StopSignals is alive; work stops before its next image.
extern std::atomic<bool> gStopRequested;

class StopSignals {
public:
    StopSignals();
    ~StopSignals();
    StopSignals(const StopSignals&) = delete;
    StopSignals& operator=(const StopSignals&) = delete;

private:
    struct sigaction oldInt_ {}, oldTerm_ {};
};

}  // namespace glint::cli
