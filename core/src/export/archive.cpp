// zlib streams and stored zip archives for the packages (archive.hpp).
#include "archive.hpp"

#include <cstdint>
#include <stdexcept>

#include <zlib.h>

namespace glint::export_detail {

std::string zlibCompress(const std::string& bytes) {
    uLongf size = compressBound(static_cast<uLong>(bytes.size()));
    std::string out(size, '\0');
    if (compress2(reinterpret_cast<Bytef*>(out.data()), &size, reinterpret_cast<const Bytef*>(bytes.data()),
                  static_cast<uLong>(bytes.size()), Z_DEFAULT_COMPRESSION) != Z_OK)
        throw std::runtime_error("zlib: cannot compress");
    out.resize(size);
    return out;
}

namespace {

void put16(std::string& s, unsigned v) {
    s += static_cast<char>(v & 0xffu);
    s += static_cast<char>((v >> 8) & 0xffu);
}

void put32(std::string& s, std::uint32_t v) {
    put16(s, v & 0xffffu);
    put16(s, v >> 16);
}

}  // namespace

// The zip format (PKWARE's APPNOTE): per file a local header and the data, then the
// central directory and its end record. Stored entries (method 0), no data descriptors,
// no zip64 (the add-on is a few kilobytes).
std::string zipArchive(const std::vector<std::pair<std::string, std::string>>& files) {
    constexpr unsigned kTime = 0, kDate = (2024 - 1980) << 9 | 1 << 5 | 1;   // 2024-01-01 00:00
    std::string out, central;
    for (const auto& [name, data] : files) {
        if (data.size() > 0xffffffffu || name.size() > 0xffffu) throw std::logic_error("zipArchive: entry too large");
        const std::uint32_t crc = static_cast<std::uint32_t>(
            crc32(0L, reinterpret_cast<const Bytef*>(data.data()), static_cast<uInt>(data.size())));
        const std::uint32_t offset = static_cast<std::uint32_t>(out.size());
        const std::uint32_t size = static_cast<std::uint32_t>(data.size());
        put32(out, 0x04034b50u);
        put16(out, 20);   // version needed: 2.0
        put16(out, 0);    // flags
        put16(out, 0);    // stored
        put16(out, kTime);
        put16(out, kDate);
        put32(out, crc);
        put32(out, size);
        put32(out, size);
        put16(out, static_cast<unsigned>(name.size()));
        put16(out, 0);
        out += name;
        out += data;
        put32(central, 0x02014b50u);
        put16(central, 20);   // made by: 2.0, MS-DOS attributes
        put16(central, 20);
        put16(central, 0);
        put16(central, 0);
        put16(central, kTime);
        put16(central, kDate);
        put32(central, crc);
        put32(central, size);
        put32(central, size);
        put16(central, static_cast<unsigned>(name.size()));
        put16(central, 0);   // extra
        put16(central, 0);   // comment
        put16(central, 0);   // disk
        put16(central, 0);   // internal attributes
        put32(central, 0);   // external attributes
        put32(central, offset);
        central += name;
    }
    const std::uint32_t at = static_cast<std::uint32_t>(out.size());
    out += central;
    put32(out, 0x06054b50u);
    put16(out, 0);
    put16(out, 0);
    put16(out, static_cast<unsigned>(files.size()));
    put16(out, static_cast<unsigned>(files.size()));
    put32(out, static_cast<std::uint32_t>(central.size()));
    put32(out, at);
    put16(out, 0);
    return out;
}

}  // namespace glint::export_detail
