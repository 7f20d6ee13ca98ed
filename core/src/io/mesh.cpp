// Mesh files through OpenMesh, checked before and after OpenMesh reads them.
//
// OpenMesh's readers report problems on its omerr stream and trust the counts they
// find in a file, so a light pre-scan of each format runs first: for the text formats
// it finds non-numbers, non-finite coordinates, out-of-range indices and truncation
// with their line; for the binary ones it checks the sizes the header announces
// against the file's size. After OpenMesh has read the file the result is checked again.

#include "glint/io/mesh.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <mutex>
#include <optional>
#include <sstream>
#include <string_view>
#include <system_error>

#include <glm/geometric.hpp>

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/System/omstream.hh>

#include "asset_scan.hpp"
#include "glint/error.hpp"
#include "glint/io/asset_access.hpp"
#include "glint/io/character.hpp"
#include "glint/io/file.hpp"
#include "glint/io/sha256.hpp"

namespace glint {

namespace detail {
// mesh_assimp.cpp: glTF 2.0 (and VRM), FBX, Collada, DirectX .x, MD2, PMX.
Character loadCharacterWithAssimp(const std::filesystem::path& file, const AssetAccess& access);
}  // namespace detail

void Aabb::extend(const glm::dvec3& p) {
    min = glm::min(min, p);
    max = glm::max(max, p);
}

namespace {

namespace fs = std::filesystem;

using OmPolyMesh = OpenMesh::PolyMesh_ArrayKernelT<>;
using OmTriMesh = OpenMesh::TriMesh_ArrayKernelT<>;

[[noreturn]] void fail(const fs::path& file, std::string where, std::string message) {
    throw InputError(Diagnostic{file.string(), std::move(where), std::move(message)});
}

std::string lineRef(std::size_t line) { return "line " + std::to_string(line); }

std::string lowerExtension(const fs::path& file) {
    std::string ext = file.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return ext;
}

// ---- OpenMesh's message streams --------------------------------------------------------

// While alive: what OpenMesh writes to omerr (or straight to std::cerr) is captured
// instead of printed, and omlog and omout are muted. std::cerr's buffer is swapped
// rather than omerr's targets disconnected, because OpenMesh's disconnect leaks. The
// streams are process-wide, hence the lock (another thread's std::cerr output in that
// window would be captured too).
class OpenMeshMessages {
public:
    OpenMeshMessages() : lock_(mutex()) {
        omerr().flush();
        std::cerr.flush();
        oldCerr_ = std::cerr.rdbuf(captured_.rdbuf());
        logWasEnabled_ = omlog().is_enabled();
        outWasEnabled_ = omout().is_enabled();
        omlog().disable();
        omout().disable();
    }
    ~OpenMeshMessages() {
        omerr().flush();
        std::cerr.rdbuf(oldCerr_);
        omlog().flush();
        omout().flush();
        if (logWasEnabled_) omlog().enable();
        if (outWasEnabled_) omout().enable();
    }
    OpenMeshMessages(const OpenMeshMessages&) = delete;
    OpenMeshMessages& operator=(const OpenMeshMessages&) = delete;

