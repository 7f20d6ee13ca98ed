#pragma once
// Glint's OpenImageIO part: a shared module of its own (glint-oiio.so, built from
// core/oiio_module/) that glint_core opens the first time it needs it (docs/architecture.md,
// "Which library reads and writes what"). Debian's OpenImageIO loads about 250 shared
// libraries (OpenCV, ffmpeg) into every process that links it; Glint writes PNG and
// OpenEXR, and checks its own such files, through libpng and OpenEXR directly
// (io/png_codec.hpp, io/exr_codec.hpp), so `glint bake` to PNG/EXR, `validate`, `nodes`
// and `farm plan` never load it. What only OpenImageIO does comes through here: reading
// textures of any format, writing and checking TIFF.
//
// The module is a thin adapter: every check, limit and message stays in glint_core
// (io/image.cpp). Both sides are built together by the same compiler, so the interface
// is C++; kApiVersion changes with it.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace glint::oiio {

inline constexpr int kApiVersion = 2;

enum class Sample { U8, U16, Half, Float };

// What an opened file's header says (OpenImageIO's ImageSpec, the parts Glint uses).
struct Header {
    int width = 0;
    int height = 0;
    int depth = 1;
    int channels = 0;
    int x = 0;   // data window origin
    int y = 0;
    int tileHeight = 0;   // 0: scanlines
    std::string formatName;   // OpenImageIO's name of the format ("png", "openexr", "tiff")
};

class Reader {
public:
    Reader() = default;
    Reader(const Reader&) = delete;
    Reader& operator=(const Reader&) = delete;
    virtual ~Reader() = default;
    virtual const Header& header() const = 0;
    virtual std::string stringAttribute(const std::string& key) const = 0;
    // Every channel as float, rows [y0, y1) of the data window, into `out`; false: error().
    virtual bool readRows(int y0, int y1, float* out) = 0;
    virtual bool readAll(float* out) = 0;
    virtual std::string error() = 0;   // the last error, possibly several lines
};

struct WriteSpec {
    std::string format;   // OpenImageIO's writer name ("tiff")
    int width = 0;
    int height = 0;
    int channels = 4;   // RGBA, alpha last
    Sample sample = Sample::U8;
    std::vector<std::pair<std::string, std::string>> strings;   // spec attributes, in order
    std::vector<std::pair<std::string, int>> ints;
};

struct Api {
    int version = 0;
    // Opens `path` with the reader named `reader` ("png", "jpeg", ...), or by the file's
    // name and contents when empty; unassociatedAlpha leaves alpha as stored. Null on
    // failure, with `error` set and `noReader` true when there is no such reader.
    // OpenImageIO's readers may throw (std::length_error, std::bad_alloc): the caller
    // catches.
    std::unique_ptr<Reader> (*open)(const std::string& path, const std::string& reader, bool unassociatedAlpha,
                                    std::string& error, bool& noReader) = nullptr;
    // The same for an image held in memory, `size` bytes at `data` (alive as long as the
    // Reader is), through OpenImageIO's IOMemReader; `reader` names the format (not empty),
    // `name` is what OpenImageIO's messages call it. Null on failure as above, also when the
    // reader does not read from memory.
    std::unique_ptr<Reader> (*openMemory)(const void* data, std::size_t size, const std::string& reader,
                                          const std::string& name, bool unassociatedAlpha, std::string& error,
                                          bool& noReader) = nullptr;
    // Writes the image to `path`; empty when written, else why.
    std::string (*write)(const std::string& path, const WriteSpec& spec, const void* samples) = nullptr;
};

// The module, opened on first use (thread-safe). Throws RuntimeFailure naming the
// module's path and why when it cannot be opened (docs/architecture.md says where it is
// looked for: GLINT_OIIO_MODULE, then next to the program, then the build tree).
const Api& module();

}  // namespace glint::oiio

// The module's one export.
extern "C" const glint::oiio::Api* glint_oiio_api();
