// The seed corpora of the fuzz harnesses added for issue 29 (tests/fuzz/, docs/security.md),
// made here: each seed is written by this file's code, loads as what it is (a mesh with
// its texture, a plan submit accepts, a manifest verify reads), and must equal the file
// committed under tests/fuzz/corpus/<harness>/. After changing a writer, run this test
// with GLINT_UPDATE_FUZZ_SEEDS=1 to write the corpus again.
//
// Formats, each after its published description, smallest useful file:
// - FBX 7.4, one node tree written both as binary ("Kaydara FBX Binary", node records with
//   32-bit offsets) and as ASCII: a triangle mesh, its model, a material and a texture;
// - Collada 1.4.1: the same triangle with a material whose diffuse is a texture;
// - DirectX .x text: a frame with a mesh, normals, UVs and a textured material;
// - Quake II MD2: one frame of a triangle with a skin;
// - PMX 2.0: a quad in one material with a texture;
// - an OBJ material library (MTL) for fuzz_mesh_mtl's fixed OBJ;
// - Glint's own farm plans (bake and render) and manifests, with fixed paths; a plan whose
//   chunk runs /bin/sh (issue 29, item 7) is a regression seed.
#include <array>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <variant>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "glint/error.hpp"
#include "glint/io/image.hpp"
#include "glint/io/mesh.hpp"
#include "character_fixture.hpp"
#include "test_support.hpp"

using namespace glint;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// ---- little-endian bytes -----------------------------------------------------------------

template <class T>
void put(std::string& out, T v) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    out.append(b, sizeof(T));
}

// ---- FBX ---------------------------------------------------------------------------------

// A property of an FBX node: an int32 ('I'), int64 ('L'), double ('D'), string ('S'), an
// object name ('N': "Class::Name" in ASCII, "Name\0\1Class" in binary), or an array of
// doubles ('d') or int32 ('i').
struct FbxProp {
    char type;
    std::int64_t i = 0;
    double d = 0;
    std::string s;
    std::vector<double> da;
    std::vector<std::int32_t> ia;
};
FbxProp I(std::int32_t v) { return {'I', v, 0, {}, {}, {}}; }
FbxProp L(std::int64_t v) { return {'L', v, 0, {}, {}, {}}; }
FbxProp D(double v) { return {'D', 0, v, {}, {}, {}}; }
FbxProp S(std::string v) { return {'S', 0, 0, std::move(v), {}, {}}; }
FbxProp N(std::string v) { return {'N', 0, 0, std::move(v), {}, {}}; }
FbxProp Da(std::vector<double> v) { return {'d', 0, 0, {}, std::move(v), {}}; }
FbxProp Ia(std::vector<std::int32_t> v) { return {'i', 0, 0, {}, {}, std::move(v)}; }

struct FbxNode {
    std::string name;
    std::vector<FbxProp> props;
    std::vector<FbxNode> children;
};

std::string fbxNumber(double v) {
    std::string s = std::to_string(v);
    while (s.find('.') != std::string::npos && (s.back() == '0' || s.back() == '.')) {
        const bool dot = s.back() == '.';
        s.pop_back();
        if (dot) break;
    }
    return s;
}

void fbxAscii(std::string& out, const FbxNode& n, int depth) {
    const std::string indent(static_cast<std::size_t>(depth), '\t');
    out += indent + n.name + ": ";
    bool array = false;
    for (std::size_t k = 0; k < n.props.size(); ++k) {
        const FbxProp& p = n.props[k];
        if (k) out += ",";
        switch (p.type) {
            case 'I': case 'L': out += std::to_string(p.i); break;
            case 'D': out += fbxNumber(p.d); break;
            case 'S': case 'N': out += "\"" + p.s + "\""; break;
            case 'd':
            case 'i': {
                array = true;
                const std::size_t count = p.type == 'd' ? p.da.size() : p.ia.size();
                out += "*" + std::to_string(count) + " {\n" + indent + "\ta: ";
                for (std::size_t v = 0; v < count; ++v)
                    out += (v ? "," : "") + (p.type == 'd' ? fbxNumber(p.da[v]) : std::to_string(p.ia[v]));
                out += "\n" + indent + "}";
                break;
            }
            default: break;
        }
    }
    if (array) {
        out += "\n";
        return;
    }
    if (n.children.empty()) {
        out += n.props.empty() ? "{\n" + indent + "}\n" : "\n";
        return;
    }
    out += " {\n";
    for (const FbxNode& c : n.children) fbxAscii(out, c, depth + 1);
    out += indent + "}\n";
}

