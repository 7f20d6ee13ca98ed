#pragma once
// The bytes a Character travels in from Assimp's reading process to Glint's
// (io/assimp_process.hpp): lengths and counts as 8-byte values, arrays of plain values as
// their bytes. The reading side trusts nothing it reads: every count against the bytes
// left, and then the character as a whole (checkCharacterShape). Internal to core.

#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "glint/io/character.hpp"

namespace glint::detail {

class MessageWriter {
public:
    std::string bytes;
    void u64(std::uint64_t v) { bytes.append(reinterpret_cast<const char*>(&v), 8); }
    void str(const std::string& s) {
        u64(s.size());
        bytes += s;
    }
    template <class T>
    void pod(const T& v) {
        static_assert(std::is_trivially_copyable_v<T>);
        bytes.append(reinterpret_cast<const char*>(&v), sizeof(T));
    }
    template <class T>
    void array(const std::vector<T>& v) {
        static_assert(std::is_trivially_copyable_v<T>);
        u64(v.size());
        // No pointer of an empty vector (possibly null) goes to append's copy.
        if (!v.empty()) bytes.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
    }
};

// Reads what MessageWriter wrote, from `at` on. Past the end (or a count larger than the
// bytes left) it stops: ok() is false and every later read gives zeros and empties.
class MessageReader {
public:
    MessageReader(std::string_view b, std::size_t at) : b_(b), at_(at) {}
    bool ok() const { return ok_; }
    bool atEnd() const { return at_ == b_.size(); }
    std::uint64_t u64() {
        std::uint64_t v = 0;
        if (take(8)) std::memcpy(&v, b_.data() + at_ - 8, 8);
        return v;
    }
    std::string str() {
        const std::uint64_t n = u64();
        if (!take(n)) return {};
        return std::string(b_.substr(at_ - n, n));
    }
    template <class T>
    T pod() {
        static_assert(std::is_trivially_copyable_v<T>);
        T v{};
        if (take(sizeof(T))) std::memcpy(&v, b_.data() + at_ - sizeof(T), sizeof(T));
        return v;
    }
    template <class T>
    std::vector<T> array() {
        static_assert(std::is_trivially_copyable_v<T>);
        const std::uint64_t n = u64();
        if (!ok_ || n > (b_.size() - at_) / sizeof(T)) {
            ok_ = false;
            return {};
        }
        std::vector<T> v(n);
        if (n == 0) return v;   // no memcpy from or to a null pointer (UBSan)
        std::memcpy(v.data(), b_.data() + at_, n * sizeof(T));
        at_ += n * sizeof(T);
        return v;
    }
    // A count of items that take at least `minBytes` each: 0 (and not ok) when the bytes
    // left cannot hold that many.
    std::uint64_t count(std::size_t minBytes) {
        const std::uint64_t n = u64();
        if (!ok_ || n > (b_.size() - at_) / minBytes) {
            ok_ = false;
            return 0;
        }
        return n;
    }

private:
    bool take(std::uint64_t n) {
        if (!ok_ || n > b_.size() - at_) return ok_ = false;
        at_ += n;
        return true;
    }
    std::string_view b_;
    std::size_t at_;
    bool ok_ = true;
};

// Appends the character to `w`: its mesh, skin (without the bounds computeSkinBounds
// makes), sub-mesh nodes, nodes (without their glTF indices) and animations. `file` and
// `vrm` do not travel: Glint's process knows the file and reads a VRM's JSON itself.
void writeCharacter(MessageWriter& w, const Character& c);

// The character that `r` holds (replacing what `out` held), or why not ("" when it was read): a message cut short,
// bytes left over, or a character that does not hold together (checkCharacterShape).
std::string readCharacter(MessageReader& r, Character& out);

// Empty when every index of `c` is inside what it indexes and every count agrees (the
// vertices' normals, UVs and influences; triangles and sub-meshes; nodes' parents before
// them and the tree at most 1000 deep; joints, morph targets and animation channels and
// their nodes; keys in time order; values finite), else the first problem found.
std::string characterShapeProblem(const Character& c);

}  // namespace glint::detail
