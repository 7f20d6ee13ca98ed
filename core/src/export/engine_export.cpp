// glint export, direct mode: the package (docs/engines.md), the GLSL and HLSL targets
// and what the other targets share (package.hpp).
#include "glint/export/engine_export.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cctype>
#include <cstdio>
#include <cstring>
#include <limits>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include <nlohmann/json.hpp>
#include <unistd.h>

#include "glint/bake/baker.hpp"
#include "glint/bake/frame_data.hpp"
#include "glint/bake/layer_masks.hpp"
#include "glint/bake/layer_ops.hpp"
#include "glint/error.hpp"
#include "glint/graph/character_rig.hpp"
#include "glint/graph/evaluate.hpp"
#include "glint/graph/frame_inputs.hpp"
#include "glint/graph/node_type.hpp"
#include "glint/io/file.hpp"
#include "glint/io/image.hpp"
#include "glint/math/cube.hpp"
#include "archive.hpp"
#include "package.hpp"
#include "rule/rule_glsl.hpp"
#include "templates.hpp"

namespace fs = std::filesystem;

namespace glint {

namespace {

void replaceAll(std::string& text, const std::string& from, const std::string& to) {
    for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
        text.replace(at, from.size(), to);
}
}  // namespace

namespace {
// The inputs parameter of the lookup's functions (GLINT_INPUTS_IN, GLINT_INPUTS): none where
// the masks and the data block are globals, or the mask atlas as the first parameter.
std::string withInputs(std::string body, bool masksAsParameter) {
    replaceAll(body, "GLINT_INPUTS_IN ", masksAsParameter ? "Texture2D<float4> glintMasks, " : "");
    replaceAll(body, "GLINT_INPUTS ", masksAsParameter ? "glintMasks, " : "");
    return body;
}
}  // namespace

std::string export_detail::bakedLookup() { return withInputs(std::string(templates::kSharedBakedLookupGlsl), false); }

std::string export_detail::shaderDefines(int layerCount, int maxOps, int maskWidth, int maskHeight, int maskRow0, int maskRows) {
    std::ostringstream s;
    s << "#define GLINT_LAYERS " << layerCount << "\n"
      << "#define GLINT_MAX_OPS " << maxOps << "\n"
      << "#define GLINT_DATA_VEC4S " << exportDataVec4Count(layerCount, maxOps) << "\n"
      << "#define GLINT_MASK_WIDTH " << maskWidth << "\n"
      << "#define GLINT_MASK_HEIGHT " << maskHeight << "\n"
      << "#define GLINT_MASK_ROW0 " << maskRow0 << "\n"
      << "#define GLINT_MASK_ROWS " << maskRows << "\n";
    return s.str();
}

std::string export_detail::packageSlug(const std::string& presetName, char separator) {
    std::string out;
    bool gap = false;
    for (const char ch : presetName) {
        const unsigned char c = static_cast<unsigned char>(ch);
        if (std::isalnum(c) && c < 128) {
            if (gap && !out.empty()) out += separator;
            out += static_cast<char>(std::tolower(c));
            gap = false;
        } else {
            gap = true;
        }
    }
    return out.empty() ? "highlight" : out;
}

std::string export_detail::lookupBody(int maxOps, bool masksAsParameter, int layers, unsigned hooks) {
    // By default the rule's four mask taps and its shift (no hooks); the layers unrolled
    // where their count is a constant.
    return withInputs(rule::lookupGlsl(maxOps > 0, hooks, layers), masksAsParameter);
}


namespace {

// HLSL reads `const` at global scope as a uniform: the rule's constants become static
// const there (a text substitution of the lines that start with "const ").
std::string hlslConstants(std::string text) {
    std::string out;
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line)) {
        if (line.rfind("const ", 0) == 0) line = "static " + line;
        out += line;
        out += '\n';
    }
    return out;
}

Diagnostic problem(const std::string& where, const std::string& message) { return {"", where, message}; }

std::string layerName(const LayerSpec& l, std::size_t index) {
    return l.name.empty() ? "layer " + std::to_string(index) : "highlight '" + l.name + "'";
}

const char* blendName(BlendMode m) {
    switch (m) {
        case BlendMode::Add: return "add";
        case BlendMode::Screen: return "screen";
        case BlendMode::Over: return "over";
    }
    return "add";
}

void writeText(const fs::path& path, const std::string& text) {
    std::ofstream f(path, std::ios::binary);
    f << text;
    f.close();
    if (!f) throw RuntimeFailure("cannot write " + path.string());
}

// Mask rows row0 .. row0 + rows - 1 (row j at v = (j + 0.5) / H) as grey values in RGB,
// alpha 1, the block's top row (the highest v) at rgba row `topRow`.
void maskPixels(const MaskRaster& mask, int width, int row0, int rows, std::vector<float>& rgba, int topRow) {
    for (int k = 0; k < rows; ++k) {
        const int j = row0 + rows - 1 - k;
        const int y = topRow + k;
        for (int i = 0; i < width; ++i) {
            const float m = std::clamp(mask.at(i, j), 0.0f, 1.0f);
            float* p = &rgba[(static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(i)) * 4];
            p[0] = p[1] = p[2] = m;
            p[3] = 1.0f;
        }
    }
}


