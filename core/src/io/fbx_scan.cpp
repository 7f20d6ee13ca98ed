// The FBX pre-scan (asset_scan.hpp, docs/meshes.md): binary and ASCII FBX walked before
// Assimp sees them.
//
// Assimp 5.2's FBX converter builds the node tree by following object-to-object
// connections from the root, recursively and unchecked: a model connected to itself (one
// changed byte in a 1.5 KB file, found by fuzz_mesh_fbx) recursed until the stack was
// gone, whatever its size. So the connections are read here and must form no loop, with
// chains no deeper than the node tree Glint walks. The structure on the way is checked
// too: in a binary file every record and property inside its parent and the file, every
// array's size against its bytes (deflated arrays against what deflate can expand to),
// nesting at most kMaxDepth; in an ASCII file the braces' nesting and every array's
// announced count ("*N") against the bytes left, since Assimp reserves what it is told.
//
// Binary layout (the format as Blender's and Autodesk's exporters write it): "Kaydara FBX
// Binary  \0\x1a\0", a uint32 version; then node records: end offset, property count and
// property list length (uint32, uint64 from version 7500), a name length byte, the name,
// the properties (a type code: Y C I F D L scalars, S R a uint32 length and bytes, f d l
// i b c arrays of a uint32 count, encoding - 0 raw, 1 zlib - and byte length), then the
// children, ended by a null record. ASCII: `Name: values {` ... `}` scopes, `;` comments.
#include <cctype>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <vector>

#include "asset_scan.hpp"
#include "glint/error.hpp"

namespace glint::detail {

namespace {

namespace fs = std::filesystem;

constexpr int kMaxDepth = 64;             // record / scope nesting
constexpr std::size_t kMaxChain = 1000;   // parent chains (Glint's own walk refuses deeper trees)
constexpr std::uint64_t kMaxArrayBytes = std::uint64_t{1} << 30;

struct Connection {
    std::string kind;   // "OO", "OP", ...
    std::string child, parent;
};

[[noreturn]] void fail(const fs::path& file, std::uint64_t at, const std::string& why) {
    throw InputError(Diagnostic{file.string(), "byte " + std::to_string(at), "FBX: " + why});
}

class BinaryWalk {
public:
    BinaryWalk(const fs::path& file, const std::vector<unsigned char>& b) : file_(file), b_(b) {}

    std::vector<Connection> run() {
        if (b_.size() < 27) fail(file_, 0, "the binary header is truncated");
        version_ = u32(23);
        wide_ = version_ >= 7500;
        list(27, b_.size(), 0, "");
        return connections_;
    }

private:
    std::uint64_t u32(std::uint64_t at) const {
        return std::uint64_t{b_[at]} | (std::uint64_t{b_[at + 1]} << 8) | (std::uint64_t{b_[at + 2]} << 16) |
               (std::uint64_t{b_[at + 3]} << 24);
    }
    std::uint64_t u64(std::uint64_t at) const { return u32(at) | (u32(at + 4) << 32); }
    std::uint64_t word(std::uint64_t at) const { return wide_ ? u64(at) : u32(at); }
    void need(std::uint64_t at, std::uint64_t n, std::uint64_t end, const char* what) const {
        if (at > end || n > end - at) fail(file_, at, std::string(what) + " runs past its record or the file");
    }

    // Records from `at` up to `end` (a parent's end, or the file's): until a null record.
    void list(std::uint64_t at, std::uint64_t end, int depth, const std::string& parent) {
        if (depth > kMaxDepth) fail(file_, at, "records nested deeper than " + std::to_string(kMaxDepth) + " levels");
        const std::uint64_t head = wide_ ? 25 : 13;
        for (std::size_t records = 0; at < end; ++records) {
            if (records > 50'000'000) fail(file_, at, "too many records");
            if (end - at < head) {
                // The top level may end in a short footer; a nested list may not.
                if (depth == 0) return;
                fail(file_, at, "a record header runs past its parent");
            }
            const std::uint64_t recordEnd = word(at), props = word(at + (wide_ ? 8 : 4)),
                                propBytes = word(at + (wide_ ? 16 : 8));
            const std::uint64_t nameLength = b_[at + head - 1];
            if (recordEnd == 0 && props == 0 && propBytes == 0 && nameLength == 0) return;   // the null record
            const std::uint64_t nameAt = at + head;
            need(nameAt, nameLength, end, "a record name");
            if (recordEnd < nameAt + nameLength || recordEnd > end)
                fail(file_, at, "a record ends at byte " + std::to_string(recordEnd) + ", outside its parent (bytes " +
                                    std::to_string(at) + " to " + std::to_string(end) + ")");
            const std::string name(reinterpret_cast<const char*>(b_.data() + nameAt), nameLength);
            const std::uint64_t propAt = nameAt + nameLength;
            need(propAt, propBytes, recordEnd, "a property list");
            std::vector<std::string> values = properties(propAt, propAt + propBytes, props, name == "C" && parent == "Connections");
            if (name == "C" && parent == "Connections" && values.size() >= 3)
                connections_.push_back({values[0], values[1], values[2]});
            if (propAt + propBytes < recordEnd) list(propAt + propBytes, recordEnd, depth + 1, name);
            at = recordEnd;
        }
    }

