// The PMX pre-scan (asset_scan.hpp, docs/meshes.md): MikuMikuDance's PMX 2.0 / 2.1, walked
// field by field as Assimp's MMD reader reads it, before Assimp sees the file.
//
// Assimp's reader (MMDPmxParser, Assimp 5.2) allocates every array from the count the file
// announces and reads every text from the length it announces (a 426-byte file made it
// allocate 4.2 GB; found by fuzz_mesh_pmx), and its importer then indexes the vertices
// with the face indices, the bones with their parents' indices and the textures with the
// materials' - unchecked. So every count and length is checked against the bytes left,
// every index against what it indexes, and the materials' face counts against the faces.
//
// Layout (the PMX 2.0 description that MMD's PmxEditor ships): "PMX ", a float version,
// a byte count of globals and the globals (text encoding, additional UV vectors, then the
// byte sizes of vertex, texture, material, bone, morph and rigid body indices: 1, 2 or 4);
// four texts (int32 length, bytes); then vertices, face indices, texture paths,
// materials, bones, morphs, display frames, rigid bodies and joints, each an int32 count
// and its records.
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "asset_scan.hpp"
#include "glint/error.hpp"

namespace glint::detail {

namespace {

namespace fs = std::filesystem;

class PmxWalk {
public:
    PmxWalk(const fs::path& file, std::vector<unsigned char> bytes) : file_(file), b_(std::move(bytes)) {}