nlohmann::json vec3Json(const glm::dvec3& v) { return {v.x, v.y, v.z}; }

// glint_params.json (docs/engines.md, "glint_params.json").
nlohmann::json paramsJson(const export_detail::Package& pkg) {
    const std::vector<ExportFrame>& frames = pkg.frames;
    nlohmann::json j;
    j["format"] = "glint-engine-export";
    j["version"] = 1;
    j["preset"] = pkg.options.presetName;
    j["mode"] = pkg.options.mode == ExportMode::Direct ? "direct" : "baked";
    j["target"] = exportTargetName(pkg.options.target);
    j["mask"] = {{"width", pkg.maskWidth}, {"height", pkg.maskHeight}, {"row0", pkg.maskRow0}, {"rows", pkg.maskRows},
                 {"atlas", "glint_masks.png"}, {"depth", 16}};
    // three.js reads the float masks (a browser decodes PNGs to 8 bits); Godot's own table
    // names them next to it (godot_target.cpp).
    if (pkg.options.target == ExportTarget::Three && pkg.options.mode == ExportMode::Direct) j["mask"]["floats"] = "glint_masks.f32";
    j["data_vec4s"] = exportDataVec4Count(pkg.layerCount(), pkg.maxOps);
    j["max_ops"] = pkg.maxOps;
    nlohmann::json jl = nlohmann::json::array();
    for (int i = 0; i < pkg.layerCount(); ++i) {
        const LayerSpec& l = frames.front().sphere.layers[pkg.layers[static_cast<std::size_t>(i)]];
        char name[32];
        std::snprintf(name, sizeof name, "masks/layer_%02d.png", i);
        jl.push_back({{"index", i}, {"name", l.name}, {"mask", name},
                      {"atlas_rows", {i * pkg.maskRows, (i + 1) * pkg.maskRows}}});
    }
    j["layers"] = jl;
    nlohmann::json jf = nlohmann::json::array();
    for (const ExportFrame& f : frames) {
        nlohmann::json fr;
        fr["frame"] = f.frame;
        const ShadingSpec& sh = f.shading;
        fr["origin"] = vec3Json(f.sphere.origin);
        fr["gamma"] = sh.gamma;
        fr["toon"] = {{"lit", vec3Json(sh.toon.litColor)}, {"shadow", vec3Json(sh.toon.shadowColor)},
                      {"threshold", sh.toon.threshold}, {"softness", sh.toon.softness},
                      {"base", vec3Json(sh.baseColor)}};
        fr["map_blend"] = blendName(mapBlendMode(f.sphere));
        nlohmann::json fl = nlohmann::json::array();
        for (const std::size_t index : pkg.layers) {
            const LayerSpec& l = f.sphere.layers[index];
            const glm::dvec3 c = l.color * l.intensity;
            nlohmann::json ops = nlohmann::json::array();
            for (const ResolvedOp& op : resolveOps(l, Offset{}))
                ops.push_back({{"kind", op.kind}, {"a", {op.a.x, op.a.y, op.a.z, op.a.w}}, {"b", {op.b.x, op.b.y, op.b.z, op.b.w}}});
            fl.push_back({{"alpha_view", l.motion.alphaView}, {"alpha_light", l.motion.alphaLight},
                          {"beta_view", l.motion.betaView}, {"beta_light", l.motion.betaLight},
                          {"dv_min", l.motion.dvMin}, {"dv_max", l.motion.dvMax},
                          {"color", vec3Json(c)}, {"blend", blendName(l.blend)}, {"ops", ops}});
        }
        fr["layers"] = fl;
        // The shot: what glint render would draw this frame with.
        fr["camera"] = {{"eye", vec3Json(f.camera.eye)}, {"target", vec3Json(f.camera.target)},
                        {"up", vec3Json(f.camera.up)}, {"fov_y_deg", f.camera.fovYDegrees}};
        if (f.light.kind == Light::Kind::Point)
            fr["light"] = {{"type", "point"}, {"position", vec3Json(f.light.position)}};
        else
            fr["light"] = {{"type", "directional"}, {"direction", vec3Json(f.light.direction)}};
        nlohmann::json m = nlohmann::json::array();
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r) m.push_back(f.model[c][r]);
        fr["model_matrix"] = m;
        fr["data"] = exportFrameData(f.sphere, f.shading, pkg.layers, pkg.maxOps, pkg.extents);
        jf.push_back(fr);
    }
    j["frames"] = jf;
    if (pkg.options.head) {
        const auto mat = [](const glm::dmat4& m) {
            nlohmann::json a = nlohmann::json::array();
            for (int c = 0; c < 4; ++c)
                for (int r = 0; r < 4; ++r) a.push_back(m[c][r]);
            return a;
        };
        j["head"] = {{"joint", pkg.options.head->joint}, {"front", mat(pkg.options.head->front)},
                     {"bind_world", mat(pkg.options.head->bindWorld)}};
    }
    return j;
}


