// The encoding floor for sequence bakes: rewrites a folder of PNG/EXR/TIFF images with
// the encoder alone, to compare `glint bake --frames` against. PNG files go through the
// libpng encoder Glint uses (core/src/io/png_codec.hpp, at Glint's default settings:
// zlib level 6, libpng's adaptive filters) and are written to disk; EXR and TIFF files
// through OpenImageIO. Images are read into memory first (untimed), then written with
// THREADS threads, each writing whole files, as Glint does.
//
//   glint_encode_floor INPUT_DIR OUTPUT_DIR [THREADS]
// prints: images=<n> seconds=<wall time of the writes>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <OpenImageIO/imageio.h>

#include "io/png_codec.hpp"

namespace fs = std::filesystem;

struct Loaded {
    std::string name;
    OIIO::ImageSpec spec;
    std::vector<unsigned char> pixels;
};

int main(int argc, char** argv) {
    if (argc < 3) {
        std::fprintf(stderr, "usage: glint_encode_floor INPUT_DIR OUTPUT_DIR [THREADS]\n");
        return 2;
    }
    const fs::path in = argv[1], out = argv[2];
    const int threads = argc > 3 ? std::max(1, std::atoi(argv[3])) : 1;
    fs::create_directories(out);
    std::vector<Loaded> images;
    for (const auto& e : fs::directory_iterator(in)) {
        if (!e.is_regular_file() || e.path().filename().string().front() == '.') continue;
        OIIO::ImageSpec config;
        config.attribute("oiio:UnassociatedAlpha", 1);
        auto input = OIIO::ImageInput::open(e.path().string(), &config);
        if (!input) continue;
        Loaded l{e.path().filename().string(), input->spec(), {}};
        l.pixels.resize(l.spec.image_bytes());
        input->read_image(0, 0, 0, l.spec.nchannels, l.spec.format, l.pixels.data());
        images.push_back(std::move(l));
    }
    std::atomic<std::size_t> next{0};
    const auto start = std::chrono::steady_clock::now();
    const auto work = [&] {
        for (std::size_t i; (i = next.fetch_add(1)) < images.size();) {
            const Loaded& l = images[i];
            if (fs::path(l.name).extension() == ".png" && l.spec.nchannels == 4 &&
                (l.spec.format == OIIO::TypeDesc::UINT8 || l.spec.format == OIIO::TypeDesc::UINT16)) {
                const int bits = l.spec.format == OIIO::TypeDesc::UINT8 ? 8 : 16;
                glint::png::Text text;
                for (const auto& p : l.spec.extra_attribs)
                    if (p.type() == OIIO::TypeDesc::STRING) text.emplace_back(p.name().string(), p.get_string());
                const std::string bytes = glint::png::encode(l.spec.width, l.spec.height, bits, l.pixels.data(),
                                                             glint::png::EncodeOptions{}, text);
                std::ofstream file(out / l.name, std::ios::binary | std::ios::trunc);
                file.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
                if (!file) std::fprintf(stderr, "cannot write %s\n", l.name.c_str());
                continue;
            }
            auto o = OIIO::ImageOutput::create(l.name);
            OIIO::ImageSpec spec = l.spec;
            spec.attribute("oiio:UnassociatedAlpha", 1);
            if (!o || !o->open((out / l.name).string(), spec) || !o->write_image(l.spec.format, l.pixels.data()))
                std::fprintf(stderr, "cannot write %s\n", l.name.c_str());
            if (o) o->close();
        }
    };
    std::vector<std::thread> pool;
    for (int t = 1; t < threads; ++t) pool.emplace_back(work);
    work();
    for (auto& t : pool) t.join();
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("images=%zu seconds=%.4f\n", images.size(), s);
    return 0;
}
