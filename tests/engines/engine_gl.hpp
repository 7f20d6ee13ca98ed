#pragma once
// GL helpers of the engines tests and the engine-export benchmark (docs/engines.md): a mesh
// drawn with a package's shaders in Glint's headless EGL context.
#include <epoxy/gl.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/mat4x4.hpp>

#include "glint/io/image.hpp"
#include "glint/io/mesh.hpp"

namespace glint::engines_test {

// A shader of `type`; 0 and the log in `error` when it does not compile.
inline GLuint compileGlShader(GLenum type, const std::string& source, std::string& error) {
    const GLuint s = glCreateShader(type);
    const char* text = source.c_str();
    glShaderSource(s, 1, &text, nullptr);
    glCompileShader(s);
    GLint ok = 0;
    glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (ok) return s;
    std::vector<char> log(8192);
    glGetShaderInfoLog(s, static_cast<GLsizei>(log.size()), nullptr, log.data());
    error = log.data();
    glDeleteShader(s);
    return 0;
}

// A program from a vertex and a fragment shader; 0 and the log in `error` on failure.
inline GLuint linkGlProgram(const std::string& vertex, const std::string& fragment, std::string& error) {
    const GLuint vs = compileGlShader(GL_VERTEX_SHADER, vertex, error);
    if (!vs) return error = "vertex shader: " + error, 0;
    const GLuint fs = compileGlShader(GL_FRAGMENT_SHADER, fragment, error);
    if (!fs) {
        glDeleteShader(vs);
        return error = "fragment shader: " + error, 0;
    }
    const GLuint p = glCreateProgram();
    glAttachShader(p, vs);
    glAttachShader(p, fs);
    glLinkProgram(p);
    glDeleteShader(vs);
    glDeleteShader(fs);
    GLint ok = 0;
    glGetProgramiv(p, GL_LINK_STATUS, &ok);
    if (ok) return p;
    std::vector<char> log(8192);
    glGetProgramInfoLog(p, static_cast<GLsizei>(log.size()), nullptr, log.data());
    error = std::string("link: ") + log.data();
    glDeleteProgram(p);
    return 0;
}

// The vertex shader of the mesh programs: model-local position and normal to the fragment
// (locations 0 and 1), uViewProj from model = world space to clip space.
inline constexpr const char* kMeshVertex =
    "layout(location = 0) in vec3 aPos;\nlayout(location = 1) in vec3 aNormal;\nuniform mat4 uViewProj;\n"
    "layout(location = 0) out vec3 vPos;\nlayout(location = 1) out vec3 vNormal;\n"
    "void main() { vPos = aPos; vNormal = aNormal; gl_Position = uViewProj * vec4(aPos, 1.0); }\n";

// The camera as glint render builds it (Renderer::viewMatrix and projectionMatrix: near
// and far from the mesh's bounds, which only the depth test sees), with the model matrix
// (model-local -> world) the mesh is drawn through: eye, target and up model-local, put in
// the world by it (docs/conventions.md, "The model transform").
inline glm::mat4 glintViewProjection(const glm::dvec3& eye, const glm::dvec3& target, const glm::dvec3& up, double fovYDegrees,
                                     double aspect, const Aabb& bounds, const glm::dmat4& model = glm::dmat4(1.0)) {
    const glm::dvec3 e(model * glm::dvec4(eye, 1.0)), t(model * glm::dvec4(target, 1.0)), u(model * glm::dvec4(up, 0.0));
    Aabb box;
    for (int k = 0; k < 8; ++k)
        box.extend(glm::dvec3(model * glm::dvec4((k & 1) ? bounds.max.x : bounds.min.x, (k & 2) ? bounds.max.y : bounds.min.y,
                                                  (k & 4) ? bounds.max.z : bounds.min.z, 1.0)));
    const double radius = 0.5 * glm::length(box.size());
    const double d = glm::length(box.centre() - e);
    const double farPlane = d + 2.0 * radius, nearPlane = std::max({d - 2.0 * radius, farPlane * 1e-3, 1e-6});
    const glm::dmat4 proj = glm::perspective(glm::radians(fovYDegrees), aspect, nearPlane, farPlane);
    return glm::mat4(proj * glm::lookAt(e, t, u) * model);
}

// One float per texel (rows from the top) into `texture` as the packages' mask atlas: no
// filtering (the shaders read it with texelFetch).
inline void uploadMaskTexels(GLuint texture, int width, int height, const std::vector<float>& r) {
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, texture);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_R32F, width, height, 0, GL_RED, GL_FLOAT, r.data());
}

// glint_masks.png as stored (R of each texel) into `texture`, texel row 0 = the file's
// top row, no filtering (the shaders read it with texelFetch).
// `bits` 8: each value rounded to 8 bits (the atlas's depth before it was 16-bit).
inline void uploadMaskAtlas(GLuint texture, const std::filesystem::path& png, int bits = 16) {
    const StoredImage img = readStoredImage(png);
    std::vector<float> r(static_cast<std::size_t>(img.width) * static_cast<std::size_t>(img.height));
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x)
            r[static_cast<std::size_t>(y) * static_cast<std::size_t>(img.width) + static_cast<std::size_t>(x)] =
                bits == 8 ? std::round(img.at(x, y, 0) * 255.0f) / 255.0f : img.at(x, y, 0);
    uploadMaskTexels(texture, img.width, img.height, r);
}