// Unreal (docs/engines.md, "Unreal"): a material Custom node can neither take an array
// nor see a global texture, so its include reads the masks from a parameter and the data
// block from a texture that holds every exported frame, one row each.
std::string unrealInclude(const export_detail::Package& pkg) {
    using namespace export_detail;
    return fillTemplate("unreal/GlintHighlight.ush", templates::kUnrealGlintHighlightUsh,
                        {{"LAYERS", std::to_string(pkg.layerCount())},
                         {"MAX_OPS", std::to_string(pkg.maxOps)},
                         {"DATA_VEC4S", std::to_string(exportDataVec4Count(pkg.layerCount(), pkg.maxOps))},
                         {"FRAMES", std::to_string(pkg.frames.size())},
                         {"MASK_WIDTH", std::to_string(pkg.maskWidth)},
                         {"MASK_HEIGHT", std::to_string(pkg.maskHeight)},
                         {"MASK_ROW0", std::to_string(pkg.maskRow0)},
                         {"MASK_ROWS", std::to_string(pkg.maskRows)},
                         {"HLSL_PRELUDE", chomp(templates::kHlslPreludeHlsl)},
                         {"RULE", chomp(hlslConstants(rule::highlightRuleGlsl()))},
                         {"LOOKUP", chomp(hlslConstants(lookupBody(pkg.maxOps, true)))},
                         {"HLSL_EPILOGUE", chomp(templates::kHlslEpilogueHlsl)}});
}

// Every frame's data block, one row per frame: float32 RGBA, linear.
void writeUnrealData(export_detail::Package& pkg, const nlohmann::json& frames) {
    const int vec4s = exportDataVec4Count(pkg.layerCount(), pkg.maxOps);
    const int rows = static_cast<int>(frames.size());
    std::vector<float> texels;
    texels.reserve(static_cast<std::size_t>(vec4s) * static_cast<std::size_t>(rows) * 4);
    for (const nlohmann::json& f : frames)
        for (const nlohmann::json& x : f.at("data")) texels.push_back(x.get<float>());
    ImageWriteOptions exr;
    exr.format = ImageFormat::Exr;
    exr.depth = SampleDepth::Float;
    exr.encoding = ColorEncoding::Linear;
    std::error_code ec;
    fs::create_directories(pkg.dir / "unreal", ec);
    writeImage(pkg.dir / "unreal" / "glint_data.exr", vec4s, rows, texels.data(), exr);
    pkg.files.emplace_back("unreal/glint_data.exr");
}

// The GLSL and HLSL targets: one include file (and for HLSL the Unity and Unreal wrappers).
void writeShaderFiles(export_detail::Package& pkg) {
    const bool glsl = pkg.options.target == ExportTarget::Glsl;
    const std::string shaderName = glsl ? "glint_highlight.glsl" : "glint_highlight.hlsl";
    const bool baked = pkg.options.mode == ExportMode::Baked;
    pkg.writeText(shaderName, exportShaderSource(glsl ? ShaderTarget::Glsl : ShaderTarget::Hlsl, pkg.layerCount(),
                                                 pkg.maxOps, pkg.maskWidth, pkg.maskHeight, baked, pkg.maskRow0, pkg.maskRows));
    if (baked) export_detail::writeBakedCubes(pkg, export_detail::CubeOrientation::OpenGl, export_detail::CubeFiles::Exr);
    std::ostringstream r;
    r << shaderName << "\n    The shader functions: glintOffset (du, dv from camera, light and O), the layer\n"
      << "    operations (inverseOp) and blend (blendLayer) of Glint's per-texel rule, glintSampleMask\n"
      << "    (wrap in u, 0 beyond v), glintUv (lat-long), glintLookupDirection (pseudonormal and gamma),\n"
      << "    glintHighlight (the composed highlight, premultiplied RGBA), glintToon and glintShade.\n"
      << "    Inputs: glintMasks (glint_masks.png) and glintData (" << exportDataVec4Count(pkg.layerCount(), pkg.maxOps)
      << " float4s: one frame's \"data\" from glint_params.json).\n";
    if (baked)
        r << "    Baked: glintBakedHighlight(p, n) and glintBakedShade(p, n, light) look up glintCube, the frame's\n"
          << "    cube map (cubes/frame_NNNN_{px,nx,py,ny,pz,nz}.png: RGB the highlight on black, sRGB-encoded,\n"
          << "    A its coverage; faces as glTexImage2D(GL_TEXTURE_CUBE_MAP_POSITIVE_X + i) takes them, row 0 the\n"
          << "    file's top row), baked for the exported frame's camera; the shift is in the cube.\n";
    if (!glsl && !baked) {   // the Unity wrapper does the direct lookup
        pkg.writeText("unity/GlintHighlight.shader",
                      export_detail::fillTemplate("unity/GlintHighlight.shader", export_detail::templates::kUnityGlintHighlightShader,
                                                  {{"DATA_VEC4S", std::to_string(exportDataVec4Count(pkg.layerCount(), pkg.maxOps))}}));
        pkg.writeText("unity/GlintHighlight.cs", std::string(export_detail::templates::kUnityGlintHighlightCs));
        r << "unity/GlintHighlight.shader, unity/GlintHighlight.cs\n"
          << "    A ShaderLab wrapper for Unity's built-in pipeline (forward base pass: the camera and the main light\n"
          << "    from Unity) and a script that sets glintData per frame. UNTESTED in Unity (it does not run where\n"
          << "    Glint is built); the HLSL of the shader compiles with glslangValidator's HLSL front end.\n";
        pkg.writeText("unreal/GlintHighlight.ush", unrealInclude(pkg));
        pkg.writeText("unreal/GlintCustomNode.hlsl", std::string(export_detail::templates::kUnrealGlintCustomNodeHlsl));
        writeUnrealData(pkg, pkg.params.at("frames"));
        r << "unreal/GlintHighlight.ush, unreal/GlintCustomNode.hlsl, unreal/glint_data.exr\n"
          << "    For an Unreal material Custom node: the include (the masks a parameter, the data block read from\n"
          << "    a texture), the node's Code and inputs, and every exported frame's data block as one float32\n"
          << "    RGBA row each (import without sRGB, compression HDR High Precision (RGBA32F), no mipmaps).\n"
          << "    UNTESTED in Unreal; the include and the Code, in a stand-in for the function Unreal writes,\n"
          << "    compile with glslangValidator and draw what Glint draws in Glint's tests.\n";
    }
    pkg.readme = r.str();
}

