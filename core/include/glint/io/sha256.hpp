#pragma once
// SHA-256 (FIPS 180-4) of bytes and files, as lowercase hex: the checksums of bake
// manifests and farm plans (docs/farm.md). Written for Glint from the standard's
// definition; checked against the standard's test vectors and sha256sum.

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace glint {

class Sha256 {
public:
    Sha256();
    void update(const void* data, std::size_t size);
    void update(std::string_view bytes) { update(bytes.data(), bytes.size()); }
    // The digest as 64 lowercase hex digits; the object is spent afterwards.
    std::string hex();

private:
    void block(const std::uint8_t* p);
    std::array<std::uint32_t, 8> h_;
    std::array<std::uint8_t, 64> buffer_{};
    std::size_t buffered_ = 0;
    std::uint64_t length_ = 0;   // bytes so far
};

std::string sha256Hex(std::string_view bytes);

// Throws InputError naming the file when it cannot be read.
std::string sha256OfFile(const std::filesystem::path& file);

}  // namespace glint