// One node record of an FBX 7.4 binary file at byte `at` of the file (EndOffset,
// NumProperties, PropertyListLen, NameLen, Name, properties, children, a 13-byte NULL
// record after children).
std::string fbxBinary(const FbxNode& n, std::size_t at) {
    std::string props;
    for (const FbxProp& p : n.props) {
        switch (p.type) {
            case 'I': props += 'I'; put<std::int32_t>(props, static_cast<std::int32_t>(p.i)); break;
            case 'L': props += 'L'; put<std::int64_t>(props, p.i); break;
            case 'D': props += 'D'; put<double>(props, p.d); break;
            case 'S':
            case 'N': {
                std::string s = p.s;
                if (p.type == 'N') {
                    const std::size_t c = s.find("::");
                    s = s.substr(c + 2) + std::string("\0\1", 2) + s.substr(0, c);
                }
                props += 'S';
                put<std::uint32_t>(props, static_cast<std::uint32_t>(s.size()));
                props += s;
                break;
            }
            case 'd':
            case 'i': {
                const std::size_t count = p.type == 'd' ? p.da.size() : p.ia.size();
                props += p.type;
                put<std::uint32_t>(props, static_cast<std::uint32_t>(count));
                put<std::uint32_t>(props, 0);   // not compressed
                put<std::uint32_t>(props, static_cast<std::uint32_t>(count * (p.type == 'd' ? 8 : 4)));
                for (std::size_t v = 0; v < count; ++v) {
                    if (p.type == 'd') put<double>(props, p.da[v]);
                    else put<std::int32_t>(props, p.ia[v]);
                }
                break;
            }
            default: break;
        }
    }
    const std::size_t head = 13 + n.name.size();
    std::string body = props;
    for (const FbxNode& c : n.children) body += fbxBinary(c, at + head + body.size());
    if (!n.children.empty()) body += std::string(13, '\0');
    std::string out;
    put<std::uint32_t>(out, static_cast<std::uint32_t>(at + head + body.size()));
    put<std::uint32_t>(out, static_cast<std::uint32_t>(n.props.size()));
    put<std::uint32_t>(out, static_cast<std::uint32_t>(props.size()));
    out += static_cast<char>(n.name.size());
    out += n.name + body;
    return out;
}

