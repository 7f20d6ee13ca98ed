#include "glint/render/renderer.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <tuple>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "glint/bake/frame_data.hpp"
#include "glint/bake/layer_masks.hpp"
#include "glint/error.hpp"
#include "glint/io/image.hpp"
#include "glint/math/cube.hpp"
#include "glint/math/texture_space.hpp"
#include "gl.hpp"
#include "shaders.hpp"

namespace glint::render {

// [SECTION] names

std::string_view lookupName(HighlightLookup lookup) {
    return lookup == HighlightLookup::CubeMap ? "cube" : "direct";
}

std::optional<HighlightLookup> lookupFromName(std::string_view name) {
    if (name == "cube") return HighlightLookup::CubeMap;
    if (name == "direct") return HighlightLookup::Direct;
    return std::nullopt;
}

const std::vector<DebugView>& allDebugViews() {
    static const std::vector<DebugView> views{DebugView::Final,       DebugView::HighlightOnly,
                                              DebugView::DiffuseOnly, DebugView::TrueNormals,
                                              DebugView::PseudoNormals, DebugView::BlendedNormals};
    return views;
}

std::string_view debugViewName(DebugView view) {
    switch (view) {
        case DebugView::Final: return "final";
        case DebugView::HighlightOnly: return "highlight";
        case DebugView::DiffuseOnly: return "diffuse";
        case DebugView::TrueNormals: return "normals";
        case DebugView::PseudoNormals: return "pseudonormals";
        case DebugView::BlendedNormals: return "blended";
    }
    return "final";
}

std::optional<DebugView> debugViewFromName(std::string_view name) {
    for (const DebugView v : allDebugViews())
        if (debugViewName(v) == name) return v;
    return std::nullopt;
}

// [SECTION] GL helpers

namespace detail {

void checkGl(const char* what) {
    const GLenum e = glGetError();
    if (e != GL_NO_ERROR) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "0x%04x", static_cast<unsigned>(e));
        throw RuntimeFailure(std::string(what) + ": OpenGL error " + buf);
    }
}

namespace {

GLuint compile(const char* name, GLenum stage, const std::string& source) {
    const GLuint s = glCreateShader(stage);
    const std::string full = "#version 410 core\n" + source;
    const char* text = full.c_str();
    glShaderSource(s, 1, &text, nullptr);
    glCompileShader(s);
    GLint ok = 0;
    glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        GLint len = 0;
        glGetShaderiv(s, GL_INFO_LOG_LENGTH, &len);
        std::string log(static_cast<std::size_t>(std::max(len, 1)), '\0');
        glGetShaderInfoLog(s, len, nullptr, log.data());
        glDeleteShader(s);
        throw RuntimeFailure(std::string("shader '") + name + (stage == GL_VERTEX_SHADER ? "' (vertex)" : "' (fragment)") +
                             " failed to compile: " + log);
    }
    return s;
}

}  // namespace

GLuint buildProgram(const char* name, const std::string& vertex, const std::string& fragment,
                    const std::vector<const char*>& feedback) {
    const GLuint vs = compile(name, GL_VERTEX_SHADER, vertex);
    const GLuint fs = fragment.empty() ? 0 : compile(name, GL_FRAGMENT_SHADER, fragment);
    const GLuint p = glCreateProgram();
    glAttachShader(p, vs);
    if (fs) glAttachShader(p, fs);
    if (!feedback.empty())
        glTransformFeedbackVaryings(p, static_cast<GLsizei>(feedback.size()), feedback.data(), GL_INTERLEAVED_ATTRIBS);
    glLinkProgram(p);
    glDeleteShader(vs);
    if (fs) glDeleteShader(fs);
    GLint ok = 0;
    glGetProgramiv(p, GL_LINK_STATUS, &ok);
    if (!ok) {
        GLint len = 0;
        glGetProgramiv(p, GL_INFO_LOG_LENGTH, &len);
        std::string log(static_cast<std::size_t>(std::max(len, 1)), '\0');
        glGetProgramInfoLog(p, len, nullptr, log.data());
        glDeleteProgram(p);
        throw RuntimeFailure(std::string("shader program '") + name + "' failed to link: " + log);
    }
    return p;
}

}  // namespace detail

namespace {

using detail::checkGl;

void setMat4(GLint location, const glm::dmat4& m) {
    const glm::mat4 f(m);
    glUniformMatrix4fv(location, 1, GL_FALSE, glm::value_ptr(f));
}

void setVec3(GLint location, const glm::dvec3& v) {
    glUniform3f(location, static_cast<float>(v.x), static_cast<float>(v.y), static_cast<float>(v.z));
}

// A colour (+ depth) framebuffer, multisampled or not.
struct ColorBuffer {
    GLuint fbo = 0, color = 0, depth = 0, texture = 0;
    int width = 0, height = 0, samples = 0;

    void release() {
        if (fbo) glDeleteFramebuffers(1, &fbo);
        if (color) glDeleteRenderbuffers(1, &color);
        if (depth) glDeleteRenderbuffers(1, &depth);
        if (texture) glDeleteTextures(1, &texture);
        *this = {};
    }

    // samples > 1: multisampled renderbuffers; else a texture (sampled by the encode pass).
    void ensure(int w, int h, int s) {
        if (fbo && w == width && h == height && s == samples) return;
        release();
        width = w;
        height = h;
        samples = s;
        glGenFramebuffers(1, &fbo);
        glBindFramebuffer(GL_FRAMEBUFFER, fbo);
        glGenRenderbuffers(1, &depth);
        glBindRenderbuffer(GL_RENDERBUFFER, depth);
        if (s > 1) {
            glGenRenderbuffers(1, &color);
            glBindRenderbuffer(GL_RENDERBUFFER, color);
            glRenderbufferStorageMultisample(GL_RENDERBUFFER, s, GL_RGBA16F, w, h);
            glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color);
            glBindRenderbuffer(GL_RENDERBUFFER, depth);
            glRenderbufferStorageMultisample(GL_RENDERBUFFER, s, GL_DEPTH_COMPONENT24, w, h);
        } else {
            glGenTextures(1, &texture);
            glBindTexture(GL_TEXTURE_2D, texture);
            glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA16F, w, h, 0, GL_RGBA, GL_FLOAT, nullptr);
            glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
            glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
            glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, texture, 0);
            glBindRenderbuffer(GL_RENDERBUFFER, depth);
            glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, w, h);
        }
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth);
        if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
            throw RuntimeFailure("renderer: the colour buffer framebuffer is incomplete");
    }
};

struct DrawRange {
    std::size_t firstIndex = 0;
    std::size_t count = 0;
    GLuint texture = 0;   // base colour, linear RGBA16F; 0 = none
    glm::dvec3 baseColor{1.0};   // the sub-mesh's material base colour factor
};

// Skinning data (core/src/render/shaders/skinning.vert): joint matrices, 4 texels each, in rows of
// kJointTexelsPerRow; morph offsets, 2 texels per target and vertex, in rows of
// kMorphTexelsPerRow; the targets with a weight this frame, 2 texels each, in one row.
constexpr int kJointTexelsPerRow = 1024;
constexpr int kMorphTexelsPerRow = 4096;
constexpr int kJointsUnit = 5, kMorphDeltasUnit = 6, kMorphActiveUnit = 7;

struct MorphSlot {
    long long firstTexel = 0;
    std::size_t firstVertex = 0, vertexCount = 0;
};

// A square block of texels of one cube face and the part of texture space it sees:
// u within uCentre +- uHalf (unwrapped), v in [vMin, vMax]; allU for blocks at a pole.
struct FaceTile {
    int face = 0;
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;   // texel columns [x0, x1), rows [y0, y1)
    double uCentre = 0.0, uHalf = 0.0, vMin = 0.0, vMax = 0.0;
    bool allU = false;
};

