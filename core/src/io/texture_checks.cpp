// The checks of every texture before OpenImageIO decodes it (io/texture_checks.hpp,
// docs/security.md "Meshes, shots and textures").
//
// Each check walks what its format's reader would trust, the way that reader reads it,
// and refuses the file where the reader would read or allocate outside what the file
// holds. Where OpenImageIO's reader is known to go wrong on a valid file (a TGA colour
// map that does not start at entry 0), that is refused too, and said. Found so far by
// fuzz_image and by reading files through OpenImageIO under valgrind (docs/security.md).
#include "io/texture_checks.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "glint/io/asset_access.hpp"

namespace glint::detail {

namespace {

// Random access to the bytes a check reads: a file's, through a 64 KiB window (the checks
// read headers scattered over a file and, for TGA and Radiance files, the whole pixel
// stream, without holding the file in memory), or an image's held in memory (one embedded
// in a mesh file). The same checks read both alike.
class FileBytes {
public:
    FileBytes(const std::filesystem::path& path, std::uintmax_t size) : in_(path, std::ios::binary), size_(size) {}
    explicit FileBytes(std::string_view memory) : memory_(memory), inMemory_(true), size_(memory.size()) {}
    std::uintmax_t size() const { return size_; }
    // The byte at `i`, or -1 past the end of the file (or when it cannot be read).
    int at(std::uintmax_t i) {
        if (i >= size_) return -1;
        if (inMemory_) return static_cast<unsigned char>(memory_[static_cast<std::size_t>(i)]);
        if (i < start_ || i >= start_ + length_) {
            start_ = i;
            buffer_.resize(kWindow);
            in_.clear();
            in_.seekg(static_cast<std::streamoff>(i));
            in_.read(buffer_.data(), static_cast<std::streamsize>(kWindow));
            length_ = static_cast<std::size_t>(std::max<std::streamsize>(in_.gcount(), 0));
            if (length_ == 0) return -1;
        }
        return static_cast<unsigned char>(buffer_[static_cast<std::size_t>(i - start_)]);
    }
    // Up to `n` bytes from `from` into `out`: how many there were.
    std::size_t read(std::uintmax_t from, void* out, std::size_t n) {
        if (from >= size_) return 0;
        n = static_cast<std::size_t>(std::min<std::uintmax_t>(n, size_ - from));
        if (inMemory_) {
            if (n > 0) std::memcpy(out, memory_.data() + from, n);
            return n;
        }
        in_.clear();
        in_.seekg(static_cast<std::streamoff>(from));
        in_.read(static_cast<char*>(out), static_cast<std::streamsize>(n));
        start_ = length_ = 0;   // the window is read again where it is needed
        return static_cast<std::size_t>(std::max<std::streamsize>(in_.gcount(), 0));
    }
    // Little- or big-endian unsigned values; 0 past the end (callers check the range first).
    std::uint32_t u16(std::uintmax_t i, bool little) {
        const std::uint32_t a = byte(i), b = byte(i + 1);
        return little ? (a | (b << 8)) : ((a << 8) | b);
    }
    std::uint32_t u32(std::uintmax_t i, bool little) {
        const std::uint32_t a = u16(i, little), b = u16(i + 2, little);
        return little ? (a | (b << 16)) : ((a << 16) | b);
    }

private:
    static constexpr std::size_t kWindow = 64 * 1024;
    std::uint32_t byte(std::uintmax_t i) { return static_cast<std::uint32_t>(std::max(at(i), 0)); }
    std::ifstream in_;
    std::string_view memory_;
    bool inMemory_ = false;
    std::uintmax_t size_;
    std::vector<char> buffer_;
    std::uintmax_t start_ = 0;
    std::size_t length_ = 0;
};

std::string number(std::uintmax_t n) { return std::to_string(n); }

// IPTC datasets as OpenImageIO's decode_iptc_iim reads them, from `p` in `data` (n bytes)
// with `left` bytes announced: 1C, a record (1 or 2), a dataset number and a 2-byte
// big-endian length, then (record 2) the value. True when the reader would read past n.
bool iptcReadsPast(const unsigned char* data, std::size_t n, std::size_t p, long left) {
    while (left > 0) {
        if (p >= n) return true;
        if (data[p] != 0x1C) break;
        if (p + 1 >= n) return true;
        if (data[p + 1] != 0x01 && data[p + 1] != 0x02) break;
        if (p + 4 >= n) return true;
        const std::size_t size = static_cast<std::size_t>((data[p + 3] << 8) | data[p + 4]);
        const bool readsValue = data[p + 1] == 0x02;
        p += 5;
        if (readsValue && size > n - p) return true;
        p += size;
        left -= 5 + static_cast<long>(size);
    }
    return false;
}

// ---- TIFF structure (TIFF files, and the EXIF block of a JPEG) --------------------------

// A TIFF structure of `length` bytes at `base` in the file (TIFF 6.0, "Image File
// Directory"): a byte order ("II" little, "MM" big), 42, the first directory's offset;
// each directory a 2-byte entry count, 12-byte entries (tag, type, count, a value or the
// offset of the values) and the next directory's offset. Offsets count from `base`.
class TiffWalk {
public:
    TiffWalk(FileBytes& bytes, std::uintmax_t base, std::uintmax_t length, std::string what)
        : f_(bytes), base_(base), length_(length), what_(std::move(what)) {}

    // A TIFF file: every directory's structure, and the image of the first one - its
    // size, samples, compression, and every strip or tile inside the file.
    std::string image() {
        if (std::string why = header(); !why.empty()) return why;
        std::vector<Entry> first;
        if (std::string why = chain(firstIfd_, &first); !why.empty()) return why;
        return imageFields(first);
    }

