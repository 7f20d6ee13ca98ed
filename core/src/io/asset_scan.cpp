// The format sniffer and the glTF / GLB pre-scan (asset_scan.hpp, docs/security.md).
//
// Assimp 5.2's glTF 2.0 reader trusts what the JSON says: it sizes its arrays from an
// accessor's count and copies `count * stride` bytes from the buffer view, patches sparse
// values at the indices the file gives, reads an attribute into an array of the POSITION
// count whatever the attribute's own count is, reads animation outputs at the inputs'
// count, and recurses once per level of the node tree. So everything those reads depend
// on is checked here first, against the glTF 2.0 specification's rules and the real
// sizes of the file and its buffers.

#include "asset_scan.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <optional>
#include <vector>

#include <nlohmann/json.hpp>

#include "glint/error.hpp"

namespace glint::detail {

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

[[noreturn]] void fail(const fs::path& file, std::string where, std::string message) {
    throw InputError(Diagnostic{file.string(), std::move(where), std::move(message)});
}

bool startsWith(std::string_view s, std::string_view prefix) { return s.substr(0, prefix.size()) == prefix; }

std::string readHead(const fs::path& file, std::size_t n) {
    std::ifstream in(file, std::ios::binary);
    std::string head(n, '\0');
    in.read(head.data(), static_cast<std::streamsize>(n));
    head.resize(static_cast<std::size_t>(std::max<std::streamsize>(in.gcount(), 0)));
    return head;
}

std::string readAll(const fs::path& file, std::uintmax_t size) {
    std::ifstream in(file, std::ios::binary);
    if (!in) fail(file, "", "cannot open the file for reading");
    std::string data(static_cast<std::size_t>(size), '\0');
    in.read(data.data(), static_cast<std::streamsize>(size));
    if (in.gcount() != static_cast<std::streamsize>(size)) fail(file, "", "read error (the file changed while read?)");
    return data;
}

std::uint32_t u32(std::string_view d, std::size_t at) {
    return static_cast<std::uint32_t>(static_cast<unsigned char>(d[at])) |
           static_cast<std::uint32_t>(static_cast<unsigned char>(d[at + 1])) << 8 |
           static_cast<std::uint32_t>(static_cast<unsigned char>(d[at + 2])) << 16 |
           static_cast<std::uint32_t>(static_cast<unsigned char>(d[at + 3])) << 24;
}

// ---- JSON shape before parsing ---------------------------------------------------------------

// The nesting depth and number of values of JSON text, counted over the bytes without
// building anything (strings and their escapes skipped); refuses past the limits.
void checkJsonShape(const fs::path& file, std::string_view text) {
    constexpr std::size_t kMaxValues = 4'000'000;
    std::size_t depth = 0, values = 0, line = 1;
    bool inString = false;
    for (std::size_t i = 0; i < text.size(); ++i) {
        const char c = text[i];
        if (c == '\n') ++line;
        if (inString) {
            if (c == '\\') ++i;
            else if (c == '"') inString = false;
            continue;
        }
        if (c == '"') {
            inString = true;
            ++values;
        } else if (c == '[' || c == '{') {
            ++values;
            if (++depth > asset_limits::kMaxJsonDepth)
                fail(file, "line " + std::to_string(line),
                     "the JSON nests deeper than " + std::to_string(asset_limits::kMaxJsonDepth) + " levels");
        } else if (c == ']' || c == '}') {
            if (depth > 0) --depth;
        } else if (c == ',') {
            ++values;
        }
        if (values > kMaxValues)
            fail(file, "line " + std::to_string(line),
                 "the JSON has more than " + std::to_string(kMaxValues) + " values (not a plausible glTF)");
    }
}

// ---- glTF types ------------------------------------------------------------------------------

std::size_t componentSize(std::int64_t type) {
    switch (type) {
        case 5120: case 5121: return 1;
        case 5122: case 5123: return 2;
        case 5125: case 5126: return 4;
        default: return 0;
    }
}

std::size_t componentCount(const std::string& type) {
    static const std::map<std::string, std::size_t> counts{{"SCALAR", 1}, {"VEC2", 2}, {"VEC3", 3}, {"VEC4", 4},
                                                           {"MAT2", 4},   {"MAT3", 9}, {"MAT4", 16}};
    const auto it = counts.find(type);
    return it == counts.end() ? 0 : it->second;
}

struct Accessor {
    std::int64_t count = 0;
    std::int64_t componentType = 0;
    std::string type;
    std::optional<std::size_t> bufferView;
    std::uint64_t byteOffset = 0;
    std::size_t elementSize = 0;
};

struct BufferView {
    std::size_t buffer = 0;
    std::uint64_t byteOffset = 0, byteLength = 0, byteStride = 0;
};

class Prescan {
public:
    Prescan(const fs::path& file, const AssetAccess& access) : file_(file), access_(access) {}

    void run() {
        const std::uintmax_t size = checkedAssetFileSize(file_);
        const std::string data = readAll(file_, size);
        std::string_view jsonText = data;
        if (startsWith(data, "glTF")) jsonText = glbChunks(data);
        checkJsonShape(file_, jsonText);
        try {
            root_ = json::parse(jsonText);
        } catch (const json::exception& e) {
            std::string what = e.what();
            if (const auto cut = what.find("] "); cut != std::string::npos) what = what.substr(cut + 2);
            fail(file_, "", "not valid glTF JSON: " + what);
        }
        if (!root_.is_object()) fail(file_, "", "not a glTF file: the JSON is not an object");
        checkAsset();
        buffers();
        bufferViews();
        accessors();
        images();
        textures();
        materials();
        meshes();
        nodes();
        scenes();
        skins();
        animations();
        cameras();
        lights();
        // The values a skinned, morphing character is drawn from (docs/characters.md).
        skinValues();
        morphCounts();
        // While the file's bytes are held (the GLB's BIN chunk lives in `data`).
        if (collectImages_) images_ = storedImages();
    }

    // Collect the stored images in run() (takeImages gives them).
    void collectImages() { collectImages_ = true; }
    std::vector<GltfStoredImage> takeImages() { return std::move(images_); }

    json takeJson() { return std::move(root_); }

private:
    // Every image stored in the file (bufferView or data: URI), identified by its bytes;
    // only while the file's bytes are held (in run()).
    std::vector<GltfStoredImage> storedImages() {
        std::vector<GltfStoredImage> out;
        const json& all = top("images");
        for (std::size_t i = 0; i < all.size(); ++i) {
            const json& img = all[i];
            const std::string where = at("images", i);
            if (const auto v = img.find("bufferView"); v != img.end() && v->is_number_unsigned()) {
                const std::string_view bytes = viewBytes(v->get<std::size_t>());
                out.push_back({dot(where, "bufferView"), bytes.size(), imageFingerprint(bytes)});
            } else if (const auto uri = img.find("uri"); uri != img.end() && uri->is_string()) {
                if (const auto payload = dataUri(uri->get<std::string>(), dot(where, "uri"), true))
                    out.push_back({dot(where, "uri"), payload->size(), imageFingerprint(*payload)});
            }
        }
        return out;
    }

    const fs::path& file_;
    const AssetAccess& access_;
    json root_;
    bool collectImages_ = false;
    std::vector<GltfStoredImage> images_;
    std::optional<std::string_view> bin_;   // the GLB BIN chunk
    std::vector<std::uint64_t> bufferLength_;
    std::vector<std::string> bufferData_;   // decoded data URIs / external files, loaded on demand
    std::vector<bool> bufferLoaded_;
    std::vector<std::string> bufferSource_;   // "" = GLB BIN chunk, "data" = data URI, else the resolved file
    std::vector<BufferView> views_;
    std::vector<Accessor> accessors_;
    std::uint64_t unbackedBytes_ = 0;