    std::string text() {
        omerr().flush();
        return captured_.str();
    }
    // The first captured line, trimmed; empty when there was none.
    std::string firstLine() {
        const std::string all = text();
        std::istringstream in(all);
        std::string line;
        while (std::getline(in, line)) {
            const auto b = line.find_first_not_of(" \t\r");
            if (b == std::string::npos) continue;
            const auto e = line.find_last_not_of(" \t\r");
            return line.substr(b, e - b + 1);
        }
        return {};
    }

private:
    static std::mutex& mutex() {
        static std::mutex m;
        return m;
    }
    std::lock_guard<std::mutex> lock_;
    std::ostringstream captured_;
    std::streambuf* oldCerr_ = nullptr;
    bool logWasEnabled_ = true;
    bool outWasEnabled_ = true;
};

// ---- Text scanning ---------------------------------------------------------------------

std::vector<std::string_view> tokens(std::string_view s) {
    std::vector<std::string_view> out;
    std::size_t i = 0;
    while (i < s.size()) {
        while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
        const std::size_t b = i;
        while (i < s.size() && !std::isspace(static_cast<unsigned char>(s[i]))) ++i;
        if (i > b) out.push_back(s.substr(b, i - b));
    }
    return out;
}

bool parseDouble(std::string_view t, double& out) {
    if (!t.empty() && t.front() == '+') t.remove_prefix(1);
    const auto r = std::from_chars(t.data(), t.data() + t.size(), out);
    return r.ec == std::errc() && r.ptr == t.data() + t.size();
}

bool parseInt(std::string_view t, long long& out) {
    if (!t.empty() && t.front() == '+') t.remove_prefix(1);
    const auto r = std::from_chars(t.data(), t.data() + t.size(), out);
    return r.ec == std::errc() && r.ptr == t.data() + t.size();
}

std::string shown(std::string_view t) { return detail::quotedForMessage(t, 24); }

// Reads lines, counting them, with '\r' and everything after `comment` removed.
class Lines {
public:
    Lines(const fs::path& file, char comment) : in_(file, std::ios::binary), comment_(comment) {
        if (!in_) fail(file, "", "cannot open the file for reading");
    }
    bool next() {
        if (!std::getline(in_, line_)) return false;
        ++number_;
        trailingComment_ = false;
        if (comment_ != '\0') {
            const auto c = line_.find(comment_);
            if (c != std::string::npos) {
                trailingComment_ = line_.find_first_not_of(" \t") < c;
                line_.erase(c);
            }
        }
        if (!line_.empty() && line_.back() == '\r') line_.pop_back();
        return true;
    }
    // Skips lines that are empty after comment removal.
    bool nextNonEmpty() {
        while (next())
            if (line_.find_first_not_of(" \t\r\f\v") != std::string::npos) return true;
        return false;
    }
    const std::string& line() const { return line_; }
    // The line had a comment after some text (removed from line()).
    bool hadTrailingComment() const { return trailingComment_; }
    std::size_t number() const { return number_; }
    std::istream& stream() { return in_; }

private:
    std::ifstream in_;
    char comment_;
    std::string line_;
    std::size_t number_ = 0;
    bool trailingComment_ = false;
};

// Parses three finite coordinates from t[first..first+2].
void checkCoordinates(const fs::path& file, std::size_t line, const std::vector<std::string_view>& t,
                      std::size_t first, const char* what) {
    if (t.size() < first + 3)
        fail(file, lineRef(line), std::string(what) + " needs 3 coordinates, found " +
                                      std::to_string(t.size() - std::min(t.size(), first)));
    for (std::size_t i = first; i < first + 3; ++i) {
        double v = 0.0;
        if (!parseDouble(t[i], v))
            fail(file, lineRef(line), std::string(what) + " coordinate " + shown(t[i]) + " is not a number");
        if (!std::isfinite(v))
            fail(file, lineRef(line), std::string(what) + " has a non-finite coordinate " + shown(t[i]));
    }
}

// ---- OBJ -------------------------------------------------------------------------------

// OpenMesh opens each `mtllib` (the rest of the line, relative to the OBJ's folder): it
// must be a file the asset rules allow (asset_access.hpp), within the size limit.
void prescanObj(const fs::path& file, const AssetAccess& access) {
    Lines in(file, '#');
    long long nv = 0, nvt = 0, nvn = 0;
    auto checkRef = [&](std::string_view t, long long count, const char* what, bool required) {
        if (t.empty()) {
            if (required) fail(file, lineRef(in.number()), std::string("face has an empty ") + what + " index");
            return;
        }
        long long i = 0;
        if (!parseInt(t, i))
            fail(file, lineRef(in.number()), std::string("face ") + what + " index " + shown(t) + " is not an integer");
        const long long resolved = i < 0 ? count + i + 1 : i;
        if (i == 0 || resolved < 1 || resolved > count)
            fail(file, lineRef(in.number()),
                 std::string("face refers to ") + what + " " + std::to_string(i) + " but only " +
                     std::to_string(count) + " are defined before it (index out of range)");
    };
    while (in.nextNonEmpty()) {
        const auto t = tokens(in.line());
        const std::string_view kw = t.front();
        if (kw == "v") {
            checkCoordinates(file, in.number(), t, 1, "vertex");
            ++nv;
        } else if (kw == "vt") {
            ++nvt;
        } else if (kw == "vn") {
            ++nvn;
        } else if (kw == "mtllib") {
            std::string name = in.line().substr(in.line().find("mtllib") + 6);
            const auto b = name.find_first_not_of(" \t");
            const auto e = name.find_last_not_of(" \t");
            name = b == std::string::npos ? std::string() : name.substr(b, e - b + 1);
            const fs::path lib = resolveAssetReference(file, name, access, lineRef(in.number()));
            (void)checkedAssetFileSize(lib);
        } else if (kw == "f") {
            // OpenMesh reads a face line to its end, a '#' and what follows included (as
            // corners that are not numbers: vertex -1, undefined behaviour in OpenMesh).
            if (in.hadTrailingComment())
                fail(file, lineRef(in.number()), "a comment after a face's corners: put it on a line of its own");
            if (t.size() < 4)
                fail(file, lineRef(in.number()),
                     "face needs at least 3 vertices, found " + std::to_string(t.size() - 1));
            for (std::size_t k = 1; k < t.size(); ++k) {
                const std::string_view ref = t[k];
                const auto s1 = ref.find('/');
                checkRef(ref.substr(0, s1), nv, "vertex", true);
                if (s1 == std::string_view::npos) continue;
                const std::string_view rest = ref.substr(s1 + 1);
                const auto s2 = rest.find('/');
                checkRef(rest.substr(0, s2), nvt, "texture coordinate", false);
                if (s2 != std::string_view::npos) checkRef(rest.substr(s2 + 1), nvn, "normal", false);
            }
        } else if (kw.size() > 12 || std::any_of(kw.begin(), kw.end(), [](char c) {
                       return !std::isalnum(static_cast<unsigned char>(c)) && c != '_';
                   })) {
            fail(file, lineRef(in.number()), "not an OBJ statement: " + shown(kw));
        }
    }
    if (in.stream().bad()) fail(file, "", "read error");
}

// ---- OFF -------------------------------------------------------------------------------

// Binary OFF as OpenMesh reads it: the header line ("[ST][N]OFF BINARY"), then
// little-endian int32 vertex, face and edge counts, each vertex as float32 x y z
// [nx ny nz] [u v], each face as an int32 corner count and that many int32 indices.
// OpenMesh trusts the counts (a face count of -1 loops for minutes), so the whole layout
// is walked here against the file's size first. The result is the same mesh as ASCII OFF
// text (floats with 9 significant digits: exact), which OpenMesh then reads: its OFF
// reader keeps a "binary" flag from one file to the next, so after a binary OFF *file* an
// ASCII OFF stream was misread (std::bad_alloc); OpenMesh never reads binary OFF itself.
std::string prescanOffBinary(const fs::path& file, std::string_view kw) {
    const std::string where = "binary OFF";
    if (kw.find('C') != std::string_view::npos || kw.find('4') != std::string_view::npos ||
        kw.find('n') != std::string_view::npos)
        fail(file, lineRef(1), "binary OFF with colours or other dimensions (" + shown(kw) + ") is not supported");
    const std::uintmax_t size = fs::file_size(file);
    std::ifstream in(file, std::ios::binary);
    std::vector<char> d(static_cast<std::size_t>(size));
    in.read(d.data(), static_cast<std::streamsize>(d.size()));
    if (in.gcount() != static_cast<std::streamsize>(d.size())) fail(file, "", "read error");
    const auto nl = std::find(d.begin(), d.end(), '\n');
    if (nl == d.end()) fail(file, lineRef(1), "binary OFF header line does not end");
    std::size_t pos = static_cast<std::size_t>(nl - d.begin()) + 1;
    const auto need = [&](std::uint64_t bytes, const std::string& what) {
        if (bytes > d.size() - pos)
            fail(file, "byte " + std::to_string(pos),
                 what + " needs " + std::to_string(bytes) + " bytes, the file has " + std::to_string(d.size() - pos) +
                     " left (truncated, or a count that is too large?)");
    };
    const auto readInt = [&]() {
        std::uint32_t v = 0;
        for (int k = 0; k < 4; ++k) v |= static_cast<std::uint32_t>(static_cast<unsigned char>(d[pos + static_cast<std::size_t>(k)])) << (8 * k);
        pos += 4;
        return static_cast<std::int32_t>(v);
    };
    need(12, "the vertex, face and edge counts");
    const std::int32_t nv = readInt(), nf = readInt();
    (void)readInt();
    if (nv < 0 || nf < 0)
        fail(file, where, "negative counts: " + std::to_string(nv) + " vertices, " + std::to_string(nf) + " faces");
    std::uint64_t vertexBytes = 12;
    if (kw.find('N') != std::string_view::npos) vertexBytes += 12;
    if (kw.find("ST") != std::string_view::npos) vertexBytes += 8;
    // The smallest faces (3 corners) first, so a huge count is refused before any walk.
    need(static_cast<std::uint64_t>(nv) * vertexBytes + static_cast<std::uint64_t>(nf) * 16,
         std::to_string(nv) + " vertices and " + std::to_string(nf) + " faces");
    std::ostringstream text;
    text.imbue(std::locale::classic());
    text.precision(9);
    text << kw << "\n" << nv << " " << nf << " 0\n";
    for (std::int32_t i = 0; i < nv; ++i) {
        for (std::size_t c = 0; c < vertexBytes / 4; ++c) {
            float v = 0.0f;
            std::memcpy(&v, &d[pos + 4 * c], 4);
            if (c < 3 && !std::isfinite(v)) fail(file, "vertex " + std::to_string(i), "non-finite coordinate");
            if (!std::isfinite(v)) v = 0.0f;   // a normal or texture coordinate: replaced after reading
            text << (c == 0 ? "" : " ") << static_cast<double>(v);
        }
        text << "\n";
        pos += static_cast<std::size_t>(vertexBytes);
    }
    for (std::int32_t i = 0; i < nf; ++i) {
        const std::string face = "face " + std::to_string(i);
        need(4, face);
        const std::int32_t n = readInt();
        if (n < 3) fail(file, face, "face needs at least 3 vertices, found " + std::to_string(n));
        need(static_cast<std::uint64_t>(n) * 4, face);
        text << n;
        for (std::int32_t k = 0; k < n; ++k) {
            const std::int32_t idx = readInt();
            if (idx < 0 || idx >= nv)
                fail(file, face, "refers to vertex " + std::to_string(idx) + " but the file has " + std::to_string(nv) +
                                     " vertices (index out of range)");
            text << " " << idx;
        }
        text << "\n";
    }
    return text.str();
}

// The OFF text OpenMesh reads: binary OFF as `prescanOffBinary` writes it; ASCII OFF as
// the lines checked here, without comments (OpenMesh's OFF reader does not know them) and
// with the counts on a line of their own. OpenMesh reads the whole header line as the
// keyword and the counts from the *next* line, so "OFF 3 1 0" followed by vertices was
// misread: the first vertex taken as the counts (an empty mesh, or a coordinate taken as a
// face's corner count: 1.5 GB and 20 s from a 79-byte file, found by fuzz_mesh_off).
std::string prescanOff(const fs::path& file) {
    Lines in(file, '#');
    if (!in.nextNonEmpty()) fail(file, "", "the file has no OFF header");
    auto t = tokens(in.line());
    const std::string kw(t.front());
    // [ST][C][N][4][n]OFF, optionally followed by BINARY.
    const bool isOff = kw.size() >= 3 && kw.substr(kw.size() - 3) == "OFF" &&
                       std::all_of(kw.begin(), kw.end() - 3, [](char c) {
                           return c == 'S' || c == 'T' || c == 'C' || c == 'N' || c == '4' || c == 'n';
                       });
    if (!isOff) fail(file, lineRef(in.number()), "not an OFF file: expected an OFF header, found " + shown(kw));
    if (t.size() > 1 && t[1] == "BINARY") return prescanOffBinary(file, kw);
    // 4OFF (homogeneous) and nOFF (n-dimensional) are not 3D meshes: OpenMesh trusted their
    // dimension and counts unchecked (2 GB from a 67-byte nOFF file, found by fuzz_mesh_off).
    if (kw.find('4') != std::string::npos || kw.find('n') != std::string::npos)
        fail(file, lineRef(in.number()), "higher-dimensional OFF (" + shown(kw) + ") is not a 3D mesh: Glint reads OFF, COFF, NOFF, STOFF and their combinations");
    const std::size_t firstCoord = 0;
    std::vector<std::string_view> counts(t.begin() + 1, t.end());
    std::size_t countsLine = in.number();
    if (counts.empty()) {
        if (!in.nextNonEmpty()) fail(file, lineRef(in.number()), "file ends after the header (truncated?)");
        t = tokens(in.line());
        counts = t;
        countsLine = in.number();
    }
    // Exactly three whole numbers: what OpenMesh reads when a count is missing or not a
    // number is unset (a 15 GB reserve was seen).
    long long nv = 0, nf = 0, ne = 0;
    if (counts.size() != 3 || !parseInt(counts[0], nv) || !parseInt(counts[1], nf) || !parseInt(counts[2], ne) ||
        nv < 0 || nf < 0 || ne < 0)
        fail(file, lineRef(countsLine), "expected the vertex, face and edge counts (three whole numbers)");
    if (nv == 0 || nf == 0) fail(file, lineRef(countsLine), "the OFF file has no " + std::string(nv == 0 ? "vertices" : "faces"));
    std::string text = kw + "\n" + std::to_string(nv) + " " + std::to_string(nf) + " " + std::to_string(ne) + "\n";
    for (long long i = 0; i < nv; ++i) {
        if (!in.nextNonEmpty())
            fail(file, lineRef(in.number()),
                 "file ends after " + std::to_string(i) + " of " + std::to_string(nv) + " vertices (truncated?)");
        checkCoordinates(file, in.number(), tokens(in.line()), firstCoord, "vertex");
        text += in.line();
        text += '\n';
    }
    for (long long i = 0; i < nf; ++i) {
        if (!in.nextNonEmpty())
            fail(file, lineRef(in.number()),
                 "file ends after " + std::to_string(i) + " of " + std::to_string(nf) + " faces (truncated?)");
        const auto f = tokens(in.line());
        long long n = 0;
        if (!parseInt(f[0], n)) fail(file, lineRef(in.number()), "face vertex count " + shown(f[0]) + " is not an integer");
        if (n < 3) fail(file, lineRef(in.number()), "face needs at least 3 vertices, found " + std::to_string(n));
        if (static_cast<long long>(f.size()) < n + 1)
            fail(file, lineRef(in.number()),
                 "face announces " + std::to_string(n) + " vertices but lists " + std::to_string(f.size() - 1));
        for (std::size_t k = 1; k <= static_cast<std::size_t>(n); ++k) {
            long long idx = 0;
            if (!parseInt(f[k], idx))
                fail(file, lineRef(in.number()), "face vertex index " + shown(f[k]) + " is not an integer");
            if (idx < 0 || idx >= nv)
                fail(file, lineRef(in.number()),
                     "face refers to vertex " + std::to_string(idx) + " but the file has " + std::to_string(nv) +
                         " vertices (index out of range)");
        }
        text += in.line();
        text += '\n';
    }
    if (in.stream().bad()) fail(file, "", "read error");
    return text;
}

// ---- PLY -------------------------------------------------------------------------------

struct PlyProperty {
    std::string name;
    bool list = false;
    int size = 0;        // scalar size, or the list's item size
    int countSize = 0;   // list count size
    std::string type;        // scalar type, or the list's item type ("float", "uchar", ...)
    std::string countType;   // list count type
};
struct PlyElement {
    std::string name;
    long long count = 0;
    std::vector<PlyProperty> props;
};

int plyTypeSize(std::string_view t) {
    if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
    if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
    if (t == "int" || t == "uint" || t == "int32" || t == "uint32" || t == "float" || t == "float32") return 4;
    if (t == "double" || t == "float64") return 8;
    return 0;
}

// Empty when `t` is a value OpenMesh reads as PLY type `type`, else what is wrong.
std::string plyValueProblem(std::string_view t, const std::string& type) {
    if (type == "float" || type == "float32" || type == "double" || type == "float64") {
        double v = 0.0;
        if (!parseDouble(t, v)) return "is not a number";
        if (!std::isfinite(v)) return "is not a finite number";
        if ((type == "float" || type == "float32") && std::abs(v) > 3.4e38) return "is out of range for a float";
        return {};
    }
    long long v = 0;
    if (!parseInt(t, v)) return "is not an integer (the property is " + type + ")";
    long long lo = 0, hi = 0;
    if (type == "char" || type == "int8") lo = -128, hi = 127;
    else if (type == "uchar" || type == "uint8") lo = 0, hi = 255;
    else if (type == "short" || type == "int16") lo = -32768, hi = 32767;
    else if (type == "ushort" || type == "uint16") lo = 0, hi = 65535;
    else if (type == "int" || type == "int32") lo = -2147483648LL, hi = 2147483647LL;
    else lo = 0, hi = 4294967295LL;
    if (v < lo || v > hi) return "is out of range for " + type;
    return {};
}

void prescanPly(const fs::path& file, std::uintmax_t fileSize) {
    Lines in(file, '\0');
    if (!in.next() || tokens(in.line()) != std::vector<std::string_view>{"ply"})
        fail(file, lineRef(1), "not a PLY file: the first line is not 'ply'");
    std::string format;
    std::vector<PlyElement> elements;
    bool ended = false;
    while (!ended) {
        if (!in.next()) fail(file, lineRef(in.number()), "PLY header has no end_header (truncated?)");
        if (in.number() > 100000) fail(file, "", "PLY header is too long");
        const std::string where = lineRef(in.number());
        if (std::any_of(in.line().begin(), in.line().end(), [](char c) {
                return !std::isprint(static_cast<unsigned char>(c)) && c != '\t';
            }))
            fail(file, where, "PLY header line has non-text characters");
        const auto t = tokens(in.line());
        if (t.empty()) continue;
        const auto kw = t[0];
        if (kw == "format") {
            if (t.size() != 3 || t[2] != "1.0") fail(file, where, "expected 'format <type> 1.0'");
            format = std::string(t[1]);
            if (format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian")
                fail(file, where, "unknown PLY format " + shown(t[1]));
        } else if (kw == "element") {
            PlyElement e;
            if (t.size() != 3 || !parseInt(t[2], e.count) || e.count < 0)
                fail(file, where, "element line needs a name and a count");
            e.name = std::string(t[1]);
            if (!elements.empty() && elements.back().props.empty() && elements.back().count > 0)
                fail(file, where, "element '" + elements.back().name + "' has no properties");
            for (const PlyElement& other : elements)
                if (other.name == e.name) fail(file, where, "element '" + e.name + "' is declared twice");
            elements.push_back(std::move(e));
        } else if (kw == "property") {
            if (elements.empty()) fail(file, where, "property before any element");
            PlyProperty p;
            if (t.size() >= 5 && t[1] == "list") {
                p.list = true;
                p.countSize = plyTypeSize(t[2]);
                p.size = plyTypeSize(t[3]);
                p.countType = std::string(t[2]);
                p.type = std::string(t[3]);
                p.name = std::string(t[4]);
                if (p.countSize == 0 || p.size == 0) fail(file, where, "unknown PLY list type");
            } else if (t.size() >= 3 && t[1] != "list") {
                p.size = plyTypeSize(t[1]);
                p.type = std::string(t[1]);
                p.name = std::string(t[2]);
                if (p.size == 0) fail(file, where, "unknown PLY property type " + shown(t[1]));
            } else {
                fail(file, where, "malformed property line");
            }
            elements.back().props.push_back(std::move(p));
        } else if (kw == "end_header") {
            ended = true;
        } else if (kw != "comment" && kw != "obj_info") {
            fail(file, where, "unknown PLY header line " + shown(kw));
        }
    }
    if (format.empty()) fail(file, "", "PLY header has no format line");
    // Every element with a count has data (a count with no property to read was reserved
    // whole by OpenMesh: 41 GB from a 424-byte file).
    if (!elements.empty() && elements.back().props.empty() && elements.back().count > 0)
        fail(file, "", "element '" + elements.back().name + "' has no properties");
    for (const auto& e : elements) {
        if (e.name == "vertex" && std::any_of(e.props.begin(), e.props.end(), [](const PlyProperty& p) { return p.list; }))
            fail(file, "", "PLY vertex element with a list property is not supported");
        if (e.name == "face" &&
            (e.props.empty() || !e.props.front().list ||
             (e.props.front().name != "vertex_indices" && e.props.front().name != "vertex_index")))
            fail(file, "", "PLY face element must start with the list 'vertex_indices'");
    }

    long long nv = 0;
    for (const auto& e : elements)
        if (e.name == "vertex") nv = e.count;

    if (format != "ascii") {
        const std::streamoff header = in.stream().tellg();
        if (header < 0) fail(file, "", "read error");
        // The smallest data the header allows: faces of 3 vertices.
        long double need = 0.0L;
        for (const auto& e : elements) {
            long double bytes = 0.0L;
            for (const auto& p : e.props) bytes += p.list ? p.countSize + 3 * p.size : p.size;
            need += bytes * static_cast<long double>(e.count);
        }
        const auto have = static_cast<long double>(fileSize) - static_cast<long double>(header);
        if (need > have)
            fail(file, "", "PLY header announces at least " + std::to_string(static_cast<unsigned long long>(need)) +
                               " bytes of data but the file has " +
                               std::to_string(static_cast<long long>(have)) + " (truncated?)");
        return;
    }

    // OpenMesh reads ASCII PLY value by value with operator>>: a token it cannot read
    // ("inf", "nan", a float in an integer property, a value out of the type's range)
    // leaves its stream failed and the values after it unset. So every value of every
    // element is checked against its property's type, one element per line.
    for (const auto& e : elements) {
        std::array<std::size_t, 3> xyz{};
        const bool isVertex = e.name == "vertex";
        for (std::size_t axis = 0; axis < 3 && isVertex; ++axis) {
            const char* names[3] = {"x", "y", "z"};
            const auto it = std::find_if(e.props.begin(), e.props.end(),
                                         [&](const PlyProperty& p) { return p.name == names[axis]; });
            if (it == e.props.end()) fail(file, "", "PLY vertex element has no '" + std::string(names[axis]) + "'");
            xyz[axis] = static_cast<std::size_t>(it - e.props.begin());
        }
        const bool checkFace = e.name == "face" && !e.props.empty() && e.props.front().list;
        for (long long i = 0; i < e.count; ++i) {
            if (!in.nextNonEmpty())
                fail(file, lineRef(in.number()),
                     "file ends after " + std::to_string(i) + " of " + std::to_string(e.count) + " " + e.name +
                         " elements (truncated?)");
            const std::string where = lineRef(in.number());
            const auto t = tokens(in.line());
            std::size_t k = 0;   // next token
            for (std::size_t pi = 0; pi < e.props.size(); ++pi) {
                const PlyProperty& p = e.props[pi];
                const auto value = [&](const std::string& type, const std::string& what) {
                    if (k >= t.size())
                        fail(file, where, e.name + " has " + std::to_string(t.size()) + " values; its " + what +
                                              " is missing (one " + e.name + " per line)");
                    const std::string problem = plyValueProblem(t[k], type);
                    if (!problem.empty()) fail(file, where, e.name + " " + what + " " + shown(t[k]) + " " + problem);
                    return t[k++];
                };
                if (!p.list) {
                    if (isVertex && k < t.size() && (pi == xyz[0] || pi == xyz[1] || pi == xyz[2]))
                        checkCoordinates(file, in.number(), std::vector<std::string_view>(3, t[k]), 0, "vertex");
                    value(p.type, "property '" + p.name + "'");
                    continue;
                }
                long long n = 0;
                const std::string_view countToken = value(p.countType, "list '" + p.name + "' count");
                if (!parseInt(countToken, n) || n < 0)
                    fail(file, where, e.name + " list count " + shown(countToken) + " is not an integer");
                if (checkFace && pi == 0 && n < 3)
                    fail(file, where, "face needs at least 3 vertices, found " + std::to_string(n));
                if (static_cast<std::size_t>(n) > t.size() - k)
                    fail(file, where, e.name + " list '" + p.name + "' announces " + std::to_string(n) +
                                          " values but the line has " + std::to_string(t.size() - k));
                for (long long j = 0; j < n; ++j) {
                    const std::string_view item = value(p.type, "list '" + p.name + "' value");
                    if (checkFace && pi == 0) {
                        long long idx = 0;
                        if (!parseInt(item, idx))
                            fail(file, where, "face vertex index " + shown(item) + " is not an integer");
                        if (idx < 0 || idx >= nv)
                            fail(file, where, "face refers to vertex " + std::to_string(idx) + " but the file has " +
                                                  std::to_string(nv) + " vertices (index out of range)");
                    }
                }
            }
            if (k != t.size())
                fail(file, where, e.name + " has " + std::to_string(t.size()) + " values, expected " + std::to_string(k) +
                                      " (one " + e.name + " per line)");
        }
    }
}

// ---- STL -------------------------------------------------------------------------------

void prescanStl(const fs::path& file, std::uintmax_t fileSize) {
    std::ifstream bin(file, std::ios::binary);
    if (!bin) fail(file, "", "cannot open the file for reading");
    std::array<unsigned char, 84> head{};
    bin.read(reinterpret_cast<char*>(head.data()), static_cast<std::streamsize>(head.size()));
    const auto got = static_cast<std::size_t>(bin.gcount());
    if (got == head.size()) {
        const std::uint32_t n = static_cast<std::uint32_t>(head[80]) | static_cast<std::uint32_t>(head[81]) << 8 |
                                static_cast<std::uint32_t>(head[82]) << 16 | static_cast<std::uint32_t>(head[83]) << 24;
        if (84u + 50ull * n == fileSize) {
            if (n == 0) fail(file, "", "binary STL with no triangles (mesh has no faces)");
            return;   // binary; coordinates are checked after reading
        }
    }
    std::string_view start(reinterpret_cast<const char*>(head.data()), got);
    const auto b = start.find_first_not_of(" \t\r\n");
    if (b == std::string_view::npos || start.substr(b, 5) != "solid") {
        if (got == head.size()) {
            const std::uint32_t n = static_cast<std::uint32_t>(head[80]) | static_cast<std::uint32_t>(head[81]) << 8 |
                                    static_cast<std::uint32_t>(head[82]) << 16 |
                                    static_cast<std::uint32_t>(head[83]) << 24;
            fail(file, "", "not an ASCII STL (no 'solid'), and as binary STL its header announces " +
                               std::to_string(n) + " triangles (" + std::to_string(84u + 50ull * n) +
                               " bytes) but the file has " + std::to_string(fileSize) + " bytes (truncated?)");
        }
        fail(file, "", "not an STL file (too short for binary STL, and no 'solid' for ASCII STL)");
    }
    Lines in(file, '\0');
    bool inFacet = false;
    int corners = 0;
    std::size_t facets = 0, facetLine = 0;
    while (in.nextNonEmpty()) {
        const auto t = tokens(in.line());
        const auto kw = t[0];
        if (kw == "facet") {
            if (inFacet) fail(file, lineRef(in.number()), "'facet' inside a facet (missing 'endfacet')");
            inFacet = true;
            corners = 0;
            facetLine = in.number();
        } else if (kw == "vertex") {
            if (!inFacet) fail(file, lineRef(in.number()), "'vertex' outside a facet");
            checkCoordinates(file, in.number(), t, 1, "vertex");
            ++corners;
        } else if (kw == "endfacet") {
            if (!inFacet) fail(file, lineRef(in.number()), "'endfacet' without 'facet'");
            if (corners != 3)
                fail(file, lineRef(in.number()), "facet has " + std::to_string(corners) + " vertices, expected 3");
            inFacet = false;
            ++facets;
        } else if (kw != "solid" && kw != "endsolid" && kw != "outer" && kw != "endloop") {
            fail(file, lineRef(in.number()), "not an ASCII STL keyword: " + shown(kw));
        }
    }
    if (inFacet) fail(file, lineRef(facetLine), "file ends inside the facet that starts here (truncated?)");
    if (facets == 0) fail(file, "", "mesh has no faces");
}

// ---- OM --------------------------------------------------------------------------------

// OpenMesh's OM reader asserts on unexpected chunk layouts and writes through the
// topology indices it reads, so the chunks are walked and checked here first. Only the
// chunks that OpenMesh writes for points, normals, texture coordinates, colours and
// topology are accepted.
struct OmChunkHeader {
    bool named;
    unsigned entity, type, isFloat, dims, bits;
};

void prescanOm(const fs::path& file, std::uintmax_t fileSize) {
    std::ifstream bin(file, std::ios::binary);
    if (!bin) fail(file, "", "cannot open the file for reading");
    std::vector<unsigned char> d(static_cast<std::size_t>(fileSize));
    bin.read(reinterpret_cast<char*>(d.data()), static_cast<std::streamsize>(d.size()));
    if (bin.gcount() != static_cast<std::streamsize>(d.size())) fail(file, "", "read error");
    if (d.size() < 16 || d[0] != 'O' || d[1] != 'M') fail(file, "", "not an OpenMesh OM file (no 'OM' header)");
    if (d[2] != 'T' && d[2] != 'Q' && d[2] != 'P') fail(file, "", "OM header has an unknown mesh type");
    auto u32 = [&](std::size_t at) {
        return static_cast<std::uint32_t>(d[at]) | static_cast<std::uint32_t>(d[at + 1]) << 8 |
               static_cast<std::uint32_t>(d[at + 2]) << 16 | static_cast<std::uint32_t>(d[at + 3]) << 24;
    };
    const unsigned version = d[3];
    const std::uint64_t nv = u32(4), nf = u32(8), ne = u32(12);
    if (nv * 12 > fileSize || nf > fileSize || ne > fileSize)
        fail(file, "", "OM header announces " + std::to_string(nv) + " vertices and " + std::to_string(nf) +
                           " faces, more than a " + std::to_string(fileSize) + "-byte file can hold (truncated?)");
    const bool topologyFormat = version >= (2u << 5);   // OM 2.0 and later store halfedges
    const std::string at = "byte ";
    std::size_t pos = 16;
    bool havePos = false, haveHalfedges = false, haveFaces = false;
    auto need = [&](std::uint64_t bytes, const char* what) {
        if (pos + bytes > d.size())
            fail(file, at + std::to_string(pos),
                 std::string(what) + " needs " + std::to_string(bytes) + " bytes, the file has " +
                     std::to_string(d.size() - pos) + " left (truncated?)");
    };
    // Reads a signed integer of `size` bytes (little endian).
    auto readInt = [&](std::size_t size) {
        std::uint64_t v = 0;
        for (std::size_t k = 0; k < size; ++k) v |= static_cast<std::uint64_t>(d[pos + k]) << (8 * k);
        pos += size;
        if (size < 8 && (v >> (8 * size - 1)) != 0) v |= ~std::uint64_t(0) << (8 * size);
        return static_cast<std::int64_t>(v);
    };
    auto checkRange = [&](std::int64_t v, std::int64_t lo, std::uint64_t hiExcl, const char* what) {
        if (v < lo || (v >= 0 && static_cast<std::uint64_t>(v) >= hiExcl))
            fail(file, at + std::to_string(pos), std::string("OM topology has ") + what + " " + std::to_string(v) +
                                                     " out of range (corrupt file)");
    };
    while (pos < d.size()) {
        need(2, "chunk header");
        const unsigned h = static_cast<unsigned>(d[pos]) | static_cast<unsigned>(d[pos + 1]) << 8;
        const OmChunkHeader c{((h >> 1) & 1u) != 0, (h >> 2) & 7u, (h >> 5) & 15u, (h >> 10) & 1u, ((h >> 11) & 7u) + 1,
                              (h >> 14) & 3u};
        const std::string where = at + std::to_string(pos);
        pos += 2;
        if (c.entity == 7) return;   // sentinel: the reader stops here
        if (c.named) fail(file, where, "OM custom properties are not supported");
        auto vectors = [&](std::uint64_t count, unsigned dims, bool isFloat, std::uint64_t bytesEach, const char* what) {
            if (c.dims != dims || c.isFloat != (isFloat ? 1u : 0u) || c.bits != 0)
                fail(file, where, std::string("OM ") + what + " chunk has an unexpected layout");
            need(count * bytesEach, what);
            pos += static_cast<std::size_t>(count * bytesEach);
        };
        const std::size_t intSize = std::size_t(1) << c.bits;
        switch (c.entity) {
        case 0:   // vertices
            if (c.type != 0 && !havePos) fail(file, where, "OM vertex data before the vertex positions");
            if (c.type == 0) {
                if (havePos) fail(file, where, "OM file has two position chunks");
                vectors(nv, 3, true, 12, "vertex position");
                havePos = true;
            } else if (c.type == 1) {
                vectors(nv, 3, true, 12, "vertex normal");
            } else if (c.type == 2) {
                vectors(nv, 2, true, 8, "texture coordinate");
            } else if (c.type == 4) {
                vectors(nv, 3, false, 3, "vertex colour");
            } else if (c.type == 7) {
                need(nv * intSize, "vertex topology");
                for (std::uint64_t i = 0; i < nv; ++i) checkRange(readInt(intSize), -1, 2 * ne, "halfedge");
            } else {
                fail(file, where, "unsupported OM vertex chunk (type " + std::to_string(c.type) + ")");
            }
            break;
        case 2:   // faces
            if (c.type == 7) {
                if (haveFaces) fail(file, where, "OM file has two face topology chunks");
                haveFaces = true;
                if (topologyFormat) {
                    need(nf * intSize, "face topology");
                    for (std::uint64_t i = 0; i < nf; ++i) checkRange(readInt(intSize), 0, 2 * ne, "halfedge");
                } else {
                    for (std::uint64_t i = 0; i < nf; ++i) {
                        std::uint64_t n = d[2] == 'T' ? 3 : 4;
                        if (d[2] == 'P') {
                            need(2, "face size");
                            n = static_cast<std::uint64_t>(readInt(2)) & 0xFFFFu;
                        }
                        need(n * intSize, "face");
                        pos += static_cast<std::size_t>(n * intSize);
                    }
                }
            } else if (c.type == 1) {
                vectors(nf, 3, true, 12, "face normal");
            } else if (c.type == 4) {
                vectors(nf, 3, false, 3, "face colour");
            } else {
                fail(file, where, "unsupported OM face chunk (type " + std::to_string(c.type) + ")");
            }
            break;
        case 6:   // halfedges
            if (c.type != 7) fail(file, where, "unsupported OM halfedge chunk (type " + std::to_string(c.type) + ")");
            if (haveHalfedges) fail(file, where, "OM file has two halfedge topology chunks");
            haveHalfedges = true;
            need(ne * 6 * intSize, "halfedge topology");
            for (std::uint64_t e = 0; e < 2 * ne; ++e) {
                checkRange(readInt(intSize), 0, 2 * ne, "next halfedge");
                checkRange(readInt(intSize), 0, nv, "vertex");
                checkRange(readInt(intSize), -1, nf, "face");
            }
            break;
        default:
            fail(file, where, "unsupported OM chunk (entity " + std::to_string(c.entity) + ")");
        }
    }
    if (topologyFormat && nf > 0 && (!haveHalfedges || !haveFaces))
        fail(file, "", "OM file has no topology (truncated?)");
}

// After OpenMesh has read an OM file: every face's halfedge loop closes and stays on
// that face (face iteration would otherwise not end).
void checkFaceLoops(const fs::path& file, const OmPolyMesh& om) {
    const auto nh = static_cast<int>(om.n_halfedges());
    for (const auto fh : om.all_faces()) {
        const auto h0 = om.halfedge_handle(fh);
        if (h0.idx() < 0 || h0.idx() >= nh) fail(file, "face " + std::to_string(fh.idx()), "corrupt topology");
        auto h = h0;
        int steps = 0;
        do {
            if (h.idx() < 0 || h.idx() >= nh || om.face_handle(h) != fh || ++steps > nh ||
                om.to_vertex_handle(h).idx() < 0 ||
                static_cast<std::size_t>(om.to_vertex_handle(h).idx()) >= om.n_vertices())
                fail(file, "face " + std::to_string(fh.idx()), "corrupt topology");
            h = om.next_halfedge_handle(h);
        } while (h != h0);
    }
}

// ---- Conversion ------------------------------------------------------------------------

bool finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

MeshData fromOpenMesh(const fs::path& file, OmPolyMesh& om, const OpenMesh::IO::Options& opt) {
    MeshData m;
    m.positions.reserve(om.n_vertices());
    for (const auto vh : om.vertices()) {
        const auto& p = om.point(vh);
        const glm::vec3 q{p[0], p[1], p[2]};
        if (!finite(q))
            fail(file, "vertex " + std::to_string(vh.idx() + 1),
                 "non-finite coordinate (" + std::to_string(q.x) + ", " + std::to_string(q.y) + ", " +
                     std::to_string(q.z) + ")");
        m.positions.push_back(q);
    }
    m.triangles.reserve(om.n_faces());
    std::vector<unsigned> corners;
    for (const auto fh : om.faces()) {
        corners.clear();
        for (const auto vh : om.fv_range(fh)) corners.push_back(static_cast<unsigned>(vh.idx()));
        for (std::size_t k = 1; k + 1 < corners.size(); ++k)
            m.triangles.emplace_back(corners[0], corners[k], corners[k + 1]);
    }
    if (opt.check(OpenMesh::IO::Options::VertexTexCoord) && om.has_vertex_texcoords2D()) {
        m.uvs.reserve(m.positions.size());
        for (const auto vh : om.vertices()) {
            const auto& t = om.texcoord2D(vh);
            const glm::vec2 uv{t[0], t[1]};
            m.uvs.push_back(std::isfinite(uv.x) && std::isfinite(uv.y) ? uv : glm::vec2(0.0f));
        }
    }
    if (opt.check(OpenMesh::IO::Options::VertexNormal) && om.has_vertex_normals()) {
        m.normals.reserve(m.positions.size());
        bool allGood = true;
        for (const auto vh : om.vertices()) {
            const auto& n = om.normal(vh);
            glm::vec3 q{n[0], n[1], n[2]};
            const float len = finite(q) ? glm::length(q) : 0.0f;
            if (len > 1e-20f && std::isfinite(len)) {
                q /= len;
            } else {
                q = glm::vec3(0.0f);
                allGood = false;
            }
            m.normals.push_back(q);
        }
        if (!allGood) {
            const auto computed = computeVertexNormals(m.positions, m.triangles);
            for (std::size_t i = 0; i < m.normals.size(); ++i)
                if (m.normals[i] == glm::vec3(0.0f)) m.normals[i] = computed[i];
        }
    } else {
        m.normals = computeVertexNormals(m.positions, m.triangles);
    }
    m.subMeshes.push_back(SubMesh{file.stem().string(), 0, m.triangles.size(), {}, {}, {}, glm::dvec4(1.0), {}});
    return m;
}

const char* formatName(const std::string& ext) {
    if (ext == ".obj") return "OBJ";
    if (ext == ".off") return "OFF";
    if (ext == ".ply") return "PLY";
    if (ext == ".stl") return "STL";
    return "OM";
}

}  // namespace

const std::vector<std::string>& supportedMeshExtensions() {
    static const std::vector<std::string> exts{".obj", ".off", ".ply", ".stl", ".om",  ".gltf", ".glb",
                                               ".vrm", ".fbx", ".dae", ".x",   ".md2", ".pmx"};
    return exts;
}

namespace detail {
bool isAssimpMeshExtension(const std::string& ext) {
    static const std::vector<std::string> exts{".gltf", ".glb", ".vrm", ".fbx", ".dae", ".x", ".md2", ".pmx"};
    return std::find(exts.begin(), exts.end(), ext) != exts.end();
}
}  // namespace detail

std::optional<std::size_t> findSubMesh(const MeshData& mesh, std::string_view name) {
    for (std::size_t i = 0; i < mesh.subMeshes.size(); ++i)
        if (mesh.subMeshes[i].name == name) return i;
    return std::nullopt;
}

namespace {

// What loadMesh checks before reading a mesh (and meshBounds before using its cache): a
// regular file within the size limit, a known extension, content that matches it.
struct CheckedMeshFile {
    std::uintmax_t size = 0;
    std::string ext;   // lower case, with the dot
};
CheckedMeshFile checkMeshFile(const fs::path& file) {
    CheckedMeshFile c;
    c.size = checkedAssetFileSize(file);
    c.ext = lowerExtension(file);
    const auto& exts = supportedMeshExtensions();
    if (std::find(exts.begin(), exts.end(), c.ext) == exts.end()) {
        std::string list;
        for (const auto& e : exts) list += (list.empty() ? "" : ", ") + e;
        fail(file, "", "unknown mesh format " + shown(c.ext.empty() ? std::string("(no extension)") : c.ext) +
                           " (supported: " + list + ")");
    }
    detail::checkContentMatchesExtension(file, c.ext);
    return c;
}

}  // namespace

namespace detail {
void checkMeshFileForCharacter(const std::filesystem::path& file) { (void)checkMeshFile(file); }
}  // namespace detail

MeshData loadMesh(const std::filesystem::path& file, const AssetAccess& access) {
    const auto [size, ext] = checkMeshFile(file);
    if (detail::isAssimpMeshExtension(ext)) return restMesh(detail::loadCharacterWithAssimp(file, access));

    std::string offText;  // OFF is handed to OpenMesh as checked text (prescanOff)
    if (ext == ".obj") prescanObj(file, access);
    else if (ext == ".off") offText = prescanOff(file);
    else if (ext == ".ply") prescanPly(file, size);
    else if (ext == ".stl") prescanStl(file, size);
    else prescanOm(file, size);

    OmPolyMesh om;
    om.request_vertex_normals();
    om.request_vertex_texcoords2D();
    OpenMesh::IO::Options opt = OpenMesh::IO::Options::VertexNormal | OpenMesh::IO::Options::VertexTexCoord;
    std::string messages;
    {
        OpenMeshMessages capture;
        bool ok = false;
        try {
            if (ext == ".off") {
                std::istringstream text(offText);
                ok = OpenMesh::IO::read_mesh(om, text, ".off", opt, true);
            } else {
                ok = OpenMesh::IO::read_mesh(om, file.string(), opt, true);
            }
        } catch (const std::bad_alloc&) {
            fail(file, "", "the file announces more data than fits in memory");
        } catch (const std::exception& e) {
            fail(file, "", std::string("could not be read as ") + formatName(ext) + ": " + e.what());
        }
        messages = capture.text();
        if (!ok) {
            const std::string first = capture.firstLine();
            fail(file, "", std::string("could not be read as ") + formatName(ext) +
                               (first.empty() ? std::string() : " (" + first + ")"));
        }
    }
    if (messages.find("invalid vertex index") != std::string::npos)
        fail(file, "", "a face refers to a vertex that does not exist (index out of range)");
    if (om.n_faces() == 0) fail(file, "", "mesh has no faces");
    if (ext == ".om") checkFaceLoops(file, om);
    MeshData m = fromOpenMesh(file, om, opt);
    if (m.triangles.empty()) fail(file, "", "mesh has no faces");
    return m;
}

void saveMesh(const MeshData& mesh, const std::filesystem::path& file) {
    const std::string ext = lowerExtension(file);
    static const std::vector<std::string> exts{".obj", ".off", ".ply", ".stl", ".om"};
    if (std::find(exts.begin(), exts.end(), ext) == exts.end())
        fail(file, "", "cannot write mesh format " + shown(ext) + " (supported: .obj .off .ply .stl .om)");
    const std::size_t nv = mesh.positions.size();
    if (!mesh.normals.empty() && mesh.normals.size() != nv)
        fail(file, "", "mesh has " + std::to_string(mesh.normals.size()) + " normals for " + std::to_string(nv) +
                           " positions");
    if (!mesh.uvs.empty() && mesh.uvs.size() != nv)
        fail(file, "", "mesh has " + std::to_string(mesh.uvs.size()) + " UVs for " + std::to_string(nv) + " positions");
    for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
        const auto& t = mesh.triangles[i];
        if (t.x >= nv || t.y >= nv || t.z >= nv)
            fail(file, "triangle " + std::to_string(i), "index out of range");
    }