// The tiles of every face of an N x N cube map. Their texture-space bounds come from the
// texel directions along each tile's border (u and v have no extremum inside a tile
// except at the poles, which get allU), widened by a margin of a few texels.
std::vector<FaceTile> faceTiles(int n) {
    const int perSide = std::clamp(n / 16, 1, 32);
    std::vector<FaceTile> tiles;
    tiles.reserve(static_cast<std::size_t>(6 * perSide * perSide));
    const double margin = 3.0 / n;
    for (int f = 0; f < 6; ++f)
        for (int ty = 0; ty < perSide; ++ty)
            for (int tx = 0; tx < perSide; ++tx) {
                FaceTile t;
                t.face = f;
                t.x0 = tx * n / perSide;
                t.x1 = (tx + 1) * n / perSide;
                t.y0 = ty * n / perSide;
                t.y1 = (ty + 1) * n / perSide;
                const auto face = static_cast<CubeFace>(f);
                const glm::dvec2 c = uvFromDirection(
                    texelDirection(face, n, std::min((t.x0 + t.x1) / 2, n - 1), std::min((t.y0 + t.y1) / 2, n - 1)));
                t.uCentre = c.x;
                t.vMin = c.y;
                t.vMax = c.y;
                const auto visit = [&](int col, int row) {
                    const glm::dvec2 uv = uvFromDirection(texelDirection(face, n, col, row));
                    double du = uv.x - t.uCentre;
                    du -= std::round(du);
                    t.uHalf = std::max(t.uHalf, std::abs(du));
                    t.vMin = std::min(t.vMin, uv.y);
                    t.vMax = std::max(t.vMax, uv.y);
                };
                constexpr int kSteps = 8;
                for (int k = 0; k <= kSteps; ++k) {
                    const int col = std::min(t.x0 + (t.x1 - t.x0) * k / kSteps, n - 1);
                    const int row = std::min(t.y0 + (t.y1 - t.y0) * k / kSteps, n - 1);
                    visit(col, t.y0);
                    visit(col, t.y1 - 1);
                    visit(t.x0, row);
                    visit(t.x1 - 1, row);
                }
                const bool pole = (f == 2 || f == 3) && 2 * t.x0 <= n && 2 * t.x1 >= n && 2 * t.y0 <= n && 2 * t.y1 >= n;
                t.allU = pole || t.uHalf + margin >= 0.5;
                t.uHalf += margin;
                t.vMin -= margin;
                t.vMax += margin;
                if (pole) {
                    if (f == 2) t.vMax = 1.0 + margin;
                    else t.vMin = -margin;
                }
                tiles.push_back(t);
            }
    return tiles;
}

// Whether a layer, sampled at (u - shift.x, v - shift.y) after its operations' inverse
// maps, can be non-zero in the tile: the mask's extent, shifted and widened by the reach
// of bilinear sampling, taken forward through the operations (forwardBox, as the CPU
// baker does).
bool layerReaches(const PreparedLayer& l, const FaceTile& t) {
    const double du = l.shifted ? l.offset.du : 0.0, dv = l.shifted ? l.offset.dv : 0.0;
    const double mu = 2.0 / l.mask->width, mv = 2.0 / l.mask->height;   // bilinear reach, and then some
    UvBox box{l.mask->uMin + du - mu, l.mask->uMax + du + mu, l.mask->vMin + dv - mv, l.mask->vMax + dv + mv};
    if (!l.ops.empty()) box = forwardBox(l.ops, box);
    if (box.vMax < t.vMin || box.vMin > t.vMax) return false;
    if (t.allU) return true;
    const double half = 0.5 * (box.uMax - box.uMin);
    if (!(half < 0.5)) return true;
    double d = 0.5 * (box.uMin + box.uMax) - t.uCentre;
    d -= std::round(d);
    return std::abs(d) <= half + t.uHalf;
}

// What the cube map was last built from; the map is rebuilt when this changes: the data
// block, the angles the layers' weights use and the masks' revisions.
struct CubeKey {
    int faceSize = 0;
    int maskHeight = 0;
    std::vector<float> data;
    glm::vec4 angles{0.0f};
    std::vector<std::uint64_t> revisions;
    bool operator==(const CubeKey&) const = default;
};

// [SECTION] uniform locations
// Looked up once per program after linking: glGetUniformLocation is a lookup by string,
// and a frame sets some thirty uniforms plus eight per layer, which the Studio pays on
// every edit (edit-to-frame latency, docs/PERFORMANCE.md). A name the linker dropped as
// unused gives -1, which glUniform* ignores, as before.

GLint uniform(GLuint program, const std::string& name) { return glGetUniformLocation(program, name.c_str()); }

// lookup_inputs.glsl's uniforms, in the cube and in the model program. The per-layer
// arrays are looked up element by element ("uRowOffset[3]"): GL 4.1 promises no
// consecutive locations for the elements of an array. The data block is the uniform block
// GlintFrame at binding kFrameBinding.
constexpr GLuint kFrameBinding = 0;

struct LayerUniforms {
    GLint masks = -1, maskWidth = -1, maskHeight = -1, angles = -1, atlasRowScale = -1;
    std::array<GLint, detail::kMaxLayers> rowOffset{}, rowBegin{}, rowCount{}, shift{};

    explicit LayerUniforms(GLuint p)
        : masks(uniform(p, "uMasks")), maskWidth(uniform(p, "uMaskWidth")), maskHeight(uniform(p, "uMaskHeight")), angles(uniform(p, "uAngles")),
          atlasRowScale(uniform(p, "uAtlasRowScale")) {
        for (int i = 0; i < detail::kMaxLayers; ++i) {
            const std::string idx = "[" + std::to_string(i) + "]";
            const auto at = static_cast<std::size_t>(i);
            rowOffset[at] = uniform(p, "uRowOffset" + idx);
            rowBegin[at] = uniform(p, "uRowBegin" + idx);
            rowCount[at] = uniform(p, "uRowCount" + idx);
            shift[at] = uniform(p, "uShift" + idx);
        }
        const GLuint block = glGetUniformBlockIndex(p, "GlintFrame");
        if (block != GL_INVALID_INDEX) glUniformBlockBinding(p, block, kFrameBinding);
    }
};

struct CubeUniforms {
    LayerUniforms layers;
    GLint face, faceSize;

    explicit CubeUniforms(GLuint p) : layers(p), face(uniform(p, "uFace")), faceSize(uniform(p, "uFaceSize")) {}
};

struct ModelUniforms {
    LayerUniforms layers;
    GLint mvp, inflate, flat, flatColor, light, baseFactor, hasTexture, baseTexture, highlight, environment, view, matcap,
        viewRotation, matcapColor;

    explicit ModelUniforms(GLuint p)
        : layers(p), mvp(uniform(p, "uMvp")), inflate(uniform(p, "uInflate")), flat(uniform(p, "uFlat")),
          flatColor(uniform(p, "uFlatColor")), light(uniform(p, "uLight")), baseFactor(uniform(p, "uBaseFactor")),
          hasTexture(uniform(p, "uHasTexture")),
          baseTexture(uniform(p, "uBaseTexture")), highlight(uniform(p, "uHighlight")),
          environment(uniform(p, "uEnvironment")), view(uniform(p, "uView")),
          matcap(uniform(p, "uMatcap")), viewRotation(uniform(p, "uViewRotation")), matcapColor(uniform(p, "uMatcapColor")) {}
};

// The skinning pass (core/src/render/shaders/skinning.vert).
struct SkinUniforms {
    GLint jointMatrices, morphDeltas, morphActive, morphCount;
    explicit SkinUniforms(GLuint p)
        : jointMatrices(uniform(p, "uJointMatrices")), morphDeltas(uniform(p, "uMorphDeltas")),
          morphActive(uniform(p, "uMorphActive")), morphCount(uniform(p, "uMorphCount")) {}
};

struct LineUniforms {
    GLint mvp, color;
    explicit LineUniforms(GLuint p) : mvp(uniform(p, "uMvp")), color(uniform(p, "uColor")) {}
};

struct EncodeUniforms {
    GLint colorBuffer;
    explicit EncodeUniforms(GLuint p) : colorBuffer(uniform(p, "uColorBuffer")) {}
};

// [SECTION] mask atlas
// Every layer's stored mask rows in one R32F texture, W = 2H texels wide: layer i owns
// the rows [offset - 1, offset + capacity): a zero row, its rowCount rows, a zero row
// after them, spare rows. The shaders take a layer's mask in one linearly filtered tap
// (glintMaskFiltered, core/src/render/shaders/lookup_inputs.glsl), repeating in u, at
// stored row y clamped to [-1, rowCount]: the zero rows on either side are what the rule's
// taps read beyond the stored rows (glintSampleMask, core/src/rule/texture_space.glsl),
// and the filter never reaches the spare rows or another layer's.
// The spare rows let a layer whose mask was re-rasterized a little taller (a dragged
// control point) be uploaded alone with glTexSubImage2D: a 2048-wide row is 8 KiB, so
// the edited layer's ~100 rows instead of all layers' rows per drag step.

// A slot's rows for a mask of `rows` rows: a quarter more, rounded up to 64 rows. A drag
// step moves a shape's v extent by a few rows; a quarter covers a long drag of a large
// shape, and 64 rows cover small ones (a few-row dot grows many times over). The cost is
// memory alone (at most a quarter and 64 rows more per layer): nothing is uploaded into
// the spare rows.
long long slotCapacity(int rows) {
    constexpr long long kQuantum = 64;
    const long long want = static_cast<long long>(rows) + rows / 4;
    return std::max(kQuantum, (want + kQuantum - 1) / kQuantum * kQuantum);
}

// [SECTION] the frame's data block
// The lookup's data block (core/src/rule/frame_data.hpp, packed by glint/bake/frame_data.hpp:
// the layers' weights, limits, colours, reaches and operations, the toon colours) in the
// uniform buffer GlintFrame, room for kMaxLayers layers of kMaxOpsPerLayer operations. It
// is uploaded only when it changed, a few hundred floats; a mask is never touched for it.