std::string readmeText(const export_detail::Package& pkg) {
    std::ostringstream r;
    r << "Glint engine export (" << (pkg.options.mode == ExportMode::Direct ? "direct" : "baked") << " mode), preset '" << pkg.options.presetName << "', target "
      << exportTargetName(pkg.options.target) << ".\n\n"
      << pkg.readme
      << "glint_masks.png\n    Every layer's static mask (as drawn, unshifted), " << pkg.maskWidth << "x" << pkg.maskHeight
      << " each, stacked top to bottom in layer order; 16-bit\n    RGBA, the mask in R, G and B, alpha 1, linear values (no sRGB decoding). Each block is upright:\n"
      << "    its top row is v = 1 (+Y), its left column u = 0 (behind, -Z), the middle u = 0.5 (front, +Z).\n"
      << "    Load it so that texel row 0 is the file's top row.\n"
      << "masks/layer_NN.png\n    The same masks one file per layer (for people and tools).\n"
      << "glint_params.json\n    Per frame: the values the shader needs (named, and packed as \"data\" for glintData),\n"
      << "    sampled per frame so that keyed parameters play, and the shot (camera, light, model matrix).\n\n"
      << "Coordinates: model-local, +Y up, the character faces +Z, +X is its left; u = 0.5 is the front.\n"
      << "Pass p, n, the camera position and the light in model space: light = (position, 1) for a point\n"
      << "light, (the direction it travels, 0) for a directional one.\n";
    if (pkg.options.head)
        r << "\nOn a skinned character: the model frame is the head joint '" << pkg.options.head->joint
          << "' (glint_params.json \"head\"):\n"
          << "its world transform from the engine's skeleton each frame, times \"head.front\". The engine skins the\n"
          << "mesh; the package takes the skinned point, its normal, the camera and the light into that frame\n"
          << "(GLSL/HLSL: glintShadeOnHead(glintHeadToWorld, p, n, eye, light) with world-space inputs).\n";
    r << "See docs/engines.md in Glint's documentation.\n";
    return r.str();
}

}  // namespace

const char* exportTargetName(ExportTarget target) {
    switch (target) {
        case ExportTarget::Glsl: return "glsl";
        case ExportTarget::Hlsl: return "hlsl";
        case ExportTarget::Godot: return "godot";
        case ExportTarget::Blender: return "blender";
        case ExportTarget::Three: return "three";
    }
    return "glsl";
}

std::optional<ExportTarget> parseExportTarget(const std::string& name) {
    for (const ExportTarget t : {ExportTarget::Glsl, ExportTarget::Hlsl, ExportTarget::Godot, ExportTarget::Blender, ExportTarget::Three})
        if (name == exportTargetName(t)) return t;
    return std::nullopt;
}