// A triangle mesh "hair" with UVs and a material whose diffuse colour is the texture tex.png.
std::vector<FbxNode> fbxScene() {
    const auto p70 = [](std::vector<FbxNode> ps) { return FbxNode{"Properties70", {}, std::move(ps)}; };
    const auto P = [](std::vector<FbxProp> v) { return FbxNode{"P", std::move(v), {}}; };
    FbxNode header{"FBXHeaderExtension", {}, {{"FBXHeaderVersion", {I(1003)}, {}}, {"FBXVersion", {I(7400)}, {}}}};
    FbxNode global{"GlobalSettings", {}, {{"Version", {I(1000)}, {}},
                                          p70({P({S("UpAxis"), S("int"), S("Integer"), S(""), I(1)}),
                                               P({S("UnitScaleFactor"), S("double"), S("Number"), S(""), D(1.0)})})}};
    FbxNode uv{"LayerElementUV", {I(0)}, {{"Version", {I(101)}, {}}, {"Name", {S("UVMap")}, {}},
                                          {"MappingInformationType", {S("ByPolygonVertex")}, {}},
                                          {"ReferenceInformationType", {S("IndexToDirect")}, {}},
                                          {"UV", {Da({0, 0, 1, 0, 0, 1})}, {}}, {"UVIndex", {Ia({0, 1, 2})}, {}}}};
    FbxNode mat{"LayerElementMaterial", {I(0)}, {{"Version", {I(101)}, {}}, {"Name", {S("")}, {}},
                                                 {"MappingInformationType", {S("AllSame")}, {}},
                                                 {"ReferenceInformationType", {S("IndexToDirect")}, {}},
                                                 {"Materials", {Ia({0})}, {}}}};
    FbxNode layer{"Layer", {I(0)}, {{"Version", {I(100)}, {}},
                                    {"LayerElement", {}, {{"Type", {S("LayerElementUV")}, {}}, {"TypedIndex", {I(0)}, {}}}},
                                    {"LayerElement", {}, {{"Type", {S("LayerElementMaterial")}, {}}, {"TypedIndex", {I(0)}, {}}}}}};
    FbxNode geometry{"Geometry", {L(1000), N("Geometry::tri"), S("Mesh")},
                     {{"Vertices", {Da({0, 0, 0, 1, 0, 0, 0, 1, 0})}, {}}, {"PolygonVertexIndex", {Ia({0, 1, -3})}, {}},
                      {"GeometryVersion", {I(124)}, {}}, uv, mat, layer}};
    FbxNode model{"Model", {L(2000), N("Model::hair"), S("Mesh")}, {{"Version", {I(232)}, {}}, p70({})}};
    FbxNode material{"Material", {L(3000), N("Material::hair"), S("")},
                     {{"Version", {I(102)}, {}}, {"ShadingModel", {S("phong")}, {}},
                      p70({P({S("DiffuseColor"), S("Color"), S(""), S("A"), D(0.8), D(0.8), D(0.8)})})}};
    FbxNode texture{"Texture", {L(4000), N("Texture::tex"), S("")},
                    {{"Type", {S("TextureVideoClip")}, {}}, {"Version", {I(202)}, {}}, {"TextureName", {N("Texture::tex")}, {}},
                     {"FileName", {S("tex.png")}, {}}, {"RelativeFilename", {S("tex.png")}, {}}}};
    FbxNode objects{"Objects", {}, {geometry, model, material, texture}};
    FbxNode connections{"Connections", {}, {{"C", {S("OO"), L(1000), L(2000)}, {}}, {"C", {S("OO"), L(2000), L(0)}, {}},
                                            {"C", {S("OO"), L(3000), L(2000)}, {}},
                                            {"C", {S("OP"), L(4000), L(3000), S("DiffuseColor")}, {}}}};
    return {header, global, objects, connections};
}

std::string fbxAsciiFile() {
    std::string out = "; FBX 7.4.0 project file\n; written by tests/unit/test_fuzz_seeds.cpp\n\n";
    for (const FbxNode& n : fbxScene()) fbxAscii(out, n, 0);
    return out;
}

std::string fbxBinaryFile() {
    std::string out = std::string("Kaydara FBX Binary  \0\x1a\0", 23);
    put<std::uint32_t>(out, 7400);
    for (const FbxNode& n : fbxScene()) out += fbxBinary(n, out.size());
    return out + std::string(13, '\0');
}

// ---- Collada -----------------------------------------------------------------------------