    [[noreturn]] void bad(const std::string& where, const std::string& message) const { fail(file_, where, message); }

    // ---- GLB container ----

    std::string_view glbChunks(std::string_view d) {
        if (d.size() < 20) bad("GLB header", "the file is too short for a GLB header and a JSON chunk");
        const std::uint32_t version = u32(d, 4), length = u32(d, 8);
        if (version != 2) bad("GLB header", "GLB version " + std::to_string(version) + " (only version 2, glTF 2.0, is read)");
        if (length != d.size())
            bad("GLB header", "the header gives a length of " + std::to_string(length) + " bytes but the file has " +
                                  std::to_string(d.size()) + (length > d.size() ? " (truncated?)" : ""));
        const std::uint32_t jsonLength = u32(d, 12), jsonType = u32(d, 16);
        if (jsonType != 0x4E4F534Au) bad("GLB chunk 0", "the first chunk is not the JSON chunk");
        if (jsonLength == 0 || jsonLength > d.size() - 20)
            bad("GLB chunk 0", "the JSON chunk's length " + std::to_string(jsonLength) + " does not fit in the " +
                                   std::to_string(d.size()) + "-byte file");
        std::size_t pos = 20 + static_cast<std::size_t>(jsonLength);
        const std::string_view text = d.substr(20, jsonLength);
        while (pos % 4 != 0 && pos < d.size()) ++pos;   // chunks are 4-byte aligned
        std::size_t chunk = 1;
        while (pos < d.size()) {
            const std::string where = "GLB chunk " + std::to_string(chunk);
            if (d.size() - pos < 8) bad(where, "the file ends inside a chunk header (truncated?)");
            const std::uint32_t n = u32(d, pos), type = u32(d, pos + 4);
            if (n > d.size() - pos - 8)
                bad(where, "the chunk's length " + std::to_string(n) + " runs past the end of the file (truncated?)");
            if (type == 0x004E4942u) {
                if (chunk != 1) bad(where, "a BIN chunk after other chunks (it must follow the JSON chunk)");
                bin_ = d.substr(pos + 8, n);
            }
            pos += 8 + static_cast<std::size_t>(n);
            while (pos % 4 != 0 && pos < d.size()) ++pos;
            ++chunk;
        }
        return text;
    }

    // ---- helpers over the JSON ----

    // The array `key` of `obj` (empty when absent), at most kMaxGltfArrayEntries long.
    const json& array(const json& obj, const char* key, const std::string& where) const {
        static const json kEmpty = json::array();
        const auto it = obj.find(key);
        if (it == obj.end()) return kEmpty;
        if (!it->is_array()) bad(where, "must be an array");
        if (it->size() > asset_limits::kMaxGltfArrayEntries)
            bad(where, "has " + std::to_string(it->size()) + " entries, more than the " +
                           std::to_string(asset_limits::kMaxGltfArrayEntries) + " Glint reads");
        return *it;
    }
    const json& top(const char* key) const { return array(root_, key, key); }

    static std::string at(const std::string& path, std::size_t i) { return path + "[" + std::to_string(i) + "]"; }
    static std::string dot(const std::string& path, const char* key) { return path + "." + key; }

    void needObject(const json& v, const std::string& where) const {
        if (!v.is_object()) bad(where, "must be an object");
    }

    // An optional non-negative integer member (default `fallback`), at most `max`.
    std::optional<std::int64_t> integer(const json& obj, const char* key, const std::string& where,
                                        std::int64_t min = 0, std::int64_t max = INT64_MAX) const {
        const auto it = obj.find(key);
        if (it == obj.end()) return std::nullopt;
        if (!it->is_number_integer() && !it->is_number_unsigned()) bad(dot(where, key), "must be an integer");
        if (it->is_number_unsigned() && it->get<std::uint64_t>() > static_cast<std::uint64_t>(INT64_MAX))
            bad(dot(where, key), "is out of range");
        const auto v = it->get<std::int64_t>();
        if (v < min || v > max)
            bad(dot(where, key), "is " + std::to_string(v) + ", outside " + std::to_string(min) + ".." + std::to_string(max));
        return v;
    }
    std::int64_t required(const json& obj, const char* key, const std::string& where, std::int64_t min = 0,
                          std::int64_t max = INT64_MAX) const {
        const auto v = integer(obj, key, where, min, max);
        if (!v) bad(where, std::string("has no '") + key + "'");
        return *v;
    }

    // An optional index into the top-level array `target`.
    std::optional<std::size_t> index(const json& obj, const char* key, const std::string& where, const char* target) const {
        const auto n = static_cast<std::int64_t>(top(target).size());
        const auto it = obj.find(key);
        if (it == obj.end()) return std::nullopt;
        if (!it->is_number_integer() && !it->is_number_unsigned()) bad(dot(where, key), std::string("must be an index into ") + target);
        const auto v = it->is_number_unsigned() ? static_cast<std::int64_t>(std::min<std::uint64_t>(it->get<std::uint64_t>(), INT64_MAX))
                                                : it->get<std::int64_t>();
        if (v < 0 || v >= n)
            bad(dot(where, key), "refers to " + std::string(target) + "[" + std::to_string(v) + "] but the file has " +
                                     std::to_string(n) + " (index out of range)");
        return static_cast<std::size_t>(v);
    }
    std::size_t requiredIndex(const json& obj, const char* key, const std::string& where, const char* target) const {
        const auto v = index(obj, key, where, target);
        if (!v) bad(where, std::string("has no '") + key + "'");
        return *v;
    }
    std::size_t indexValue(const json& v, const std::string& where, const char* target) const {
        const auto n = static_cast<std::int64_t>(top(target).size());
        if (!v.is_number_integer() && !v.is_number_unsigned()) bad(where, std::string("must be an index into ") + target);
        const std::int64_t i = v.is_number_unsigned() ? static_cast<std::int64_t>(std::min<std::uint64_t>(v.get<std::uint64_t>(), INT64_MAX))
                                                      : v.get<std::int64_t>();
        if (i < 0 || i >= n)
            bad(where, "refers to " + std::string(target) + "[" + std::to_string(i) + "] but the file has " +
                           std::to_string(n) + " (index out of range)");
        return static_cast<std::size_t>(i);
    }

    void numbers(const json& obj, const char* key, const std::string& where, std::size_t count) const {
        const auto it = obj.find(key);
        if (it == obj.end()) return;
        if (!it->is_array() || it->size() != count ||
            !std::all_of(it->begin(), it->end(), [](const json& x) { return x.is_number(); }))
            bad(dot(where, key), "must be an array of " + std::to_string(count) + " numbers");
    }

    // ---- asset ----

    void checkAsset() const {
        const auto it = root_.find("asset");
        if (it == root_.end() || !it->is_object()) bad("asset", "missing: not a glTF 2.0 file");
        const auto v = it->find("version");
        if (v == it->end() || !v->is_string()) bad("asset.version", "missing");
        const std::string version = v->get<std::string>();
        if (!startsWith(version, "2.")) bad("asset.version", "is \"" + version.substr(0, 16) + "\": only glTF 2.0 is read");
    }

    // ---- data URIs ----