// Six faces (px nx py ny pz nz: the package's half-float EXR files, linear and
// premultiplied, rows from the top as glTexImage2D takes them) into the cube map `texture`
// as an engine loads baked mode's faces: GL_RGBA16F, linear filtering, no mipmaps,
// seamless. `eightBit`: as 8-bit sRGB texels (GL_SRGB8_ALPHA8) instead, values clamped to
// [0, 1], the faces' format before they were half floats.
inline void uploadCubeFaces(GLuint texture, const std::vector<std::filesystem::path>& faces, bool eightBit = false) {
    glActiveTexture(GL_TEXTURE1);
    glBindTexture(GL_TEXTURE_CUBE_MAP, texture);
    for (std::size_t f = 0; f < faces.size() && f < 6; ++f) {
        const StoredImage img = readStoredImage(faces[f]);
        const std::size_t texels = static_cast<std::size_t>(img.width) * static_cast<std::size_t>(img.height);
        std::vector<float> rgba(texels * 4);
        for (std::size_t i = 0; i < texels; ++i)
            for (std::size_t c = 0; c < 4; ++c)
                rgba[i * 4 + c] = c < static_cast<std::size_t>(img.channels) ? img.pixels[i * static_cast<std::size_t>(img.channels) + c] : 1.0f;
        const GLenum target = static_cast<GLenum>(GL_TEXTURE_CUBE_MAP_POSITIVE_X + f);
        if (eightBit) {
            std::vector<unsigned char> px(texels * 4);
            for (std::size_t i = 0; i < px.size(); ++i) {
                const double v = std::clamp(static_cast<double>(rgba[i]), 0.0, 1.0);
                px[i] = static_cast<unsigned char>(std::lround((i % 4 == 3 ? v : srgbEncode(v)) * 255.0));
            }
            glTexImage2D(target, 0, GL_SRGB8_ALPHA8, img.width, img.height, 0, GL_RGBA, GL_UNSIGNED_BYTE, px.data());
        } else {
            glTexImage2D(target, 0, GL_RGBA16F, img.width, img.height, 0, GL_RGBA, GL_FLOAT, rgba.data());
        }
    }
    glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glEnable(GL_TEXTURE_CUBE_MAP_SEAMLESS);
    glActiveTexture(GL_TEXTURE0);
}

// The package's inputs for `program` (in use): the masks at texture unit 0, and one
// frame's data block as the uniform array glintData (GLSL; ubo 0) or, with a buffer
// `ubo`, as the uniform block at binding 0 (the HLSL cbuffer: 16-byte float4s).
inline void bindGlintInputs(GLuint program, GLuint masks, GLuint ubo, const std::vector<float>& data) {
    if (ubo) {
        glBindBuffer(GL_UNIFORM_BUFFER, ubo);
        glBufferData(GL_UNIFORM_BUFFER, static_cast<GLsizeiptr>(data.size() * sizeof(float)), data.data(), GL_STATIC_DRAW);
        glBindBufferBase(GL_UNIFORM_BUFFER, 0, ubo);
    } else {
        glUniform4fv(glGetUniformLocation(program, "glintData"), static_cast<GLsizei>(data.size() / 4), data.data());
        glUniform1i(glGetUniformLocation(program, "glintMasks"), 0);
    }
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, masks);
}

// Points every sampler uniform of `program` (in use) that `pick(name, type)` chooses at
// texture unit `unit`, whatever names the compiler (or spirv-cross) gave them.
template <typename Pick>
void pointSamplers(GLuint program, Pick pick, GLint unit) {
    GLint count = 0;
    glGetProgramiv(program, GL_ACTIVE_UNIFORMS, &count);
    for (GLint i = 0; i < count; ++i) {
        char name[256];
        GLint size = 0;
        GLenum type = 0;
        glGetActiveUniform(program, static_cast<GLuint>(i), sizeof name, nullptr, &size, &type, name);
        if (pick(std::string(name), type)) glUniform1i(glGetUniformLocation(program, name), unit);
    }
}

// Points every samplerCube uniform of `program` (in use) at texture unit 1.
inline void bindCubeSamplers(GLuint program) {
    pointSamplers(program, [](const std::string&, GLenum type) { return type == GL_SAMPLER_CUBE; }, 1);
}