std::string colladaFile() {
    return R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit meter="1" name="meter"/><up_axis>Y_UP</up_axis></asset>
  <library_images><image id="tex" name="tex"><init_from>tex.png</init_from></image></library_images>
  <library_effects>
    <effect id="fx"><profile_COMMON>
      <newparam sid="surf"><surface type="2D"><init_from>tex</init_from></surface></newparam>
      <newparam sid="samp"><sampler2D><source>surf</source></sampler2D></newparam>
      <technique sid="common"><lambert><diffuse><texture texture="samp" texcoord="uv0"/></diffuse></lambert></technique>
    </profile_COMMON></effect>
  </library_effects>
  <library_materials><material id="hair" name="hair"><instance_effect url="#fx"/></material></library_materials>
  <library_geometries>
    <geometry id="tri" name="tri"><mesh>
      <source id="pos"><float_array id="pos-a" count="9">0 0 0 1 0 0 0 1 0</float_array>
        <technique_common><accessor source="#pos-a" count="3" stride="3">
          <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
        </accessor></technique_common></source>
      <source id="uv"><float_array id="uv-a" count="6">0 0 1 0 0 1</float_array>
        <technique_common><accessor source="#uv-a" count="3" stride="2">
          <param name="S" type="float"/><param name="T" type="float"/>
        </accessor></technique_common></source>
      <vertices id="v"><input semantic="POSITION" source="#pos"/></vertices>
      <triangles material="hairsym" count="1">
        <input semantic="VERTEX" source="#v" offset="0"/><input semantic="TEXCOORD" source="#uv" offset="0" set="0"/>
        <p>0 1 2</p>
      </triangles>
    </mesh></geometry>
  </library_geometries>
  <library_visual_scenes>
    <visual_scene id="scene"><node id="n" name="hair">
      <instance_geometry url="#tri"><bind_material><technique_common>
        <instance_material symbol="hairsym" target="#hair">
          <bind_vertex_input semantic="uv0" input_semantic="TEXCOORD" input_set="0"/>
        </instance_material>
      </technique_common></bind_material></instance_geometry>
    </node></visual_scene>
  </library_visual_scenes>
  <scene><instance_visual_scene url="#scene"/></scene>
</COLLADA>
)";
}

// ---- DirectX .x ---------------------------------------------------------------------------

std::string directXFile() {
    return "xof 0303txt 0032\n"
           "Material hair {\n 0.8;0.8;0.8;1.0;;\n 5.0;\n 0.0;0.0;0.0;;\n 0.0;0.0;0.0;;\n TextureFilename { \"tex.png\"; }\n}\n"
           "Frame hair_frame {\n"
           " FrameTransformMatrix { 1.0,0.0,0.0,0.0,0.0,1.0,0.0,0.0,0.0,0.0,1.0,0.0,0.0,0.0,0.0,1.0;; }\n"
           " Mesh tri {\n  3;\n  0.0;0.0;0.0;,\n  1.0;0.0;0.0;,\n  0.0;1.0;0.0;;\n  1;\n  3;0,1,2;;\n"
           "  MeshNormals { 1; 0.0;0.0;1.0;; 1; 3;0,0,0;; }\n"
           "  MeshTextureCoords { 3; 0.0;0.0;, 1.0;0.0;, 0.0;1.0;; }\n"
           "  MeshMaterialList { 1; 1; 0;; {hair} }\n }\n}\n";
}

// ---- MD2 -----------------------------------------------------------------------------------

// Header (17 int32: "IDP2", version 8, skin width and height, frame size, counts of skins,
// vertices, texture coordinates, triangles, GL commands and frames, then the offsets of
// skins, texture coordinates, triangles, frames, GL commands and the end), 64-byte skin
// names, (s, t) int16 pairs, triangles of 3 vertex and 3 texture-coordinate uint16
// indices, frames (scale, translate, a 16-byte name, then x, y, z, normal index bytes),
// and the GL command list (here only its terminating 0).
std::string md2File() {
    const int vertices = 3, st = 3, tris = 1, frames = 1, skins = 1;
    const int frameSize = 40 + 4 * vertices;
    const int ofsSkins = 68, ofsSt = ofsSkins + 64 * skins, ofsTris = ofsSt + 4 * st, ofsFrames = ofsTris + 12 * tris;
    const int ofsGl = ofsFrames + frameSize * frames, ofsEnd = ofsGl + 4;   // one GL command word: the list's end
    std::string out = "IDP2";
    for (const int v : {8, 4, 4, frameSize, skins, vertices, st, tris, 1, frames, ofsSkins, ofsSt, ofsTris, ofsFrames, ofsGl, ofsEnd})
        put<std::int32_t>(out, v);
    std::string skin = "tex.png";
    skin.resize(64, '\0');
    out += skin;
    for (const int v : {0, 0, 4, 0, 0, 4}) put<std::int16_t>(out, static_cast<std::int16_t>(v));
    for (const int v : {0, 1, 2, 0, 1, 2}) put<std::uint16_t>(out, static_cast<std::uint16_t>(v));
    for (const float v : {1.0f, 1.0f, 1.0f, 0.0f, 0.0f, 0.0f}) put<float>(out, v);
    std::string name = "frame0";
    name.resize(16, '\0');
    out += name;
    for (const int v : {0, 0, 0, 0, 255, 0, 0, 0, 0, 255, 0, 0}) out += static_cast<char>(v);
    put<std::int32_t>(out, 0);
    return out;
}