namespace export_detail {

namespace {

// Three.js's face k (px nx py ny pz nz) is Glint's face for -x mirrored left to right:
// three.js's built-in cube lookups (scene.background, envMap) read direction d at
// (-d.x, d.y, d.z), so face +X holds Glint's -X and every face is mirrored in its image
// x (for +-Y and +-Z that is x itself; for +-X it is z, which a mirror in x keeps).
// docs/engines/three.md shows it.
CubeFace glintFaceFor(CubeFace threeFace) {
    if (threeFace == CubeFace::PX) return CubeFace::NX;
    if (threeFace == CubeFace::NX) return CubeFace::PX;
    return threeFace;
}

// A half float (IEEE 754 binary16, round to nearest even) from a float: Godot's
// Image.FORMAT_RGBAH texels.
std::uint16_t halfOf(float value) {
    std::uint32_t f = 0;
    std::memcpy(&f, &value, 4);
    const std::uint32_t sign = (f >> 16) & 0x8000u;
    const std::uint32_t exp = (f >> 23) & 0xffu;
    std::uint32_t mant = f & 0x7fffffu;
    if (exp == 0xffu) return static_cast<std::uint16_t>(sign | 0x7c00u | (mant ? 0x200u : 0u));
    const int e = static_cast<int>(exp) - 127 + 15;
    if (e >= 31) return static_cast<std::uint16_t>(sign | 0x7c00u);   // overflow: infinity
    if (e <= 0) {                                                      // subnormal or zero
        if (e < -10) return static_cast<std::uint16_t>(sign);
        mant |= 0x800000u;
        const int shift = 14 - e;
        std::uint32_t h = mant >> shift;
        const std::uint32_t rest = mant & ((1u << shift) - 1u), halfway = 1u << (shift - 1);
        if (rest > halfway || (rest == halfway && (h & 1u))) ++h;
        return static_cast<std::uint16_t>(sign | h);
    }
    std::uint32_t h = (static_cast<std::uint32_t>(e) << 10) | (mant >> 13);
    const std::uint32_t rest = mant & 0x1fffu;
    if (rest > 0x1000u || (rest == 0x1000u && (h & 1u))) ++h;   // may carry into the exponent: right
    return static_cast<std::uint16_t>(sign | h);
}

// One face's texels (premultiplied linear RGBA floats, rows from the top) as the file
// `name` of the package: OpenEXR half (GLSL, HLSL, three.js) or Godot's raw RGBA half,
// zlib-compressed (docs/engines/godot.md, Baked mode).
void writeFace(Package& pkg, const std::string& name, int n, const std::vector<float>& rgba, CubeFiles files) {
    std::error_code ec;
    std::filesystem::create_directories((pkg.dir / name).parent_path(), ec);
    if (files == CubeFiles::Exr) {
        ImageWriteOptions exr;
        exr.format = ImageFormat::Exr;
        exr.depth = SampleDepth::Half;
        exr.encoding = ColorEncoding::Linear;
        writeImage(pkg.dir / name, n, static_cast<int>(rgba.size() / 4 / static_cast<std::size_t>(n)), rgba.data(), exr);
    } else {
        std::string raw(rgba.size() * 2, '\0');
        for (std::size_t i = 0; i < rgba.size(); ++i) {
            const std::uint16_t h = halfOf(rgba[i]);
            raw[2 * i] = static_cast<char>(h & 0xffu);   // little-endian
            raw[2 * i + 1] = static_cast<char>(h >> 8);
        }
        pkg.writeText(name, zlibCompress(raw));
        return;
    }
    pkg.files.emplace_back(name);
}

}  // namespace

// Baked mode: Glint's cube map of every frame (the frame's camera eye and light), six
// files per frame in OpenGL's orientation or three.js's: the premultiplied highlight in
// linear half floats (values above 1 of a bright layer kept), A its coverage (for the
// "over" map blend).
void writeBakedCubes(Package& pkg, CubeOrientation orientation, CubeFiles files, const std::string& prefix) {
    const bool three = orientation == CubeOrientation::ThreeJs;
    const int n = pkg.options.cubeSize;
    if (n < 1 || n > 8192) throw InputError(Diagnostic{"", "--cube-size", "must be between 1 and 8192"});
    const char* ext = files == CubeFiles::Exr ? "exr" : "rgbah";
    Baker baker;
    std::vector<float> rgba(static_cast<std::size_t>(n) * static_cast<std::size_t>(n) * 4);
    for (std::size_t i = 0; i < pkg.frames.size(); ++i) {
        const ExportFrame& f = pkg.frames[i];
        SceneSpec scene;
        scene.eye = f.camera.eye;
        scene.light = f.light;
        const CubeMapImage cube = baker.bakeCube(f.sphere, scene, n);
        nlohmann::json names = nlohmann::json::array();
        for (const CubeFace face : kCubeFaces) {
            const RgbaImage src = cube.face(three ? glintFaceFor(face) : face);
            for (int y = 0; y < n; ++y)
                for (int x = 0; x < n; ++x) {
                    const glm::vec4 v = src.pixel(three ? n - 1 - x : x, y);
                    float* q = &rgba[(static_cast<std::size_t>(y) * static_cast<std::size_t>(n) + static_cast<std::size_t>(x)) * 4];
                    for (int c = 0; c < 4; ++c) q[c] = v[c];
                }
            char name[64];
            std::snprintf(name, sizeof name, "cubes/frame_%04d_%s.%s", f.frame, std::string(faceToken(face)).c_str(), ext);
            writeFace(pkg, prefix + name, n, rgba, files);
            names.push_back(prefix + name);
        }
        pkg.params["frames"][i]["cube"] = names;
    }
    nlohmann::json desc = {{"size", n},
                           {"faces", {"px", "nx", "py", "ny", "pz", "nz"}},
                           {"orientation", three ? "three.js: px is Glint's -X face, nx Glint's +X face, py ny pz nz Glint's own, each "
                                                   "mirrored left to right (three.js's CubeTexture lookups negate x); row 0 the "
                                                   "file's top row"
                                                 : "OpenGL: the faces as glTexImage2D(GL_TEXTURE_CUBE_MAP_POSITIVE_X + i) takes them, "
                                                   "row 0 the file's top row (docs/layouts.md, faces)"},
                           {"rgb", "premultiplied highlight, linear (values above 1 kept)"},
                           {"alpha", "coverage"}};
    if (files == CubeFiles::Exr) {
        desc["format"] = "OpenEXR, half float, RGBA";
    } else {
        desc["format"] = "rgba-half-zlib";
        desc["texels"] = "RGBA half floats, little-endian, rows from the top, compressed as one zlib stream";
        desc["bytes"] = static_cast<long long>(n) * n * 8;
    }
    pkg.params["cube"] = desc;
}

}  // namespace export_detail