    // EXIF metadata: every directory's structure only (a block that is not a TIFF
    // structure is not read as EXIF, so it is not checked).
    std::string metadata() {
        if (length_ < 8) return {};
        const int a = f_.at(base_), b = f_.at(base_ + 1);
        if (!((a == 'I' && b == 'I') || (a == 'M' && b == 'M'))) return {};
        little_ = a == 'I';
        if (f_.u16(base_ + 2, little_) != 42) return {};
        if (std::string why = header(); !why.empty()) return why;
        return chain(firstIfd_, nullptr);
    }

private:
    struct Entry {
        std::uint32_t tag = 0, type = 0, count = 0;
        std::uintmax_t data = 0;    // offset of the values (from base), inline ones included
        std::uintmax_t bytes = 0;   // count x the type's size (0: a type TIFF 6.0 does not define)
    };

    static std::uint32_t typeSize(std::uint32_t type) {
        switch (type) {
            case 1: case 2: case 6: case 7: return 1;   // BYTE, ASCII, SBYTE, UNDEFINED
            case 3: case 8: return 2;                   // SHORT, SSHORT
            case 4: case 9: case 11: case 13: return 4; // LONG, SLONG, FLOAT, IFD
            case 5: case 10: case 12: return 8;         // RATIONAL, SRATIONAL, DOUBLE
            default: return 0;
        }
    }

    std::string header() {
        if (length_ < 8) return what_ + " is truncated (its header needs 8 bytes)";
        little_ = f_.at(base_) == 'I';
        firstIfd_ = f_.u32(base_ + 4, little_);
        return {};
    }

    std::string at(std::uintmax_t offset) const { return " at byte " + number(base_ + offset); }

    // Walks the directory at `offset` and every directory it leads to (the next one,
    // SubIFDs, the EXIF, GPS and interoperability directories). The first directory's
    // entries go to `first`.
    std::string chain(std::uintmax_t offset, std::vector<Entry>* first) {
        std::vector<std::uintmax_t> pending{offset};
        bool isFirst = true;
        while (!pending.empty()) {
            const std::uintmax_t off = pending.back();
            pending.pop_back();
            if (off == 0 && !isFirst) continue;
            std::vector<Entry> entries;
            std::uintmax_t next = 0;
            if (std::string why = directory(off, entries, next); !why.empty()) return why;
            for (const Entry& e : entries) {
                // SubIFDs (330), EXIF (34665), GPS (34853), interoperability (40965).
                if (e.tag != 330 && e.tag != 34665 && e.tag != 34853 && e.tag != 40965) continue;
                if (e.type != 4 && e.type != 13) continue;
                for (std::uint32_t k = 0; k < e.count && k < 64; ++k) pending.push_back(f_.u32(base_ + e.data + 4u * k, little_));
            }
            if (next != 0) pending.push_back(next);
            if (isFirst && first != nullptr) *first = std::move(entries);
            isFirst = false;
        }
        return {};
    }

    std::string directory(std::uintmax_t off, std::vector<Entry>& entries, std::uintmax_t& next) {
        if (off < 8 || off > length_ || length_ - off < 2)
            return what_ + " names a directory at byte " + number(base_ + off) + ", outside it";
        if (!visited_.insert(off).second) return what_ + "'s directories form a loop" + at(off);
        if (visited_.size() > 1024) return what_ + " has more than 1024 directories";
        const std::uint32_t n = f_.u16(base_ + off, little_);
        if (std::uintmax_t{12} * n + 6 > length_ - off)
            return what_ + "'s directory" + at(off) + " has " + number(n) + " entries, more than fit in it";
        for (std::uint32_t i = 0; i < n; ++i) {
            const std::uintmax_t e = off + 2 + std::uintmax_t{12} * i;
            Entry entry;
            entry.tag = f_.u16(base_ + e, little_);
            entry.type = f_.u16(base_ + e + 2, little_);
            entry.count = f_.u32(base_ + e + 4, little_);
            entry.bytes = std::uintmax_t{typeSize(entry.type)} * entry.count;
            entry.data = e + 8;
            if (entry.bytes > 4) {
                entry.data = f_.u32(base_ + e + 8, little_);
                if (entry.data > length_ || entry.bytes > length_ - entry.data)
                    return what_ + "'s tag " + number(entry.tag) + " announces " + number(entry.bytes) + " bytes" +
                           at(entry.data) + ", past its end: a damaged file";
            }
            entries.push_back(entry);
        }
        next = f_.u32(base_ + off + 2 + std::uintmax_t{12} * n, little_);
        return {};
    }

    const Entry* find(const std::vector<Entry>& entries, std::uint32_t tag) const {
        for (const Entry& e : entries)
            if (e.tag == tag) return &e;
        return nullptr;
    }
    // Value k of a SHORT or LONG entry (BYTE too); 0 for other types.
    std::uintmax_t value(const Entry& e, std::uint32_t k) {
        switch (e.type) {
            case 1: return static_cast<std::uintmax_t>(std::max(f_.at(base_ + e.data + k), 0));
            case 3: return f_.u16(base_ + e.data + 2u * k, little_);
            case 4: return f_.u32(base_ + e.data + 4u * k, little_);
            default: return 0;
        }
    }
    std::uintmax_t value(const std::vector<Entry>& entries, std::uint32_t tag, std::uintmax_t otherwise) {
        const Entry* e = find(entries, tag);
        return e != nullptr && e->count > 0 ? value(*e, 0) : otherwise;
    }