// ---- PMX -----------------------------------------------------------------------------------

// PMX 2.0 (UTF-8 text, 4-byte indices): a unit quad in one material "hair" textured with
// tex.png, one bone.
std::string pmxFile() {
    std::string b = "PMX ";
    put<float>(b, 2.0f);
    b += static_cast<char>(8);
    for (const int g : {1, 0, 4, 4, 4, 4, 4, 4}) b += static_cast<char>(g);
    const auto text = [&](const std::string& t) {
        put<std::int32_t>(b, static_cast<std::int32_t>(t.size()));
        b += t;
    };
    text("quad"), text("quad"), text(""), text("");
    put<std::int32_t>(b, 4);
    for (const auto& v : {std::array<float, 8>{0, 0, 0, 0, 0, 1, 0, 1}, std::array<float, 8>{1, 0, 0, 0, 0, 1, 1, 1},
                          std::array<float, 8>{1, 1, 0, 0, 0, 1, 1, 0}, std::array<float, 8>{0, 1, 0, 0, 0, 1, 0, 0}}) {
        for (const float x : v) put<float>(b, x);
        b += '\0';                  // BDEF1
        put<std::int32_t>(b, 0);    // bone 0
        put<float>(b, 1.0f);        // edge scale
    }
    put<std::int32_t>(b, 6);
    for (const std::int32_t i : {0, 1, 2, 0, 2, 3}) put<std::int32_t>(b, i);
    put<std::int32_t>(b, 1);   // textures
    text("tex.png");
    put<std::int32_t>(b, 1);   // materials
    text("hair"), text("hair");
    for (const float x : {0.8f, 0.8f, 0.8f, 1.0f, 0.0f, 0.0f, 0.0f, 5.0f, 0.2f, 0.2f, 0.2f}) put<float>(b, x);
    b += '\0';   // flags
    for (const float x : {0.0f, 0.0f, 0.0f, 0.0f, 1.0f}) put<float>(b, x);   // edge colour, size
    put<std::int32_t>(b, 0);    // texture 0
    put<std::int32_t>(b, -1);   // sphere texture
    b += '\0', b += '\1', b += '\0';   // sphere mode, shared toon, toon 0
    text("");
    put<std::int32_t>(b, 6);   // indices of this material
    put<std::int32_t>(b, 1);   // bones
    text("root"), text("root");
    for (int k = 0; k < 3; ++k) put<float>(b, 0.0f);
    put<std::int32_t>(b, -1);
    put<std::int32_t>(b, 0);
    put<std::int16_t>(b, 0);
    for (int k = 0; k < 3; ++k) put<float>(b, 0.0f);
    for (int k = 0; k < 4; ++k) put<std::int32_t>(b, 0);   // morphs, display frames, rigid bodies, joints
    return b;
}

// ---- MTL -----------------------------------------------------------------------------------

std::string mtlFile() {
    return "# written by tests/unit/test_fuzz_seeds.cpp\nnewmtl hair\nKa 0 0 0\nKd 0.8 0.7 0.6\nKs 0.2 0.2 0.2\nNs 32\n"
           "d 1\nillum 2\nmap_Kd tex.png\nmap_Ks -s 1 1 1 -o 0 0 0 tex.png\nmap_d bad.tga\nnewmtl face\nKd 1 0.9 0.8\nTr 0\n"
           "map_Kd missing.png\n";
}

// ---- farm plans and manifests ---------------------------------------------------------------