// One frame's data block as the passes take it.
struct FrameBlock {
    std::vector<float> data;       // packFrameData's block
    int maxOps = 0;                // operations each layer has room for in it
    glm::vec4 angles{0.0f};        // the frame's view and light angles (glintFrameAngles)
    glm::vec4 usedAngles{0.0f};    // those some layer's weights use, the others 0: what step II depends on
    std::vector<glm::vec2> shifts;   // each layer's shift (the lookup's GLINT_LAYER_SHIFT)
};

FrameBlock frameBlock(const SphereSpec& sphere, const ShadingSpec& shading, const SceneSpec& scene,
                      const std::vector<PreparedLayer>& prepared) {
    const std::vector<FrameDataLayer> layers = frameDataLayers(sphere, prepared);
    FrameBlock b;
    b.maxOps = frameDataMaxOps(layers);
    if (b.maxOps > detail::kMaxOpsPerLayer)
        throw RuntimeFailure("renderer: a highlight layer with " + std::to_string(b.maxOps) +
                             " operations; the GPU path takes at most " + std::to_string(detail::kMaxOpsPerLayer));
    b.data = packFrameData(sphere, shading, layers, b.maxOps);
    b.angles = frameAngles(sphere, scene);
    bool used[4] = {false, false, false, false};
    for (const FrameDataLayer& l : layers) {
        if (!l.shifted) continue;
        const MotionParams& m = l.layer->motion;
        used[0] = used[0] || m.alphaView != 0.0;
        used[1] = used[1] || m.betaView != 0.0;
        used[2] = used[2] || m.alphaLight != 0.0;
        used[3] = used[3] || m.betaLight != 0.0;
    }
    for (int i = 0; i < 4; ++i) b.usedAngles[i] = used[i] ? b.angles[i] : 0.0f;
    // The shift the lookup would compute at every pixel, once: the rule's glintShift
    // (texture_space.glsl compiled as C++ in float, as the shaders run it) of the weights
    // and limits the block holds.
    const auto vec4At = [&](int i) {
        const auto k = static_cast<std::size_t>(4 * i);
        return glm::vec4(b.data[k], b.data[k + 1], b.data[k + 2], b.data[k + 3]);
    };
    for (std::size_t i = 0; i < layers.size(); ++i) {
        const int base = rule::glintLayerBase(static_cast<int>(i), b.maxOps);
        const glm::vec4 limits = vec4At(base + rule::GLINT_LAYER_LIMITS);
        b.shifts.push_back(rule::glintShift(vec4At(base + rule::GLINT_LAYER_MOTION), glm::vec2(limits.x, limits.y),
                                            glm::vec2(b.angles.x, b.angles.y), glm::vec2(b.angles.z, b.angles.w)));
    }
    return b;
}

struct MaskSlot {
    int offset = 0;     // first atlas row
    int capacity = 0;   // rows reserved from offset: the mask's and the zero row after them
    std::optional<std::uint64_t> revision;   // of the mask the rows hold; none: not uploaded yet
};

}  // namespace

// [SECTION] renderer

struct Renderer::Impl {
    GLuint lineProgram = 0, encodeProgram = 0, skinProgram = 0;
    GLuint emptyVao = 0;
    GLuint meshVao = 0, meshVbo = 0, meshEbo = 0;
    GLuint sphereVao = 0, sphereVbo = 0;
    GLsizei sphereVertices = 0;
    GLuint maskTexture = 0;
    int maskTextureWidth = 0, maskTextureRows = 0;
    std::vector<float> zeroRow;   // one atlas row of zeros (the rows between the layers)
    GLuint dataBuffer = 0;
    std::vector<float> dataUploaded;   // the block the buffer holds
    GLuint cubeTexture = 0, cubeFbo = 0;
    int cubeTextureSize = 0;
    GLuint tileVao = 0, tileVbo = 0;
    std::vector<FaceTile> tiles;   // of tileSize
    int tileSize = 0;
    GLuint matcapTexture = 0;
    GLuint whiteTexture = 0;
    int maxSamples = 1;
    int maxTextureSize = 0;
    ColorBuffer msaa, resolved;

    std::vector<DrawRange> ranges;
    std::vector<GLuint> textures;
    Aabb bounds;
    Aabb drawnBounds;          // of the mesh as last drawn (posed), for the clip planes
    // Skinning (setMesh with a skin).
    GLuint skinVbo = 0, jointTexture = 0, morphTexture = 0, morphActiveTexture = 0;
    GLuint skinnedVao = 0, skinnedVbo = 0;   // the skinning pass's output: position, normal per vertex
    bool skinned = false;
    std::size_t jointCount = 0, vertexCount = 0;
    int jointTextureRows = 0, morphActiveWidth = 0;
    std::vector<MorphSlot> morphSlots;
    double meanRadius = 0.0;   // mean distance of the vertices from the bounding-box centre
    bool hasMesh = false;
    std::vector<std::string> warnings;

    // The cube and model programs, each variant compiled on its first frame. The lookup's
    // are compiled for the frame's layer count and operations room (constants of the
    // program: the layers unrolled, without the operations loop when no layer has one;
    // rule::lookupGlsl), the model pass once per shading model and lookup too
    // (shaders/model.frag). A software GL runs every branch of a program, and reads the
    // data block at an index it cannot prove the same for every pixel lane by lane, so a
    // frame runs only the code of its own variant, at constant indices
    // (docs/PERFORMANCE.md). The variants are bounded: kMaxLayers x (kMaxOpsPerLayer + 1)
    // lookups at most, and a session meets a handful.
    struct CubeProgram {
        GLuint program = 0;
        std::optional<CubeUniforms> loc;
    };
    struct ModelProgram {
        GLuint program = 0;
        std::optional<ModelUniforms> loc;
    };
    std::map<std::pair<int, int>, CubeProgram> cubePrograms;               // (layers, maxOps)
    std::map<std::tuple<int, bool, int, int>, ModelProgram> modelPrograms;   // (shading, direct, layers, maxOps)

    CubeProgram& cubeProgramFor(int layerCount, int maxOps) {
        CubeProgram& c = cubePrograms[{layerCount, maxOps}];
        if (c.program == 0) {
            c.program = detail::buildProgram("cube", std::string(shaders::kTileVert),
                                             detail::lookupSource(layerCount, maxOps) + std::string(shaders::kCubeFrag));
            c.loc.emplace(c.program);
        }
        return c;
    }

    ModelProgram& modelProgramFor(ShadingModel shading, bool direct, int layerCount, int maxOps) {
        const int model = static_cast<int>(shading);
        const bool glint = shading == ShadingModel::Glint;
        direct = glint && direct;   // the other models read no highlight
        if (!direct) layerCount = maxOps = 0;   // nor the layers: one program whatever they are
        ModelProgram& p = modelPrograms[{model, direct, layerCount, maxOps}];
        if (p.program == 0) {
            const std::string defines = "#define GLINT_SHADING " + std::to_string(model) + "\n#define GLINT_LOOKUP " +
                                        std::string(direct ? "1" : "0") + "\n";
            p.program = detail::buildProgram("model", std::string(shaders::kModelVert),
                                             defines + detail::lookupSource(layerCount, maxOps) + std::string(shaders::kModelFrag));
            p.loc.emplace(p.program);
        }
        return p;
    }
    // The other programs' uniform locations (set right after each program is linked).
    std::optional<SkinUniforms> skinLoc;
    std::optional<LineUniforms> lineLoc;
    std::optional<EncodeUniforms> encodeLoc;

    LayerMaskCache masks;
    std::vector<MaskSlot> maskSlots;   // per prepared layer, its rows of the atlas
    std::optional<CubeKey> cubeKey;
    FrameStats stats;

    // Lays the atlas out anew for the prepared layers (slots with spare rows, or exact
    // ones when the spare rows would not fit the GL's limit) and allocates it; its
    // contents are undefined until each slot is uploaded.
    void layOutAtlas(const std::vector<PreparedLayer>& layers, int width) {
        long long exact = 0, spare = 0;
        for (const PreparedLayer& l : layers) {
            exact += l.mask->rowCount + 2;
            spare += 1 + slotCapacity(l.mask->rowCount + 1);
        }
        if (exact > maxTextureSize || width > maxTextureSize)
            throw RuntimeFailure("renderer: the layers' masks need a " + std::to_string(width) + "x" + std::to_string(exact) +
                                 " texture, more than this GL's limit of " + std::to_string(maxTextureSize) +
                                 "; lower the mask height or the number of layers");
        const bool withSpare = spare <= maxTextureSize;
        maskSlots.assign(layers.size(), MaskSlot{});
        int at = 0;
        for (std::size_t i = 0; i < layers.size(); ++i) {
            const int rows = layers[i].mask->rowCount + 1;   // and the zero row after them
            maskSlots[i].offset = at + 1;                    // after a zero row
            maskSlots[i].capacity = withSpare ? static_cast<int>(slotCapacity(rows)) : rows;
            at += 1 + maskSlots[i].capacity;
        }
        // A power of two tall where the GL takes it (the filtered tap's coordinate exact,
        // lookup_inputs.glsl), the rows past `at` never read.
        const int pow2 = static_cast<int>(std::bit_ceil(static_cast<unsigned>(std::max(at, 1))));
        const int height = pow2 <= maxTextureSize ? pow2 : at;
        glBindTexture(GL_TEXTURE_2D, maskTexture);
        glTexImage2D(GL_TEXTURE_2D, 0, GL_R32F, width, height, 0, GL_RED, GL_FLOAT, nullptr);
        maskTextureWidth = width;
        maskTextureRows = height;
    }