    // The data blocks (strips or tiles) of the image: `count` of them, each inside the file.
    std::string blocks(const std::vector<Entry>& entries, std::uint32_t offsetsTag, std::uint32_t countsTag,
                       const char* name, std::uintmax_t count) {
        const Entry* offsets = find(entries, offsetsTag);
        const Entry* sizes = find(entries, countsTag);
        if (offsets == nullptr || sizes == nullptr)
            return what_ + " has no " + std::string(name) + " offsets or byte counts (tags " + number(offsetsTag) +
                   ", " + number(countsTag) + ")";
        if (offsets->count < count || sizes->count < count)
            return what_ + " lists " + number(std::min(offsets->count, sizes->count)) + " " + name + "s; its image needs " +
                   number(count);
        for (std::uint32_t k = 0; k < count; ++k) {
            const std::uintmax_t start = value(*offsets, k), size = value(*sizes, k);
            if (start > f_.size() - base_ || size > f_.size() - base_ - start)
                return what_ + "'s " + name + " " + number(k) + " of " + number(size) + " bytes" + at(start) +
                       " runs past the end of the file: a damaged or truncated file";
        }
        return {};
    }

    std::string imageFields(const std::vector<Entry>& d) {
        const std::uintmax_t width = value(d, 256, 0), height = value(d, 257, 0);
        const auto side = static_cast<std::uintmax_t>(asset_limits::kMaxImageSide);
        if (width < 1 || height < 1 || width > side || height > side)
            return what_ + " announces " + number(width) + " x " + number(height) +
                   " pixels; Glint reads images of 1 to " + number(side) + " pixels a side";
        const std::uintmax_t spp = value(d, 277, 1);
        if (spp < 1 || spp > 16) return what_ + " announces " + number(spp) + " samples per pixel (1 to 16)";
        std::uintmax_t bps = 1;
        if (const Entry* e = find(d, 258); e != nullptr && e->count > 0) {
            bps = value(*e, 0);
            for (std::uint32_t k = 1; k < e->count && k < spp; ++k)
                if (value(*e, k) != bps) return what_ + " has samples of different sizes; Glint reads TIFFs whose samples are all one size";
        }
        const std::uintmax_t format = value(d, 339, 1);
        if (bps != 1 && bps != 2 && bps != 4 && bps != 8 && bps != 16 && bps != 32 && bps != 64)
            return what_ + " has samples of " + number(bps) + " bits (1, 2, 4, 8, 16, 32 or 64)";
        if (format < 1 || format > 3) return what_ + " has sample format " + number(format) + " (1 unsigned, 2 signed, 3 float)";
        if (format == 3 ? (bps < 16) : (bps == 64))
            return what_ + " has " + number(bps) + "-bit " + (format == 3 ? "floating-point" : "integer") + " samples";
        const std::uintmax_t compression = value(d, 259, 1);
        if (compression != 1 && compression != 5 && compression != 7 && compression != 8 && compression != 32946 &&
            compression != 32773)
            return what_ + " uses compression " + number(compression) +
                   "; Glint reads TIFFs uncompressed or compressed with LZW, deflate (zip), PackBits or JPEG";
        const std::uintmax_t photometric = value(d, 262, spp >= 3 ? 2 : 1);
        if (photometric > 6 || photometric == 4)
            return what_ + " has photometric interpretation " + number(photometric) +
                   "; Glint reads grey, RGB, palette, CMYK and (JPEG) YCbCr TIFFs";
        if (photometric == 6 && compression != 7) return what_ + " stores YCbCr samples without JPEG compression";
        if (photometric == 3) {
            if (spp != 1 || bps > 16) return what_ + " is a palette image with " + number(spp) + " samples of " + number(bps) + " bits";
            const Entry* map = find(d, 320);
            if (map == nullptr || map->type != 3 || map->count != (std::uintmax_t{3} << bps))
                return what_ + " is a palette image without a colour map of 3 x " + number(std::uintmax_t{1} << bps) + " entries";
        }
        const std::uintmax_t planar = value(d, 284, 1);
        if (planar != 1 && planar != 2) return what_ + " has planar configuration " + number(planar) + " (1 or 2)";
        const std::uintmax_t planes = planar == 2 ? spp : 1;
        if (find(d, 322) != nullptr || find(d, 323) != nullptr) {
            const std::uintmax_t tw = value(d, 322, 0), tl = value(d, 323, 0);
            // A tile is allocated whole: one far larger than the image is a hostile header.
            const auto up16 = [](std::uintmax_t v) { return (v + 15) / 16 * 16; };
            if (tw < 1 || tl < 1 || tw > up16(width) || tl > up16(height))
                return what_ + " has tiles of " + number(tw) + " x " + number(tl) + " pixels for an image of " + number(width) +
                       " x " + number(height);
            return blocks(d, 324, 325, "tile", ((width + tw - 1) / tw) * ((height + tl - 1) / tl) * planes);
        }
        const std::uintmax_t rows = std::min(value(d, 278, height), height);
        if (rows < 1) return what_ + " has 0 rows per strip";
        if (const Entry* iptc = find(d, 33723); iptc != nullptr && iptc->bytes > 0) {
            if (iptc->bytes > (std::uintmax_t{16} << 20)) return what_ + "'s IPTC block of " + number(iptc->bytes) + " bytes is too large";
            std::vector<unsigned char> data(static_cast<std::size_t>(iptc->bytes));
            for (std::size_t k = 0; k < data.size(); ++k)
                data[k] = static_cast<unsigned char>(std::max(f_.at(base_ + iptc->data + k), 0));
            if (iptcReadsPast(data.data(), data.size(), 0, static_cast<long>(data.size())))
                return what_ + "'s IPTC metadata (tag 33723)" + at(iptc->data) + " runs past its block: a damaged file";
        }
        return blocks(d, 273, 279, "strip", ((height + rows - 1) / rows) * planes);
    }