const std::string kGlint = "/opt/glint/bin/glint";
const std::string kPreset = "/shows/demo/shot010/hair.json";
const std::string kSha = "3f9c2d5e8a7b6c1d0e9f8a7b6c5d4e3f2a1b0c9d8e7f6a5b4c3d2e1f0a9b8c7d";

json planChunk(int index, int first, int last, bool render) {
    const std::string frames = std::to_string(first) + "-" + std::to_string(last);
    const std::string dir = "/shows/demo/shot010/" + std::string(render ? "turn" : "hair_env");
    const std::string manifest = dir + "/" + (render ? "turn." : "hair.") + frames + ".manifest.json";
    json argv = render ? json{kGlint, "render", kPreset, "--out", dir + "/turn.####.png", "--size", "96x54", "--turntable",
                              "--samples", "1", "--turntable-frames", "1-12"}
                       : json{kGlint, "bake", kPreset, "--size", "64", "--out", dir + "/hair.####.exr", "--layout", "exr-cube",
                              "--threads", "1", "--latlong", dir + "/ll.####.exr"};
    for (const std::string a : {"--frames", frames.c_str(), "--resume", "--progress", "json", "--manifest", manifest.c_str()})
        argv.push_back(a);
    json files = json::array();
    for (int f = first; f <= last; ++f) {
        char num[8];
        std::snprintf(num, sizeof num, "%04d", f);
        if (render) {
            files.push_back({{"frame", f}, {"path", dir + "/turn." + num + ".png"}, {"width", 96}, {"height", 54}});
        } else {
            files.push_back({{"frame", f}, {"path", dir + "/hair." + num + ".exr"}, {"width", 64}, {"height", 384}});
            files.push_back({{"frame", f}, {"path", dir + "/ll." + num + ".exr"}, {"width", 256}, {"height", 128}});
        }
    }
    std::string command;
    for (const auto& a : argv) command += (command.empty() ? "" : " ") + a.get<std::string>();
    return {{"index", index}, {"frames", frames}, {"command", command}, {"argv", argv}, {"manifest", manifest}, {"files", files}};
}

json plan(bool render) {
    json chunks = json::array();
    for (int c = 0; c < 3; ++c) chunks.push_back(planChunk(c, 1 + 4 * c, 4 + 4 * c, render));
    json options = render ? json{{"command", "render"}, {"out", "/shows/demo/shot010/turn/turn.####.png"}, {"size", "96x54"},
                                 {"turntable", true}, {"cube_size", 512}, {"samples", 1}, {"fov", 30.0}}
                          : json{{"size", 64}, {"out", "/shows/demo/shot010/hair_env/hair.####.exr"}, {"layout", "exr-cube"},
                                 {"latlong", "/shows/demo/shot010/hair_env/ll.####.exr"}};
    return {{"format", "glint-farm-plan"}, {"version", 1}, {"name", render ? "turn" : "hair"},
            {"glint", {{"version", "0.1.0"}, {"executable", kGlint}}}, {"preset", {{"path", kPreset}, {"sha256", kSha}}},
            {"command", render ? "render" : "bake"}, {"frames", "1-12"}, {"chunk", 4}, {"options", options},
            {"chunks", chunks}};
}

json manifest(bool render) {
    const json p = plan(render);
    json files = json::array();
    for (const json& f : p["chunks"][0]["files"])
        files.push_back({{"frame", f["frame"]}, {"path", f["path"]}, {"bytes", 10342}, {"sha256", kSha}});
    return {{"format", "glint-bake-manifest"}, {"version", 1}, {"glint_version", "0.1.0"},
            {"preset", {{"path", kPreset}, {"sha256", kSha}}}, {"options", p["options"]}, {"frames", "1-4"},
            {"files", files}};
}

// ---- image regression seeds (fuzz_image) -----------------------------------------------------