    OmTriMesh om;
    om.request_vertex_normals();
    const bool uvs = mesh.hasUvs();
    if (uvs) om.request_vertex_texcoords2D();
    const std::vector<glm::vec3> normals =
        mesh.normals.empty() ? computeVertexNormals(mesh.positions, mesh.triangles) : mesh.normals;
    auto addVertex = [&](std::size_t i) {
        const glm::vec3& p = mesh.positions[i];
        const auto vh = om.add_vertex(OmTriMesh::Point(p.x, p.y, p.z));
        om.set_normal(vh, OmTriMesh::Normal(normals[i].x, normals[i].y, normals[i].z));
        if (uvs) om.set_texcoord2D(vh, OmTriMesh::TexCoord2D(mesh.uvs[i].x, mesh.uvs[i].y));
        return vh;
    };
    // STL holds only triangles with their face normals.
    OpenMesh::IO::Options opt = OpenMesh::IO::Options::Binary;
    if (ext != ".stl") {
        opt += OpenMesh::IO::Options::VertexNormal;
        if (uvs) opt += OpenMesh::IO::Options::VertexTexCoord;
        if (ext == ".obj" || ext == ".off") opt -= OpenMesh::IO::Options::Binary;
    }
    bool ok = false;
    std::string first;
    {
        OpenMeshMessages capture;
        for (std::size_t i = 0; i < nv; ++i) addVertex(i);
        for (const auto& t : mesh.triangles) {
            if (t.x == t.y || t.y == t.z || t.x == t.z) continue;
            const std::array<unsigned, 3> idx{t.x, t.y, t.z};
            std::vector<OmTriMesh::VertexHandle> vh;
            for (unsigned i : idx) vh.emplace_back(static_cast<int>(i));
            if (!om.add_face(vh).is_valid()) {
                // Not manifold at this face: give it its own copies of the vertices.
                for (std::size_t k = 0; k < 3; ++k) vh[k] = addVertex(idx[k]);
                om.add_face(vh);
            }
        }
        if (ext == ".stl") {
            om.request_face_normals();
            om.update_face_normals();
        }
        try {
            ok = OpenMesh::IO::write_mesh(om, file.string(), opt, 9);
        } catch (const std::exception& e) {
            throw RuntimeFailure(file.string() + ": could not write the mesh: " + e.what());
        }
        first = capture.firstLine();
    }
    if (!ok)
        throw RuntimeFailure(file.string() + ": could not write the mesh" + (first.empty() ? "" : " (" + first + ")"));
}

std::vector<glm::vec3> computeVertexNormals(const std::vector<glm::vec3>& positions,
                                            const std::vector<glm::uvec3>& triangles) {
    std::vector<glm::dvec3> acc(positions.size(), glm::dvec3(0.0));
    for (const auto& t : triangles) {
        const std::array<unsigned, 3> idx{t.x, t.y, t.z};
        if (idx[0] >= positions.size() || idx[1] >= positions.size() || idx[2] >= positions.size()) continue;
        const std::array<glm::dvec3, 3> p{glm::dvec3(positions[idx[0]]), glm::dvec3(positions[idx[1]]),
                                          glm::dvec3(positions[idx[2]])};
        const glm::dvec3 cross = glm::cross(p[1] - p[0], p[2] - p[0]);
        const double twiceArea = glm::length(cross);
        if (!(twiceArea > 0.0) || !std::isfinite(twiceArea)) continue;
        const glm::dvec3 faceNormal = cross / twiceArea;
        for (std::size_t k = 0; k < 3; ++k) {
            const glm::dvec3 a = p[(k + 1) % 3] - p[k], b = p[(k + 2) % 3] - p[k];
            const double la = glm::length(a), lb = glm::length(b);
            if (!(la > 0.0) || !(lb > 0.0)) continue;
            const double angle = std::acos(std::clamp(glm::dot(a, b) / (la * lb), -1.0, 1.0));
            acc[idx[k]] += faceNormal * (0.5 * twiceArea * angle);
        }
    }
    Aabb box;
    for (const auto& p : positions) box.extend(glm::dvec3(p));
    std::vector<glm::vec3> out(positions.size());
    for (std::size_t i = 0; i < positions.size(); ++i) {
        glm::dvec3 n = acc[i];
        double len = glm::length(n);
        if (!(len > 1e-300) || !std::isfinite(len)) {
            n = box.empty() ? glm::dvec3(0.0) : glm::dvec3(positions[i]) - box.centre();
            len = glm::length(n);
            if (!(len > 1e-12) || !std::isfinite(len)) {
                n = glm::dvec3(0.0, 1.0, 0.0);
                len = 1.0;
            }
        }
        out[i] = glm::vec3(n / len);
    }
    return out;
}

Aabb boundingBox(const MeshData& mesh) {
    Aabb box;
    if (mesh.triangles.empty()) {
        for (const auto& p : mesh.positions) box.extend(glm::dvec3(p));
        return box;
    }
    std::vector<bool> used(mesh.positions.size(), false);
    for (const auto& t : mesh.triangles)
        for (unsigned i : {t.x, t.y, t.z})
            if (i < used.size()) used[i] = true;
    for (std::size_t i = 0; i < used.size(); ++i)
        if (used[i]) box.extend(glm::dvec3(mesh.positions[i]));
    return box;
}

Aabb boundingBox(const MeshData& mesh, std::size_t subMesh) {
    Aabb box;
    if (subMesh >= mesh.subMeshes.size()) return box;
    const SubMesh& s = mesh.subMeshes[subMesh];
    const std::size_t end = std::min(mesh.triangles.size(), s.firstTriangle + s.triangleCount);
    for (std::size_t t = s.firstTriangle; t < end; ++t)
        for (unsigned i : {mesh.triangles[t].x, mesh.triangles[t].y, mesh.triangles[t].z})
            if (i < mesh.positions.size()) box.extend(glm::dvec3(mesh.positions[i]));
    return box;
}

// ---- the bounds cache ------------------------------------------------------------------

namespace {

// Bumped when loading can give another box for the same bytes (a change to the importers
// or the pre-scans that keeps or drops other triangles): older entries are then not found.
constexpr int kMeshBoundsRevision = 2;   // 2: skinned meshes at their rest pose, morph default weights

// The cache file of `file`'s bytes: FOLDER/mesh-bounds/VERSION-rN/SHA256.EXT (the version
// reduced to letters, digits, '.', '_' and '-').
fs::path boundsEntry(const fs::path& file, const std::string& ext, const MeshBoundsCache& cache) {
    std::string version = cache.version.empty() ? std::string("unknown") : cache.version;
    for (char& c : version)
        if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '_' && c != '-') c = '_';
    return cache.folder / "mesh-bounds" / (version + "-r" + std::to_string(kMeshBoundsRevision)) /
           (sha256OfFile(file) + ext);
}

// "glint-mesh-bounds 1" and the six numbers min x y z, max x y z as C99 hex floats
// (exact); nullopt for anything else.
std::optional<Aabb> readBoundsEntry(const fs::path& entry) {
    std::ifstream in(entry, std::ios::binary);
    if (!in) return std::nullopt;
    std::string head;
    std::getline(in, head);
    if (head != "glint-mesh-bounds 1") return std::nullopt;
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (text.size() > 1024) return std::nullopt;
    double v[6];
    const char* p = text.c_str();
    for (double& x : v) {
        char* end = nullptr;
        x = std::strtod(p, &end);
        if (end == p || !std::isfinite(x)) return std::nullopt;
        p = end;
    }
    while (*p == ' ' || *p == '\n') ++p;
    if (*p != '\0') return std::nullopt;
    Aabb box;
    box.min = {v[0], v[1], v[2]};
    box.max = {v[3], v[4], v[5]};
    if (box.empty()) return std::nullopt;
    return box;
}

void writeBoundsEntry(const fs::path& entry, const Aabb& box) {
    std::string text = "glint-mesh-bounds 1\n";
    char buf[64];
    for (const double x : {box.min.x, box.min.y, box.min.z, box.max.x, box.max.y, box.max.z}) {
        std::snprintf(buf, sizeof buf, "%a\n", x);
        text += buf;
    }
    std::error_code ec;
    fs::create_directories(entry.parent_path(), ec);
    if (ec) return;
    try {
        writeFileAtomically(entry, text);
    } catch (const RuntimeFailure&) {
        // A cache that can't be written (read-only home, full disk) only costs the next load.
    }
}

}  // namespace

Aabb meshBounds(const std::filesystem::path& file, const AssetAccess& access, const MeshBoundsCache& cache) {
    if (cache.folder.empty()) return boundingBox(loadMesh(file, access));
    const std::string ext = checkMeshFile(file).ext;
    const fs::path entry = boundsEntry(file, ext, cache);
    if (const std::optional<Aabb> known = readBoundsEntry(entry)) return *known;
    const Aabb box = boundingBox(loadMesh(file, access));
    // Stored only when the bytes loaded are the bytes hashed (the file did not change meanwhile).
    if (!box.empty() && boundsEntry(file, ext, cache) == entry) writeBoundsEntry(entry, box);
    return box;
}

}  // namespace glint