    // The payload of a base64 data URI (decoded size checked against `need`), or nothing
    // when `uri` is not a data URI.
    std::optional<std::string> dataUri(const std::string& uri, const std::string& where, bool decode) const {
        if (!startsWith(uri, "data:")) return std::nullopt;
        const auto comma = uri.find(',');
        if (comma == std::string::npos) bad(where, "a data URI without ','");
        const std::string_view meta = std::string_view(uri).substr(5, comma - 5);
        if (meta.size() < 7 || meta.substr(meta.size() - 7) != ";base64")
            bad(where, "a data URI that is not base64 (only ';base64' data URIs are read)");
        const std::string_view payload = std::string_view(uri).substr(comma + 1);
        static const auto value = [](char c) -> int {
            if (c >= 'A' && c <= 'Z') return c - 'A';
            if (c >= 'a' && c <= 'z') return c - 'a' + 26;
            if (c >= '0' && c <= '9') return c - '0' + 52;
            if (c == '+') return 62;
            if (c == '/') return 63;
            return -1;
        };
        std::size_t n = payload.size();
        while (n > 0 && payload[n - 1] == '=') --n;
        if (payload.size() - n > 2 || payload.size() % 4 != 0)
            bad(where, "the data URI's base64 payload has a bad length (" + std::to_string(payload.size()) + " characters)");
        for (std::size_t i = 0; i < n; ++i)
            if (value(payload[i]) < 0) bad(where, "the data URI has a character that is not base64 at offset " + std::to_string(comma + 1 + i));
        std::string out;
        if (!decode) {
            out.resize(n * 3 / 4);   // only its size is used
            return out;
        }
        out.reserve(n * 3 / 4);
        std::uint32_t acc = 0;
        int bits = 0;
        for (std::size_t i = 0; i < n; ++i) {
            acc = (acc << 6) | static_cast<std::uint32_t>(value(payload[i]));
            bits += 6;
            if (bits >= 8) {
                bits -= 8;
                out.push_back(static_cast<char>((acc >> bits) & 0xFFu));
            }
        }
        return out;
    }

    static std::string percentDecoded(const std::string& uri) {
        std::string out;
        for (std::size_t i = 0; i < uri.size(); ++i) {
            const auto hex = [](char c) -> int {
                if (c >= '0' && c <= '9') return c - '0';
                if (c >= 'a' && c <= 'f') return c - 'a' + 10;
                if (c >= 'A' && c <= 'F') return c - 'A' + 10;
                return -1;
            };
            if (uri[i] == '%' && i + 2 < uri.size() && hex(uri[i + 1]) >= 0 && hex(uri[i + 2]) >= 0) {
                out.push_back(static_cast<char>(hex(uri[i + 1]) * 16 + hex(uri[i + 2])));
                i += 2;
            } else {
                out.push_back(uri[i]);
            }
        }
        return out;
    }

    // ---- buffers ----

    void buffers() {
        const json& all = top("buffers");
        for (std::size_t i = 0; i < all.size(); ++i) {
            const std::string where = at("buffers", i);
            const json& b = all[i];
            needObject(b, where);
            const auto length = static_cast<std::uint64_t>(required(b, "byteLength", where, 1));
            std::string source;
            const auto uri = b.find("uri");
            if (uri == b.end()) {
                if (i != 0 || !bin_) bad(where, "has no 'uri' and is not the GLB's BIN chunk");
                if (length > bin_->size())
                    bad(dot(where, "byteLength"), "is " + std::to_string(length) + " but the GLB's BIN chunk has " +
                                                      std::to_string(bin_->size()) + " bytes");
            } else {
                if (!uri->is_string()) bad(dot(where, "uri"), "must be a string");
                const std::string u = uri->get<std::string>();
                if (const auto payload = dataUri(u, dot(where, "uri"), false)) {
                    if (length > payload->size())
                        bad(dot(where, "byteLength"), "is " + std::to_string(length) + " but its data URI holds " +
                                                          std::to_string(payload->size()) + " bytes");
                    source = "data";
                } else {
                    const fs::path p = resolveAssetReference(file_, percentDecoded(u), access_, dot(where, "uri"));
                    const std::uintmax_t have = checkedAssetFileSize(p);
                    if (length > have)
                        bad(dot(where, "byteLength"), "is " + std::to_string(length) + " but " + p.filename().string() +
                                                          " has " + std::to_string(have) + " bytes");
                    source = p.string();
                }
            }
            bufferLength_.push_back(length);
            bufferSource_.push_back(source);
        }
        bufferData_.resize(bufferLength_.size());
        bufferLoaded_.assign(bufferLength_.size(), false);
    }

    // The bytes of buffer `i` (loaded once).
    std::string_view bufferBytes(std::size_t i) {
        if (bufferSource_[i].empty()) return *bin_;
        if (!bufferLoaded_[i]) {
            const json& b = top("buffers")[i];
            if (bufferSource_[i] == "data") bufferData_[i] = *dataUri(b["uri"].get<std::string>(), "", true);
            else bufferData_[i] = readAll(bufferSource_[i], std::min<std::uint64_t>(bufferLength_[i], fs::file_size(bufferSource_[i])));
            bufferLoaded_[i] = true;
        }
        return bufferData_[i];
    }

    void bufferViews() {
        const json& all = top("bufferViews");
        for (std::size_t i = 0; i < all.size(); ++i) {
            const std::string where = at("bufferViews", i);
            const json& v = all[i];
            needObject(v, where);
            BufferView view;
            view.buffer = requiredIndex(v, "buffer", where, "buffers");
            view.byteOffset = static_cast<std::uint64_t>(integer(v, "byteOffset", where).value_or(0));
            view.byteLength = static_cast<std::uint64_t>(required(v, "byteLength", where, 1));
            view.byteStride = static_cast<std::uint64_t>(integer(v, "byteStride", where, 4, 252).value_or(0));
            const std::uint64_t have = bufferLength_[view.buffer];
            if (view.byteOffset > have || view.byteLength > have - view.byteOffset)
                bad(where, "bytes " + std::to_string(view.byteOffset) + ".." + std::to_string(view.byteOffset + view.byteLength) +
                               " run past the end of buffers[" + std::to_string(view.buffer) + "] (" + std::to_string(have) +
                               " bytes)");
            views_.push_back(view);
        }
    }

    // ---- accessors ----

    // `count` elements of `elementSize` bytes at `offset` of view `v` (with the view's
    // stride, if any) fit inside it.
    void fits(std::size_t v, std::uint64_t offset, std::uint64_t count, std::size_t elementSize, bool strided,
              const std::string& where) const {
        const BufferView& view = views_[v];
        const std::uint64_t stride = strided && view.byteStride != 0 ? view.byteStride : elementSize;
        if (strided && view.byteStride != 0 && view.byteStride < elementSize)
            bad(where, "its elements (" + std::to_string(elementSize) + " bytes) are larger than the byteStride " +
                           std::to_string(view.byteStride) + " of bufferViews[" + std::to_string(v) + "]");
        // offset + stride * (count - 1) + elementSize <= byteLength, without overflow.
        if (offset > view.byteLength || elementSize > view.byteLength - offset ||
            (count > 1 && (count - 1) > (view.byteLength - offset - elementSize) / stride))
            bad(where, std::to_string(count) + " elements of " + std::to_string(elementSize) + " bytes from byte " +
                           std::to_string(offset) + " do not fit in bufferViews[" + std::to_string(v) + "] (" +
                           std::to_string(view.byteLength) + " bytes)");
    }