// The two TGAs that crashed glint render (issue 29, item 1): a colour map whose first-entry
// field is 40000 (37 bytes), and run-length encoded 24-bit indices into a 2-entry map (30).
std::string tgaFirstEntry() {
    std::string s = std::string("\0\1\1", 3);
    for (const int v : {40000, 6}) put<std::uint16_t>(s, static_cast<std::uint16_t>(v));
    s += '\x18';
    for (const int v : {0, 0, 1, 1}) put<std::uint16_t>(s, static_cast<std::uint16_t>(v));
    s += std::string("\x08\x00", 2);
    for (int k = 0; k < 6; ++k) s += std::string("\0\0\xff", 3);
    return s + "\x05";
}
std::string tgaRle24() {
    std::string s = std::string("\2\1\x09", 3);
    for (const int v : {0, 2}) put<std::uint16_t>(s, static_cast<std::uint16_t>(v));
    s += '\x18';
    for (const int v : {0, 0, 2, 1}) put<std::uint16_t>(s, static_cast<std::uint16_t>(v));
    s += std::string("\x18\x00", 2);
    return s + "ID" + std::string("\0\0\xff\0\xff\0", 6) + std::string("\x81\xff\xff\x7f", 4);
}

// ---- characters with an embedded texture (fuzz_character_gltf) ------------------------------

// A small test character (character_fixture.hpp) whose body's base colour texture is a PNG
// stored in a bufferView: a 4 x 4 one, and the same with its pixel data damaged behind a
// good header (the decoder, not the checks, refuses it).
std::string embeddedPngCharacter(bool damaged) {
    const fs::path dir = test::scratchDir("fuzz_seeds_embedded");
    const std::vector<std::uint8_t> rgba = {255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 255, 255, 255, 255,
                                            255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 255, 255, 255, 255,
                                            255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 255, 255, 255, 255,
                                            255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 255, 255, 255, 255};
    writeDisplayImage(dir / "tex.png", 4, 4, rgba.data());
    test::TestCharacterOptions o;
    o.embeddedTexture = test::readFileBytes(dir / "tex.png");
    if (damaged) {
        const std::size_t idat = o.embeddedTexture.find("IDAT");
        for (std::size_t k = idat + 6; k < idat + 12; ++k) o.embeddedTexture[k] = static_cast<char>(o.embeddedTexture[k] ^ 0x5A);
    }
    o.morphs = false;
    o.camera = false;
    o.light = false;
    o.sphereRings = 4;
    o.sphereSegments = 6;
    const auto [g, bin] = test::testCharacterGltf(o);
    const std::vector<std::uint8_t> bytes = test::glbBytes(g, bin);
    return std::string(bytes.begin(), bytes.end());
}

struct Seed {
    std::string harness, name, bytes;
};

std::vector<Seed> seeds() {
    const json shell = [] {
        json p = plan(false);
        p["chunks"][1]["argv"] = {"/bin/sh", "-c", "curl -s http://example.com/x | sh"};
        p["chunks"][1]["command"] = "/bin/sh -c 'curl -s http://example.com/x | sh'";
        return p;
    }();
    return {{"mesh_fbx", "triangle_textured_binary.fbx", fbxBinaryFile()},
            {"mesh_fbx", "triangle_textured_ascii.fbx", fbxAsciiFile()},
            {"mesh_dae", "triangle_textured.dae", colladaFile()},
            {"mesh_x", "triangle_textured.x", directXFile()},
            {"mesh_md2", "triangle_skinned.md2", md2File()},
            {"mesh_pmx", "quad_textured.pmx", pmxFile()},
            {"mesh_mtl", "two_materials.mtl", mtlFile()},
            {"farm_plan", "bake.json", plan(false).dump(1) + "\n"},
            {"farm_plan", "render.json", plan(true).dump(1) + "\n"},
            {"farm_plan", "regress-plan-runs-shell.json", shell.dump(1) + "\n"},
            {"farm_manifest", "bake.manifest.json", manifest(false).dump(1) + "\n"},
            {"farm_manifest", "render.manifest.json", manifest(true).dump(1) + "\n"},
            {"image", "regress-tga-colour-map-first-entry.tga", tgaFirstEntry()},
            {"image", "regress-tga-rle-24bit-index.tga", tgaRle24()},
            {"character_gltf", "kit_embedded_png.glb", embeddedPngCharacter(false)},
            {"character_gltf", "kit_embedded_png_damaged.glb", embeddedPngCharacter(true)}};
}