// The package's shaders rasterising a mesh as Glint's renderer does (glint/render: the
// camera's lookAt and perspective, two-sided normals), into a float target; the picture
// read back top row first and put through the sRGB curve, as glint render's PNGs are.
struct MeshGpu {
    GLuint fbo = 0, color = 0, depth = 0, vao = 0, masks = 0, cube = 0;
    GLuint buffers[3] = {0, 0, 0};
    GLsizei indexCount = 0;
    int width = 0, height = 0;
    // With the GL context current.
    MeshGpu(const MeshData& mesh, int w, int h) : width(w), height(h) {
        glGenFramebuffers(1, &fbo);
        glGenTextures(1, &color);
        glBindTexture(GL_TEXTURE_2D, color);
        glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, width, height, 0, GL_RGBA, GL_FLOAT, nullptr);
        glGenRenderbuffers(1, &depth);
        glBindRenderbuffer(GL_RENDERBUFFER, depth);
        glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT32F, width, height);
        glBindFramebuffer(GL_FRAMEBUFFER, fbo);
        glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, color, 0);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth);
        glGenVertexArrays(1, &vao);
        glBindVertexArray(vao);
        glGenBuffers(3, buffers);
        glBindBuffer(GL_ARRAY_BUFFER, buffers[0]);
        glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.positions.size() * sizeof(glm::vec3)), mesh.positions.data(), GL_STATIC_DRAW);
        glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
        glEnableVertexAttribArray(0);
        glBindBuffer(GL_ARRAY_BUFFER, buffers[1]);
        glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.normals.size() * sizeof(glm::vec3)), mesh.normals.data(), GL_STATIC_DRAW);
        glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
        glEnableVertexAttribArray(1);
        glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, buffers[2]);
        glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.triangles.size() * sizeof(glm::uvec3)), mesh.triangles.data(), GL_STATIC_DRAW);
        indexCount = static_cast<GLsizei>(mesh.triangles.size() * 3);
        glGenTextures(1, &masks);
        glGenTextures(1, &cube);
    }
    ~MeshGpu() {
        glDeleteFramebuffers(1, &fbo);
        glDeleteTextures(1, &color);
        glDeleteTextures(1, &masks);
        glDeleteTextures(1, &cube);
        glDeleteRenderbuffers(1, &depth);
        glDeleteBuffers(3, buffers);
        glDeleteVertexArrays(1, &vao);
    }
    MeshGpu(const MeshGpu&) = delete;
    MeshGpu& operator=(const MeshGpu&) = delete;

    void loadMasks(const std::filesystem::path& png, int bits = 16) { uploadMaskAtlas(masks, png, bits); }
    // Baked mode: the frame's faces, at texture unit 1 (every samplerCube uniform).
    void loadCube(const std::vector<std::filesystem::path>& faces, bool eightBit = false) { uploadCubeFaces(cube, faces, eightBit); }

    // Draws the mesh with `program` and one frame's data block: as the uniform array
    // glintData (GLSL) or as the uniform block at binding 0 (the HLSL cbuffer).
    void render(GLuint program, const glm::mat4& viewProj, const std::vector<float>& data, bool uniformBlock) {
        glBindFramebuffer(GL_FRAMEBUFFER, fbo);
        glViewport(0, 0, width, height);
        glClearColor(0.0f, 0.0f, 0.0f, 1.0f);
        glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
        glEnable(GL_DEPTH_TEST);
        glDisable(GL_CULL_FACE);
        glUseProgram(program);
        glUniformMatrix4fv(glGetUniformLocation(program, "uViewProj"), 1, GL_FALSE, &viewProj[0][0]);
        GLuint ubo = 0;
        if (uniformBlock) glGenBuffers(1, &ubo);
        bindGlintInputs(program, masks, ubo, data);
        bindCubeSamplers(program);
        glActiveTexture(GL_TEXTURE1);
        glBindTexture(GL_TEXTURE_CUBE_MAP, cube);
        glActiveTexture(GL_TEXTURE0);
        glBindVertexArray(vao);
        glDrawElements(GL_TRIANGLES, indexCount, GL_UNSIGNED_INT, nullptr);
        glDisable(GL_DEPTH_TEST);
        if (ubo) glDeleteBuffers(1, &ubo);
        if (glGetError() != GL_NO_ERROR) throw std::runtime_error("MeshGpu::render: a GL error");
    }

    // render(), then the picture: RGB in [0, 1], sRGB-encoded, rows from the top.
    std::vector<float> draw(GLuint program, const glm::mat4& viewProj, const std::vector<float>& data, bool uniformBlock) {
        render(program, viewProj, data, uniformBlock);
        std::vector<float> rgba(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4);
        glReadPixels(0, 0, width, height, GL_RGBA, GL_FLOAT, rgba.data());
        if (glGetError() != GL_NO_ERROR) throw std::runtime_error("MeshGpu::draw: a GL error");
        std::vector<float> out(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3);
        for (int y = 0; y < height; ++y)
            for (int x = 0; x < width; ++x)
                for (int c = 0; c < 3; ++c) {
                    const float v = std::clamp(rgba[(static_cast<std::size_t>(height - 1 - y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) * 4 +
                                                    static_cast<std::size_t>(c)],
                                               0.0f, 1.0f);
                    const float e = v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
                    out[(static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) * 3 + static_cast<std::size_t>(c)] =
                        std::round(e * 255.0f) / 255.0f;
                }
        return out;
    }
};

}  // namespace glint::engines_test