    FileBytes& f_;
    std::uintmax_t base_, length_;
    std::string what_;
    bool little_ = true;
    std::uintmax_t firstIfd_ = 0;
    std::set<std::uintmax_t> visited_;
};

// OpenEXR headers: the attributes' declared sizes against the file, before OpenEXR
// allocates them (a 93-byte file declaring a huge attribute made it allocate 330 MB).
// Layout (openexr.com "OpenEXR file layout"): magic, version (4 bytes each), then per
// part a list of attributes - name, type name (NUL-terminated, at most 255 bytes each),
// int32 little-endian size, the value - ended by an empty name; a multi-part file (bit 12
// of the version) ends its list of headers with an empty one. Empty: fine, else why not.
std::string exrHeaderProblem(FileBytes& f) {
    const std::uintmax_t fileBytes = f.size();
    std::vector<char> bytes(static_cast<std::size_t>(std::min<std::uintmax_t>(fileBytes, std::uintmax_t{64} << 20)));
    const std::size_t n = f.read(0, bytes.data(), bytes.size());
    if (n < 8) return "the OpenEXR header is truncated";
    const auto u8 = [&](std::size_t i) { return static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[i])); };
    const bool multipart = (u8(5) & 0x10u) != 0;
    std::size_t at = 8;
    // A NUL-terminated name of at most 255 bytes at `at`; its length, or npos.
    const auto name = [&]() -> std::size_t {
        for (std::size_t k = 0; k < 256 && at + k < n; ++k)
            if (bytes[at + k] == '\0') return k;
        return std::string::npos;
    };
    for (int part = 0;; ++part) {
        if (part > 10000) return "the OpenEXR file has too many parts";
        std::size_t attributes = 0;
        bool hasChannels = false, hasDataWindow = false;
        for (;; ++attributes) {
            const std::size_t nameLength = name();
            if (nameLength == std::string::npos) return "an OpenEXR attribute name is too long or truncated";
            if (nameLength == 0) {
                ++at;
                if (attributes > 0 && (!hasChannels || !hasDataWindow))
                    return std::string("the OpenEXR header has no ") + (hasChannels ? "dataWindow" : "channels") +
                           " attribute";
                break;
            }
            const std::string attribute(bytes.data() + at, nameLength);
            at += nameLength + 1;
            const std::size_t typeLength = name();
            if (typeLength == std::string::npos || typeLength == 0)
                return "the OpenEXR attribute '" + attribute + "' has no type name";
            at += typeLength + 1;
            if (at + 4 > n) return "the OpenEXR header is truncated";
            const std::uint32_t size = u8(at) | (u8(at + 1) << 8) | (u8(at + 2) << 16) | (u8(at + 3) << 24);
            at += 4;
            if (size > fileBytes - std::min<std::uintmax_t>(fileBytes, at))
                return "the OpenEXR attribute '" + attribute + "' announces " + std::to_string(size) +
                       " bytes, more than the file holds";
            if (at + size > n) return {};   // a header beyond what was read: sizes so far fit
            if (attribute == "channels") hasChannels = true;
            if (attribute == "dataWindow") {
                // box2i: xMin, yMin, xMax, yMax (int32): the image's size, which OpenEXR
                // sizes its tables by before any pixel is read.
                if (size != 16) return "the OpenEXR dataWindow is not a box2i";
                const auto i32 = [&](std::size_t k) {
                    return static_cast<std::int32_t>(u8(k) | (u8(k + 1) << 8) | (u8(k + 2) << 16) | (u8(k + 3) << 24));
                };
                const std::int64_t w = std::int64_t{i32(at + 8)} - i32(at) + 1, h = std::int64_t{i32(at + 12)} - i32(at + 4) + 1;
                if (w < 1 || h < 1 || w > asset_limits::kMaxImageSide || h > asset_limits::kMaxImageSide)
                    return "the OpenEXR dataWindow is " + std::to_string(w) + " x " + std::to_string(h) +
                           " pixels; Glint reads images of at most " + std::to_string(asset_limits::kMaxImageSide) +
                           " pixels a side";
                hasDataWindow = true;
            }
            at += size;
        }
        if (!multipart || attributes == 0) return {};
    }
}

// PNG chunks: each declared length must fit in the file, before libpng allocates it (a
// 345-byte PNG whose tEXt chunk declared 1.7 GB took 2 GB; found by fuzz_image). Layout:
// the 8-byte signature, then chunks of a 4-byte big-endian length, a 4-byte type, the
// data and a 4-byte CRC, up to IEND. Empty: fine, else why not.
std::string pngChunkProblem(FileBytes& f) {
    const std::uintmax_t fileBytes = f.size();
    std::uintmax_t at = 8;
    for (int chunks = 0; at + 8 <= fileBytes; ++chunks) {
        if (chunks > 1'000'000) return "the PNG file has too many chunks";
        std::array<unsigned char, 8> h{};
        if (f.read(at, h.data(), 8) != 8) return {};
        const std::uint32_t length = (std::uint32_t{h[0]} << 24) | (std::uint32_t{h[1]} << 16) |
                                     (std::uint32_t{h[2]} << 8) | std::uint32_t{h[3]};
        const std::string type(reinterpret_cast<const char*>(h.data()) + 4, 4);
        if (length > fileBytes - at - 8)
            return "the PNG chunk '" + type + "' at byte " + std::to_string(at) + " announces " + std::to_string(length) +
                   " bytes, more than the file holds";
        if (type == "IEND") return {};
        at += 12 + std::uintmax_t{length};
    }
    return {};
}

// How many samples (pixels x channels) a file of `fileBytes` may announce: a damaged or
// hostile header announces far more than its bytes can hold (asset_limits, asset_access.hpp).
std::uint64_t sampleAllowanceFor(std::uintmax_t fileBytes) {
    return std::max(asset_limits::kMinImageSampleAllowance,
                    static_cast<std::uint64_t>(fileBytes) * asset_limits::kMaxImageSamplesPerFileByte);
}