    // Uploads the prepared layers' masks that changed, each into its own rows of the
    // atlas (every mask when the atlas is laid out anew: another layer count or width,
    // or a mask outgrew its slot), and the frame's data block, and sets the lookup's
    // uniforms of `program`.
    void bindLayers(GLuint program, const LayerUniforms& u, const std::vector<PreparedLayer>& layers, int maskHeight,
                    const FrameBlock& block) {
        if (layers.size() > static_cast<std::size_t>(detail::kMaxLayers))
            throw RuntimeFailure("renderer: " + std::to_string(layers.size()) + " highlight layers on one guide sphere; the GPU path takes at most " +
                                 std::to_string(detail::kMaxLayers));
        const int width = 2 * maskHeight;
        bool layOut = layers.size() != maskSlots.size() || width != maskTextureWidth;
        for (std::size_t i = 0; i < layers.size() && !layOut; ++i) layOut = layers[i].mask->rowCount + 1 > maskSlots[i].capacity;
        if (layOut) layOutAtlas(layers, width);
        glBindTexture(GL_TEXTURE_2D, maskTexture);
        glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
        for (std::size_t i = 0; i < layers.size(); ++i) {
            const MaskRaster& mask = *layers[i].mask;
            MaskSlot& slot = maskSlots[i];
            if (slot.revision == layers[i].revision) continue;
            if (zeroRow.size() != static_cast<std::size_t>(width)) zeroRow.assign(static_cast<std::size_t>(width), 0.0f);
            if (!slot.revision)   // the slot's first upload: the zero row before it
                glTexSubImage2D(GL_TEXTURE_2D, 0, 0, slot.offset - 1, width, 1, GL_RED, GL_FLOAT, zeroRow.data());
            if (mask.rowCount > 0)
                glTexSubImage2D(GL_TEXTURE_2D, 0, 0, slot.offset, width, mask.rowCount, GL_RED, GL_FLOAT, mask.values.data());
            glTexSubImage2D(GL_TEXTURE_2D, 0, 0, slot.offset + mask.rowCount, width, 1, GL_RED, GL_FLOAT, zeroRow.data());
            slot.revision = layers[i].revision;
            ++stats.masksUploaded;
            stats.maskRowsUploaded += mask.rowCount;
        }
        if (block.data != dataUploaded) {
            glBindBuffer(GL_UNIFORM_BUFFER, dataBuffer);
            glBufferSubData(GL_UNIFORM_BUFFER, 0, static_cast<GLsizeiptr>(block.data.size() * sizeof(float)), block.data.data());
            dataUploaded = block.data;
        }
        glBindBufferBase(GL_UNIFORM_BUFFER, kFrameBinding, dataBuffer);
        glUseProgram(program);
        glActiveTexture(GL_TEXTURE0);
        glBindTexture(GL_TEXTURE_2D, maskTexture);
        glUniform1i(u.masks, 0);
        glUniform1i(u.maskWidth, width);
        glUniform1i(u.maskHeight, maskHeight);
        glUniform4f(u.angles, block.angles.x, block.angles.y, block.angles.z, block.angles.w);
        glUniform1f(u.atlasRowScale, 1.0f / static_cast<float>(std::max(maskTextureRows, 1)));
        for (std::size_t i = 0; i < layers.size(); ++i) {
            glUniform1i(u.rowOffset[i], maskSlots[i].offset);
            glUniform1i(u.rowBegin[i], layers[i].mask->rowBegin);
            glUniform1i(u.rowCount[i], layers[i].mask->rowCount);
            glUniform2f(u.shift[i], block.shifts[i].x, block.shifts[i].y);
        }
    }

    // The skin's weights as vertex attributes 3-6 of the mesh VAO (bound) and its morph
    // offsets into morphTexture; no skin: the attributes off, the mesh drawn as uploaded.
    void uploadSkin(const MeshData& mesh, const Skin* skin) {
        skinned = skin != nullptr && !skin->empty();
        morphSlots.clear();
        jointCount = skinned ? skin->joints.size() : 0;
        vertexCount = mesh.positions.size();
        for (GLuint a = 3; a <= 6; ++a) glDisableVertexAttribArray(a);
        if (!skinned) return;
        if (skin->influences.size() != mesh.positions.size())
            throw InputError(Diagnostic{"", "skin", "the skin has " + std::to_string(skin->influences.size()) +
                                                        " weighted vertices but the mesh has " +
                                                        std::to_string(mesh.positions.size())});
        // Per vertex: 8 joint indices (uint16) then 8 weights (float), 48 bytes.
        constexpr std::size_t kStride = 8 * sizeof(std::uint16_t) + 8 * sizeof(float);
        std::vector<unsigned char> data(skin->influences.size() * kStride);
        for (std::size_t v = 0; v < skin->influences.size(); ++v) {
            const VertexInfluences& vi = skin->influences[v];
            for (std::size_t k = 0; k < 8; ++k)
                if (vi.weights[k] != 0.0f && vi.joints[k] >= jointCount)
                    throw InputError(Diagnostic{"", "skin", "vertex " + std::to_string(v) + " refers to joint " +
                                                                std::to_string(vi.joints[k]) + " of " + std::to_string(jointCount)});
            std::memcpy(data.data() + v * kStride, vi.joints.data(), 8 * sizeof(std::uint16_t));
            std::memcpy(data.data() + v * kStride + 8 * sizeof(std::uint16_t), vi.weights.data(), 8 * sizeof(float));
        }
        if (!skinVbo) glGenBuffers(1, &skinVbo);
        glBindBuffer(GL_ARRAY_BUFFER, skinVbo);
        glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(data.size()), data.data(), GL_STATIC_DRAW);
        const auto at = [](std::size_t bytes) { return reinterpret_cast<const void*>(bytes); };
        for (GLuint a = 3; a <= 6; ++a) glEnableVertexAttribArray(a);
        glVertexAttribIPointer(3, 4, GL_UNSIGNED_SHORT, kStride, at(0));
        glVertexAttribIPointer(4, 4, GL_UNSIGNED_SHORT, kStride, at(4 * sizeof(std::uint16_t)));
        glVertexAttribPointer(5, 4, GL_FLOAT, GL_FALSE, kStride, at(8 * sizeof(std::uint16_t)));
        glVertexAttribPointer(6, 4, GL_FLOAT, GL_FALSE, kStride, at(8 * sizeof(std::uint16_t) + 4 * sizeof(float)));