    void accessors() {
        const json& all = top("accessors");
        for (std::size_t i = 0; i < all.size(); ++i) {
            const std::string where = at("accessors", i);
            const json& a = all[i];
            needObject(a, where);
            Accessor acc;
            acc.componentType = required(a, "componentType", where);
            const std::size_t cs = componentSize(acc.componentType);
            if (cs == 0) bad(dot(where, "componentType"), "is " + std::to_string(acc.componentType) + ", not a glTF component type");
            const auto type = a.find("type");
            if (type == a.end() || !type->is_string() || componentCount(type->get<std::string>()) == 0)
                bad(dot(where, "type"), "must be SCALAR, VEC2, VEC3, VEC4, MAT2, MAT3 or MAT4");
            acc.type = type->get<std::string>();
            acc.elementSize = cs * componentCount(acc.type);
            acc.count = required(a, "count", where, 1, UINT32_MAX);
            acc.byteOffset = static_cast<std::uint64_t>(integer(a, "byteOffset", where).value_or(0));
            acc.bufferView = index(a, "bufferView", where, "bufferViews");
            numbers(a, "min", where, componentCount(acc.type));
            numbers(a, "max", where, componentCount(acc.type));
            if (acc.bufferView) {
                if (acc.byteOffset % cs != 0) bad(dot(where, "byteOffset"), "is not a multiple of the component size");
                fits(*acc.bufferView, acc.byteOffset, static_cast<std::uint64_t>(acc.count), acc.elementSize, true, where);
            } else {
                if (acc.byteOffset != 0) bad(dot(where, "byteOffset"), "is set but the accessor has no bufferView");
                unbackedBytes_ += static_cast<std::uint64_t>(acc.count) * acc.elementSize;
                if (unbackedBytes_ > asset_limits::kMaxUnbackedAccessorBytes)
                    bad(where, "accessors without a bufferView announce more than " +
                                   std::to_string(asset_limits::kMaxUnbackedAccessorBytes >> 20) +
                                   " MiB of zeros in all (count " + std::to_string(acc.count) + ")");
            }
            accessors_.push_back(acc);
            if (const auto sparse = a.find("sparse"); sparse != a.end()) checkSparse(*sparse, acc, dot(where, "sparse"));
        }
    }

    void checkSparse(const json& s, const Accessor& acc, const std::string& where) {
        needObject(s, where);
        const std::int64_t count = required(s, "count", where, 1);
        if (count > acc.count)
            bad(dot(where, "count"), "is " + std::to_string(count) + " but the accessor has only " +
                                         std::to_string(acc.count) + " elements");
        const auto ind = s.find("indices");
        const auto val = s.find("values");
        if (ind == s.end() || val == s.end()) bad(where, "needs 'indices' and 'values'");
        const std::string iw = dot(where, "indices"), vw = dot(where, "values");
        needObject(*ind, iw);
        needObject(*val, vw);
        const std::size_t iv = requiredIndex(*ind, "bufferView", iw, "bufferViews");
        const auto iOffset = static_cast<std::uint64_t>(integer(*ind, "byteOffset", iw).value_or(0));
        const std::int64_t iType = required(*ind, "componentType", iw);
        if (iType != 5121 && iType != 5123 && iType != 5125)
            bad(dot(iw, "componentType"), "must be an unsigned byte, short or int type (5121, 5123, 5125)");
        const std::size_t isz = componentSize(iType);
        fits(iv, iOffset, static_cast<std::uint64_t>(count), isz, false, iw);
        const std::size_t vv = requiredIndex(*val, "bufferView", vw, "bufferViews");
        const auto vOffset = static_cast<std::uint64_t>(integer(*val, "byteOffset", vw).value_or(0));
        fits(vv, vOffset, static_cast<std::uint64_t>(count), acc.elementSize, false, vw);
        // Every index names an element of the accessor (Assimp writes the value there).
        const std::string_view bytes = viewBytes(iv);
        std::uint64_t previous = 0;
        for (std::int64_t k = 0; k < count; ++k) {
            const std::uint64_t idx = readUnsigned(bytes, iOffset + static_cast<std::uint64_t>(k) * isz, isz);
            if (idx >= static_cast<std::uint64_t>(acc.count))
                bad(iw, "index " + std::to_string(k) + " is " + std::to_string(idx) + " but the accessor has " +
                            std::to_string(acc.count) + " elements");
            if (k > 0 && idx <= previous) bad(iw, "the indices must increase (index " + std::to_string(k) + ")");
            previous = idx;
        }
    }

    std::string_view viewBytes(std::size_t v) {
        const BufferView& view = views_[v];
        const std::string_view b = bufferBytes(view.buffer);
        if (view.byteOffset + view.byteLength > b.size()) bad(at("bufferViews", v), "its buffer has fewer bytes than announced");
        return b.substr(static_cast<std::size_t>(view.byteOffset), static_cast<std::size_t>(view.byteLength));
    }

    static std::uint64_t readUnsigned(std::string_view bytes, std::uint64_t at, std::size_t size) {
        std::uint64_t v = 0;
        for (std::size_t k = 0; k < size; ++k)
            v |= static_cast<std::uint64_t>(static_cast<unsigned char>(bytes[static_cast<std::size_t>(at) + k])) << (8 * k);
        return v;
    }

    // The accessor `i` is of one of `types` and one of `components` (empty = any).
    void accessorIs(std::size_t i, std::initializer_list<const char*> types, std::initializer_list<std::int64_t> components,
                    const std::string& where) const {
        const Accessor& a = accessors_[i];
        const bool typeOk = std::any_of(types.begin(), types.end(), [&](const char* t) { return a.type == t; });
        const bool compOk = components.size() == 0 ||
                            std::find(components.begin(), components.end(), a.componentType) != components.end();
        if (!typeOk || !compOk) {
            std::string expected;
            for (const char* t : types) expected += (expected.empty() ? "" : " or ") + std::string(t);
            bad(where, "accessors[" + std::to_string(i) + "] is " + a.type + " of component type " +
                           std::to_string(a.componentType) + "; expected " + expected);
        }
    }

    // ---- images, textures, materials ----

    void images() {
        const json& all = top("images");
        for (std::size_t i = 0; i < all.size(); ++i) {
            const std::string where = at("images", i);
            const json& img = all[i];
            needObject(img, where);
            index(img, "bufferView", where, "bufferViews");
            if (const auto uri = img.find("uri"); uri != img.end()) {
                if (!uri->is_string()) bad(dot(where, "uri"), "must be a string");
                const std::string u = uri->get<std::string>();
                if (!dataUri(u, dot(where, "uri"), false)) {
                    const fs::path p = resolveAssetReference(file_, percentDecoded(u), access_, dot(where, "uri"));
                    (void)checkedAssetFileSize(p);
                }
            }
        }
    }

    void textures() const {
        const json& all = top("textures");
        for (std::size_t i = 0; i < all.size(); ++i) {
            const std::string where = at("textures", i);
            needObject(all[i], where);
            index(all[i], "source", where, "images");
            index(all[i], "sampler", where, "samplers");
        }
    }

    void textureRef(const json& obj, const char* key, const std::string& where) const {
        const auto it = obj.find(key);
        if (it == obj.end()) return;
        needObject(*it, dot(where, key));
        requiredIndex(*it, "index", dot(where, key), "textures");
        integer(*it, "texCoord", dot(where, key), 0, 31);
    }

    void materials() const {
        const json& all = top("materials");
        for (std::size_t i = 0; i < all.size(); ++i) {
            const std::string where = at("materials", i);
            const json& m = all[i];
            needObject(m, where);
            if (const auto pbr = m.find("pbrMetallicRoughness"); pbr != m.end()) {
                const std::string pw = dot(where, "pbrMetallicRoughness");
                needObject(*pbr, pw);
                textureRef(*pbr, "baseColorTexture", pw);
                textureRef(*pbr, "metallicRoughnessTexture", pw);
                numbers(*pbr, "baseColorFactor", pw, 4);
            }
            for (const char* key : {"normalTexture", "occlusionTexture", "emissiveTexture"}) textureRef(m, key, where);
            numbers(m, "emissiveFactor", where, 3);
        }
    }

    // ---- meshes ----

    std::vector<std::size_t> meshVertexCount_;   // per mesh, the largest POSITION count of its primitives

