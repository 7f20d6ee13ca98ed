#pragma once
// The GL function loader, private to core/render: libepoxy resolves the functions of
// whatever context is current (GLX, EGL). No header outside core/src/render includes it.
#include <epoxy/gl.h>

#include <string>
#include <vector>

namespace glint::render::detail {

// Throws RuntimeFailure "what: GL error 0x...." when glGetError reports one.
void checkGl(const char* what);

// Compiles and links a program from vertex and fragment sources (no fragment shader when
// `fragment` is empty), capturing the vertex outputs `feedback` (interleaved) for
// transform feedback; throws RuntimeFailure with the info log naming `name` on failure.
GLuint buildProgram(const char* name, const std::string& vertex, const std::string& fragment,
                    const std::vector<const char*>& feedback = {});

}  // namespace glint::render::detail