    void run() {
        need(4 + 4 + 1, "header");
        if (std::memcmp(b_.data(), "PMX ", 4) != 0) fail("the file does not start with 'PMX '");
        float version = 0;
        std::memcpy(&version, b_.data() + 4, 4);
        if (version != 2.0f && version != 2.1f) fail("PMX version " + std::to_string(version) + " (Glint reads 2.0 and 2.1)");
        at_ = 8;
        const unsigned globals = byte();
        if (globals < 8) fail("the PMX header has " + std::to_string(globals) + " globals (at least 8)");
        need(globals, "header globals");
        const unsigned encoding = b_[at_], uv = b_[at_ + 1];
        if (encoding > 1) fail("text encoding " + std::to_string(encoding) + " (0 UTF-16, 1 UTF-8)");
        if (uv > 4) fail(std::to_string(uv) + " additional UV vectors (at most 4)");
        uv_ = uv;
        const char* const names[] = {"vertex", "texture", "material", "bone", "morph", "rigid body"};
        for (int k = 0; k < 6; ++k) {
            const unsigned s = b_[at_ + 2 + static_cast<std::size_t>(k)];
            if (s != 1 && s != 2 && s != 4) fail(std::string(names[k]) + " index size " + std::to_string(s) + " (1, 2 or 4)");
            size_[k] = s;
        }
        at_ += globals;
        for (int k = 0; k < 4; ++k) text("model name or comment");

        const std::int64_t vertices = count("vertices", 12 + 12 + 8 + 16 * uv_ + 1 + size_[kBone] + 4);
        for (std::int64_t i = 0; i < vertices; ++i) {
            skip(12 + 12 + 8 + 16 * uv_, "vertex");
            const unsigned deform = byte();
            const std::size_t bone = size_[kBone];
            switch (deform) {
                case 0: skip(bone, "vertex"); break;                    // BDEF1
                case 1: skip(2 * bone + 4, "vertex"); break;            // BDEF2
                case 2: case 4: skip(4 * bone + 16, "vertex"); break;   // BDEF4, QDEF
                case 3: skip(2 * bone + 4 + 36, "vertex"); break;       // SDEF
                default: fail("vertex " + std::to_string(i) + " has weight type " + std::to_string(deform) + " (0 to 4)");
            }
            skip(4, "vertex");
        }
        const std::int64_t faces = count("face indices", size_[kVertex]);
        for (std::int64_t i = 0; i < faces; ++i) {
            const std::int64_t v = index(kVertex);
            if (v < 0 || v >= vertices)
                fail("face index " + std::to_string(i) + " is " + std::to_string(v) + ", not one of the " +
                     std::to_string(vertices) + " vertices");
        }
        const std::int64_t textures = count("textures", 4);
        for (std::int64_t i = 0; i < textures; ++i) text("texture path");
        const std::int64_t materials = count("materials", 8 + 16 + 12 + 4 + 12 + 1 + 16 + 4 + 2 * size_[kTexture] + 2 + 4 + 4);
        std::int64_t facesUsed = 0;
        for (std::int64_t i = 0; i < materials; ++i) {
            text("material name"), text("material name");
            skip(16 + 12 + 4 + 12 + 1 + 16 + 4, "material");
            for (int t = 0; t < 2; ++t) textureIndex(i, textures);
            skip(1, "material");
            if (byte() != 0) skip(1, "material");
            else textureIndex(i, textures);
            text("material memo");
            const std::int64_t used = int32("material");
            if (used < 0 || used > faces - facesUsed)
                fail("material " + std::to_string(i) + " draws " + std::to_string(used) + " face indices; " +
                     std::to_string(faces - facesUsed) + " of the " + std::to_string(faces) + " are left");
            facesUsed += used;
        }
        const std::int64_t bones = count("bones", 8 + 12 + size_[kBone] + 4 + 2 + size_[kBone]);
        std::vector<std::int64_t> parents;
        for (std::int64_t i = 0; i < bones; ++i) {
            text("bone name"), text("bone name");
            skip(12, "bone");
            const std::int64_t parent = index(kBone);
            if (parent >= bones)
                fail("bone " + std::to_string(i) + " has parent " + std::to_string(parent) + ", not one of the " +
                     std::to_string(bones) + " bones");
            parents.push_back(parent);
            skip(4, "bone");
            need(2, "bone");
            const unsigned flags = b_[at_] | (static_cast<unsigned>(b_[at_ + 1]) << 8);
            at_ += 2;
            skip((flags & 0x0001) ? size_[kBone] : 12, "bone");
            if (flags & (0x0100 | 0x0200)) skip(size_[kBone] + 4, "bone");
            if (flags & 0x0400) skip(12, "bone");
            if (flags & 0x0800) skip(24, "bone");
            if (flags & 0x2000) skip(4, "bone");
            if (flags & 0x0020) {
                skip(size_[kBone] + 8, "bone IK");
                const std::int64_t links = count("IK links", size_[kBone] + 1);
                for (std::int64_t k = 0; k < links; ++k) {
                    skip(size_[kBone], "IK link");
                    if (byte() == 1) skip(24, "IK link");
                }
            }
        }
        // Assimp makes a node per bone under its parent: parents must form a tree (a loop
        // would make its node graph cyclic), each chain reaching a root within `bones` steps.
        for (std::size_t i = 0; i < parents.size(); ++i) {
            std::int64_t p = parents[i];
            for (std::size_t steps = 0; p >= 0; ++steps) {
                if (steps >= parents.size() || p == static_cast<std::int64_t>(i))
                    fail("bone " + std::to_string(i) + "'s parents form a loop");
                p = parents[static_cast<std::size_t>(p)];
            }
        }
        const std::int64_t morphs = count("morphs", 8 + 2 + 4);
        for (std::int64_t i = 0; i < morphs; ++i) {
            text("morph name"), text("morph name");
            skip(1, "morph");
            const unsigned type = byte();
            std::size_t record = 0;
            switch (type) {
                case 0: record = size_[kMorph] + 4; break;                  // group
                case 1: record = size_[kVertex] + 12; break;                // vertex
                case 2: record = size_[kBone] + 28; break;                  // bone
                case 3: case 4: case 5: case 6: case 7: record = size_[kVertex] + 16; break;   // UV
                case 8: record = size_[kMaterial] + 113; break;             // material
                default: fail("morph " + std::to_string(i) + " is of type " + std::to_string(type) + " (0 to 8)");
            }
            const std::int64_t offsets = count("morph offsets", record);
            skip(static_cast<std::size_t>(offsets) * record, "morph");
        }
        const std::int64_t frames = count("display frames", 8 + 1 + 4);
        for (std::int64_t i = 0; i < frames; ++i) {
            text("display frame name"), text("display frame name");
            skip(1, "display frame");
            const std::int64_t elements = count("display frame elements", 1 + std::min(size_[kBone], size_[kMorph]));
            for (std::int64_t k = 0; k < elements; ++k) skip(byte() == 0 ? size_[kBone] : size_[kMorph], "display frame");
        }
        const std::int64_t bodies = count("rigid bodies", 8 + size_[kBone] + 61);
        for (std::int64_t i = 0; i < bodies; ++i) {
            text("rigid body name"), text("rigid body name");
            skip(size_[kBone] + 61, "rigid body");
        }
        const std::int64_t joints = count("joints", 8 + 1 + 2 * size_[kRigid] + 96);
        for (std::int64_t i = 0; i < joints; ++i) {
            text("joint name"), text("joint name");
            skip(1 + 2 * size_[kRigid] + 96, "joint");
        }
    }

private:
    enum { kVertex = 0, kTexture = 1, kMaterial = 2, kBone = 3, kMorph = 4, kRigid = 5 };