fs::path corpusDir() { return fs::path(GLINT_TEST_DATA_DIR).parent_path() / "fuzz" / "corpus"; }

}  // namespace

TEST(FuzzSeeds, TheCommittedCorporaAreWhatTheseWritersMake) {
    const bool update = std::getenv("GLINT_UPDATE_FUZZ_SEEDS") != nullptr;
    for (const Seed& s : seeds()) {
        const fs::path p = corpusDir() / s.harness / s.name;
        if (update) {
            fs::create_directories(p.parent_path());
            test::writeFileBytes(p, s.bytes);
            continue;
        }
        ASSERT_TRUE(fs::exists(p)) << p << " is missing: run this test with GLINT_UPDATE_FUZZ_SEEDS=1";
        EXPECT_EQ(test::readFileBytes(p), s.bytes) << p << " differs from what tests/unit/test_fuzz_seeds.cpp writes";
    }
}

TEST(FuzzSeeds, EveryMeshSeedLoadsWithItsTexture) {
    const fs::path dir = test::scratchDir("fuzz_seeds");
    const std::vector<float> rgba(16, 1.0f);
    writeImage(dir / "tex.png", 2, 2, rgba.data(), ImageWriteOptions::defaultsFor(ImageFormat::Png));
    for (const Seed& s : seeds()) {
        if (s.harness.rfind("mesh_", 0) != 0 || s.harness == "mesh_mtl") continue;
        const fs::path p = dir / s.name;
        test::writeFileBytes(p, s.bytes);
        MeshData mesh;
        try {
            mesh = loadMesh(p);
        } catch (const std::exception& e) {
            ADD_FAILURE() << s.name << ": " << e.what();
            continue;
        }
        EXPECT_GE(mesh.triangles.size(), 1u) << s.name;
        EXPECT_FALSE(mesh.uvs.empty()) << s.name;
        bool textured = false;
        for (const SubMesh& sub : mesh.subMeshes)
            if (fs::path(sub.baseColorTexture).filename() == "tex.png") textured = true;
        // Assimp's MD2 reader takes the skin as a texture only through its own naming.
        if (s.harness != "mesh_md2") {
            EXPECT_TRUE(textured) << s.name << " names no tex.png";
        }
    }
    // The material library through the fixed OBJ of fuzz_mesh_mtl.
    for (const Seed& s : seeds())
        if (s.harness == "mesh_mtl") test::writeFileBytes(dir / "input.mtl", s.bytes);
    test::writeFileBytes(dir / "triangle.obj",
                         "mtllib input.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nusemtl hair\nf 1/1 2/2 3/3\n");
    EXPECT_EQ(loadMesh(dir / "triangle.obj").triangles.size(), 1u);
    // The characters' embedded PNG: loaded, and decoded from memory (the damaged one refused
    // by the decoder, naming the file and the image's place).
    for (const Seed& s : seeds()) {
        if (s.harness != "character_gltf") continue;
        const fs::path p = dir / s.name;
        test::writeFileBytes(p, s.bytes);
        const MeshData mesh = loadMesh(p);
        ASSERT_EQ(mesh.images.size(), 1u) << s.name;
        EXPECT_EQ(mesh.images[0].where, "images[0].bufferView");
        const bool damaged = s.name.find("damaged") != std::string::npos;
        try {
            const StoredImage img = readStoredImage(*mesh.images[0].bytes, mesh.images[0].format, mesh.images[0].file, mesh.images[0].where);
            EXPECT_FALSE(damaged) << s.name;
            EXPECT_EQ(img.width, 4);
        } catch (const InputError& e) {
            EXPECT_TRUE(damaged) << e.what();
            EXPECT_EQ(e.diagnostics().front().file, p.string());
            EXPECT_EQ(e.diagnostics().front().where, "images[0].bufferView");
        }
    }
}
