#include "glint/render/headless.hpp"

#include <epoxy/egl.h>

#include <cstring>
#include <string>

#include "glint/error.hpp"
#include "gl.hpp"

#ifndef EGL_PLATFORM_SURFACELESS_MESA
#define EGL_PLATFORM_SURFACELESS_MESA 0x31DD
#endif

namespace glint::render {

namespace {

std::string eglErrorText(const char* step) {
    char buf[64];
    std::snprintf(buf, sizeof buf, " (EGL error 0x%04x)", static_cast<unsigned>(eglGetError()));
    return std::string("headless OpenGL: ") + step + buf;
}

bool hasExtension(const char* list, const char* name) {
    if (list == nullptr) return false;
    const std::size_t n = std::strlen(name);
    for (const char* p = list; (p = std::strstr(p, name)) != nullptr; p += n) {
        if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
    }
    return false;
}

}  // namespace

struct HeadlessContext::Impl {
    EGLDisplay display = EGL_NO_DISPLAY;
    EGLContext context = EGL_NO_CONTEXT;
};

HeadlessContext::HeadlessContext() : impl_(std::make_unique<Impl>()) {
    const char* clientExts = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    if (!hasExtension(clientExts, "EGL_MESA_platform_surfaceless"))
        throw RuntimeFailure("headless OpenGL: this EGL has no surfaceless platform (EGL_MESA_platform_surfaceless); install Mesa's libegl-mesa0");
    impl_->display = eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (impl_->display == EGL_NO_DISPLAY) throw RuntimeFailure(eglErrorText("no surfaceless EGL display"));
    EGLint major = 0, minor = 0;
    if (!eglInitialize(impl_->display, &major, &minor)) throw RuntimeFailure(eglErrorText("eglInitialize failed"));
    const char* exts = eglQueryString(impl_->display, EGL_EXTENSIONS);
    if (!hasExtension(exts, "EGL_KHR_surfaceless_context") || !hasExtension(exts, "EGL_KHR_no_config_context")) {
        throw RuntimeFailure("headless OpenGL: the EGL display lacks EGL_KHR_surfaceless_context or EGL_KHR_no_config_context");
    }
    if (!eglBindAPI(EGL_OPENGL_API)) {
        throw RuntimeFailure(eglErrorText("desktop OpenGL is not available through EGL"));
    }
    const EGLint attribs[] = {EGL_CONTEXT_MAJOR_VERSION, 4, EGL_CONTEXT_MINOR_VERSION, 1,
                              EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
    impl_->context = eglCreateContext(impl_->display, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, attribs);
    if (impl_->context == EGL_NO_CONTEXT) {
        const std::string why = eglErrorText("no OpenGL 4.1 core context");
        throw RuntimeFailure(why);
    }
    makeCurrent();
}

// The display is not terminated: EGL hands the same display to every caller in the
// process, so terminating it would pull it from under other contexts (and unload the
// driver while its allocations are still referenced).
HeadlessContext::~HeadlessContext() {
    if (impl_->display != EGL_NO_DISPLAY) {
        eglMakeCurrent(impl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
        if (impl_->context != EGL_NO_CONTEXT) eglDestroyContext(impl_->display, impl_->context);
    }
}

void HeadlessContext::makeCurrent() {
    if (!eglMakeCurrent(impl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, impl_->context))
        throw RuntimeFailure(eglErrorText("eglMakeCurrent failed"));
}

OffscreenTarget::OffscreenTarget(int width, int height) : width_(width), height_(height) {
    if (width <= 0 || height <= 0 || width > 16384 || height > 16384)
        throw InputError({Diagnostic{"", "size", "image size must be between 1x1 and 16384x16384"}});
    glGenFramebuffers(1, &fbo_);
    glGenRenderbuffers(1, &color_);
    glGenRenderbuffers(1, &depth_);
    glBindRenderbuffer(GL_RENDERBUFFER, color_);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
    glBindRenderbuffer(GL_RENDERBUFFER, depth_);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width, height);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
        throw RuntimeFailure("offscreen framebuffer is incomplete");
    detail::checkGl("offscreen target");
}

OffscreenTarget::~OffscreenTarget() {
    glDeleteFramebuffers(1, &fbo_);
    glDeleteRenderbuffers(1, &color_);
    glDeleteRenderbuffers(1, &depth_);
}

RenderTarget OffscreenTarget::target() const { return {fbo_, width_, height_}; }

Rgba8Image OffscreenTarget::read() const { return readTarget(target()); }

void finishGpuWork() { glFinish(); }

Rgba8Image readTarget(const RenderTarget& target) {
    Rgba8Image img;
    img.width = target.width;
    img.height = target.height;
    const auto w = static_cast<std::size_t>(target.width), h = static_cast<std::size_t>(target.height);
    std::vector<std::uint8_t> bottomUp(w * h * 4);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, target.framebuffer);
    if (target.framebuffer == 0) glReadBuffer(GL_BACK);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, target.width, target.height, GL_RGBA, GL_UNSIGNED_BYTE, bottomUp.data());
    detail::checkGl("reading pixels");
    img.rgba.resize(bottomUp.size());
    for (std::size_t y = 0; y < h; ++y)
        std::memcpy(img.rgba.data() + y * w * 4, bottomUp.data() + (h - 1 - y) * w * 4, w * 4);
    return img;
}

}  // namespace glint::render
