#pragma once
// Offscreen rendering without a display: an OpenGL 4.1 core context on EGL's
// surfaceless platform (Mesa: llvmpipe on any Linux machine, or a GPU driver), and an
// offscreen colour + depth framebuffer to render into and read back.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "glint/render/renderer.hpp"

namespace glint::render {

class HeadlessContext {
public:
    // Creates the context and makes it current on this thread. Throws RuntimeFailure
    // saying which EGL step failed (no EGL, no surfaceless platform, no GL 4.1 core).
    HeadlessContext();
    ~HeadlessContext();
    HeadlessContext(const HeadlessContext&) = delete;
    HeadlessContext& operator=(const HeadlessContext&) = delete;

    void makeCurrent();

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

// 8-bit RGBA pixels, rows from the top, as written to PNG files.
struct Rgba8Image {
    int width = 0;
    int height = 0;
    std::vector<std::uint8_t> rgba;   // width * height * 4
};

// A single-sample RGBA8 colour + depth framebuffer. Needs a current context.
class OffscreenTarget {
public:
    OffscreenTarget(int width, int height);
    ~OffscreenTarget();
    OffscreenTarget(const OffscreenTarget&) = delete;
    OffscreenTarget& operator=(const OffscreenTarget&) = delete;

    RenderTarget target() const;
    // Reads the pixels back (rows from the top).
    Rgba8Image read() const;

private:
    unsigned fbo_ = 0, color_ = 0, depth_ = 0;
    int width_ = 0, height_ = 0;
};

// Waits until the current context has finished all its GL work (for benchmarks).
void finishGpuWork();

// Reads the bound framebuffer's pixels of a target (rows from the top); for windows.
Rgba8Image readTarget(const RenderTarget& target);

}  // namespace glint::render