        // The skinned vertices (the skinning pass writes them each frame) with the mesh's UVs
        // and triangles: what the model program draws, as from a rigid mesh.
        if (!skinnedVao) {
            glGenVertexArrays(1, &skinnedVao);
            glGenBuffers(1, &skinnedVbo);
        }
        glBindBuffer(GL_ARRAY_BUFFER, skinnedVbo);
        glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.positions.size() * 6 * sizeof(float)), nullptr, GL_DYNAMIC_COPY);
        glBindVertexArray(skinnedVao);
        glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, meshEbo);
        glEnableVertexAttribArray(0);
        glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
        glEnableVertexAttribArray(1);
        glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), at(3 * sizeof(float)));
        glBindBuffer(GL_ARRAY_BUFFER, meshVbo);
        glEnableVertexAttribArray(2);
        glVertexAttribPointer(2, 2, GL_FLOAT, GL_FALSE, 8 * sizeof(float), at(6 * sizeof(float)));
        glBindVertexArray(meshVao);

        long long texels = 0;
        for (const MorphTarget& t : skin->morphs) {
            if (t.firstVertex + t.vertexCount > mesh.positions.size() || t.positionDeltas.size() != t.vertexCount ||
                (!t.normalDeltas.empty() && t.normalDeltas.size() != t.vertexCount))
                throw InputError(Diagnostic{"", "skin", "morph target '" + t.name + "' does not fit the mesh's vertices"});
            morphSlots.push_back(MorphSlot{texels, t.firstVertex, t.vertexCount});
            texels += 2 * static_cast<long long>(t.vertexCount);
        }
        const long long rows = (texels + kMorphTexelsPerRow - 1) / kMorphTexelsPerRow;
        if (rows > maxTextureSize)
            throw RuntimeFailure("renderer: the morph targets need " + std::to_string(rows) + " rows of " +
                                 std::to_string(kMorphTexelsPerRow) + " texels, more than this GL's limit of " +
                                 std::to_string(maxTextureSize));
        std::vector<float> deltas(static_cast<std::size_t>(std::max(rows, 1LL) * kMorphTexelsPerRow) * 4, 0.0f);
        for (std::size_t i = 0; i < skin->morphs.size(); ++i) {
            const MorphTarget& t = skin->morphs[i];
            float* out = deltas.data() + static_cast<std::size_t>(morphSlots[i].firstTexel) * 4;
            for (std::size_t v = 0; v < t.vertexCount; ++v) {
                std::memcpy(out + 8 * v, &t.positionDeltas[v], 3 * sizeof(float));
                if (!t.normalDeltas.empty()) std::memcpy(out + 8 * v + 4, &t.normalDeltas[v], 3 * sizeof(float));
            }
        }
        glBindTexture(GL_TEXTURE_2D, morphTexture);
        glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
        glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, kMorphTexelsPerRow, static_cast<GLsizei>(std::max(rows, 1LL)), 0, GL_RGBA,
                     GL_FLOAT, deltas.data());
    }

    // The skinning pass: the frame's joint matrices and weighted morph targets applied to
    // every vertex once, by transform feedback into skinnedVbo (rasterization off), which
    // the model program then draws like a rigid mesh (both the outline and the surface).
    void skin(const MeshDeformation* d) {
        const SkinUniforms& u = *skinLoc;
        glUseProgram(skinProgram);
        glUniform1i(u.jointMatrices, kJointsUnit);
        glUniform1i(u.morphDeltas, kMorphDeltasUnit);
        glUniform1i(u.morphActive, kMorphActiveUnit);
        if (d->joints.size() != jointCount)
            throw InputError(Diagnostic{"", "deformation", "the frame has " + std::to_string(d->joints.size()) +
                                                               " joint matrices but the skin has " + std::to_string(jointCount)});
        glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
        const int rows = static_cast<int>((4 * jointCount + kJointTexelsPerRow - 1) / kJointTexelsPerRow);
        std::vector<float> joints(static_cast<std::size_t>(std::max(rows, 1)) * kJointTexelsPerRow * 4, 0.0f);
        for (std::size_t j = 0; j < jointCount; ++j) std::memcpy(joints.data() + 16 * j, &d->joints[j][0][0], 16 * sizeof(float));
        glActiveTexture(GL_TEXTURE0 + kJointsUnit);
        glBindTexture(GL_TEXTURE_2D, jointTexture);
        if (rows != jointTextureRows) {
            glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, kJointTexelsPerRow, std::max(rows, 1), 0, GL_RGBA, GL_FLOAT, joints.data());
            jointTextureRows = rows;
        } else {
            glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, kJointTexelsPerRow, std::max(rows, 1), GL_RGBA, GL_FLOAT, joints.data());
        }
        std::vector<float> active;
        for (std::size_t t = 0; t < morphSlots.size() && t < d->morphWeights.size(); ++t) {
            const float w = d->morphWeights[t];
            if (w == 0.0f || !std::isfinite(w)) continue;
            const MorphSlot& slot = morphSlots[t];
            for (const float x : {static_cast<float>(slot.firstTexel), static_cast<float>(slot.firstVertex),
                                  static_cast<float>(slot.vertexCount), w, 0.0f, 0.0f, 0.0f, 0.0f})
                active.push_back(x);
        }
        const int count = static_cast<int>(active.size() / 8);
        if (2 * count > maxTextureSize)
            throw RuntimeFailure("renderer: " + std::to_string(count) + " morph targets weighted at once; this GL takes " +
                                 std::to_string(maxTextureSize / 2));
        glActiveTexture(GL_TEXTURE0 + kMorphActiveUnit);
        glBindTexture(GL_TEXTURE_2D, morphActiveTexture);
        if (count > 0) {
            if (2 * count > morphActiveWidth) {
                morphActiveWidth = std::min(maxTextureSize, std::max(2 * count, 2 * morphActiveWidth));
                glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, morphActiveWidth, 1, 0, GL_RGBA, GL_FLOAT, nullptr);
            }
            glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, 2 * count, 1, GL_RGBA, GL_FLOAT, active.data());
        }
        glActiveTexture(GL_TEXTURE0 + kMorphDeltasUnit);
        glBindTexture(GL_TEXTURE_2D, morphTexture);
        glUniform1i(u.morphCount, count);
        glActiveTexture(GL_TEXTURE0);
        glBindVertexArray(meshVao);
        glEnable(GL_RASTERIZER_DISCARD);
        glBindBufferBase(GL_TRANSFORM_FEEDBACK_BUFFER, 0, skinnedVbo);
        glBeginTransformFeedback(GL_POINTS);
        glDrawArrays(GL_POINTS, 0, static_cast<GLsizei>(vertexCount));
        glEndTransformFeedback();
        glBindBufferBase(GL_TRANSFORM_FEEDBACK_BUFFER, 0, 0);
        glDisable(GL_RASTERIZER_DISCARD);
        glBindVertexArray(0);
    }

    CubeKey keyOf(const std::vector<PreparedLayer>& layers, const FrameBlock& block, int faceSize, int maskHeight) const {
        CubeKey k;
        k.faceSize = faceSize;
        k.maskHeight = maskHeight;
        // The layers' part of the block: step II reads no global of it.
        k.data.assign(block.data.begin() + 4 * rule::GLINT_GLOBAL_VEC4S, block.data.end());
        k.angles = block.usedAngles;
        for (const PreparedLayer& l : layers) k.revisions.push_back(l.revision);
        return k;
    }

    // Step II on the GPU into cubeTexture.
    void rebuildCube(const std::vector<PreparedLayer>& layers, const FrameBlock& block, int faceSize, int maskHeight) {
        if (faceSize <= 0 || faceSize > maxTextureSize)
            throw RuntimeFailure("renderer: cube face size " + std::to_string(faceSize) + " is outside 1.." + std::to_string(maxTextureSize));
        if (cubeTextureSize != faceSize) {
            glBindTexture(GL_TEXTURE_CUBE_MAP, cubeTexture);
            for (int f = 0; f < 6; ++f)
                glTexImage2D(static_cast<GLenum>(GL_TEXTURE_CUBE_MAP_POSITIVE_X + f), 0, GL_RGBA16F, faceSize, faceSize, 0,
                             GL_RGBA, GL_FLOAT, nullptr);
            glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
            glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
            glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
            glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
            glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_WRAP_R, GL_CLAMP_TO_EDGE);
            cubeTextureSize = faceSize;
        }
        if (tileSize != faceSize) {
            tiles = faceTiles(faceSize);
            tileSize = faceSize;
        }
        const CubeProgram& cube = cubeProgramFor(static_cast<int>(layers.size()), block.maxOps);
        bindLayers(cube.program, cube.loc->layers, layers, maskHeight, block);
        glUniform1i(cube.loc->faceSize, faceSize);
        glBindFramebuffer(GL_FRAMEBUFFER, cubeFbo);
        glViewport(0, 0, faceSize, faceSize);
        glDisable(GL_DEPTH_TEST);
        glDisable(GL_BLEND);
        glDisable(GL_CULL_FACE);
        glDisable(GL_SCISSOR_TEST);
        glBindVertexArray(tileVao);
        glBindBuffer(GL_ARRAY_BUFFER, tileVbo);
        const float zero[4] = {0, 0, 0, 0};
        std::vector<float> quads;
        for (int f = 0; f < 6; ++f) {
            glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, static_cast<GLenum>(GL_TEXTURE_CUBE_MAP_POSITIVE_X + f),
                                   cubeTexture, 0);
            glClearBufferfv(GL_COLOR, 0, zero);
            // Two triangles per tile some layer reaches; the rest of the face stays 0.
            quads.clear();
            for (const FaceTile& t : tiles) {
                if (t.face != f) continue;
                if (std::none_of(layers.begin(), layers.end(), [&](const PreparedLayer& l) { return layerReaches(l, t); })) continue;
                const auto ndc = [&](int texels) { return static_cast<float>(2.0 * texels / faceSize - 1.0); };
                const float x0 = ndc(t.x0), x1 = ndc(t.x1), y0 = ndc(t.y0), y1 = ndc(t.y1);
                for (const float v : {x0, y0, x1, y0, x1, y1, x0, y0, x1, y1, x0, y1}) quads.push_back(v);
            }
            if (quads.empty()) continue;
            glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(quads.size() * sizeof(float)), quads.data(), GL_STREAM_DRAW);
            glUniform1i(cube.loc->face, f);
            glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(quads.size() / 2));
        }
        glBindVertexArray(0);
        checkGl("rebuilding the cube map");
        cubeKey = keyOf(layers, block, faceSize, maskHeight);
        stats.cubeRebuilt = true;
    }
};