    void meshes() {
        const json& all = top("meshes");
        for (std::size_t i = 0; i < all.size(); ++i) {
            const std::string where = at("meshes", i);
            const json& m = all[i];
            needObject(m, where);
            const json& prims = array(m, "primitives", dot(where, "primitives"));
            if (prims.empty()) bad(dot(where, "primitives"), "must list at least one primitive");
            for (std::size_t p = 0; p < prims.size(); ++p) primitive(prims[p], at(dot(where, "primitives"), p));
        }
    }

    void primitive(const json& prim, const std::string& where) {
        needObject(prim, where);
        const auto attrs = prim.find("attributes");
        if (attrs == prim.end() || !attrs->is_object()) bad(dot(where, "attributes"), "must be an object");
        const std::string aw = dot(where, "attributes");
        std::optional<std::int64_t> vertices;
        if (attrs->contains("POSITION")) {
            const std::size_t pos = requiredIndex(*attrs, "POSITION", aw, "accessors");
            accessorIs(pos, {"VEC3"}, {5126}, dot(aw, "POSITION"));
            vertices = accessors_[pos].count;
        }
        for (const auto& [name, value] : attrs->items()) {
            const std::string w = aw + "." + name;
            const std::size_t a = indexValue(value, w, "accessors");
            if (name == "NORMAL") accessorIs(a, {"VEC3"}, {5126}, w);
            else if (name == "TANGENT") accessorIs(a, {"VEC4"}, {5126}, w);
            else if (startsWith(name, "TEXCOORD_")) accessorIs(a, {"VEC2"}, {5126, 5121, 5123}, w);
            else if (startsWith(name, "COLOR_")) accessorIs(a, {"VEC3", "VEC4"}, {5126, 5121, 5123}, w);
            else if (startsWith(name, "JOINTS_")) accessorIs(a, {"VEC4"}, {5121, 5123}, w);
            else if (startsWith(name, "WEIGHTS_")) accessorIs(a, {"VEC4"}, {5126, 5121, 5123}, w);
            if (vertices && accessors_[a].count != *vertices)
                bad(w, "has " + std::to_string(accessors_[a].count) + " elements but POSITION has " +
                           std::to_string(*vertices) + " (all attributes of a primitive have the same count)");
        }
        integer(prim, "mode", where, 0, 6);
        index(prim, "material", where, "materials");
        if (const auto ind = index(prim, "indices", where, "accessors")) {
            accessorIs(*ind, {"SCALAR"}, {5121, 5123, 5125}, dot(where, "indices"));
            if (vertices) checkIndexValues(*ind, static_cast<std::uint64_t>(*vertices), dot(where, "indices"));
        }
        const json& targets = array(prim, "targets", dot(where, "targets"));
        for (std::size_t t = 0; t < targets.size(); ++t) {
            const std::string tw = at(dot(where, "targets"), t);
            needObject(targets[t], tw);
            for (const auto& [name, value] : targets[t].items()) {
                const std::string w = tw + "." + name;
                const std::size_t a = indexValue(value, w, "accessors");
                if (name == "POSITION" || name == "NORMAL" || name == "TANGENT")
                    accessorIs(a, {"VEC3"}, {5126, 5120, 5122}, w);
                if (vertices && accessors_[a].count != *vertices)
                    bad(w, "has " + std::to_string(accessors_[a].count) + " elements but POSITION has " +
                               std::to_string(*vertices));
            }
        }
    }

    // Every index value (where the accessor has data) is below `vertices`.
    void checkIndexValues(std::size_t i, std::uint64_t vertices, const std::string& where) {
        const Accessor& a = accessors_[i];
        if (!a.bufferView) return;   // all zeros (or sparse, checked against its own count)
        const std::string_view bytes = viewBytes(*a.bufferView);
        const std::uint64_t stride = views_[*a.bufferView].byteStride != 0 ? views_[*a.bufferView].byteStride : a.elementSize;
        for (std::int64_t k = 0; k < a.count; ++k) {
            const std::uint64_t v = readUnsigned(bytes, a.byteOffset + static_cast<std::uint64_t>(k) * stride, a.elementSize);
            if (v >= vertices)
                bad(where, "index " + std::to_string(k) + " of accessors[" + std::to_string(i) + "] is " + std::to_string(v) +
                               " but the primitive has " + std::to_string(vertices) + " vertices");
        }
    }

    // ---- nodes and scenes ----

    void nodes() const {
        const json& all = top("nodes");
        const std::size_t n = all.size();
        constexpr std::size_t kNone = SIZE_MAX;
        std::vector<std::size_t> parent(n, kNone);
        for (std::size_t i = 0; i < n; ++i) {
            const std::string where = at("nodes", i);
            const json& node = all[i];
            needObject(node, where);
            index(node, "mesh", where, "meshes");
            index(node, "camera", where, "cameras");
            index(node, "skin", where, "skins");
            numbers(node, "matrix", where, 16);
            numbers(node, "translation", where, 3);
            numbers(node, "rotation", where, 4);
            numbers(node, "scale", where, 3);
            const json& children = array(node, "children", dot(where, "children"));
            for (std::size_t c = 0; c < children.size(); ++c) {
                const std::string cw = at(dot(where, "children"), c);
                const std::size_t child = indexValue(children[c], cw, "nodes");
                if (child == i) bad(cw, "a node cannot be its own child");
                if (parent[child] != kNone)
                    bad(cw, "nodes[" + std::to_string(child) + "] already has the parent nodes[" +
                                std::to_string(parent[child]) + "] (a node has at most one parent)");
                parent[child] = i;
            }
            if (const auto ext = node.find("extensions"); ext != node.end() && ext->is_object()) {
                if (const auto l = ext->find("KHR_lights_punctual"); l != ext->end()) {
                    needObject(*l, dot(where, "extensions.KHR_lights_punctual"));
                    const auto li = l->find("light");
                    const std::size_t lights = lightCount();
                    if (li != l->end() &&
                        (!li->is_number_integer() || li->get<std::int64_t>() < 0 ||
                         static_cast<std::size_t>(li->get<std::int64_t>()) >= lights))
                        bad(dot(where, "extensions.KHR_lights_punctual.light"),
                            "is not an index into the file's " + std::to_string(lights) + " lights");
                }
            }
        }
        // Depth of every node: walk up to a node of known depth, then fill in on the way back.
        std::vector<std::size_t> depth(n, 0);
        std::vector<bool> known(n, false);
        std::vector<std::size_t> chain;
        for (std::size_t i = 0; i < n; ++i) {
            chain.clear();
            std::size_t k = i;
            while (k != kNone && !known[k]) {
                chain.push_back(k);
                if (chain.size() > n) bad(at("nodes", i), "the node hierarchy has a cycle through this node" + jointOf(i));
                k = parent[k];
            }
            std::size_t d = k == kNone ? 0 : depth[k] + 1;
            for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
                depth[*it] = d++;
                known[*it] = true;
                if (depth[*it] >= asset_limits::kMaxNodeDepth)
                    bad(at("nodes", *it), "the node hierarchy is deeper than " + std::to_string(asset_limits::kMaxNodeDepth) +
                                              " levels here");
            }
        }
    }

    // " (a joint of skins[k])" when node `n` is one, for messages about the hierarchy.
    std::string jointOf(std::size_t n) const {
        const json& skinsJson = top("skins");
        for (std::size_t s = 0; s < skinsJson.size(); ++s) {
            if (!skinsJson[s].is_object()) continue;
            const auto joints = skinsJson[s].find("joints");
            if (joints == skinsJson[s].end() || !joints->is_array()) continue;
            for (std::size_t j = 0; j < joints->size(); ++j)
                if ((*joints)[j].is_number_unsigned() && (*joints)[j].get<std::size_t>() == n)
                    return " (a joint of skins[" + std::to_string(s) + "], joints[" + std::to_string(j) + "]: the skin's joints form a cycle)";
        }
        return {};
    }