    // Checks `count` properties in [at, end); for a connection, their values as text.
    std::vector<std::string> properties(std::uint64_t at, std::uint64_t end, std::uint64_t count, bool keep) {
        std::vector<std::string> values;
        if (count > end - at) fail(file_, at, "a record announces more properties than its bytes hold");
        for (std::uint64_t k = 0; k < count; ++k) {
            need(at, 1, end, "a property");
            const char type = static_cast<char>(b_[at++]);
            std::uint64_t size = 0;
            switch (type) {
                case 'Y': size = 2; break;
                case 'C': size = 1; break;
                case 'I': case 'F': size = 4; break;
                case 'D': case 'L': size = 8; break;
                case 'S':
                case 'R':
                    need(at, 4, end, "a string property");
                    size = u32(at);
                    at += 4;
                    need(at, size, end, "a string property");
                    if (keep) values.emplace_back(reinterpret_cast<const char*>(b_.data() + at), size);
                    at += size;
                    continue;
                case 'f': case 'i': size = 4; [[fallthrough]];
                case 'd': case 'l':
                    if (size == 0) size = 8;
                    [[fallthrough]];
                case 'b': case 'c': {
                    if (size == 0) size = 1;
                    need(at, 12, end, "an array property");
                    const std::uint64_t length = u32(at), encoding = u32(at + 4), bytes = u32(at + 8);
                    at += 12;
                    need(at, bytes, end, "an array property");
                    const std::uint64_t wanted = length * size;
                    if (encoding > 1) fail(file_, at, "an array with encoding " + std::to_string(encoding) + " (0 or 1)");
                    if (encoding == 0 && wanted != bytes)
                        fail(file_, at, "an array of " + std::to_string(length) + " values in " + std::to_string(bytes) + " bytes");
                    // zlib expands at most about 1032:1.
                    if (wanted > kMaxArrayBytes || (encoding == 1 && wanted > bytes * 1032 + 64))
                        fail(file_, at, "an array of " + std::to_string(length) + " values from " + std::to_string(bytes) +
                                            " compressed bytes: more than they can hold");
                    at += bytes;
                    continue;
                }
                default:
                    fail(file_, at - 1, std::string("a property of unknown type 0x") + "0123456789abcdef"[(type >> 4) & 15] +
                                            "0123456789abcdef"[type & 15]);
            }
            need(at, size, end, "a property");
            if (keep) {
                std::int64_t v = 0;
                if (type == 'L') std::memcpy(&v, b_.data() + at, 8);
                else if (type == 'I') {
                    std::int32_t i = 0;
                    std::memcpy(&i, b_.data() + at, 4);
                    v = i;
                }
                values.push_back(std::to_string(v));
            }
            at += size;
        }
        return values;
    }

