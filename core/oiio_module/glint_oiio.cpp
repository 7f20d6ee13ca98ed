// glint-oiio.so: the OpenImageIO adapter that glint_core opens on first use
// (core/src/io/oiio_module.hpp says why and what). No checks or messages of its own:
// those are glint_core's (core/src/io/image.cpp).

#include <cstddef>
#include <memory>
#include <string>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include "io/oiio_module.hpp"

namespace {

using glint::oiio::Header;
using glint::oiio::Sample;
using glint::oiio::WriteSpec;

class OiioReader final : public glint::oiio::Reader {
public:
    // `proxy`: the memory the reader reads from, when it reads no file (outlives `in`).
    explicit OiioReader(std::unique_ptr<OIIO::ImageInput> in, std::unique_ptr<OIIO::Filesystem::IOProxy> proxy = nullptr)
        : proxy_(std::move(proxy)), in_(std::move(in)) {
        const OIIO::ImageSpec& s = in_->spec();
        header_.width = s.width;
        header_.height = s.height;
        header_.depth = s.depth;
        header_.channels = s.nchannels;
        header_.x = s.x;
        header_.y = s.y;
        header_.tileHeight = s.tile_height;
        header_.formatName = in_->format_name();
    }
    ~OiioReader() override { in_->close(); }
    const Header& header() const override { return header_; }
    std::string stringAttribute(const std::string& key) const override { return in_->spec().get_string_attribute(key); }
    bool readRows(int y0, int y1, float* out) override {
        return in_->read_scanlines(0, 0, y0, y1, 0, 0, header_.channels, OIIO::TypeDesc::FLOAT, out);
    }
    bool readAll(float* out) override { return in_->read_image(0, 0, 0, header_.channels, OIIO::TypeDesc::FLOAT, out); }
    std::string error() override { return in_->geterror(); }

private:
    std::unique_ptr<OIIO::Filesystem::IOProxy> proxy_;   // declared first: destroyed after in_
    std::unique_ptr<OIIO::ImageInput> in_;
    Header header_;
};

std::unique_ptr<glint::oiio::Reader> openImage(const std::string& path, const std::string& reader, bool unassociatedAlpha,
                                               std::string& error, bool& noReader) {
    noReader = false;
    OIIO::ImageSpec config;
    if (unassociatedAlpha) config.attribute("oiio:UnassociatedAlpha", 1);
    std::unique_ptr<OIIO::ImageInput> in;
    if (reader.empty()) {
        in = OIIO::ImageInput::open(path, &config);
        if (!in) {
            error = OIIO::geterror();
            return nullptr;
        }
    } else {
        in = OIIO::ImageInput::create(reader);
        if (!in) {
            noReader = true;
            error = OIIO::geterror();
            return nullptr;
        }
        OIIO::ImageSpec spec;
        if (!in->open(path, spec, config)) {
            error = in->geterror();
            return nullptr;
        }
    }
    return std::make_unique<OiioReader>(std::move(in));
}

std::unique_ptr<glint::oiio::Reader> openMemory(const void* data, std::size_t size, const std::string& reader,
                                                const std::string& name, bool unassociatedAlpha, std::string& error,
                                                bool& noReader) {
    noReader = false;
    auto proxy = std::make_unique<OIIO::Filesystem::IOMemReader>(data, size);
    std::unique_ptr<OIIO::ImageInput> in = OIIO::ImageInput::create(reader);
    if (!in) {
        noReader = true;
        error = OIIO::geterror();
        return nullptr;
    }
    if (!in->supports("ioproxy")) {
        error = "OpenImageIO's " + reader + " reader does not read from memory";
        return nullptr;
    }
    OIIO::ImageSpec config;
    if (unassociatedAlpha) config.attribute("oiio:UnassociatedAlpha", 1);
    OIIO::Filesystem::IOProxy* p = proxy.get();
    config.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &p);
    OIIO::ImageSpec spec;
    if (!in->open(name, spec, config)) {
        error = in->geterror();
        return nullptr;
    }
    return std::make_unique<OiioReader>(std::move(in), std::move(proxy));
}

OIIO::TypeDesc typeOf(Sample s) {
    switch (s) {
        case Sample::U8: return OIIO::TypeDesc::UINT8;
        case Sample::U16: return OIIO::TypeDesc::UINT16;
        case Sample::Half: return OIIO::TypeDesc::HALF;
        case Sample::Float: return OIIO::TypeDesc::FLOAT;
    }
    return OIIO::TypeDesc::UINT8;
}

std::string writeImage(const std::string& path, const WriteSpec& w, const void* samples) {
    auto out = OIIO::ImageOutput::create(w.format);
    if (!out) return "no " + w.format + " writer: " + OIIO::geterror();
    OIIO::ImageSpec spec(w.width, w.height, w.channels, typeOf(w.sample));
    spec.channelnames = {"R", "G", "B", "A"};
    spec.alpha_channel = w.channels - 1;
    for (const auto& [k, v] : w.strings) spec.attribute(k, v);
    for (const auto& [k, v] : w.ints) spec.attribute(k, v);
    if (!out->open(path, spec)) return out->geterror();
    if (!out->write_image(typeOf(w.sample), samples)) {
        std::string why = out->geterror();
        out->close();
        return why;
    }
    if (!out->close()) return out->geterror();
    return {};
}

const glint::oiio::Api kApi{glint::oiio::kApiVersion, &openImage, &openMemory, &writeImage};

}  // namespace

extern "C" __attribute__((visibility("default"))) const glint::oiio::Api* glint_oiio_api() { return &kApi; }
