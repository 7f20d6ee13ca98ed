#include "io/png_codec.hpp"

#include <png.h>
#include <zlib.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <new>
#include <stdexcept>
#include <system_error>

#include "glint/io/asset_access.hpp"

namespace glint::png {

// [SECTION] libpng errors
//
// libpng reports an error by calling the error function and then longjmp-ing to the
// setjmp of png_jmpbuf (libpng-manual.txt, "Setting up error handling"); it is C, so a C++
// exception thrown through its frames is undefined. Every setjmp here is in a small
// function whose locals are trivially destructible and which calls only libpng between
// setjmp and its return (C++ [csetjmp.syn]: a longjmp is defined where a throw would run
// no destructor); it reports failure by its return value, with libpng's message in a
// buffer the caller owns. The C++ objects (bytes, strings, the row buffer, the file) live
// in the callers, which never call setjmp.

namespace {

// libpng's message, truncated to the buffer (its messages are short: png_error's own
// buffer holds 196 bytes), and the last warning: libpng sometimes says why in a warning
// before a general error ("Image width exceeds user limit in IHDR", then "Invalid IHDR
// data").
struct Failure {
    char message[256] = {};
    char warning[256] = {};
};

void keepText(char (&to)[256], const char* text) {
    std::size_t n = 0;
    if (text != nullptr)
        for (; n + 1 < sizeof to && text[n] != '\0'; ++n) to[n] = text[n];
    to[n] = '\0';
}

void keepMessage(Failure& f, const char* message) { keepText(f.message, message); }

// The error function must not return: libpng's default handler, which it falls back to
// when one does, prints the message on stderr before its longjmp.
[[noreturn]] void onError(png_structp png, png_const_charp message) {
    keepMessage(*static_cast<Failure*>(png_get_error_ptr(png)), message);
    png_longjmp(png, 1);
}

// Warnings are kept quiet (libpng's default prints them on stderr): a file either
// decodes or it does not, and the last one only adds to an error's message.
void onWarning(png_structp png, png_const_charp message) {
    keepText(static_cast<Failure*>(png_get_error_ptr(png))->warning, message);
}

std::string messageOf(const Failure& f, const char* otherwise) {
    std::string text = f.message[0] != '\0' ? std::string(f.message) : std::string(otherwise);
    if (f.warning[0] != '\0') text += " (" + std::string(f.warning) + ")";
    return text;
}

}  // namespace

// [SECTION] writing

namespace {

// Where the write function appends the file's bytes (png_get_io_ptr).
struct Sink {
    std::string* bytes = nullptr;
};

void appendBytes(png_structp png, png_bytep data, std::size_t length) {
    auto* sink = static_cast<Sink*>(png_get_io_ptr(png));
    bool appended = true;
    // A bad_alloc must not leave through libpng: caught here, it becomes libpng's error,
    // raised once the catch block (and the exception object) is gone.
    try {
        sink->bytes->append(reinterpret_cast<const char*>(data), length);
    } catch (...) {
        appended = false;
    }
    if (!appended) png_error(png, "out of memory for the encoded file");
}

void flushNothing(png_structp) {}

// Everything the encoding needs, prepared by encode(): plain pointers and numbers only.
struct WriteJob {
    png_structp png = nullptr;
    png_infop info = nullptr;
    png_uint_32 width = 0, height = 0;
    int bits = 8;
    const unsigned char* samples = nullptr;
    std::size_t rowBytes = 0;
    int zlibLevel = 6;
    int filters = 0;
    bool srgb = true;
    png_text* text = nullptr;
    int textCount = 0;
    Sink* sink = nullptr;
    Failure* failure = nullptr;
};

// Encodes into job.sink; false with job.failure's message when libpng raised an error.
// The structs are in the job, not in locals, so that the longjmp cannot clobber them.
bool writePng(WriteJob& job) {
    job.png = png_create_write_struct(PNG_LIBPNG_VER_STRING, job.failure, onError, onWarning);
    if (job.png == nullptr) return false;
    job.info = png_create_info_struct(job.png);
    if (job.info == nullptr) {
        keepMessage(*job.failure, "out of memory for libpng's info struct");
        png_destroy_write_struct(&job.png, nullptr);
        return false;
    }
    if (setjmp(png_jmpbuf(job.png))) {
        png_destroy_write_struct(&job.png, &job.info);
        return false;
    }
    png_set_write_fn(job.png, job.sink, appendBytes, flushNothing);
    png_set_compression_level(job.png, job.zlibLevel);
    // zlib's default strategy, as OpenImageIO asks for: libpng's own choice is Z_FILTERED
    // whenever rows are filtered, which gave other (larger) bytes than OpenImageIO's files.
    png_set_compression_strategy(job.png, Z_DEFAULT_STRATEGY);
    if (job.filters != 0) png_set_filter(job.png, PNG_FILTER_TYPE_BASE, job.filters);
    png_set_IHDR(job.png, job.info, job.width, job.height, job.bits, PNG_COLOR_TYPE_RGB_ALPHA, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    // libpng writes gAMA, then sRGB, then cHRM (png_write_info_before_PLTE), and oFFs and
    // the text after them: the order OpenImageIO's files have.
    if (job.srgb)
        png_set_sRGB_gAMA_and_cHRM(job.png, job.info, PNG_sRGB_INTENT_ABSOLUTE);
    else
        png_set_gAMA_fixed(job.png, job.info, PNG_FP_1);
    png_set_oFFs(job.png, job.info, 0, 0, PNG_OFFSET_PIXEL);
    if (job.textCount > 0) png_set_text(job.png, job.info, job.text, job.textCount);
    png_write_info(job.png, job.info);
    // PNG stores 16-bit samples big-endian; libpng swaps a copy of each row, not the
    // caller's samples.
    if (job.bits == 16 && std::endian::native == std::endian::little) png_set_swap(job.png);
    for (png_uint_32 y = 0; y < job.height; ++y) png_write_row(job.png, job.samples + job.rowBytes * y);
    png_write_end(job.png, nullptr);
    png_destroy_write_struct(&job.png, &job.info);
    return true;
}

}  // namespace

std::string encode(int width, int height, int bits, const void* samples, const EncodeOptions& options, const Text& text) {
    if (width < 1 || height < 1)
        throw std::runtime_error("cannot encode a PNG of " + std::to_string(width) + " x " + std::to_string(height) +
                                 " pixels");
    if (bits != 8 && bits != 16) throw std::runtime_error("PNG samples are 8 or 16 bits, not " + std::to_string(bits));
    if (samples == nullptr) throw std::runtime_error("cannot encode a PNG without samples");
    if (text.size() > static_cast<std::size_t>(std::numeric_limits<int>::max()))
        throw std::runtime_error("too many PNG text entries");

    // png_set_text copies keys and texts, so pointing into the caller's (const) strings is
    // safe: libpng never writes through them.
    std::vector<png_text> entries(text.size());
    for (std::size_t i = 0; i < text.size(); ++i) {
        png_text& e = entries[i];
        e.compression = PNG_TEXT_COMPRESSION_NONE;
        e.key = const_cast<char*>(text[i].first.c_str());
        e.text = const_cast<char*>(text[i].second.c_str());
        e.text_length = text[i].second.size();
    }
    std::string bytes;
    Sink sink{&bytes};
    Failure failure;
    WriteJob job;
    job.width = static_cast<png_uint_32>(width);
    job.height = static_cast<png_uint_32>(height);
    job.bits = bits;
    job.samples = static_cast<const unsigned char*>(samples);
    job.rowBytes = static_cast<std::size_t>(width) * 4 * static_cast<std::size_t>(bits / 8);
    job.zlibLevel = std::clamp(options.zlibLevel, 0, 9);
    job.filters = options.filters;
    job.srgb = options.srgb;
    job.text = entries.data();
    job.textCount = static_cast<int>(entries.size());
    job.sink = &sink;
    job.failure = &failure;
    if (!writePng(job)) throw std::runtime_error("cannot encode the PNG: " + messageOf(failure, "libpng failed"));
    return bytes;
}

// [SECTION] reading

namespace {

// Bounds on what a file may make libpng allocate: a damaged or hostile header announces
// far more than it holds (docs/security.md). 64 MiB for any one chunk (a text, an ICC
// profile), the default 1000 ancillary chunks kept.
constexpr png_alloc_size_t kMaxChunkBytes = png_alloc_size_t{64} << 20;
constexpr png_uint_32 kMaxCachedChunks = 1000;

// The file libpng reads from (png_get_io_ptr); the stream belongs to decodeFile.
struct Source {
    std::ifstream* in = nullptr;
};

void readBytes(png_structp png, png_bytep data, std::size_t length) {
    auto* source = static_cast<Source*>(png_get_io_ptr(png));
    // An ifstream throws only when asked to (exceptions() is left off).
    source->in->read(reinterpret_cast<char*>(data), static_cast<std::streamsize>(length));
    if (static_cast<std::size_t>(source->in->gcount()) != length) png_error(png, "the file is truncated");
}

struct ReadJob {
    png_structp png = nullptr;
    png_infop info = nullptr;
    png_infop end = nullptr;
    Failure* failure = nullptr;
    int passes = 1;
    std::size_t rowBytes = 0;
};

// The chunks up to the image data; false with job.failure's message when they do not
// decode. The signature has been read and checked already.
bool readHeader(ReadJob& job) {
    if (setjmp(png_jmpbuf(job.png))) return false;
    png_set_sig_bytes(job.png, 8);
    png_set_user_limits(job.png, static_cast<png_uint_32>(asset_limits::kMaxImageSide),
                        static_cast<png_uint_32>(asset_limits::kMaxImageSide));
    png_set_chunk_cache_max(job.png, kMaxCachedChunks);
    png_set_chunk_malloc_max(job.png, kMaxChunkBytes);
    // A CRC error in any chunk is damage: libpng's default drops an ancillary chunk with
    // a bad CRC (a warning) and goes on.
    png_set_crc_action(job.png, PNG_CRC_ERROR_QUIT, PNG_CRC_ERROR_QUIT);
    // What libpng calls a benign error is damage too: reading, libpng only warns of them
    // and goes on, and one of them is "chunk data is too large", after which it allocates
    // the chunk anyway (a zTXt announcing 2 GB in a 60-byte file took 2 GB and seconds).
    // Others are image data beyond the last row and a known-bad sRGB ICC profile.
    png_set_benign_errors(job.png, 0);
    png_read_info(job.png, job.info);
    // An interlaced image comes in 7 passes, each of them `height` calls of
    // png_read_row; every pass goes into the same row buffer (the samples are not kept).
    job.passes = png_set_interlace_handling(job.png);
    png_read_update_info(job.png, job.info);
    job.rowBytes = png_get_rowbytes(job.png, job.info);
    return true;
}

// Every row of every pass into `row`, then the chunks after the image data up to IEND
// (into job.end); false with job.failure's message at the first problem.
bool readRows(ReadJob& job, unsigned char* row) {
    if (setjmp(png_jmpbuf(job.png))) return false;
    for (int pass = 0; pass < job.passes; ++pass)
        for (png_uint_32 y = 0, height = png_get_image_height(job.png, job.info); y < height; ++y)
            png_read_row(job.png, row, nullptr);
    png_read_end(job.png, job.end);
    return true;
}

// Frees libpng's structs however decodeFile leaves (png_destroy_read_struct never
// raises an error).
struct ReadStructs {
    ReadJob& job;
    ~ReadStructs() {
        if (job.png != nullptr) png_destroy_read_struct(&job.png, &job.info, &job.end);
    }
};

void appendText(png_structp png, png_infop info, Text& text) {
    png_textp entries = nullptr;
    const int count = png_get_text(png, info, &entries, nullptr);
    for (int i = 0; i < count; ++i) {
        const png_text& e = entries[i];
        // iTXt keeps its length in itxt_length (png.h, png_text).
        const bool international =
            e.compression == PNG_ITXT_COMPRESSION_NONE || e.compression == PNG_ITXT_COMPRESSION_zTXt;
        const std::size_t length = international ? e.itxt_length : e.text_length;
        text.emplace_back(std::string(e.key), e.text != nullptr ? std::string(e.text, length) : std::string());
    }
}

std::string decodeOrWhy(const std::filesystem::path& path, Info& info) {
    std::error_code ec;
    const auto status = std::filesystem::status(path, ec);
    if (ec || !std::filesystem::exists(status)) return "unreadable: no such file";
    if (!std::filesystem::is_regular_file(status)) return "unreadable: not a regular file";
    errno = 0;
    std::ifstream in(path, std::ios::binary);
    if (!in) return "unreadable: cannot open it" + (errno != 0 ? ": " + std::string(std::strerror(errno)) : std::string());
    png_byte signature[8] = {};
    in.read(reinterpret_cast<char*>(signature), sizeof signature);
    if (in.gcount() != static_cast<std::streamsize>(sizeof signature) || png_sig_cmp(signature, 0, sizeof signature) != 0)
        return "unreadable: not a PNG file";

    Failure failure;
    ReadJob job;
    job.failure = &failure;
    const ReadStructs structs{job};
    job.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &failure, onError, onWarning);
    if (job.png == nullptr) return "unreadable: " + messageOf(failure, "libpng cannot start");
    job.info = png_create_info_struct(job.png);
    job.end = png_create_info_struct(job.png);
    if (job.info == nullptr || job.end == nullptr) return "unreadable: out of memory for libpng's info structs";
    Source source{&in};
    png_set_read_fn(job.png, &source, readBytes);

    const bool header = readHeader(job);
    // Once IHDR is read the size is known, even when a later chunk is damaged (zero
    // before: png_get_* read the info struct and raise no error).
    info.width = static_cast<int>(png_get_image_width(job.png, job.info));
    info.height = static_cast<int>(png_get_image_height(job.png, job.info));
    info.bits = png_get_bit_depth(job.png, job.info);
    info.channels = png_get_channels(job.png, job.info);
    if (!header) {
        appendText(job.png, job.info, info.text);
        return "damaged: " + messageOf(failure, "libpng failed");
    }
    std::vector<unsigned char> row(job.rowBytes);
    const bool rows = readRows(job, row.data());
    appendText(job.png, job.info, info.text);
    appendText(job.png, job.end, info.text);
    if (!rows) return "damaged: " + messageOf(failure, "libpng failed");
    return {};
}

}  // namespace

std::string decodeFile(const std::filesystem::path& path, Info& info) {
    info = Info{};
    try {
        return decodeOrWhy(path, info);
    } catch (const std::bad_alloc&) {
        return "damaged: decoding it needs more memory than there is";
    }
}

}  // namespace glint::png