    [[noreturn]] void fail(const std::string& why) const {
        throw InputError(Diagnostic{file_.string(), "byte " + std::to_string(at_), "PMX: " + why});
    }
    void need(std::size_t n, const char* what) const {
        if (n > b_.size() - at_) fail(std::string("the file ends inside a ") + what + " (truncated)");
    }
    void skip(std::size_t n, const char* what) {
        need(n, what);
        at_ += n;
    }
    unsigned byte() {
        need(1, "record");
        return b_[at_++];
    }
    std::int64_t int32(const char* what) {
        need(4, what);
        std::int32_t v = 0;
        std::memcpy(&v, b_.data() + at_, 4);
        at_ += 4;
        return v;
    }
    // An index of `kind` as Assimp reads it: 1 and 2-byte indices of all ones are -1.
    std::int64_t index(int kind) {
        const std::size_t s = size_[kind];
        need(s, "index");
        std::int64_t v = 0;
        if (s == 1) {
            v = b_[at_] == 0xFF ? -1 : std::int64_t{b_[at_]};
        } else if (s == 2) {
            const std::int64_t u = b_[at_] | (std::int64_t{b_[at_ + 1]} << 8);
            v = u == 0xFFFF ? -1 : u;
        } else {
            std::int32_t i = 0;
            std::memcpy(&i, b_.data() + at_, 4);
            v = i;
        }
        at_ += s;
        return v;
    }
    void textureIndex(std::int64_t material, std::int64_t textures) {
        const std::int64_t t = index(kTexture);
        if (t >= textures)
            fail("material " + std::to_string(material) + " uses texture " + std::to_string(t) + ", not one of the " +
                 std::to_string(textures) + " textures");
    }
    void text(const char* what) {
        const std::int64_t n = int32(what);
        if (n < 0 || static_cast<std::uint64_t>(n) > b_.size() - at_)
            fail(std::string("a ") + what + " announces " + std::to_string(n) + " bytes; " +
                 std::to_string(b_.size() - at_) + " are left in the file");
        at_ += static_cast<std::size_t>(n);
    }
    // An int32 count of records of at least `minBytes` each, checked against what is left.
    std::int64_t count(const char* what, std::size_t minBytes) {
        const std::int64_t n = int32(what);
        const std::uint64_t left = b_.size() - at_;
        if (n < 0 || static_cast<std::uint64_t>(n) > left / minBytes)
            fail("the file announces " + std::to_string(n) + " " + what + " of at least " + std::to_string(minBytes) +
                 " bytes each; " + std::to_string(left) + " bytes are left");
        return n;
    }

    const fs::path& file_;
    std::vector<unsigned char> b_;
    std::size_t at_ = 0;
    std::size_t uv_ = 0;
    std::size_t size_[6] = {4, 4, 4, 4, 4, 4};
};

}  // namespace

void prescanPmx(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    PmxWalk(file, std::move(bytes)).run();
}

}  // namespace glint::detail