ExportFrame exportFrame(const Evaluated& evaluated, int frame, double fovYDegrees) {
    const FrameInputs in = frameInputs(evaluated, fovYDegrees);
    ExportFrame f;
    f.frame = frame;
    f.sphere = evaluated.sphere;
    f.shading = evaluated.shading;
    f.camera = {in.camera.eye, in.camera.target, in.camera.up, in.camera.fovYDegrees};
    f.light = evaluated.sceneState.light;
    f.model = evaluated.sceneState.model;
    return f;
}

std::vector<ExportFrame> exportFrames(const Document& doc, const EvalContext& base, const std::vector<int>& frames,
                                      double fovYDegrees) {
    std::vector<ExportFrame> out;
    out.reserve(frames.size());
    for (const int f : frames) {
        EvalContext ctx = base;
        ctx.frame = f;
        out.push_back(exportFrame(evaluate(doc, ctx), f, fovYDegrees));
    }
    return out;
}

std::optional<ExportHead> exportHead(const EvalContext& base) {
    const auto* rig = dynamic_cast<const CharacterRig*>(base.modelFrame.get());
    if (rig == nullptr || !rig->headNode()) return std::nullopt;
    ExportHead h;
    h.joint = rig->headName();
    h.front = glm::dmat4(rig->frontMatrix());
    h.bindWorld = bindWorld(rig->character(), *rig->headNode());
    return h;
}

std::string export_detail::floatMaskAtlas(const Package& pkg) {
    const int w = pkg.maskWidth, block = pkg.maskRows;
    std::string bytes(static_cast<std::size_t>(w) * static_cast<std::size_t>(block) * pkg.masks.size() * 4, '\0');
    for (std::size_t i = 0; i < pkg.masks.size(); ++i)
        for (int k = 0; k < block; ++k) {
            const int j = pkg.maskRow0 + block - 1 - k;   // the block's top row first
            const std::size_t y = i * static_cast<std::size_t>(block) + static_cast<std::size_t>(k);
            for (int c = 0; c < w; ++c) {
                const float v = std::clamp(pkg.masks[i].at(c, j), 0.0f, 1.0f);
                std::memcpy(&bytes[(y * static_cast<std::size_t>(w) + static_cast<std::size_t>(c)) * 4], &v, 4);   // little-endian hosts
            }
        }
    return bytes;
}

void export_detail::Package::writeText(const fs::path& relative, const std::string& text) {
    const fs::path path = dir / relative;
    std::error_code ec;
    if (relative.has_parent_path()) fs::create_directories(path.parent_path(), ec);
    glint::writeText(path, text);
    files.push_back(relative);
}

MaskRows exportMaskRows(const std::vector<MaskRaster>& masks, const std::vector<glm::dvec2>& dvRanges,
                        const std::vector<bool>& hasOps, int maskHeight) {
    if (dvRanges.size() != masks.size() || hasOps.size() != masks.size())
        throw std::logic_error("exportMaskRows: one dv range and one operations flag per mask");
    int lo = 0, hi = maskHeight;   // [lo, hi): at least the sphere's own rows
    const double h = maskHeight;
    for (std::size_t i = 0; i < masks.size(); ++i) {
        const MaskRaster& m = masks[i];
        if (m.empty()) continue;
        int a = m.rowBegin, b = m.rowBegin + m.rowCount;
        if (!hasOps[i]) {
            // A lookup at v in [0, 1] samples v - dv: between rows floor((v - dv) H - 0.5) and
            // the one above it, for dv in [dvMin, dvMax].
            const double dvMin = std::isfinite(dvRanges[i].x) ? dvRanges[i].x : 0.0;
            const double dvMax = std::isfinite(dvRanges[i].y) ? dvRanges[i].y : 0.0;
            const int reachLo = static_cast<int>(std::floor(-dvMax * h - 0.5));
            const int reachHi = static_cast<int>(std::floor((1.0 - dvMin) * h - 0.5)) + 2;
            a = std::max(a, reachLo);
            b = std::min(b, reachHi);
        }
        if (a >= b) continue;
        lo = std::min(lo, a);
        hi = std::max(hi, b);
    }
    return {lo, hi - lo};
}

UvBox exportMaskExtent(const MaskRaster& mask, int width, int height) {
    const double mu = 2.0 / width, mv = 2.0 / height;   // bilinear reach, and then some
    return {mask.uMin - mu, mask.uMax + mu, mask.vMin - mv, mask.vMax + mv};
}