Renderer::Renderer() : impl_(std::make_unique<Impl>()) {
    if (epoxy_gl_version() < 41 || epoxy_is_desktop_gl() == 0)
        throw RuntimeFailure("renderer: needs desktop OpenGL 4.1 core; the current context is " + contextDescription());
    Impl& m = *impl_;
    using detail::buildProgram;
    glGenVertexArrays(1, &m.tileVao);
    glGenBuffers(1, &m.tileVbo);
    glBindVertexArray(m.tileVao);
    glBindBuffer(GL_ARRAY_BUFFER, m.tileVbo);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 2 * sizeof(float), nullptr);
    glBindVertexArray(0);
    m.skinProgram = buildProgram("skinning", std::string(shaders::kSkinningVert), "", {"tfPosition", "tfNormal"});
    m.skinLoc.emplace(m.skinProgram);
    m.lineProgram = buildProgram("lines", std::string(shaders::kLineVert), std::string(shaders::kLineFrag));
    m.lineLoc.emplace(m.lineProgram);
    m.encodeProgram = buildProgram("encode", std::string(shaders::kFullscreenVert), std::string(shaders::kEncodeFrag));
    m.encodeLoc.emplace(m.encodeProgram);
    glGenVertexArrays(1, &m.emptyVao);
    glGenTextures(1, &m.maskTexture);
    glBindTexture(GL_TEXTURE_2D, m.maskTexture);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    const float zero = 0.0f;
    glTexImage2D(GL_TEXTURE_2D, 0, GL_R32F, 1, 1, 0, GL_RED, GL_FLOAT, &zero);
    // Linear, no mipmaps: the one filtered tap (GL 4.5 filters R32F), repeating round the
    // sphere in u. The data block's buffer, room for the most layers and operations.
    glGenBuffers(1, &m.dataBuffer);
    glBindBuffer(GL_UNIFORM_BUFFER, m.dataBuffer);
    glBufferData(GL_UNIFORM_BUFFER, static_cast<GLsizeiptr>(detail::dataCapacity()) * 4 * static_cast<GLsizeiptr>(sizeof(float)),
                 nullptr, GL_DYNAMIC_DRAW);
    // The skinning pass's textures (joint matrices, morph deltas, the frame's weighted targets).
    const float none[4] = {0, 0, 0, 0};
    for (GLuint* t : {&m.jointTexture, &m.morphTexture, &m.morphActiveTexture}) {
        glGenTextures(1, t);
        glBindTexture(GL_TEXTURE_2D, *t);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
        glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, 1, 1, 0, GL_RGBA, GL_FLOAT, none);
    }
    glGenTextures(1, &m.cubeTexture);
    glGenFramebuffers(1, &m.cubeFbo);
    glEnable(GL_TEXTURE_CUBE_MAP_SEAMLESS);
    GLint samples = 1, texSize = 0;
    glGetIntegerv(GL_MAX_SAMPLES, &samples);
    glGetIntegerv(GL_MAX_TEXTURE_SIZE, &texSize);
    m.maxSamples = std::max(1, samples);
    m.maxTextureSize = texSize;

    // A 1x1 white base texture for sub-meshes without one.
    glGenTextures(1, &m.whiteTexture);
    glBindTexture(GL_TEXTURE_2D, m.whiteTexture);
    const float white[4] = {1, 1, 1, 1};
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA16F, 1, 1, 0, GL_RGBA, GL_FLOAT, white);

    // The matcap of the baseline shader: a soft horizontal ring band in view space, the
    // way toon shaders' hair highlights are commonly drawn.
    constexpr int kMatcap = 256;
    std::vector<float> matcap(static_cast<std::size_t>(kMatcap * kMatcap));
    for (int y = 0; y < kMatcap; ++y)
        for (int x = 0; x < kMatcap; ++x) {
            const double nx = (x + 0.5) / kMatcap * 2.0 - 1.0, ny = (y + 0.5) / kMatcap * 2.0 - 1.0;
            const double band = std::exp(-std::pow((ny - 0.45) / 0.08, 2.0)) * (nx * nx + ny * ny < 1.0 ? 1.0 : 0.0);
            matcap[static_cast<std::size_t>(y * kMatcap + x)] = static_cast<float>(band);
        }
    glGenTextures(1, &m.matcapTexture);
    glBindTexture(GL_TEXTURE_2D, m.matcapTexture);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_R32F, kMatcap, kMatcap, 0, GL_RED, GL_FLOAT, matcap.data());
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);

    // Guide sphere wireframe: 12 meridians and 7 parallels of the unit sphere.
    std::vector<glm::vec3> lines;
    constexpr int kSeg = 64;
    const double pi = 3.14159265358979323846;
    for (int mer = 0; mer < 12; ++mer) {
        const double lon = mer * pi / 6.0;
        for (int s = 0; s < kSeg; ++s)
            for (int e = 0; e < 2; ++e) {
                const double lat = -pi / 2 + (s + e) * pi / kSeg;
                lines.emplace_back(std::cos(lat) * std::sin(lon), std::sin(lat), std::cos(lat) * std::cos(lon));
            }
    }
    for (int par = 1; par < 8; ++par) {
        const double lat = -pi / 2 + par * pi / 8.0;
        for (int s = 0; s < kSeg; ++s)
            for (int e = 0; e < 2; ++e) {
                const double lon = (s + e) * 2.0 * pi / kSeg;
                lines.emplace_back(std::cos(lat) * std::sin(lon), std::sin(lat), std::cos(lat) * std::cos(lon));
            }
    }
    m.sphereVertices = static_cast<GLsizei>(lines.size());
    glGenVertexArrays(1, &m.sphereVao);
    glGenBuffers(1, &m.sphereVbo);
    glBindVertexArray(m.sphereVao);
    glBindBuffer(GL_ARRAY_BUFFER, m.sphereVbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(lines.size() * sizeof(glm::vec3)), lines.data(), GL_STATIC_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(glm::vec3), nullptr);
    glBindVertexArray(0);
    checkGl("creating the renderer");
}

Renderer::~Renderer() {
    Impl& m = *impl_;
    for (const auto& [key, c] : m.cubePrograms) glDeleteProgram(c.program);
    for (const auto& [key, p] : m.modelPrograms) glDeleteProgram(p.program);
    glDeleteProgram(m.lineProgram);
    glDeleteProgram(m.encodeProgram);
    glDeleteProgram(m.skinProgram);
    if (m.skinnedVao) glDeleteVertexArrays(1, &m.skinnedVao);
    if (m.skinnedVbo) glDeleteBuffers(1, &m.skinnedVbo);
    glDeleteVertexArrays(1, &m.emptyVao);
    glDeleteVertexArrays(1, &m.tileVao);
    glDeleteBuffers(1, &m.tileVbo);
    glDeleteVertexArrays(1, &m.meshVao);
    glDeleteBuffers(1, &m.meshVbo);
    glDeleteBuffers(1, &m.meshEbo);
    if (m.skinVbo) glDeleteBuffers(1, &m.skinVbo);
    glDeleteTextures(1, &m.jointTexture);
    glDeleteTextures(1, &m.morphTexture);
    glDeleteTextures(1, &m.morphActiveTexture);
    glDeleteVertexArrays(1, &m.sphereVao);
    glDeleteBuffers(1, &m.sphereVbo);
    glDeleteTextures(1, &m.maskTexture);
    glDeleteBuffers(1, &m.dataBuffer);
    glDeleteTextures(1, &m.cubeTexture);
    glDeleteFramebuffers(1, &m.cubeFbo);
    glDeleteTextures(1, &m.matcapTexture);
    glDeleteTextures(1, &m.whiteTexture);
    if (!m.textures.empty()) glDeleteTextures(static_cast<GLsizei>(m.textures.size()), m.textures.data());
    m.msaa.release();
    m.resolved.release();
}

std::string Renderer::contextDescription() {
    const auto* r = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    const auto* v = reinterpret_cast<const char*>(glGetString(GL_VERSION));
    return std::string(r ? r : "(no renderer)") + " / OpenGL " + (v ? v : "(no version)");
}

