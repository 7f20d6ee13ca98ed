// glint export --target godot (docs/engines/godot.md): a Godot 3 project folder. The
// spatial shader (templates/godot/glint_highlight.shader) holds the one source (the
// per-texel rule and Glint's lookup) turned into Godot's shading language in code; a
// script on the MeshInstance (templates/godot/glint_highlight.gd) feeds it the camera,
// the light and the frame's data block; a demo scene shows the shot.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "glint/bake/layer_masks.hpp"
#include "glint/io/mesh.hpp"
#include "glint/error.hpp"
#include "package.hpp"
#include "rule/rule_glsl.hpp"
#include "templates.hpp"

namespace glint::export_detail {

namespace {

namespace fs = std::filesystem;

void replaceAll(std::string& s, const std::string& from, const std::string& to) {
    for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
        s.replace(at, from.size(), to);
}

// `real`, real2, real3, real4 (whole words) as Godot's float, vec2, vec3, vec4.
void realTypes(std::string& s) {
    static const char* const kTypes[] = {"float", "vec2", "vec3", "vec4"};
    const auto word = [&](std::size_t at) { return at < s.size() && (std::isalnum(static_cast<unsigned char>(s[at])) || s[at] == '_'); };
    for (std::size_t at = s.find("real"); at != std::string::npos; at = s.find("real", at + 1)) {
        if (at > 0 && word(at - 1)) continue;
        std::size_t end = at + 4;
        int k = 0;
        if (end < s.size() && s[end] >= '2' && s[end] <= '4') k = s[end++] - '1';
        if (word(end)) continue;
        s.replace(at, end - at, kTypes[k]);
    }
}

// The rule's GLSL subset in Godot 3's shading language: no preprocessor (RULE_FN dropped,
// the host's macros become the template's functions: glintDataAt, glintMaskTexel, ...),
// no uniform arrays (the data block is a one-row float texture). Godot 3.2 reads the f
// suffixes and global constants as they are.
std::string godotText(std::string text) {
    replaceAll(text, "#define RULE_FN\n", "");
    replaceAll(text, "RULE_FN ", "");
    replaceAll(text, "GLINT_ATAN2(", "atan(");
    replaceAll(text, "GLINT_DATA(", "glintDataAt(");
    replaceAll(text, "GLINT_MASK_TEXEL(", "glintMaskTexel(");
    replaceAll(text, "GLINT_MASK_ROW_BEGIN(", "glintMaskRowBegin(");
    replaceAll(text, "GLINT_MASK_ROW_COUNT(", "glintMaskRowCount(");
    replaceAll(text, "GLINT_CUBE_SAMPLE(", "glintCubeSample(");
    realTypes(text);
    for (const char* left : {"RULE_FN", "GLINT_ATAN2", "GLINT_DATA(", "GLINT_MASK_TEXEL", "GLINT_MASK_ROW", "GLINT_CUBE_SAMPLE",
                             "GLINT_INPUTS_IN ", "GLINT_INPUTS ", "glintData["})
        if (text.find(left) != std::string::npos) throw std::logic_error(std::string("godot shader: ") + left + " left");
    if (text.find("\n#") != std::string::npos || text.rfind('#', 0) == 0)
        throw std::logic_error("godot shader: a preprocessor line is left (Godot 3 has no preprocessor)");
    return text;
}

// Direct mode: Glint's lookup every fragment. Baked mode: the same text with the baked
// lookup after it (templates/shared/baked_lookup.glsl), the frame's cube map in glint_cube.
std::string shaderSource(const Package& pkg, bool baked) {
    std::string lookup = godotText(lookupBody(pkg.maxOps));
    if (baked) lookup += "\n" + godotText(bakedLookup());
    return fillTemplate("godot/glint_highlight.shader", templates::kGodotGlintHighlightShader,
                        {{"WHAT", baked ? "baked (the frame's cube map)" : "direct lookup"},
                         {"LAYERS", std::to_string(pkg.layerCount())},
                         {"MAX_OPS", std::to_string(pkg.maxOps)},
                         {"DATA_VEC4S", std::to_string(exportDataVec4Count(pkg.layerCount(), pkg.maxOps))},
                         {"MASK_WIDTH", std::to_string(pkg.maskWidth)},
                         {"MASK_HEIGHT", std::to_string(pkg.maskHeight)},
                         {"MASK_ROW0", std::to_string(pkg.maskRow0)},
                         {"MASK_ROWS", std::to_string(pkg.maskRows)},
                         {"RULE", chomp(godotText(rule::highlightRuleGlsl()))},
                         {"LOOKUP", chomp(lookup)}},
                        {{"BAKED", baked}, {"DIRECT", !baked}});
}

std::string readFile(const fs::path& p) {
    std::ifstream f(p, std::ios::binary);
    if (!f) throw InputError(Diagnostic{p.string(), "mesh", "cannot read the preset's mesh"});
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
}




std::string num(double v) {
    char b[40];
    std::snprintf(b, sizeof b, "%.9g", std::abs(v) < 1e-12 ? 0.0 : v);
    return b;
}

// A tscn Transform: the basis rows, then the origin.
std::string transformText(const glm::dvec3& x, const glm::dvec3& y, const glm::dvec3& z, const glm::dvec3& o) {
    return "Transform( " + num(x.x) + ", " + num(y.x) + ", " + num(z.x) + ", " + num(x.y) + ", " + num(y.y) + ", " +
           num(z.y) + ", " + num(x.z) + ", " + num(y.z) + ", " + num(z.z) + ", " + num(o.x) + ", " + num(o.y) + ", " +
           num(o.z) + " )";
}

// Godot's look_at: -Z towards the target.
std::string lookAtText(const glm::dvec3& eye, const glm::dvec3& target, glm::dvec3 up) {
    const glm::dvec3 back = glm::normalize(eye - target);
    if (glm::length(glm::cross(back, up)) < 1e-9) up = {0.0, 0.0, back.y < 0 ? 1.0 : -1.0};
    const glm::dvec3 x = glm::normalize(glm::cross(up, back));
    return transformText(x, glm::cross(back, x), back, eye);
}

// A JSON value in Godot's text resource syntax (Variant text): dictionaries, arrays
// (numbers-only arrays as PoolRealArray), strings, numbers, booleans.
void godotValue(std::ostringstream& s, const nlohmann::json& v) {
    if (v.is_object()) {
        s << "{\n";
        bool first = true;
        for (const auto& [k, x] : v.items()) {
            if (!first) s << ",\n";
            first = false;
            godotValue(s, k);
            s << ": ";
            godotValue(s, x);
        }
        s << "\n}";
    } else if (v.is_array()) {
        const bool numbers = !v.empty() && std::all_of(v.begin(), v.end(), [](const nlohmann::json& x) { return x.is_number(); });
        s << (numbers ? "PoolRealArray( " : "[ ");
        for (std::size_t i = 0; i < v.size(); ++i) {
            if (i) s << ", ";
            godotValue(s, v[i]);
        }
        s << (numbers ? " )" : " ]");
    } else if (v.is_string()) {
        s << '"';
        for (const char c : v.get<std::string>()) {
            if (c == '"' || c == '\\') s << '\\';
            s << c;
        }
        s << '"';
    } else if (v.is_boolean()) {
        s << (v.get<bool>() ? "true" : "false");
    } else if (v.is_number_integer()) {
        s << v.get<long long>();
    } else if (v.is_number()) {
        s << num(v.get<double>());
    } else {
        s << "null";
    }
}

// The frame table (templates/godot/glint_frames.gd, a Resource): what glint_params.json
// says of the package, the file names relative to the highlight's folder.
std::string framesResource(const Package& pkg, const std::string& shaderFile, const std::string& prefix) {
    nlohmann::json frames = pkg.params.at("frames");
    for (nlohmann::json& f : frames)
        if (f.contains("cube"))
            for (nlohmann::json& name : f["cube"]) name = name.get<std::string>().substr(prefix.size());
    std::ostringstream s;
    s << "[gd_resource type=\"Resource\" load_steps=2 format=2]\n\n"
      << "[ext_resource path=\"res://addons/glint/glint_frames.gd\" type=\"Script\" id=1]\n\n"
      << "[resource]\nscript = ExtResource( 1 )\npreset = ";
    godotValue(s, pkg.options.presetName);
    s << "\nmode = \"" << (pkg.options.mode == ExportMode::Baked ? "baked" : "direct") << "\"\nshader = \"" << shaderFile
      << "\"\nlayers = " << pkg.layerCount() << "\ndata_vec4s = " << exportDataVec4Count(pkg.layerCount(), pkg.maxOps) << "\nmask = ";
    godotValue(s, pkg.params.at("mask"));
    s << "\ncube = ";
    godotValue(s, pkg.params.contains("cube") ? pkg.params.at("cube") : nlohmann::json::object());
    s << "\nframes = ";
    godotValue(s, frames);
    // A skinned character's head (the joint, F, its bind-pose world): glint_highlight.gd
    // takes the model frame from that bone of the engine's skeleton every frame.
    if (pkg.params.contains("head")) {
        s << "\nhead = ";
        godotValue(s, pkg.params.at("head"));
    }
    s << "\n";
    return s.str();
}

std::string demoScene(const Package& pkg, const std::string& dataDir, const std::string& meshFile) {
    const ExportFrame& f = pkg.frames.front();
    const glm::dmat4& m = f.model;
    const auto world = [&](const glm::dvec3& p, double w) { return glm::dvec3(m * glm::dvec4(p, w)); };
    std::ostringstream s;
    s << "[gd_scene load_steps=3 format=2]\n\n"
      << "[ext_resource path=\"res://glint_demo.gd\" type=\"Script\" id=1]\n"
      << "[ext_resource path=\"res://addons/glint/glint_highlight.gd\" type=\"Script\" id=2]\n\n"
      << "[node name=\"GlintDemo\" type=\"Spatial\"]\nscript = ExtResource( 1 )\n\n"
      << "[node name=\"Hair\" type=\"MeshInstance\" parent=\".\"]\n"
      << "transform = " << transformText(glm::dvec3(m[0]), glm::dvec3(m[1]), glm::dvec3(m[2]), glm::dvec3(m[3])) << "\n"
      << "script = ExtResource( 2 )\n"
      << "package_dir = \"res://" << dataDir << "\"\n"
      << "camera_path = NodePath(\"../Camera\")\n"
      << "light_path = NodePath(\"../Light\")\n";
    if (!meshFile.empty()) s << "mesh_obj = \"res://" << meshFile << "\"\n";
    s << "\n[node name=\"Camera\" type=\"Camera\" parent=\".\"]\n"
      << "transform = " << lookAtText(world(f.camera.eye, 1), world(f.camera.target, 1), glm::dvec3(m * glm::dvec4(f.camera.up, 0)))
      << "\nfov = " << num(f.camera.fovYDegrees) << "\ncurrent = true\n\n";
    if (f.light.kind == Light::Kind::Point) {
        s << "[node name=\"Light\" type=\"OmniLight\" parent=\".\"]\n"
          << "transform = " << transformText({1, 0, 0}, {0, 1, 0}, {0, 0, 1}, world(f.light.position, 1)) << "\n";
    } else {
        const glm::dvec3 d = glm::dvec3(m * glm::dvec4(f.light.direction, 0));
        const glm::dvec3 at = glm::dvec3(m[3]);
        s << "[node name=\"Light\" type=\"DirectionalLight\" parent=\".\"]\n"
          << "transform = " << lookAtText(at - d, at, std::abs(glm::normalize(d).y) < 0.99 ? glm::dvec3(0, 1, 0) : glm::dvec3(1, 0, 0))
          << "\n";
    }
    return s.str();
}

std::string projectFile(const Package& pkg) {
    std::string name = pkg.options.presetName;
    replaceAll(name, "\\", "\\\\");
    replaceAll(name, "\"", "\\\"");
    return "; Godot 3 project written by glint export --target godot (docs/engines/godot.md).\n"
           "config_version=4\n\n"
           "[application]\n\nconfig/name=\"Glint highlight: " + name + "\"\n"
           "run/main_scene=\"res://glint_demo.tscn\"\n\n"
           "[editor_plugins]\n\nenabled=PoolStringArray( \"glint\" )\n\n"
           "[rendering]\n\nenvironment/default_clear_color=Color( 0, 0, 0, 1 )\n";
}

}  // namespace

void writeGodotFiles(Package& pkg) {
    const bool baked = pkg.options.mode == ExportMode::Baked;
    // The add-on (docs/engines/godot.md): addons/glint/ holds the plugin, the node's script
    // and the frame table's class, the same for every export; the highlight's own files
    // go to addons/glint/highlights/NAME/, so exports of several presets merge.
    const std::string addon = "addons/glint/";
    const std::string dataDir = addon + "highlights/" + packageSlug(pkg.options.presetName, '_') + "/";
    // Godot 3's CubeMap sides go to GL's faces and its images' rows are uploaded as they
    // are (tested: docs/engines/godot.md, Baked mode), so OpenGL's orientation is Godot's.
    if (baked) writeBakedCubes(pkg, CubeOrientation::OpenGl, CubeFiles::GodotHalf, dataDir);
    const std::string shaderFile = baked ? "glint_baked.shader" : "glint_highlight.shader";
    pkg.writeText(dataDir + shaderFile, shaderSource(pkg, baked));
    if (!baked) pkg.writeText(dataDir + "glint_masks.f32", floatMaskAtlas(pkg));
    pkg.writeText(dataDir + "glint_frames.tres", framesResource(pkg, shaderFile, dataDir));
    pkg.writeText(addon + "plugin.cfg", std::string(templates::kGodotPluginCfg));
    pkg.writeText(addon + "plugin.gd", std::string(templates::kGodotPluginGd));
    pkg.writeText(addon + "glint_highlight.gd", std::string(templates::kGodotGlintHighlightGd));
    pkg.writeText(addon + "glint_obj.gd", std::string(templates::kGodotGlintObjGd));
    pkg.writeText(addon + "glint_frames.gd", std::string(templates::kGodotGlintFramesGd));
    pkg.writeText(addon + "README.md", std::string(templates::kGodotREADMEMd));

    // The demo's mesh: the preset's, as an OBJ (glint_obj.gd reads OBJ; other formats Glint
    // reads are written as one).
    std::string meshFile;
    const fs::path& mesh = pkg.options.mesh;
    std::string ext = mesh.extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    std::error_code ec;
    std::string meshNote;
    if (!mesh.empty() && fs::is_regular_file(mesh, ec)) {
        meshFile = mesh.stem().string() + ".obj";
        if (ext == ".obj") {
            pkg.writeText(meshFile, readFile(mesh));
            meshNote = "The preset's mesh (model-local), as the preset names it.";
        } else {
            saveMesh(loadMesh(mesh), pkg.dir / meshFile);
            pkg.files.emplace_back(meshFile);
            meshNote = "The preset's mesh " + mesh.filename().string() + " written as OBJ (positions, normals, uvs) for the demo.";
        }
    } else if (!mesh.empty()) {
        std::fprintf(stderr, "glint export: %s: the preset's mesh is not there: the demo scene has no mesh (set Hair's mesh or mesh_obj)\n",
                     mesh.string().c_str());
    }
    pkg.writeText("glint_demo.gd", std::string(templates::kGodotGlintDemoGd));
    pkg.writeText("glint_demo.tscn", demoScene(pkg, dataDir, meshFile));
    pkg.writeText("project.godot", projectFile(pkg));

    std::ostringstream r;
    const int vec4s = exportDataVec4Count(pkg.layerCount(), pkg.maxOps);
    r << "project.godot\n    A Godot 3 project (3.2 or later, GLES3): `godot3 --path THIS_FOLDER` plays glint_demo.tscn; the\n"
      << "    Glint Highlight plugin enabled.\n"
      << "addons/glint/\n    The Godot add-on: copy it into any project (Project Settings > Plugins: enable Glint Highlight).\n"
      << addon << "plugin.cfg\n    The plugin's description for Godot.\n"
      << addon << "plugin.gd\n    The plugin: adds the node type GlintHighlight (a MeshInstance with glint_highlight.gd).\n"
      << addon << "glint_highlight.gd\n    The node's script: loads a highlight's frame table and "
      << (baked ? "each frame's cube faces" : "the masks") << ", and every frame puts the\n"
      << "    camera position and the light (DirectionalLight direction or OmniLight position) into the\n"
      << "    mesh's local frame and the frame's \"data\" row into glint_data" << (baked ? " and its cube into glint_cube" : "")
      << " (frame: `frame`, or the time\n"
      << "    * fps, or an AnimationPlayer's position), so keyed parameters play as sampled; apply_shot(camera,\n"
      << "    light) puts the exported shot on them.\n"
      << addon << "glint_frames.gd\n    GlintFrames, the frame table's Resource class.\n"
      << addon << "glint_obj.gd\n    A small OBJ reader (the mesh is loaded at run time, no import step).\n"
      << addon << "README.md\n    How to use the add-on, in five lines.\n"
      << dataDir << "\n    This preset's highlight (the node's package_dir):\n"
      << dataDir << "glint_frames.tres\n    Its frame table: per frame the data block (" << vec4s << " RGBA float texels: glint_data),\n"
      << "    the shot (camera, light, model matrix) and, baked, the cube faces; the sizes.\n";
    if (pkg.params.contains("head"))
        r << "    Its head: the joint \"" << pkg.params.at("head").at("joint").get<std::string>()
          << "\", whose bone in the mesh's Skeleton (found by name) is the model frame every frame:\n"
          << "    put glint_highlight.gd on the character's imported hair mesh (docs/engines/godot.md, On a skinned\n"
          << "    character); the demo's mesh is the bind pose, carried rigidly by the table's head transform.\n";
    if (baked) {
        r << dataDir << "glint_baked.shader\n    The baked spatial shader (unshaded, two-sided): the frame's cube map (glint_cube, linear\n"
          << "    half floats, bilinear) looked up at the gamma-blended pseudonormal (glintBakedHighlight), on the\n"
          << "    toon diffuse (glintBakedShade); Glint's lookup functions in Godot's shading language.\n"
          << "    The camera is baked into the cubes: the picture is right from the exported shot's camera.\n"
          << dataDir << "cubes/frame_NNNN_{px,nx,py,ny,pz,nz}.rgbah\n    Each frame's cube map: RGBA half floats, little-endian, rows from the top, one zlib stream\n"
          << "    each (PoolByteArray.decompress, Image.FORMAT_RGBAH); RGB the premultiplied highlight, linear (values\n"
          << "    above 1 kept), A its coverage; OpenGL's faces, given to Godot's CubeMap as px SIDE_RIGHT, nx\n"
          << "    SIDE_LEFT, py SIDE_TOP, ny SIDE_BOTTOM, pz SIDE_BACK, nz SIDE_FRONT.\n";
    } else {
        r << dataDir << "glint_highlight.shader\n    The spatial shader (unshaded, two-sided): Glint's per-texel rule and lookup (glintOffset,\n"
          << "    inverseOp, blendLayer, glintSampleMask, glintUv, glintLookupDirection, glintHighlight,\n"
          << "    glintToon, glintShade) in Godot's shading language. Uniforms: glint_masks (the mask atlas,\n"
          << "    texelFetch), glint_data (one row of " << vec4s << " RGBA float texels: a frame's \"data\"), glint_eye\n"
          << "    and glint_light (model-local), glint_highlight_only (the highlight term alone on black).\n"
          << dataDir << "glint_masks.f32\n    The masks as Glint samples them: raw little-endian float32, the layout of glint_masks.png\n"
          << "    (" << pkg.maskWidth << " x " << pkg.maskRows * pkg.layerCount()
          << ", row 0 = the top row). The script uses it (float_masks) before the 8-bit PNG.\n";
    }
    r << "glint_demo.tscn\n    The demo scene: the mesh" << (meshFile.empty() ? " (the preset names no mesh that is there: set Hair's mesh or mesh_obj)" : "")
      << " as a GlintHighlight, a Camera and the light.\n"
      << "glint_demo.gd\n    Places the camera and the light from each frame's shot (GlintHighlight.apply_shot).\n";
    if (!meshFile.empty()) r << meshFile << "\n    " << meshNote << "\n";
    pkg.readme = r.str();
}

}  // namespace glint::export_detail