// BMP headers: OpenImageIO decodes a run-length-encoded BMP whole inside open(), sized by
// the header, before the size can be checked (a 59-byte BMP announcing 33554433 x 77
// pixels threw std::length_error out of open(); found by fuzz_image). Layout
// (little-endian): "BM" and the rest of the 14-byte file header, then the DIB header,
// starting with its uint32 size. A 12-byte core header holds uint16 width, height,
// planes and bits per pixel from byte 18; the others int32 width and height (negative:
// top-down) at bytes 18 and 22, uint16 planes and bits per pixel at 26 and 28, uint32
// compression at 30. Empty: fine, else why not.
std::string bmpHeaderProblem(FileBytes& f) {
    const std::uintmax_t fileBytes = f.size();
    std::array<unsigned char, 34> h{};
    const std::size_t n = f.read(0, h.data(), h.size());
    const auto u16 = [&](std::size_t i) { return std::uint32_t{h[i]} | (std::uint32_t{h[i + 1]} << 8); };
    const auto u32 = [&](std::size_t i) { return u16(i) | (u16(i + 2) << 16); };
    if (n < 26) return "the BMP header is truncated";
    const bool core = u32(14) == 12;   // BITMAPCOREHEADER
    if (!core && n < 34) return "the BMP header is truncated";
    const auto i32 = [&](std::size_t i) { return std::int64_t{static_cast<std::int32_t>(u32(i))}; };
    const std::int64_t w = core ? std::int64_t{u16(18)} : i32(18);
    std::int64_t rows = core ? std::int64_t{u16(20)} : i32(22);
    if (rows < 0) rows = -rows;   // top-down
    const std::uint32_t bpp = core ? u16(24) : u16(28);
    const std::uint32_t compression = core ? 0 : u32(30);
    if (bpp != 1 && bpp != 4 && bpp != 8 && bpp != 16 && bpp != 24 && bpp != 32)
        return "the BMP header announces " + std::to_string(bpp) + " bits per pixel (BMP has 1, 4, 8, 16, 24 or 32)";
    // Run-length encoding is defined for 8 bits (RLE8, 1) and 4 bits (RLE4, 2) per pixel
    // only; OpenImageIO crashed (SIGSEGV) reading an RLE8 BMP of 24 bits per pixel.
    if (compression > 3)
        return "the BMP uses compression " + std::to_string(compression) +
               " (JPEG or PNG inside BMP); Glint reads uncompressed, RLE and bit-field BMPs";
    if ((compression == 1 && bpp != 8) || (compression == 2 && bpp != 4))
        return "the BMP header announces " + std::string(compression == 1 ? "RLE8" : "RLE4") + " compression with " +
               std::to_string(bpp) + " bits per pixel: a damaged header";
    if (w < 1 || rows < 1 || w > asset_limits::kMaxImageSide || rows > asset_limits::kMaxImageSide)
        return "the BMP header announces " + std::to_string(w) + " x " + std::to_string(rows) +
               " pixels; Glint reads images of at most " + std::to_string(asset_limits::kMaxImageSide) +
               " pixels a side";
    // OpenImageIO holds up to 4 channels of a BMP.
    const std::uint64_t samples = static_cast<std::uint64_t>(w) * static_cast<std::uint64_t>(rows) * 4;
    if (samples > sampleAllowanceFor(fileBytes))
        return "the BMP header announces " + std::to_string(w) + " x " + std::to_string(rows) +
               " pixels, more than a file of " + std::to_string(fileBytes) + " bytes can hold: a damaged or hostile header";
    return {};
}