int exportDataVec4Count(int layerCount, int maxOps) { return frameDataVec4s(layerCount, maxOps); }

std::vector<float> exportFrameData(const SphereSpec& sphere, const ShadingSpec& shading,
                                   const std::vector<std::size_t>& layers, int maxOps, const std::vector<UvBox>& extents) {
    if (extents.size() != layers.size()) throw std::logic_error("exportFrameData: one mask extent per layer");
    std::vector<FrameDataLayer> block;
    for (std::size_t i = 0; i < layers.size(); ++i) {
        const LayerSpec& l = sphere.layers.at(layers[i]);
        if (static_cast<int>(resolveOps(l, Offset{}).size()) > maxOps)
            throw InputError(problem(layerName(l, layers[i]), "has more operations than the package holds"));
        block.push_back({&l, extents[i], true, Offset{}});
    }
    return packFrameData(sphere, shading, block, maxOps);
}

std::string exportShaderSource(ShaderTarget target, int layerCount, int maxOps, int maskWidth, int maskHeight, bool baked,
                               int maskRow0, int maskRows) {
    using namespace export_detail;
    std::string defines = shaderDefines(layerCount, maxOps, maskWidth, maskHeight, maskRow0, maskRows > 0 ? maskRows : maskHeight);
    defines = chomp(defines);
    const std::string rule = rule::highlightRuleGlsl();
    if (target == ShaderTarget::Glsl)
        return fillTemplate("glsl/glint_highlight.glsl", templates::kGlslGlintHighlightGlsl,
                            {{"DEFINES", defines},
                             {"GLSL_PRELUDE", chomp(templates::kGlslPreludeGlsl)},
                             {"GLSL_BAKED_PRELUDE", chomp(templates::kGlslBakedPreludeGlsl)},
                             {"RULE", chomp(rule)},
                             {"LOOKUP", chomp(lookupBody(maxOps))},
                             {"BAKED_LOOKUP", chomp(bakedLookup())}},
                            {{"BAKED", baked}});
    return fillTemplate("hlsl/glint_highlight.hlsl", templates::kHlslGlintHighlightHlsl,
                        {{"DEFINES", defines},
                         {"HLSL_PRELUDE", chomp(templates::kHlslPreludeHlsl)},
                         {"HLSL_BAKED_PRELUDE", chomp(templates::kHlslBakedPreludeHlsl)},
                         {"RULE", chomp(hlslConstants(rule))},
                         {"LOOKUP", chomp(hlslConstants(lookupBody(maxOps)))},
                         {"BAKED_LOOKUP", chomp(bakedLookup())},
                         {"HLSL_EPILOGUE", chomp(templates::kHlslEpilogueHlsl)}},
                        {{"BAKED", baked}});
}