    const fs::path& file_;
    const std::vector<unsigned char>& b_;
    std::uint64_t version_ = 0;
    bool wide_ = false;
    std::vector<Connection> connections_;
};

// ASCII FBX: brace nesting, "*N" array counts, and the connections ("C: "OO",1,2" in
// version 7; "Connect: "OO", "Model::a", "Model::b"" in version 6).
std::vector<Connection> asciiWalk(const fs::path& file, const std::vector<unsigned char>& b) {
    std::vector<Connection> out;
    std::vector<std::string> scopes;
    std::string lastName;   // the key before the current values
    const std::size_t n = b.size();
    std::size_t lineStart = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const char c = static_cast<char>(b[i]);
        if (c == ';') {   // a comment to the end of the line
            while (i < n && b[i] != '\n') ++i;
            continue;
        }
        if (c == '"') {
            ++i;
            while (i < n && b[i] != '"') ++i;
            continue;
        }
        if (c == '\n') lineStart = i + 1;
        if (c == '{') {
            if (scopes.size() >= static_cast<std::size_t>(kMaxDepth))
                fail(file, i, "scopes nested deeper than " + std::to_string(kMaxDepth) + " levels");
            scopes.push_back(lastName);
        } else if (c == '}') {
            if (scopes.empty()) fail(file, i, "an unbalanced '}'");
            scopes.pop_back();
        } else if (c == '*') {
            std::uint64_t count = 0;
            std::size_t k = i + 1;
            while (k < n && std::isdigit(b[k]) != 0 && count <= n) count = count * 10 + (b[k++] - '0');
            // Each value takes at least one byte.
            if (k > i + 1 && count > n - k) fail(file, i, "an array announces " + std::to_string(count) + " values; the file has " +
                                                              std::to_string(n - k) + " bytes left");
        } else if (c == ':') {
            // The key of this line: what precedes the colon, from the line's start.
            std::size_t s = lineStart;
            while (s < i && (b[s] == ' ' || b[s] == '\t')) ++s;
            lastName.assign(reinterpret_cast<const char*>(b.data() + s), i - s);
            if (!scopes.empty() && scopes.back() == "Connections" && (lastName == "C" || lastName == "Connect")) {
                // The values to the end of the line, split at commas outside quotes.
                std::size_t e = i + 1;
                std::vector<std::string> values(1);
                for (; e < n && b[e] != '\n' && b[e] != '{'; ++e) {
                    if (b[e] == '"') {
                        for (++e; e < n && b[e] != '"'; ++e) values.back() += static_cast<char>(b[e]);
                    } else if (b[e] == ',') {
                        values.emplace_back();
                    } else if (b[e] != ' ' && b[e] != '\t' && b[e] != '\r') {
                        values.back() += static_cast<char>(b[e]);
                    }
                }
                if (values.size() >= 3) out.push_back({values[0], values[1], values[2]});
            }
        }
    }
    if (!scopes.empty()) fail(file, n, "the file ends inside a scope (truncated?)");
    return out;
}

// Object-to-object connections must form no loop, and no chain deeper than kMaxChain.
void checkConnections(const fs::path& file, const std::vector<Connection>& connections) {
    std::map<std::string, std::vector<std::string>> parents;
    for (const Connection& c : connections)
        if (c.kind == "OO") {
            if (c.child == c.parent) fail(file, 0, "object " + c.child + " is connected to itself");
            parents[c.child].push_back(c.parent);
        }
    // Depth-first over child -> parent, iteratively: 0 unseen, 1 on the path, 2 done (with
    // the longest chain above it).
    std::map<std::string, int> state;
    std::map<std::string, std::size_t> height;
    for (const auto& [start, unused] : parents) {
        if (state[start] == 2) continue;
        std::vector<std::pair<std::string, std::size_t>> stack{{start, 0}};
        state[start] = 1;
        while (!stack.empty()) {
            auto& [node, next] = stack.back();
            const auto it = parents.find(node);
            const std::vector<std::string>* up = it == parents.end() ? nullptr : &it->second;
            if (up != nullptr && next < up->size()) {
                const std::string p = (*up)[next++];
                const int s = state[p];
                if (s == 1) fail(file, 0, "the connections of object " + p + " form a loop");
                if (s == 0) {
                    state[p] = 1;
                    stack.emplace_back(p, 0);
                }
                continue;
            }
            std::size_t h = 0;
            if (up != nullptr)
                for (const std::string& p : *up) h = std::max(h, height[p] + 1);
            if (h > kMaxChain) fail(file, 0, "object " + node + " lies deeper than " + std::to_string(kMaxChain) + " levels");
            height[node] = h;
            state[node] = 2;
            stack.pop_back();
        }
    }
}

}  // namespace

void prescanFbx(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    static const char kBinary[] = "Kaydara FBX Binary";
    const bool binary = bytes.size() >= 18 && std::memcmp(bytes.data(), kBinary, 18) == 0;
    checkConnections(file, binary ? BinaryWalk(file, bytes).run() : asciiWalk(file, bytes));
}

}  // namespace glint::detail