void Renderer::setMesh(const MeshData& mesh, const Skin* skin) {
    Impl& m = *impl_;
    m.warnings = mesh.warnings;   // what loadMesh left out (a refused texture path, ...)
    if (!m.textures.empty()) glDeleteTextures(static_cast<GLsizei>(m.textures.size()), m.textures.data());
    m.textures.clear();
    m.ranges.clear();
    if (!m.meshVao) {
        glGenVertexArrays(1, &m.meshVao);
        glGenBuffers(1, &m.meshVbo);
        glGenBuffers(1, &m.meshEbo);
    }
    // Interleaved position, normal, uv.
    const std::size_t n = mesh.positions.size();
    std::vector<float> vertices(n * 8, 0.0f);
    const bool uvs = mesh.hasUvs();
    for (std::size_t i = 0; i < n; ++i) {
        float* v = vertices.data() + i * 8;
        v[0] = mesh.positions[i].x;
        v[1] = mesh.positions[i].y;
        v[2] = mesh.positions[i].z;
        if (i < mesh.normals.size()) {
            v[3] = mesh.normals[i].x;
            v[4] = mesh.normals[i].y;
            v[5] = mesh.normals[i].z;
        }
        if (uvs) {
            v[6] = mesh.uvs[i].x;
            v[7] = mesh.uvs[i].y;
        }
    }
    glBindVertexArray(m.meshVao);
    glBindBuffer(GL_ARRAY_BUFFER, m.meshVbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(float)), vertices.data(), GL_STATIC_DRAW);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, m.meshEbo);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.triangles.size() * sizeof(glm::uvec3)),
                 mesh.triangles.data(), GL_STATIC_DRAW);
    const GLsizei stride = 8 * sizeof(float);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride, nullptr);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<const void*>(3 * sizeof(float)));
    glEnableVertexAttribArray(2);
    glVertexAttribPointer(2, 2, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<const void*>(6 * sizeof(float)));
    m.uploadSkin(mesh, skin);
    glBindVertexArray(0);

    std::vector<SubMesh> subs = mesh.subMeshes;
    if (subs.empty() && !mesh.triangles.empty()) subs.push_back(SubMesh{"mesh", 0, mesh.triangles.size(), {}, {}, {}, glm::dvec4(1.0), {}});
    for (const SubMesh& s : subs) {
        DrawRange r;
        r.firstIndex = s.firstTriangle * 3;
        r.count = s.triangleCount * 3;
        r.baseColor = glm::dvec3(s.baseColor);
        // A texture file, or an image embedded in the mesh file (its bytes checked and
        // decoded alike: readStoredImage).
        const EmbeddedImage* embedded =
            s.baseColorImage && *s.baseColorImage < mesh.images.size() && mesh.images[*s.baseColorImage].bytes
                ? &mesh.images[*s.baseColorImage]
                : nullptr;
        if ((!s.baseColorTexture.empty() || embedded != nullptr) && uvs) {
            try {
                const StoredImage img = embedded != nullptr ? readStoredImage(*embedded->bytes, embedded->format, embedded->file, embedded->where)
                                                            : readStoredImage(s.baseColorTexture);
                const bool decode = img.colorSpace.empty() || img.colorSpace == "sRGB" || img.colorSpace == "srgb_rec709_scene";
                std::vector<float> rgba(static_cast<std::size_t>(img.width) * static_cast<std::size_t>(img.height) * 4, 1.0f);
                // Rows from the top in the file; GL's first row is v = 0 (the bottom).
                for (int y = 0; y < img.height; ++y)
                    for (int x = 0; x < img.width; ++x)
                        for (int c = 0; c < 4; ++c) {
                            float value = 1.0f;
                            if (c < img.channels && c < 3) {
                                value = img.at(x, y, img.channels >= 3 ? c : 0);
                                if (decode) value = static_cast<float>(srgbDecode(static_cast<double>(value)));
                            } else if (c < 3 && img.channels < 3) {
                                value = img.at(x, y, 0);
                                if (decode) value = static_cast<float>(srgbDecode(static_cast<double>(value)));
                            }
                            rgba[((static_cast<std::size_t>(img.height - 1 - y) * static_cast<std::size_t>(img.width)) + static_cast<std::size_t>(x)) * 4 +
                                 static_cast<std::size_t>(c)] = value;
                        }
                GLuint t = 0;
                glGenTextures(1, &t);
                glBindTexture(GL_TEXTURE_2D, t);
                glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA16F, img.width, img.height, 0, GL_RGBA, GL_FLOAT, rgba.data());
                glGenerateMipmap(GL_TEXTURE_2D);
                glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
                glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
                glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
                glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);
                m.textures.push_back(t);
                r.texture = t;
            } catch (const InputError& e) {
                // An embedded one is named as loading names it: its place in the mesh file.
                if (embedded != nullptr && !e.diagnostics().empty())
                    m.warnings.push_back("sub-mesh '" + s.name + "': base colour texture " + embedded->where + " of " +
                                         std::filesystem::path(embedded->file).filename().string() +
                                         " not loaded: " + e.diagnostics().front().message);
                else
                    m.warnings.push_back("sub-mesh '" + s.name + "': base colour texture not loaded: " + e.what());
            } catch (const std::exception& e) {
                m.warnings.push_back("sub-mesh '" + s.name + "': base colour texture not loaded: " + e.what());
            }
        }
        m.ranges.push_back(r);
    }
    m.bounds = boundingBox(mesh);
    m.drawnBounds = m.bounds;
    m.meanRadius = 0.0;
    if (!m.bounds.empty() && !mesh.positions.empty()) {
        double sum = 0.0;
        for (const glm::vec3& p : mesh.positions) sum += glm::length(glm::dvec3(p) - m.bounds.centre());
        m.meanRadius = sum / static_cast<double>(mesh.positions.size());
    }
    m.hasMesh = !mesh.triangles.empty();
    checkGl("uploading the mesh");
}

bool Renderer::hasMesh() const { return impl_->hasMesh; }
const Aabb& Renderer::meshBounds() const { return impl_->bounds; }
const std::vector<std::string>& Renderer::warnings() const { return impl_->warnings; }
const FrameStats& Renderer::lastFrameStats() const { return impl_->stats; }

void Renderer::setMaskStore(std::shared_ptr<MaskStore> store) {
    Impl& m = *impl_;
    m.masks.setStore(std::move(store));
    // Another store numbers its masks anew: nothing uploaded can be trusted.
    m.maskSlots.clear();
    m.cubeKey.reset();
}

glm::dmat4 Renderer::viewMatrix(const ViewCamera& camera) const {
    // The camera in the world (docs/conventions.md, "The model transform"): the model-local
    // eye, target and up put through the model matrix, and the mesh drawn through it. The
    // identity takes the model-local camera as it is.
    const glm::dmat4& m = camera.model;
    const bool identity = m == glm::dmat4(1.0);
    const glm::dvec3 eye = identity ? camera.eye : glm::dvec3(m * glm::dvec4(camera.eye, 1.0));
    const glm::dvec3 target = identity ? camera.target : glm::dvec3(m * glm::dvec4(camera.target, 1.0));
    glm::dvec3 up = identity ? camera.up : glm::dvec3(m * glm::dvec4(camera.up, 0.0));
    const glm::dvec3 forward = target - eye;
    if (glm::length(glm::cross(forward, up)) < 1e-9 * glm::length(forward)) up = {0.0, 0.0, forward.y > 0 ? 1.0 : -1.0};
    const glm::dmat4 view = glm::lookAt(eye, target, up);
    return identity ? view : view * m;
}

glm::dmat4 Renderer::projectionMatrix(const ViewCamera& camera, double aspect) const {
    double nearPlane = camera.nearPlane, farPlane = camera.farPlane;
    if (nearPlane <= 0.0 || farPlane <= nearPlane) {
        // Around the mesh's bounds as drawn (a skinned mesh's at this frame's pose), as the
        // model matrix places them (their box in the world).
        const Aabb& local = impl_->drawnBounds;
        const glm::dmat4& m = camera.model;
        Aabb b = local;
        if (!local.empty() && !(m == glm::dmat4(1.0))) {
            b = Aabb{};
            for (int k = 0; k < 8; ++k) {
                const glm::dvec3 c((k & 1) ? local.max.x : local.min.x, (k & 2) ? local.max.y : local.min.y,
                                   (k & 4) ? local.max.z : local.min.z);
                b.extend(glm::dvec3(m * glm::dvec4(c, 1.0)));
            }
        }
        const glm::dvec3 eye = glm::dvec3(m * glm::dvec4(camera.eye, 1.0));
        const glm::dvec3 centre = b.empty() ? glm::dvec3(m * glm::dvec4(camera.target, 1.0)) : b.centre();
        const double radius = b.empty() ? 1.0 : std::max(0.5 * glm::length(b.size()), 1e-6);
        const double d = glm::length(centre - eye);
        farPlane = d + 2.0 * radius;
        nearPlane = std::max({d - 2.0 * radius, farPlane * 1e-3, 1e-6});
    }
    const double fov = glm::radians(std::clamp(camera.fovYDegrees, 1.0, 170.0));
    return glm::perspective(fov, std::max(aspect, 1e-6), nearPlane, farPlane);
}

void Renderer::rebuildCubeMap(const SphereSpec& sphere, const SceneSpec& scene, int faceSize, int maskHeight) {
    Impl& m = *impl_;
    m.stats = {};
    const int mh = maskHeight > 0 ? maskHeight : 2 * faceSize;
    const std::vector<PreparedLayer> layers = m.masks.prepare(sphere, scene, mh);
    m.rebuildCube(layers, frameBlock(sphere, ShadingSpec{}, scene, layers), faceSize, mh);
}