std::vector<fs::path> exportEnginePackage(const std::vector<ExportFrame>& frames, const EngineExportOptions& options,
                                          const fs::path& dir) {
    if (frames.empty()) throw InputError(problem("--frames", "no frames to export"));
    const int height = options.maskHeight, width = 2 * options.maskHeight;
    std::error_code ec;
    if (fs::exists(dir, ec)) {
        if (!fs::is_directory(dir, ec)) throw InputError({dir.string(), "--out", "exists and is not a folder"});
        if (!fs::is_empty(dir, ec) && !options.force)
            throw InputError({dir.string(), "--out", "the folder exists and is not empty (pass --force to replace it)"});
    }

    // The layers and their masks from the first frame; every frame must draw the same.
    SceneSpec scene;
    LayerMaskCache cache;
    const std::vector<PreparedLayer> prepared = cache.prepare(frames.front().sphere, scene, height);
    std::vector<std::size_t> layers;
    std::vector<MaskRaster> masks;
    int maxOps = 0;   // 0: no layer has operations in any frame (the shaders have no operations loop)
    for (const PreparedLayer& p : prepared) {
        const LayerSpec& l = frames.front().sphere.layers[p.layer];
        if (!p.shifted && options.mode == ExportMode::Direct)
            throw InputError(problem(layerName(l, p.layer),
                                     "its points move with weights other than 1, so its shape changes with (du, dv): "
                                     "direct mode moves the drawn mask as a whole; export it with --mode baked, which "
                                     "bakes the highlight per frame (for shots whose camera is the exported one)"));
        layers.push_back(p.layer);
        masks.push_back(*p.mask);
    }
    if (layers.empty()) throw InputError(problem("", "the guide sphere has no non-empty highlight layer to export"));
    for (const ExportFrame& f : frames) {
        const SphereSpec& s = f.sphere;
        const std::string at = "frame " + std::to_string(f.frame);
        if (s.layers.size() != frames.front().sphere.layers.size())
            throw InputError(problem(at, "the number of highlight layers changes over the frames"));
        for (std::size_t i = 0; i < layers.size(); ++i) {
            const LayerSpec& l = s.layers[layers[i]];
            const LayerSpec& first = frames.front().sphere.layers[layers[i]];
            if ((!(l.shape == first.shape) || l.softness != first.softness) && options.mode == ExportMode::Direct)
                throw InputError(problem(at + ", " + layerName(l, layers[i]),
                                         "the shape or its softness is animated: direct mode exports one static mask "
                                         "per layer; export it with --mode baked, which bakes the highlight per frame"));
            maxOps = std::max(maxOps, static_cast<int>(resolveOps(l, Offset{}).size()));
        }
    }
    // The rows of each mask a lookup can reach (a shape drawn beyond v in [0, 1] included).
    std::vector<glm::dvec2> dvRanges(layers.size(), glm::dvec2(std::numeric_limits<double>::infinity(),
                                                               -std::numeric_limits<double>::infinity()));
    std::vector<bool> hasOps(layers.size(), false);
    for (const ExportFrame& f : frames)
        for (std::size_t i = 0; i < layers.size(); ++i) {
            const LayerSpec& l = f.sphere.layers[layers[i]];
            dvRanges[i].x = std::min(dvRanges[i].x, l.motion.dvMin);
            dvRanges[i].y = std::max(dvRanges[i].y, l.motion.dvMax);
            if (!l.ops.empty()) hasOps[i] = true;
        }
    const MaskRows rows = exportMaskRows(masks, dvRanges, hasOps, height);
    if (static_cast<long long>(rows.rows) * static_cast<long long>(layers.size()) > kMaxAtlasRows) {
        std::size_t widest = 0;
        for (std::size_t i = 0; i < masks.size(); ++i)
            if (masks[i].rowCount > masks[widest].rowCount) widest = i;
        const LayerSpec& l = frames.front().sphere.layers[layers[widest]];
        throw InputError(problem(layerName(l, layers[widest]),
                                 "its shape reaches from v " + formatNumber(masks[widest].vMin) + " to " +
                                     formatNumber(masks[widest].vMax) + ": the mask atlas would be " +
                                     std::to_string(rows.rows) + " rows x " + std::to_string(layers.size()) +
                                     " layers tall, more than " + std::to_string(kMaxAtlasRows) +
                                     " texture rows; keep the shape nearer v in [0, 1] or lower --mask-size"));
    }

    // Everything goes into a temporary folder next to `dir`, renamed at the end.
    const fs::path parent = dir.parent_path().empty() ? fs::path(".") : dir.parent_path();
    fs::create_directories(parent, ec);
    const fs::path tmp = parent / ("." + dir.filename().string() + ".tmp-" + std::to_string(::getpid()));
    fs::remove_all(tmp, ec);
    if (!fs::create_directories(tmp / "masks", ec))
        throw RuntimeFailure("cannot create " + (tmp / "masks").string() + ": " + ec.message());
    export_detail::Package pkg{options, frames, layers, maxOps, width, height, rows.row0, rows.rows, masks, {}, tmp, {}, {}, {}};
    for (const MaskRaster& m : masks) pkg.extents.push_back(exportMaskExtent(m, width, height));
    try {
        // 16-bit: an 8-bit mask rounded to 1/255 moves a soft edge by several /255 once
        // the sRGB curve is applied (docs/engines.md, "The package").
        ImageWriteOptions png;
        png.format = ImageFormat::Png;
        png.depth = SampleDepth::U16;
        png.encoding = ColorEncoding::Linear;
        const int count = pkg.layerCount(), block = pkg.maskRows;
        std::vector<float> atlas(static_cast<std::size_t>(width) * static_cast<std::size_t>(block * count) * 4, 0.0f);
        for (int i = 0; i < count; ++i) {
            std::vector<float> one(static_cast<std::size_t>(width) * static_cast<std::size_t>(block) * 4, 0.0f);
            maskPixels(masks[static_cast<std::size_t>(i)], width, pkg.maskRow0, block, one, 0);
            maskPixels(masks[static_cast<std::size_t>(i)], width, pkg.maskRow0, block, atlas, i * block);
            char name[32];
            std::snprintf(name, sizeof name, "layer_%02d.png", i);
            writeImage(tmp / "masks" / name, width, block, one.data(), png);
            pkg.files.push_back(fs::path("masks") / name);
        }
        writeImage(tmp / "glint_masks.png", width, block * count, atlas.data(), png);
        pkg.files.emplace_back("glint_masks.png");

        pkg.params = paramsJson(pkg);
        switch (options.target) {
            case ExportTarget::Glsl:
            case ExportTarget::Hlsl: writeShaderFiles(pkg); break;
            case ExportTarget::Godot: export_detail::writeGodotFiles(pkg); break;
            case ExportTarget::Blender: export_detail::writeBlenderFiles(pkg); break;
            case ExportTarget::Three: export_detail::writeThreeFiles(pkg); break;
        }
        pkg.writeText("glint_params.json", pkg.params.dump(1) + "\n");
        pkg.writeText("README.txt", readmeText(pkg));

        if (fs::exists(dir)) fs::remove_all(dir);
        fs::rename(tmp, dir);
    } catch (...) {
        fs::remove_all(tmp, ec);
        throw;
    }
    return pkg.files;
}

}  // namespace glint