    void scenes() const {
        const json& all = top("scenes");
        for (std::size_t i = 0; i < all.size(); ++i) {
            const std::string where = at("scenes", i);
            needObject(all[i], where);
            const json& roots = array(all[i], "nodes", dot(where, "nodes"));
            for (std::size_t r = 0; r < roots.size(); ++r) indexValue(roots[r], at(dot(where, "nodes"), r), "nodes");
        }
        index(root_, "scene", "", "scenes");
    }

    void skins() const {
        const json& all = top("skins");
        for (std::size_t i = 0; i < all.size(); ++i) {
            const std::string where = at("skins", i);
            const json& s = all[i];
            needObject(s, where);
            const json& joints = array(s, "joints", dot(where, "joints"));
            if (joints.empty()) bad(dot(where, "joints"), "must list at least one joint");
            for (std::size_t j = 0; j < joints.size(); ++j) indexValue(joints[j], at(dot(where, "joints"), j), "nodes");
            index(s, "skeleton", where, "nodes");
            if (const auto ibm = index(s, "inverseBindMatrices", where, "accessors")) {
                accessorIs(*ibm, {"MAT4"}, {5126}, dot(where, "inverseBindMatrices"));
                if (static_cast<std::size_t>(accessors_[*ibm].count) < joints.size())
                    bad(dot(where, "inverseBindMatrices"), "has " + std::to_string(accessors_[*ibm].count) +
                                                               " matrices for " + std::to_string(joints.size()) + " joints");
            }
        }
    }

    void animations() const {
        const json& all = top("animations");
        for (std::size_t i = 0; i < all.size(); ++i) {
            const std::string where = at("animations", i);
            const json& a = all[i];
            needObject(a, where);
            const json& samplers = array(a, "samplers", dot(where, "samplers"));
            for (std::size_t s = 0; s < samplers.size(); ++s) {
                const std::string sw = at(dot(where, "samplers"), s);
                needObject(samplers[s], sw);
                const std::size_t in = requiredIndex(samplers[s], "input", sw, "accessors");
                requiredIndex(samplers[s], "output", sw, "accessors");
                accessorIs(in, {"SCALAR"}, {5126}, dot(sw, "input"));
                if (const auto interp = samplers[s].find("interpolation"); interp != samplers[s].end()) {
                    if (!interp->is_string() ||
                        (*interp != "LINEAR" && *interp != "STEP" && *interp != "CUBICSPLINE"))
                        bad(dot(sw, "interpolation"), "must be LINEAR, STEP or CUBICSPLINE");
                }
            }
            const json& channels = array(a, "channels", dot(where, "channels"));
            for (std::size_t c = 0; c < channels.size(); ++c) {
                const std::string cw = at(dot(where, "channels"), c);
                const json& ch = channels[c];
                needObject(ch, cw);
                const auto s = required(ch, "sampler", cw);
                if (static_cast<std::size_t>(s) >= samplers.size())
                    bad(dot(cw, "sampler"), "refers to sampler " + std::to_string(s) + " but the animation has " +
                                                std::to_string(samplers.size()));
                const auto target = ch.find("target");
                if (target == ch.end() || !target->is_object()) bad(dot(cw, "target"), "must be an object");
                index(*target, "node", dot(cw, "target"), "nodes");
                const auto path = target->find("path");
                if (path == target->end() || !path->is_string()) bad(dot(cw, "target.path"), "must be a string");
                const json& sampler = samplers[static_cast<std::size_t>(s)];
                const Accessor& in = accessors_[sampler["input"].get<std::size_t>()];
                const std::size_t out = sampler["output"].get<std::size_t>();
                const bool cubic = sampler.value("interpolation", std::string("LINEAR")) == "CUBICSPLINE";
                const std::string p = path->get<std::string>();
                const std::string ow = dot(at(dot(where, "samplers"), static_cast<std::size_t>(s)), "output");
                if (p == "translation" || p == "scale") accessorIs(out, {"VEC3"}, {5126}, ow);
                else if (p == "rotation") accessorIs(out, {"VEC4"}, {5126, 5120, 5121, 5122, 5123}, ow);
                else if (p == "weights") accessorIs(out, {"SCALAR"}, {5126, 5120, 5121, 5122, 5123}, ow);
                else bad(dot(cw, "target.path"), "must be translation, rotation, scale or weights");
                const std::int64_t need = in.count * (cubic ? 3 : 1);
                if (accessors_[out].count < need)
                    bad(ow, "has " + std::to_string(accessors_[out].count) + " values for " + std::to_string(in.count) +
                                " keys (" + std::to_string(need) + " needed)");
            }
        }
    }

    // ---- the values of skins and morph targets ----

    // The accessor's elements as numbers (count x components, row by row): the view's data
    // with its stride, normalized integers mapped to [0, 1] / [-1, 1], sparse values put in.
    std::vector<double> values(std::size_t i) {
        const Accessor& a = accessors_[i];
        const std::size_t comps = componentCount(a.type), cs = componentSize(a.componentType);
        const json& aj = top("accessors")[i];
        const bool normalized = aj.value("normalized", false);
        const auto decode = [&](std::string_view bytes, std::uint64_t at) {
            const std::uint64_t raw = readUnsigned(bytes, at, cs);
            switch (a.componentType) {
                case 5126: {
                    float f = 0.0f;
                    const auto bits = static_cast<std::uint32_t>(raw);
                    std::memcpy(&f, &bits, sizeof f);
                    return static_cast<double>(f);
                }
                case 5120: { const auto v = static_cast<double>(static_cast<std::int8_t>(raw)); return normalized ? std::max(v / 127.0, -1.0) : v; }
                case 5122: { const auto v = static_cast<double>(static_cast<std::int16_t>(raw)); return normalized ? std::max(v / 32767.0, -1.0) : v; }
                case 5121: return normalized ? static_cast<double>(raw) / 255.0 : static_cast<double>(raw);
                case 5123: return normalized ? static_cast<double>(raw) / 65535.0 : static_cast<double>(raw);
                default: return normalized ? static_cast<double>(raw) / 4294967295.0 : static_cast<double>(raw);
            }
        };
        const auto count = static_cast<std::size_t>(a.count);
        std::vector<double> out(count * comps, 0.0);
        if (a.bufferView) {
            const std::string_view bytes = viewBytes(*a.bufferView);
            const std::uint64_t stride = views_[*a.bufferView].byteStride != 0 ? views_[*a.bufferView].byteStride : a.elementSize;
            for (std::size_t k = 0; k < count; ++k)
                for (std::size_t c = 0; c < comps; ++c)
                    out[k * comps + c] = decode(bytes, a.byteOffset + k * stride + c * cs);
        }
        if (const auto sparse = aj.find("sparse"); sparse != aj.end()) {
            const json& ind = (*sparse)["indices"];
            const json& val = (*sparse)["values"];
            const auto n = sparse->at("count").get<std::uint64_t>();
            const std::size_t isz = componentSize(ind.at("componentType").get<std::int64_t>());
            const std::string_view ib = viewBytes(ind.at("bufferView").get<std::size_t>());
            const std::string_view vb = viewBytes(val.at("bufferView").get<std::size_t>());
            const std::uint64_t io = ind.value("byteOffset", std::uint64_t{0}), vo = val.value("byteOffset", std::uint64_t{0});
            for (std::uint64_t k = 0; k < n; ++k) {
                const auto idx = static_cast<std::size_t>(readUnsigned(ib, io + k * isz, isz));
                for (std::size_t c = 0; c < comps; ++c) out[idx * comps + c] = decode(vb, vo + k * a.elementSize + c * cs);
            }
        }
        return out;
    }