// JPEG metadata: OpenImageIO's JPEG reader decodes a Photoshop APP13 segment's IPTC block
// trusting the block's own sizes, not the segment's, and reads past the segment (a
// 1068-byte JPEG whose IPTC block announced 97 bytes in a 91-byte segment read 92 bytes
// beyond it; ASan heap-buffer-overflow, found by fuzz_image). Layout (ITU T.81 B.1.1):
// after the SOI marker FF D8, segments of a marker (FF, fill FFs, a code) and, except for
// RST0-7, SOI, EOI and TEM, a 2-byte big-endian length counting itself, up to SOS (FF DA)
// where the entropy-coded data starts. A Photoshop APP13 (FF ED) segment holds
// "Photoshop 3.0\0", then image resources "8BIM", a 2-byte id (0x0404: IPTC), a name and a
// 4-byte size; OpenImageIO reads the IPTC block's size from bytes 24-25 of the segment's
// data and its datasets from byte 26: 1C, a record (1 or 2), a dataset number and a
// 2-byte length, then the value. This walks those bytes as the reader does and refuses
// the file where the reader would read outside the segment. Empty: fine, else why not.
std::string jpegMarkerProblem(FileBytes& f) {
    const std::uintmax_t fileBytes = f.size();
    const auto byteAt = [&](std::uintmax_t at) -> int { return f.at(at); };
    std::uintmax_t at = 2;   // after SOI
    for (int segments = 0; at + 4 <= fileBytes; ++segments) {
        if (segments > 100'000) return "the JPEG file has too many segments before its image data";
        // libjpeg skips bytes that are not a marker (warning of "extraneous bytes") up to
        // the next FF, then FF fill bytes; FF 00 is no marker.
        std::uintmax_t codeAt = at;
        int code = 0;
        while (code == 0) {
            while (codeAt < fileBytes && byteAt(codeAt) != 0xFF) ++codeAt;
            while (codeAt < fileBytes && byteAt(codeAt) == 0xFF) ++codeAt;
            if (codeAt >= fileBytes) return {};
            code = byteAt(codeAt);
            if (code == 0) ++codeAt;
        }
        if (code < 0 || code == 0xDA || code == 0xD9) return {};         // image data or the end
        if (code == 0x01 || (code >= 0xD0 && code <= 0xD8)) {            // no length
            at = codeAt + 1;
            continue;
        }
        const int hi = byteAt(codeAt + 1), lo = byteAt(codeAt + 2);
        if (hi < 0 || lo < 0) return {};
        const std::uintmax_t length = static_cast<std::uintmax_t>((hi << 8) | lo);
        const std::uintmax_t dataAt = codeAt + 3;
        // A length below 2 counts less than itself: libjpeg reads an APPn or COM segment as
        // empty and goes on right after the length bytes (found by fuzz_image:
        // regress-jpeg-iptc-after-bogus-length.jpg, an APP0 of length 0 before the APP13).
        if (length < 2) {
            at = dataAt;
            continue;
        }
        if (length - 2 > fileBytes - std::min(fileBytes, dataAt)) return {};   // libjpeg reports it
        const std::size_t n = static_cast<std::size_t>(length - 2);
        if (code == 0xED) {
            std::vector<unsigned char> data(n);
            (void)f.read(dataAt, data.data(), n);
            const std::string where = "the JPEG's IPTC metadata (APP13 segment at byte " + std::to_string(codeAt - 1) + ")";
            const std::string overrun = where + " runs past its segment: a damaged file";
            // The reader compares "Photoshop 3.0\0" and "8BIM" byte by byte, stopping at
            // the first difference: a segment ending before a difference is overrun.
            const auto matches = [&](std::size_t from, const char* text, std::size_t count, bool& past) {
                for (std::size_t k = 0; k < count; ++k) {
                    if (from + k >= n) { past = true; return false; }
                    if (data[from + k] != static_cast<unsigned char>(text[k])) return false;
                }
                return true;
            };
            bool past = false;
            const bool iptc = matches(0, "Photoshop 3.0", 14, past) && matches(14, "8BIM", 4, past) && n >= 20 &&
                              ((data[18] << 8) | data[19]) == 0x0404;
            if (past) return overrun;
            if (iptc) {
                if (n < 26) return overrun;
                if (iptcReadsPast(data.data(), n, 26, (data[24] << 8) | data[25])) return overrun;
            }
        }
        // EXIF (APP1, "Exif\0\0" then a TIFF structure): OpenImageIO decodes it itself,
        // following its directories' offsets; every one must stay inside the segment.
        if (code == 0xE1 && n > 14) {
            static const unsigned char kExif[6] = {'E', 'x', 'i', 'f', 0, 0};
            bool exif = true;
            for (std::size_t k = 0; k < 6; ++k) exif = exif && f.at(dataAt + k) == kExif[k];
            if (exif) {
                TiffWalk walk(f, dataAt + 6, n - 6,
                              "the JPEG's EXIF metadata (APP1 segment at byte " + std::to_string(codeAt - 1) + ")");
                if (std::string why = walk.metadata(); !why.empty()) return why;
            }
        }
        at = dataAt + n;
    }
    return {};
}

// ---- TGA ----------------------------------------------------------------------------------

// TGA (Truevision TGA 2.0): an 18-byte header - ID length, colour-map type, image type,
// colour-map first entry, length and entry size, origin, width, height, bits per pixel,
// descriptor (bits 0-3 alpha, 4 right-to-left, 5 top-to-bottom, 6-7 interleaving) - then
// the ID, the colour map and the pixels, raw or in run-length packets (a byte: bit 7 a
// run of one value, else raw values; bits 0-6 the count - 1). OpenImageIO's reader
// indexes the colour map with first entry + index unchecked (a first entry of 32768 in a
// 37-byte file, or 24-bit indices into a 2-entry map, crashed `glint render`; smaller
// ones read past the map, shown by valgrind), and trusts the data to be there. So every
// field it uses is checked, every index of a colour-mapped image is read and compared
// with the map, the data must hold every pixel, and so must a TGA 2.0 thumbnail.
std::string tgaProblem(FileBytes& f) {
    const std::uintmax_t fileBytes = f.size();
    if (fileBytes < 18) return "the TGA header is truncated (it has 18 bytes)";
    const std::uint32_t idLength = f.u16(0, true) & 0xFF, mapType = f.u16(1, true) & 0xFF, type = f.u16(2, true) & 0xFF;
    const std::uint32_t mapFirst = f.u16(3, true), mapLength = f.u16(5, true), mapBits = f.u16(7, true) & 0xFF;
    const std::uint32_t width = f.u16(12, true), height = f.u16(14, true);
    const std::uint32_t bits = f.u16(16, true) & 0xFF, descriptor = f.u16(17, true) & 0xFF;
    const bool mapped = type == 1 || type == 9, grey = type == 3 || type == 11, rle = type >= 9;
    if (type != 1 && type != 2 && type != 3 && type != 9 && type != 10 && type != 11)
        return "the TGA image type is " + number(type) +
               " (Glint reads colour-mapped, true-colour and grey TGAs, raw or run-length encoded: 1, 2, 3, 9, 10, 11)";
    if (mapType > 1) return "the TGA colour-map type is " + number(mapType) + " (0 or 1)";
    if (mapType == 1 && mapBits != 15 && mapBits != 16 && mapBits != 24 && mapBits != 32)
        return "the TGA colour map has entries of " + number(mapBits) + " bits (15, 16, 24 or 32)";
    if (mapped) {
        if (mapType != 1 || mapLength == 0) return "a colour-mapped TGA without a colour map";
        if (bits != 8 && bits != 16) return "a colour-mapped TGA with " + number(bits) + "-bit indices (8 or 16)";
        if (mapFirst != 0)
            return "the TGA colour map starts at entry " + number(mapFirst) +
                   ": OpenImageIO's TGA reader reads such maps out of bounds; Glint reads colour maps that start at entry 0";
    } else if (grey) {
        if (mapType != 0) return "a grey TGA with a colour map";
        if (bits != 8 && bits != 16) return "a grey TGA of " + number(bits) + " bits per pixel (8, or 16 with alpha)";
    } else if (bits != 15 && bits != 16 && bits != 24 && bits != 32) {
        return "a true-colour TGA of " + number(bits) + " bits per pixel (15, 16, 24 or 32)";
    }
    if ((descriptor & 0xC0) != 0) return "an interleaved TGA (image descriptor bits 6 and 7): Glint reads TGAs stored row by row";
    if (width < 1 || height < 1 || width > static_cast<std::uint32_t>(asset_limits::kMaxImageSide) ||
        height > static_cast<std::uint32_t>(asset_limits::kMaxImageSide))
        return "the TGA header announces " + number(width) + " x " + number(height) +
               " pixels; Glint reads images of 1 to " + number(asset_limits::kMaxImageSide) + " pixels a side";
    const std::uintmax_t pixelBytes = bits == 15 ? 2 : bits / 8;
    const std::uintmax_t mapBytes = mapType == 1 ? std::uintmax_t{mapLength} * ((mapBits + 7) / 8) : 0;
    std::uintmax_t at = 18 + std::uintmax_t{idLength} + mapBytes;
    if (at > fileBytes) return "the TGA colour map runs past the end of the file";
    // The colour-map index of the pixel value at `p`, checked.
    const auto indexProblem = [&](std::uintmax_t p, std::uintmax_t pixel, const char* where) -> std::string {
        const std::uint32_t index = bits == 8 ? (f.u16(p, true) & 0xFF) : f.u16(p, true);
        if (index < mapLength) return {};
        return std::string("the TGA ") + where + " pixel " + number(pixel) + " (byte " + number(p) +
               ") uses colour-map entry " + number(index) + " of a map of " + number(mapLength) + " entries";
    };
    const std::uintmax_t pixels = std::uintmax_t{width} * height;
    if (!rle) {
        if (pixels * pixelBytes > fileBytes - at)
            return "the TGA pixel data is truncated: " + number(pixels * pixelBytes) + " bytes of " + number(pixels) +
                   " pixels from byte " + number(at) + ", the file has " + number(fileBytes - at);
        if (mapped)
            for (std::uintmax_t i = 0; i < pixels; ++i)
                if (std::string why = indexProblem(at + i * pixelBytes, i, "image's"); !why.empty()) return why;
    } else {
        for (std::uintmax_t done = 0; done < pixels;) {
            const int packet = f.at(at);
            if (packet < 0)
                return "the TGA run-length data ends after " + number(done) + " of " + number(pixels) + " pixels (truncated)";
            const std::uintmax_t count = (static_cast<std::uintmax_t>(packet) & 0x7F) + 1;
            const std::uintmax_t values = (packet & 0x80) != 0 ? 1 : count;
            if (count > pixels - done)
                return "the TGA run-length packet at byte " + number(at) + " covers " + number(count) + " pixels; only " +
                       number(pixels - done) + " are left in the image";
            ++at;
            if (values * pixelBytes > fileBytes - at)
                return "the TGA run-length data ends after " + number(done) + " of " + number(pixels) + " pixels (truncated)";
            if (mapped)
                for (std::uintmax_t k = 0; k < values; ++k)
                    if (std::string why = indexProblem(at + k * pixelBytes, done + k, "image's"); !why.empty()) return why;
            at += values * pixelBytes;
            done += count;
        }
    }
    // TGA 2.0: a 26-byte footer ending "TRUEVISION-XFILE.\0" gives the extension area,
    // whose byte 486 is the offset of a thumbnail OpenImageIO decodes at open: two bytes
    // (width, height), then raw pixels in the image's format.
    static const char kSignature[] = "TRUEVISION-XFILE.";
    if (fileBytes < 18 + 26) return {};
    for (std::size_t k = 0; k < 18; ++k)
        if (f.at(fileBytes - 18 + k) != static_cast<unsigned char>(kSignature[k])) return {};
    const std::uintmax_t extension = f.u32(fileBytes - 26, true);
    if (extension == 0 || extension > fileBytes || fileBytes - extension < 495 || f.u16(extension, true) < 495) return {};
    const std::uintmax_t thumbnail = f.u32(extension + 486, true);
    if (thumbnail == 0) return {};
    if (thumbnail > fileBytes || fileBytes - thumbnail < 2) return "the TGA thumbnail offset " + number(thumbnail) + " lies past the end of the file";
    const std::uintmax_t thumbPixels = std::uintmax_t(f.at(thumbnail)) * std::uintmax_t(f.at(thumbnail + 1));
    if (thumbPixels * pixelBytes > fileBytes - thumbnail - 2) return "the TGA thumbnail at byte " + number(thumbnail) + " is truncated";
    if (mapped)
        for (std::uintmax_t i = 0; i < thumbPixels; ++i)
            if (std::string why = indexProblem(thumbnail + 2 + i * pixelBytes, i, "thumbnail's"); !why.empty()) return why;
    return {};
}

// ---- Radiance HDR ---------------------------------------------------------------------------

// Radiance RGBE (Greg Ward, "Real Pixels", Graphics Gems II; the format OpenImageIO's hdr
// reader decodes): text lines from "#?PROGRAM" to an empty line (FORMAT=32-bit_rle_rgbe or
// _xyze), a resolution line "-Y H +X W" (rows of W pixels; Y first), then each row:
// with 8 <= W <= 32767, either run-length encoded - 2, 2, W's two bytes, then each of the
// four components as packets: a count above 128 is a run of count - 128 copies of the
// next byte, a count of 1..128 that many literal bytes - or flat, 4 bytes a pixel. A run
// or literal longer than what is left of its row, a count of 0 or a row announcing
// another width is what a decoder writes past its row buffer on; the data must also hold
// every row.
std::string hdrProblem(FileBytes& f) {
    const std::uintmax_t fileBytes = f.size();
    std::uintmax_t at = 0;
    // One text line from `at` (without its newline), at most 4096 bytes.
    const auto line = [&](std::string& out) -> bool {
        out.clear();
        for (;;) {
            const int c = f.at(at);
            if (c < 0) return false;
            ++at;
            if (c == '\n') return true;
            if (out.size() >= 4096) return false;
            out += static_cast<char>(c);
        }
    };
    std::string text;
    if (!line(text) || text.rfind("#?", 0) != 0) return "the Radiance header does not start with a #? line";
    for (int lines = 0;; ++lines) {
        if (lines > 10000 || !line(text)) return "the Radiance header has no end (an empty line) before its image data";
        if (text.empty()) break;
        if (text.rfind("FORMAT=", 0) == 0 && text != "FORMAT=32-bit_rle_rgbe" && text != "FORMAT=32-bit_rle_xyze")
            return "the Radiance file has " + text + " (Glint reads 32-bit_rle_rgbe and 32-bit_rle_xyze)";
    }
    if (!line(text)) return "the Radiance file has no resolution line";
    char ySign = 0, xSign = 0, yAxis = 0, xAxis = 0;
    long h = 0, w = 0;
    int used = 0;
    const int got = std::sscanf(text.c_str(), "%c%c %ld %c%c %ld%n", &ySign, &yAxis, &h, &xSign, &xAxis, &w, &used);
    if (got != 6 || static_cast<std::size_t>(used) != text.size() || yAxis != 'Y' || xAxis != 'X' ||
        (ySign != '-' && ySign != '+') || (xSign != '-' && xSign != '+'))
        return "the Radiance resolution line " + (text.size() > 40 ? text.substr(0, 40) + "..." : text) +
               " is not '-Y HEIGHT +X WIDTH' (Glint reads Radiance files stored row by row)";
    if (w < 1 || h < 1 || w > asset_limits::kMaxImageSide || h > asset_limits::kMaxImageSide)
        return "the Radiance header announces " + std::to_string(w) + " x " + std::to_string(h) +
               " pixels; Glint reads images of 1 to " + number(asset_limits::kMaxImageSide) + " pixels a side";
    const auto width = static_cast<std::uintmax_t>(w);
    const auto truncated = [&](long row) {
        return "the Radiance image data ends in row " + std::to_string(row) + " of " + std::to_string(h) + " (truncated)";
    };
    for (long row = 0; row < h; ++row) {
        const int b0 = f.at(at), b1 = f.at(at + 1), b2 = f.at(at + 2), b3 = f.at(at + 3);
        const bool encoded = width >= 8 && width <= 0x7FFF && b0 == 2 && b1 == 2 && b2 >= 0 && (b2 & 0x80) == 0;
        if (!encoded) {
            if (width * 4 > fileBytes - std::min(at, fileBytes)) return truncated(row);
            at += width * 4;
            continue;
        }
        if (b3 < 0) return truncated(row);
        if (static_cast<std::uintmax_t>((b2 << 8) | b3) != width)
            return "the Radiance row " + std::to_string(row) + " (byte " + number(at) + ") announces " +
                   number(static_cast<std::uintmax_t>((b2 << 8) | b3)) + " pixels in an image " + number(width) + " wide";
        at += 4;
        for (int component = 0; component < 4; ++component) {
            for (std::uintmax_t x = 0; x < width;) {
                const int count = f.at(at);
                if (count < 0) return truncated(row);
                const std::uintmax_t n = count > 128 ? static_cast<std::uintmax_t>(count - 128) : static_cast<std::uintmax_t>(count);
                if (n == 0 || n > width - x)
                    return "the Radiance row " + std::to_string(row) + " has a " + (count > 128 ? "run" : "literal") +
                           " of " + number(n) + " at byte " + number(at) + " where " + number(width - x) +
                           " pixels are left: a damaged file";
                const std::uintmax_t bytes = count > 128 ? 1 : n;
                if (bytes > fileBytes - std::min(at + 1, fileBytes)) return truncated(row);
                at += 1 + bytes;
                x += n;
            }
        }
    }
    return {};
}

// ---- TIFF -----------------------------------------------------------------------------------

// TIFF through libtiff (OpenImageIO's reader): every directory inside the file, the first
// one's image of a size, sample layout and compression Glint reads, every strip or tile
// inside the file and of a sane size, and the IPTC block as OpenImageIO decodes it.
std::string tiffProblem(FileBytes& f) {
    const std::uintmax_t fileBytes = f.size();
    return TiffWalk(f, 0, fileBytes, "the TIFF").image();
}

}  // namespace

std::uint64_t textureSampleAllowance(std::uintmax_t fileBytes) { return sampleAllowanceFor(fileBytes); }

namespace {

std::string headerProblem(FileBytes& f, const std::string& reader) {
    if (reader == "openexr") return exrHeaderProblem(f);
    if (reader == "png") return pngChunkProblem(f);
    if (reader == "bmp") return bmpHeaderProblem(f);
    if (reader == "jpeg") return jpegMarkerProblem(f);
    if (reader == "targa") return tgaProblem(f);
    if (reader == "hdr") return hdrProblem(f);
    if (reader == "tiff") return tiffProblem(f);
    return {};
}

}  // namespace

std::string textureHeaderProblem(const std::filesystem::path& path, const std::string& reader, std::uintmax_t fileBytes) {
    FileBytes f(path, fileBytes);
    return headerProblem(f, reader);
}

std::string textureHeaderProblem(std::string_view bytes, const std::string& reader) {
    FileBytes f(bytes);
    return headerProblem(f, reader);
}

}  // namespace glint::detail
