#include "cli_support.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <system_error>

#include "glint/io/image.hpp"

namespace fs = std::filesystem;

namespace glint::cli {

InputError usage(const std::string& option, const std::string& message) {
    return InputError(Diagnostic{"", option, message});
}

glm::dvec3 parseVec3(const std::string& text, const std::string& option) {
    glm::dvec3 v{};
    std::size_t at = 0;
    for (int i = 0; i < 3; ++i) {
        const std::size_t comma = text.find(',', at);
        const std::string part = text.substr(at, comma == std::string::npos ? std::string::npos : comma - at);
        double x = 0.0;
        const auto [end, ec] = std::from_chars(part.data(), part.data() + part.size(), x);
        if (ec != std::errc() || end != part.data() + part.size() || part.empty() || !std::isfinite(x))
            throw usage(option, "expected three finite numbers X,Y,Z, got '" + text + "'");
        v[i] = x;
        if (i < 2 && comma == std::string::npos) throw usage(option, "expected three numbers X,Y,Z, got '" + text + "'");
        at = comma + 1;
        if (i == 2 && comma != std::string::npos) throw usage(option, "expected three numbers X,Y,Z, got '" + text + "'");
    }
    return v;
}

// Creates the folder if needed and checks that files can be made in it.
void prepareFolder(const fs::path& file, const std::string& option) {
    fs::path dir = file.parent_path();
    if (dir.empty()) dir = ".";
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) throw usage(option, "cannot create the output folder '" + dir.string() + "': " + ec.message());
    if (!fs::is_directory(dir)) throw usage(option, "'" + dir.string() + "' is not a folder");
    // Root passes access() checks everywhere, so really try to make a file there.
    const fs::path probe = temporarySibling(dir / ".glint-write-probe");
    std::FILE* f = std::fopen(probe.c_str(), "wb");
    if (!f) throw usage(option, "the output folder '" + dir.string() + "' is not writable");
    std::fclose(f);
    fs::remove(probe, ec);
}

// Set by SIGINT / SIGTERM; the bake stops before its next image.
std::atomic<bool> gStopRequested{false};
namespace {
extern "C" void onStopSignal(int) { gStopRequested.store(true); }
}  // namespace

StopSignals::StopSignals() {
    struct sigaction sa {};
    sa.sa_handler = onStopSignal;
    sigemptyset(&sa.sa_mask);
    ::sigaction(SIGINT, &sa, &oldInt_);
    ::sigaction(SIGTERM, &sa, &oldTerm_);
}

StopSignals::~StopSignals() {
    ::sigaction(SIGINT, &oldInt_, nullptr);
    ::sigaction(SIGTERM, &oldTerm_, nullptr);
}

}  // namespace glint::cli