    // The nodes reachable from the scene Assimp imports (root.scene, else scenes[0]).
    std::vector<bool> inScene() const {
        const json& nodesJson = top("nodes");
        std::vector<bool> reached(nodesJson.size(), false);
        const json& sc = top("scenes");
        if (sc.empty()) return std::vector<bool>(nodesJson.size(), true);
        const std::size_t which = root_.contains("scene") ? root_["scene"].get<std::size_t>() : 0;
        std::vector<std::size_t> stack;
        if (const auto roots = sc[which].find("nodes"); roots != sc[which].end())
            for (const json& r : *roots) stack.push_back(r.get<std::size_t>());
        while (!stack.empty()) {
            const std::size_t n = stack.back();
            stack.pop_back();
            if (reached[n]) continue;
            reached[n] = true;
            if (const auto ch = nodesJson[n].find("children"); ch != nodesJson[n].end())
                for (const json& c : *ch) stack.push_back(c.get<std::size_t>());
        }
        return reached;
    }

    static std::string nodeLabel(const json& nodesJson, std::size_t n) {
        std::string label = "nodes[" + std::to_string(n) + "]";
        if (const auto name = nodesJson[n].find("name"); name != nodesJson[n].end() && name->is_string())
            label += " " + quotedForMessage(name->get<std::string>(), 60);
        return label;
    }

    // Skins: joints in the scene, inverse bind matrices finite, affine and invertible;
    // every vertex of a skinned primitive: joint indices inside the skin, weights finite,
    // not negative, and not all 0.
    void skinValues() {
        const json& nodesJson = top("nodes");
        const json& skinsJson = top("skins");
        const json& meshesJson = top("meshes");
        if (skinsJson.empty()) return;
        const std::vector<bool> reached = inScene();
        for (std::size_t s = 0; s < skinsJson.size(); ++s) {
            const std::string where = at("skins", s);
            const json& joints = skinsJson[s]["joints"];
            for (std::size_t j = 0; j < joints.size(); ++j) {
                const auto n = joints[j].get<std::size_t>();
                if (!reached[n])
                    bad(at(dot(where, "joints"), j), nodeLabel(nodesJson, n) +
                                                         " is not in the scene (no path to it from the scene's root nodes)");
            }
            const auto ibm = skinsJson[s].find("inverseBindMatrices");
            if (ibm == skinsJson[s].end()) continue;   // identity matrices (glTF's default)
            const std::vector<double> m = values(ibm->get<std::size_t>());
            const std::string iw = dot(where, "inverseBindMatrices");
            for (std::size_t j = 0; j < joints.size(); ++j) {
                const double* e = m.data() + 16 * j;   // column-major
                const std::string which = "matrix " + std::to_string(j) + " (joint " +
                                          nodeLabel(nodesJson, joints[j].get<std::size_t>()) + ")";
                if (!std::all_of(e, e + 16, [](double x) { return std::isfinite(x); }))
                    bad(iw, which + " has a value that is not finite");
                if (std::abs(e[3]) > 1e-6 || std::abs(e[7]) > 1e-6 || std::abs(e[11]) > 1e-6 || std::abs(e[15] - 1.0) > 1e-6)
                    bad(iw, which + " is not affine (its last row must be 0, 0, 0, 1)");
                const double det = e[0] * (e[5] * e[10] - e[9] * e[6]) - e[4] * (e[1] * e[10] - e[9] * e[2]) +
                                   e[8] * (e[1] * e[6] - e[5] * e[2]);
                double scale = 0.0;
                for (int c = 0; c < 3; ++c)
                    scale = std::max(scale, std::sqrt(e[4 * c] * e[4 * c] + e[4 * c + 1] * e[4 * c + 1] + e[4 * c + 2] * e[4 * c + 2]));
                if (!(std::abs(det) > 1e-12 * scale * scale * scale) || scale == 0.0)
                    bad(iw, which + " is singular (determinant " + std::to_string(det) + "): it cannot be the inverse of a bind pose");
            }
        }
        std::vector<std::pair<std::size_t, std::size_t>> checked;   // (mesh, skin) pairs done
        for (std::size_t n = 0; n < nodesJson.size(); ++n) {
            const auto mesh = nodesJson[n].find("mesh");
            const auto skin = nodesJson[n].find("skin");
            if (mesh == nodesJson[n].end() || skin == nodesJson[n].end()) continue;
            const auto mi = mesh->get<std::size_t>(), si = skin->get<std::size_t>();
            if (std::find(checked.begin(), checked.end(), std::make_pair(mi, si)) != checked.end()) continue;
            checked.emplace_back(mi, si);
            const std::size_t jointCount = skinsJson[si]["joints"].size();
            const json& prims = meshesJson[mi]["primitives"];
            for (std::size_t p = 0; p < prims.size(); ++p) {
                const std::string aw = dot(at(dot(at("meshes", mi), "primitives"), p), "attributes");
                const json& attrs = prims[p]["attributes"];
                std::vector<double> sum;
                for (int set = 0;; ++set) {
                    const std::string jn = "JOINTS_" + std::to_string(set), wn = "WEIGHTS_" + std::to_string(set);
                    const auto ja = attrs.find(jn), wa = attrs.find(wn);
                    if (ja == attrs.end() && wa == attrs.end()) break;
                    if (ja == attrs.end() || wa == attrs.end())
                        bad(dot(aw, ja == attrs.end() ? wn.c_str() : jn.c_str()),
                            "has no " + (ja == attrs.end() ? jn : wn) + " beside it (joints and weights come in pairs)");
                    const std::vector<double> jv = values(ja->get<std::size_t>());
                    const std::vector<double> wv = values(wa->get<std::size_t>());
                    if (sum.empty()) sum.assign(jv.size() / 4, 0.0);
                    for (std::size_t v = 0; v < sum.size() && 4 * v + 3 < jv.size() && 4 * v + 3 < wv.size(); ++v)
                        for (std::size_t c = 0; c < 4; ++c) {
                            const double w = wv[4 * v + c];
                            const auto joint = static_cast<std::size_t>(jv[4 * v + c]);
                            if (!std::isfinite(w))
                                bad(dot(aw, wn.c_str()), "vertex " + std::to_string(v) + ": weight " + std::to_string(c) + " is not finite");
                            if (w < 0.0)
                                bad(dot(aw, wn.c_str()), "vertex " + std::to_string(v) + ": weight " + std::to_string(c) + " is negative (" +
                                                             std::to_string(w) + ")");
                            if (joint >= jointCount)
                                bad(dot(aw, jn.c_str()), "vertex " + std::to_string(v) + " refers to joint " + std::to_string(joint) +
                                                             " but skins[" + std::to_string(si) + "] (the skin of " +
                                                             nodeLabel(nodesJson, n) + ") has " + std::to_string(jointCount) +
                                                             " joints (index out of range)");
                            sum[v] += w;
                        }
                }
                for (std::size_t v = 0; v < sum.size(); ++v)
                    if (!(sum[v] > 0.0))
                        bad(dot(aw, "WEIGHTS_0"), "vertex " + std::to_string(v) +
                                                      ": its weights sum to 0 (a skinned vertex needs a joint to follow)");
            }
        }
    }