CubeMapImage Renderer::bakeCubeOnGpu(const SphereSpec& sphere, const SceneSpec& scene, int faceSize, int maskHeight) {
    Impl& m = *impl_;
    rebuildCubeMap(sphere, scene, faceSize, maskHeight);
    CubeMapImage img;
    img.size = faceSize;
    const std::size_t faceFloats = static_cast<std::size_t>(faceSize) * static_cast<std::size_t>(faceSize) * 4;
    img.rgba.resize(6 * faceFloats);
    glBindTexture(GL_TEXTURE_CUBE_MAP, m.cubeTexture);
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    for (int f = 0; f < 6; ++f)
        glGetTexImage(static_cast<GLenum>(GL_TEXTURE_CUBE_MAP_POSITIVE_X + f), 0, GL_RGBA, GL_FLOAT,
                      img.rgba.data() + static_cast<std::size_t>(f) * faceFloats);
    checkGl("reading the cube map back");
    return img;
}

void Renderer::render(const FrameInputs& frame, const RenderSettings& settings, const RenderTarget& target) {
    Impl& m = *impl_;
    m.stats = {};
    if (target.width <= 0 || target.height <= 0) return;
    const int samples = std::clamp(settings.samples, 1, m.maxSamples);
    const int mh = settings.maskHeight > 0 ? settings.maskHeight : 2 * settings.cubeSize;

    // Step II (or its inputs for the direct lookup).
    const std::vector<PreparedLayer> layers = m.masks.prepare(frame.sphere, frame.scene, mh);
    const FrameBlock block = frameBlock(frame.sphere, frame.shading, frame.scene, layers);
    const bool cube = settings.lookup == HighlightLookup::CubeMap;
    if (cube) {
        if (!m.cubeKey || !(*m.cubeKey == m.keyOf(layers, block, settings.cubeSize, mh)))
            m.rebuildCube(layers, block, settings.cubeSize, mh);
    }

    // Step III into the (multisampled) linear colour buffer.
    ColorBuffer& draw = samples > 1 ? m.msaa : m.resolved;
    draw.ensure(target.width, target.height, samples);
    m.resolved.ensure(target.width, target.height, 1);
    glBindFramebuffer(GL_FRAMEBUFFER, draw.fbo);
    glViewport(0, 0, target.width, target.height);
    glDisable(GL_FRAMEBUFFER_SRGB);
    glDisable(GL_BLEND);
    glDisable(GL_CULL_FACE);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDepthMask(GL_TRUE);
    if (samples > 1) glEnable(GL_MULTISAMPLE);
    const float bg[4] = {static_cast<float>(settings.background.x), static_cast<float>(settings.background.y),
                         static_cast<float>(settings.background.z), 1.0f};
    glClearBufferfv(GL_COLOR, 0, bg);
    glClear(GL_DEPTH_BUFFER_BIT);

    const bool deform = m.skinned && !frame.deformation.empty();
    m.drawnBounds = deform && !frame.deformation.bounds.empty() ? frame.deformation.bounds : m.bounds;
    const double aspect = static_cast<double>(target.width) / target.height;
    const glm::dmat4 view = viewMatrix(frame.camera);
    const glm::dmat4 mvp = projectionMatrix(frame.camera, aspect) * view;

    if (m.hasMesh && deform) m.skin(&frame.deformation);   // before the model program's uniforms
    if (m.hasMesh) {
        const Impl::ModelProgram& program = m.modelProgramFor(settings.shading, !cube, static_cast<int>(layers.size()), block.maxOps);
        const GLuint p = program.program;
        const ModelUniforms& u = *program.loc;
        // The data block always (O, gamma, the toon's colours); the direct lookup samples
        // the masks too.
        m.bindLayers(p, u.layers, layers, mh, block);
        glUseProgram(p);
        setMat4(u.mvp, mvp);
        const Light& light = frame.scene.light;
        const bool point = light.kind == Light::Kind::Point;
        const glm::dvec3 lv = point ? light.position : light.direction;
        glUniform4f(u.light, static_cast<float>(lv.x), static_cast<float>(lv.y), static_cast<float>(lv.z), point ? 1.0f : 0.0f);
        glUniform1i(u.view, static_cast<int>(settings.view));
        // The view-space normal for the matcap: the view's linear part, through its inverse
        // transpose when the model matrix stretches (a rigid view is its own).
        const glm::dmat3 viewLinear(view);
        const glm::mat3 viewRot = glm::mat3(frame.camera.model == glm::dmat4(1.0) ? viewLinear
                                                                               : glm::transpose(glm::inverse(viewLinear)));
        glUniformMatrix3fv(u.viewRotation, 1, GL_FALSE, glm::value_ptr(viewRot));
        glm::dvec3 matcapColor{1.0};
        if (!frame.sphere.layers.empty()) matcapColor = frame.sphere.layers.front().color * frame.sphere.layers.front().intensity;
        setVec3(u.matcapColor, matcapColor);
        glActiveTexture(GL_TEXTURE1);
        glBindTexture(GL_TEXTURE_CUBE_MAP, m.cubeTexture);
        glUniform1i(u.environment, 1);
        glActiveTexture(GL_TEXTURE3);
        glBindTexture(GL_TEXTURE_2D, m.matcapTexture);
        glUniform1i(u.matcap, 3);
        glUniform1i(u.baseTexture, 2);
        glBindVertexArray(deform ? m.skinnedVao : m.meshVao);

        // Inverted hull: the mesh pushed out along its normals, only its back faces drawn.
        if (settings.outline && settings.outlineWidth > 0.0 && settings.view == DebugView::Final) {
            const double diag = m.bounds.empty() ? 1.0 : glm::length(m.bounds.size());
            glUniform1i(u.flat, 1);
            setVec3(u.flatColor, settings.outlineColor);
            glUniform1f(u.inflate, static_cast<float>(settings.outlineWidth * diag));
            glEnable(GL_CULL_FACE);
            glCullFace(GL_FRONT);
            glFrontFace(GL_CCW);
            for (const DrawRange& r : m.ranges)
                glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(r.count), GL_UNSIGNED_INT,
                               reinterpret_cast<const void*>(r.firstIndex * sizeof(unsigned)));
            glDisable(GL_CULL_FACE);
        }
        glUniform1i(u.flat, 0);
        glUniform1f(u.inflate, 0.0f);
        for (std::size_t i = 0; i < m.ranges.size(); ++i) {
            const DrawRange& r = m.ranges[i];
            const bool highlight = carriesHighlight(i, settings.highlightSubMeshes, settings.highlightSubMesh);
            glUniform1i(u.highlight, highlight ? 1 : 0);
            setVec3(u.baseFactor, r.baseColor);   // times the block's base colour
            glUniform1i(u.hasTexture, r.texture ? 1 : 0);
            glActiveTexture(GL_TEXTURE2);
            glBindTexture(GL_TEXTURE_2D, r.texture ? r.texture : m.whiteTexture);
            glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(r.count), GL_UNSIGNED_INT,
                           reinterpret_cast<const void*>(r.firstIndex * sizeof(unsigned)));
        }
        glBindVertexArray(0);
    }

    if (settings.guideSphere) {
        double radius = settings.guideSphereRadius;
        if (radius <= 0.0) radius = m.meanRadius > 0.0 ? m.meanRadius : 1.0;
        const glm::dmat4 model = glm::scale(glm::translate(glm::dmat4(1.0), frame.sphere.origin), glm::dvec3(radius));
        glUseProgram(m.lineProgram);
        setMat4(m.lineLoc->mvp, mvp * model);
        glEnable(GL_BLEND);
        glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
        glBindVertexArray(m.sphereVao);
        // Hidden parts faint, visible parts bright.
        glDepthFunc(GL_GREATER);
        glDepthMask(GL_FALSE);
        glUniform4f(m.lineLoc->color, 0.35f, 0.75f, 1.0f, 0.18f);
        glDrawArrays(GL_LINES, 0, m.sphereVertices);
        glDepthFunc(GL_LEQUAL);
        glUniform4f(m.lineLoc->color, 0.35f, 0.75f, 1.0f, 0.85f);
        glDrawArrays(GL_LINES, 0, m.sphereVertices);
        glDepthFunc(GL_LESS);
        glDepthMask(GL_TRUE);
        glDisable(GL_BLEND);
        glBindVertexArray(0);
    }

    // Resolve the samples, then encode to sRGB into the caller's framebuffer.
    if (samples > 1) {
        glBindFramebuffer(GL_READ_FRAMEBUFFER, m.msaa.fbo);
        glBindFramebuffer(GL_DRAW_FRAMEBUFFER, m.resolved.fbo);
        glBlitFramebuffer(0, 0, target.width, target.height, 0, 0, target.width, target.height, GL_COLOR_BUFFER_BIT,
                          GL_NEAREST);
    }
    glBindFramebuffer(GL_FRAMEBUFFER, target.framebuffer);
    glViewport(0, 0, target.width, target.height);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_FRAMEBUFFER_SRGB);
    glUseProgram(m.encodeProgram);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, m.resolved.texture);
    glUniform1i(m.encodeLoc->colorBuffer, 0);
    glBindVertexArray(m.emptyVao);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glBindVertexArray(0);
    glUseProgram(0);
    glEnable(GL_DEPTH_TEST);
    checkGl("rendering a frame");
}

}  // namespace glint::render
