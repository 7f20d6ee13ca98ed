#pragma once
// Shared by the mesh tests: loading a file that must be refused.

#include <exception>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "glint/error.hpp"
#include "glint/io/mesh.hpp"

namespace glint::test {

// Loads `file` expecting InputError; returns its message, and checks that nothing else
// (OpenMesh's own complaints) reached stderr.
inline std::string loadError(const std::filesystem::path& file) {
    testing::internal::CaptureStderr();
    std::string message;
    try {
        (void)glint::loadMesh(file);
        ADD_FAILURE() << "no InputError for " << file;
    } catch (const glint::InputError& e) {
        message = e.what();
        EXPECT_FALSE(e.diagnostics().empty());
        if (!e.diagnostics().empty()) {
            EXPECT_EQ(e.diagnostics().front().file, file.string());
        }
    } catch (const std::exception& e) {
        ADD_FAILURE() << "wrong exception type for " << file << ": " << e.what();
    }
    const std::string err = testing::internal::GetCapturedStderr();
    EXPECT_EQ(err, "") << "stderr output while loading " << file;
    EXPECT_NE(message.find(file.filename().string()), std::string::npos) << message;
    return message;
}

}  // namespace glint::test