    // Morph targets: every primitive of a mesh has the same number, mesh.weights one per
    // target, their values finite; an animation's weights output one value per target and key.
    void morphCounts() {
        const json& meshesJson = top("meshes");
        std::vector<std::size_t> targetCount(meshesJson.size(), 0);
        for (std::size_t m = 0; m < meshesJson.size(); ++m) {
            const std::string where = at("meshes", m);
            const json& prims = meshesJson[m]["primitives"];
            for (std::size_t p = 0; p < prims.size(); ++p) {
                const std::size_t n = prims[p].contains("targets") ? prims[p]["targets"].size() : 0;
                if (p == 0) targetCount[m] = n;
                else if (n != targetCount[m])
                    bad(dot(at(dot(where, "primitives"), p), "targets"),
                        "has " + std::to_string(n) + " morph targets but primitives[0] has " + std::to_string(targetCount[m]) +
                            " (every primitive of a mesh has the same targets)");
                for (std::size_t t = 0; t < n; ++t)
                    for (const auto& [name, value] : prims[p]["targets"][t].items()) {
                        const std::vector<double> d = values(value.get<std::size_t>());
                        if (!std::all_of(d.begin(), d.end(), [](double x) { return std::isfinite(x); }))
                            bad(at(dot(at(dot(where, "primitives"), p), "targets"), t) + "." + name, "has a value that is not finite");
                    }
            }
            if (const auto w = meshesJson[m].find("weights"); w != meshesJson[m].end()) {
                if (!w->is_array() || !std::all_of(w->begin(), w->end(), [](const json& x) { return x.is_number() && std::isfinite(x.get<double>()); }))
                    bad(dot(where, "weights"), "must be an array of finite numbers");
                if (w->size() != targetCount[m])
                    bad(dot(where, "weights"), "has " + std::to_string(w->size()) + " weights for " +
                                                   std::to_string(targetCount[m]) + " morph targets");
            }
        }
        const json& nodesJson = top("nodes");
        const json& all = top("animations");
        for (std::size_t i = 0; i < all.size(); ++i) {
            const std::string where = at("animations", i);
            const json& channels = array(all[i], "channels", dot(where, "channels"));
            for (std::size_t c = 0; c < channels.size(); ++c) {
                const json& target = channels[c]["target"];
                if (target["path"] != "weights" || !target.contains("node")) continue;
                const std::string cw = at(dot(where, "channels"), c);
                const auto n = target["node"].get<std::size_t>();
                const auto mesh = nodesJson[n].find("mesh");
                if (mesh == nodesJson[n].end() || targetCount[mesh->get<std::size_t>()] == 0)
                    bad(dot(cw, "target.node"), nodeLabel(nodesJson, n) + " has no mesh with morph targets to weigh");
                const std::size_t targets = targetCount[mesh->get<std::size_t>()];
                const auto s = channels[c]["sampler"].get<std::size_t>();
                const json& sampler = all[i]["samplers"][s];
                const bool cubic = sampler.value("interpolation", std::string("LINEAR")) == "CUBICSPLINE";
                const auto keys = static_cast<std::uint64_t>(accessors_[sampler["input"].get<std::size_t>()].count);
                const auto out = static_cast<std::uint64_t>(accessors_[sampler["output"].get<std::size_t>()].count);
                const std::uint64_t need = keys * targets * (cubic ? 3u : 1u);
                if (out != need)
                    bad(dot(at(dot(where, "samplers"), s), "output"),
                        "has " + std::to_string(out) + " values but " + std::to_string(keys) + " keys of " +
                            std::to_string(targets) + " morph weights need " + std::to_string(need) + " (the counts do not match)");
            }
        }
    }

    void cameras() const {
        const json& all = top("cameras");
        for (std::size_t i = 0; i < all.size(); ++i) needObject(all[i], at("cameras", i));
    }

    std::size_t lightCount() const {
        const auto ext = root_.find("extensions");
        if (ext == root_.end() || !ext->is_object()) return 0;
        const auto l = ext->find("KHR_lights_punctual");
        if (l == ext->end() || !l->is_object()) return 0;
        return array(*l, "lights", "extensions.KHR_lights_punctual.lights").size();
    }

    void lights() const {
        const auto ext = root_.find("extensions");
        if (ext == root_.end() || !ext->is_object()) return;
        const auto l = ext->find("KHR_lights_punctual");
        if (l == ext->end()) return;
        needObject(*l, "extensions.KHR_lights_punctual");
        const json& all = array(*l, "lights", "extensions.KHR_lights_punctual.lights");
        for (std::size_t i = 0; i < all.size(); ++i) needObject(all[i], at("extensions.KHR_lights_punctual.lights", i));
    }
};

}  // namespace

std::string sniffFormat(std::string_view h) {
    if (startsWith(h, "glTF")) return "glTF binary (GLB)";
    if (startsWith(h, "ply\n") || startsWith(h, "ply\r")) return "PLY";
    if (startsWith(h, "Kaydara FBX Binary")) return "binary FBX";
    if (startsWith(h, "xof ")) return "DirectX";
    if (startsWith(h, "IDP2")) return "MD2";
    if (startsWith(h, "PMX ")) return "PMX";
    if (startsWith(h, "Pmd")) return "PMD";
    if (startsWith(h, "\x89PNG")) return "PNG image";
    if (startsWith(h, "\xFF\xD8\xFF")) return "JPEG image";
    if (startsWith(h, "\x7F" "ELF")) return "ELF executable";
    if (startsWith(h, "PK\x03\x04")) return "ZIP archive";
    std::string_view t = h;
    if (startsWith(t, "\xEF\xBB\xBF")) t.remove_prefix(3);
    const auto b = t.find_first_not_of(" \t\r\n");
    if (b != std::string_view::npos && t[b] == '{') return "JSON";
    if (b != std::string_view::npos && t[b] == '<' && h.find("<COLLADA") != std::string_view::npos) return "Collada";
    if (h.find("FBXHeaderExtension") != std::string_view::npos || startsWith(h, "; FBX")) return "ASCII FBX";
    return {};
}

void checkContentMatchesExtension(const fs::path& file, const std::string& ext) {
    const std::string head = readHead(file, 4096);
    const std::string found = sniffFormat(head);
    std::vector<std::string> accepted;
    std::string expected;
    if (ext == ".glb" || ext == ".vrm") accepted = {"glTF binary (GLB)"}, expected = "a glTF binary file (starting with 'glTF')";
    else if (ext == ".gltf") accepted = {"JSON"}, expected = "glTF JSON text";
    else if (ext == ".fbx") accepted = {"binary FBX", "ASCII FBX"}, expected = "an FBX file";
    else if (ext == ".dae") accepted = {"Collada"}, expected = "a Collada XML file (with a <COLLADA> element)";
    else if (ext == ".x") accepted = {"DirectX"}, expected = "a DirectX file (starting with 'xof ')";
    else if (ext == ".md2") accepted = {"MD2"}, expected = "an MD2 file (starting with 'IDP2')";
    else if (ext == ".pmx") accepted = {"PMX"}, expected = "a PMX file (starting with 'PMX ')";
    else if (ext == ".ply") accepted = {"PLY"}, expected = "a PLY file (starting with 'ply')";
    if (accepted.empty()) return;
    if (std::find(accepted.begin(), accepted.end(), found) != accepted.end()) return;
    if (!found.empty())
        fail(file, "", "the content is " + found + ", not " + expected + ": the extension does not match the file");
    fail(file, "", "the content is not " + expected + " (the extension does not match the file, or it is damaged)");
}

void prescanGltf(const fs::path& file, const AssetAccess& access) { Prescan(file, access).run(); }

nlohmann::json prescanGltfJson(const fs::path& file, const AssetAccess& access, std::vector<GltfStoredImage>* images) {
    Prescan scan(file, access);
    if (images != nullptr) scan.collectImages();
    scan.run();
    if (images != nullptr) *images = scan.takeImages();
    return scan.takeJson();
}

std::uint64_t imageFingerprint(std::string_view bytes) {
    std::uint64_t h = 0xcbf29ce484222325ull;
    for (const char c : bytes) {
        h ^= static_cast<unsigned char>(c);
        h *= 0x100000001b3ull;
    }
    return h;
}

}  // namespace glint::detail
