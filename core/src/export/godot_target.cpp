// glint export --target godot (docs/engines/godot.md): a Godot 3 project folder. The
// spatial shader is the one source (the per-texel rule and Glint's lookup) turned into
// Godot's shading language in code; a script on the MeshInstance feeds it the camera, the
// light and the frame's data block; a demo scene shows the shot.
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

#include "glint/bake/layer_masks.hpp"
#include "glint/error.hpp"
#include "package.hpp"
#include "rule/highlight_rule_glsl.hpp"

namespace glint::export_detail {

namespace {

namespace fs = std::filesystem;

void replaceAll(std::string& s, const std::string& from, const std::string& to) {
    for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
        s.replace(at, from.size(), to);
}

// `name[index]` -> `call(index)`, the brackets matched.
void indexToCall(std::string& s, const std::string& name, const std::string& call) {
    const std::string open = name + "[";
    for (std::size_t at = s.find(open); at != std::string::npos; at = s.find(open, at)) {
        int depth = 1;
        std::size_t end = at + open.size();
        for (; end < s.size() && depth > 0; ++end) {
            if (s[end] == '[') ++depth;
            if (s[end] == ']') --depth;
        }
        if (depth != 0) throw std::logic_error("godot shader: unbalanced " + open);
        const std::string index = s.substr(at + open.size(), end - 1 - (at + open.size()));
        const std::string repl = call + "(" + index + ")";
        s.replace(at, end - at, repl);
        at += repl.size();
    }
}

// The rule's GLSL subset in Godot 3's shading language: no preprocessor (RULE_FN dropped,
// the two macros become a call and a function), no uniform arrays (the data block is a
// one-row float texture). Godot 3.2 reads the f suffixes and global constants as they are.
std::string godotText(std::string text) {
    replaceAll(text, "#define RULE_FN\n", "");
    replaceAll(text, "RULE_FN ", "");
    replaceAll(text, "GLINT_ATAN2(", "atan(");
    replaceAll(text, "GLINT_MASK_TEXEL(", "glintMaskTexel(");
    replaceAll(text, "GLINT_CUBE_SAMPLE(", "glintCubeSample(");
    indexToCall(text, "glintData", "glintDataAt");
    for (const char* left : {"RULE_FN vec", "RULE_FN float", "RULE_FN bool", "RULE_FN int", "GLINT_ATAN2", "GLINT_MASK_TEXEL",
                             "GLINT_CUBE_SAMPLE", "glintData["})
        if (text.find(left) != std::string::npos) throw std::logic_error(std::string("godot shader: ") + left + " left");
    if (text.find("\n#") != std::string::npos || text.rfind('#', 0) == 0)
        throw std::logic_error("godot shader: a preprocessor line is left (Godot 3 has no preprocessor)");
    return text;
}

// Direct mode: Glint's lookup every fragment. Baked mode: the same text with the baked
// lookup after it (kBakedBodyGlsl), the frame's cube map in glint_cube.
std::string shaderSource(const Package& pkg, bool baked) {
    std::ostringstream s;
    s << "// Glint highlight, " << (baked ? "baked (the frame's cube map)" : "direct lookup")
      << ", for Godot 3 (glint export --target godot; docs/engines/godot.md).\n"
      << "// Generated from Glint's one source (the per-texel rule and the lookup): do not edit.\n"
      << "// Model space = the MeshInstance's local frame: +Y up, the character faces +Z, u = 0.5 in front.\n"
      << "shader_type spatial;\n"
      << "render_mode unshaded, cull_disabled;\n\n"
      << "// Set by glint_highlight.gd.\n"
      << (baked ? "uniform samplerCube glint_cube : hint_albedo;   // this frame's cubes/frame_NNNN_*.png: sRGB decoded, linear filter, no mipmaps\n"
                  "uniform sampler2D glint_masks;     // not set in baked mode (the direct lookup's functions are compiled, not called)\n"
                : "uniform sampler2D glint_masks;     // glint_masks.png (or glint_masks.f32), flags 0, read with texelFetch\n")
      << "uniform sampler2D glint_data;      // one row of " << exportDataVec4Count(pkg.layerCount(), pkg.maxOps)
      << " RGBA float texels: a frame's \"data\" (glint_params.json)\n"
      << "uniform vec3 glint_eye = vec3(0.0, 1.55, 4.6);     // camera position, model-local\n"
      << "uniform vec4 glint_light = vec4(-0.4, -0.6, -0.7, 0.0);  // (position, 1) point, (direction it travels, 0) directional\n"
      << "uniform bool glint_highlight_only = false;   // true: the highlight term alone (on black); false: toon + highlight\n\n"
      << "varying vec3 glint_p;\n"
      << "varying vec3 glint_n;\n"
      << (baked ? "" : "varying flat vec4 glint_angles;   // the frame's view and light angles (glintFrameAngles): the same at every vertex\n")
      << "\n"
      << "const int GLINT_LAYERS = " << pkg.layerCount() << ";\n"
      << "const int GLINT_MAX_OPS = " << pkg.maxOps << ";\n"
      << "const int GLINT_DATA_VEC4S = " << exportDataVec4Count(pkg.layerCount(), pkg.maxOps) << ";\n"
      << "const int GLINT_MASK_WIDTH = " << pkg.maskWidth << ";\n"
      << "const int GLINT_MASK_HEIGHT = " << pkg.maskHeight << ";\n\n"
      << "vec4 glintDataAt(int i) { return texelFetch(glint_data, ivec2(i, 0), 0); }\n"
      << "float glintMaskTexel(int col, int row) { return texelFetch(glint_masks, ivec2(col, row), 0).r; }\n"
      << (baked ? "vec4 glintCubeSample(vec3 d) { return texture(glint_cube, d); }\n" : "") << "\n"
      << "// ---- the per-texel rule, core/src/rule/highlight_rule.glsl ----\n"
      << godotText(render::detail::kHighlightRuleGlsl) << "\n// ---- Glint's lookup ----" << godotText(lookupBody(pkg.maxOps))
      << (baked ? godotText(kBakedBodyGlsl) : "")
      << R"GD(
// ---- Godot's entry points ----
void vertex() {
    glint_p = VERTEX;   // model-local (no world_vertex_coords)
    glint_n = NORMAL;
)GD" << (baked ? "" : "    glint_angles = glintFrameAngles(glint_eye, glint_light);   // per vertex, not per fragment\n") << R"GD(}

// The highlight once, then the switch picks (glintShadeMap: a software rasterizer runs
// both sides of an if on a uniform, so an if with glintShade in one side computed the
// highlight twice).
void fragment() {
    vec3 n = normalize(glint_n);
    if (!FRONT_FACING) n = -n;   // two-sided: hair cards are seen from both sides
)GD" << (baked ? "    vec4 map = glintBakedHighlight(glint_p, n);\n" : "    vec4 map = glintHighlightAngles(glint_p, n, glint_angles);\n")
      << "    ALBEDO = glint_highlight_only ? vec3(map.x, map.y, map.z) : glintShadeMap(glint_p, n, glint_light, map);\n}\n";
    return s.str();
}

std::string materialText(const std::string& shaderFile) {
    return "[gd_resource type=\"ShaderMaterial\" load_steps=2 format=2]\n\n"
           "[ext_resource path=\"res://" + shaderFile + "\" type=\"Shader\" id=1]\n\n"
           "[resource]\nshader = ExtResource( 1 )\nshader_param/glint_highlight_only = false\n";
}

// The MeshInstance's script: the package's data, the per-frame uniforms.
constexpr const char* kHighlightScript = R"GD(# Glint highlight on a MeshInstance (glint export --target godot; docs/engines/godot.md).
# Every frame: the camera and the light in the mesh's local frame, the frame's row of
# glint_params.json ("data") into the shader's data texture; in a baked package (params
# "mode" = "baked") also the frame's six cube faces (frames[i].cube) into glint_cube.
extends MeshInstance

const GlintObj = preload("res://glint_obj.gd")

export(NodePath) var camera_path = NodePath("")   # empty: the viewport's current camera
export(NodePath) var light_path = NodePath("")    # a DirectionalLight or OmniLight; empty: the package's light of the frame
export(NodePath) var animation_player_path = NodePath("")   # set: the time is its current_animation_position
export(float) var fps = 24.0                      # frames per second of the time
export(int) var frame = 0                         # > 0: this frame of glint_params.json; 0: play by time (looping)
export(bool) var highlight_only = false           # the highlight term alone, on black
export(String) var mesh_obj = ""                  # a Wavefront OBJ loaded at run time when the node has no mesh
export(String) var package_dir = "res://"         # where glint_params.json and the masks are
export(bool) var float_masks = true               # glint_masks.f32 (Glint's float masks) when there, else glint_masks.png

var params = {}
var frames = []
var clock = 0.0
var shown_row = -1
var data_image = Image.new()
var data_texture = ImageTexture.new()
var mask_texture = ImageTexture.new()
var glint_material = null
var baked = false            # a baked package: the frame's cube map instead of the direct lookup
var cube = CubeMap.new()     # baked: the shown frame's six faces
var cube_error = ""          # baked: the face file that could not be read, if any

# Glint's face tokens (glTexImage2D's +X -X +Y -Y +Z -Z) as Godot's CubeMap sides
# (Godot 3 uploads SIDE_LEFT .. SIDE_BACK to GL's -X +X -Y +Y -Z +Z, rows as they are).
const CUBE_SIDES = {"px": CubeMap.SIDE_RIGHT, "nx": CubeMap.SIDE_LEFT, "py": CubeMap.SIDE_TOP,
		"ny": CubeMap.SIDE_BOTTOM, "pz": CubeMap.SIDE_BACK, "nz": CubeMap.SIDE_FRONT}

func _ready():
	params = _read_json(package_dir + "glint_params.json")
	frames = params["frames"]
	baked = params.get("mode", "direct") == "baked"
	if mesh == null and mesh_obj != "":
		mesh = GlintObj.load_mesh(mesh_obj)
	glint_material = load(package_dir + "glint_material.tres").duplicate()
	material_override = glint_material
	if baked:
		cube.flags = CubeMap.FLAG_FILTER   # bilinear, no mipmaps (as glint render samples its cube)
	else:
		mask_texture.create_from_image(_load_masks(), 0)   # flags 0: no filter, mipmaps, repeat or sRGB
		glint_material.set_shader_param("glint_masks", mask_texture)
	data_image.create(int(params["data_vec4s"]), 1, false, Image.FORMAT_RGBAF)
	_show_row(row_of(current_frame()))
	data_texture.create_from_image(data_image, 0)
	glint_material.set_shader_param("glint_data", data_texture)
	if baked:
		glint_material.set_shader_param("glint_cube", cube)
	update_uniforms()

func _process(delta):
	clock += delta
	update_uniforms()

# The frame shown now: `frame`, else the time (the AnimationPlayer's or the clock) * fps,
# looping over the exported range.
func current_frame():
	if frame > 0:
		return frame
	var t = clock
	if animation_player_path != NodePath(""):
		var player = get_node(animation_player_path)
		if player != null and player.current_animation != "":
			t = player.current_animation_position
	var first = int(frames[0]["frame"])
	var last = int(frames[frames.size() - 1]["frame"])
	return first + int(floor(t * fps)) % int(max(1, last - first + 1))

# The row of glint_params.json for frame f: the last exported frame at or before f.
func row_of(f):
	var best = 0
	for i in range(frames.size()):
		if int(frames[i]["frame"]) <= f and int(frames[i]["frame"]) >= int(frames[best]["frame"]):
			best = i
	return best

func update_uniforms():
	if glint_material == null:
		return
	var row = row_of(current_frame())
	if row != shown_row:
		_show_row(row)
		data_texture.set_data(data_image)
	var to_local = global_transform.affine_inverse()
	var camera = get_node(camera_path) if camera_path != NodePath("") else get_viewport().get_camera()
	if camera != null:
		glint_material.set_shader_param("glint_eye", to_local.xform(camera.global_transform.origin))
	var light = get_node(light_path) if light_path != NodePath("") else null
	var l = Quat()
	if light is DirectionalLight:
		var d = to_local.basis.xform(-light.global_transform.basis.z)   # it shines along its -Z
		l = Quat(d.x, d.y, d.z, 0.0)
	elif light is OmniLight or light is SpotLight:
		var p = to_local.xform(light.global_transform.origin)
		l = Quat(p.x, p.y, p.z, 1.0)
	else:
		var pl = frames[row]["light"]
		if pl["type"] == "point":
			l = Quat(pl["position"][0], pl["position"][1], pl["position"][2], 1.0)
		else:
			l = Quat(pl["direction"][0], pl["direction"][1], pl["direction"][2], 0.0)
	glint_material.set_shader_param("glint_light", l)
	glint_material.set_shader_param("glint_highlight_only", highlight_only)

func _show_row(row):
	var d = frames[row]["data"]
	data_image.lock()
	for i in range(data_image.get_width()):
		data_image.set_pixel(i, 0, Color(d[4 * i], d[4 * i + 1], d[4 * i + 2], d[4 * i + 3]))
	data_image.unlock()
	if baked:
		_load_cube(row)
	shown_row = row

# Baked: frames[row].cube (six PNGs, in params "cube" "faces" order) into the CubeMap.
func _load_cube(row):
	var names = frames[row]["cube"]
	var tokens = params["cube"]["faces"]
	for k in range(6):
		var path = package_dir + names[k]
		var image = Image.new()
		var f = File.new()
		if f.open(path, File.READ) != OK:
			cube_error = path
			push_error("glint: cannot open " + path + " (frame %d's cube face %s)" % [int(frames[row]["frame"]), tokens[k]])
			continue
		var err = image.load_png_from_buffer(f.get_buffer(f.get_len()))
		f.close()
		if err != OK:
			cube_error = path
			push_error("glint: " + path + " is not a PNG (frame %d's cube face %s)" % [int(frames[row]["frame"]), tokens[k]])
			continue
		if image.get_format() != Image.FORMAT_RGBA8:
			image.convert(Image.FORMAT_RGBA8)
		cube.set_side(CUBE_SIDES[tokens[k]], image)

func _read_json(path):
	var f = File.new()
	if f.open(path, File.READ) != OK:
		push_error("glint: cannot open " + path)
		return {}
	var parsed = JSON.parse(f.get_as_text())
	f.close()
	if parsed.error != OK:
		push_error("glint: %s line %d: %s" % [path, parsed.error_line, parsed.error_string])
		return {}
	return parsed.result

# The mask atlas, row 0 = the file's top row (as texelFetch reads it).
func _load_masks():
	var w = int(params["mask"]["width"])
	var h = int(params["mask"]["height"]) * int(params["layers"].size())
	var image = Image.new()
	var f = File.new()
	if float_masks and f.file_exists(package_dir + "glint_masks.f32") and f.open(package_dir + "glint_masks.f32", File.READ) == OK:
		image.create_from_data(w, h, false, Image.FORMAT_RF, f.get_buffer(f.get_len()))
		f.close()
		return image
	if f.open(package_dir + "glint_masks.png", File.READ) != OK:
		push_error("glint: cannot open " + package_dir + "glint_masks.png")
		return image
	image.load_png_from_buffer(f.get_buffer(f.get_len()))
	f.close()
	return image
)GD";

// A Wavefront OBJ read at run time (no import step): positions, normals, uvs.
constexpr const char* kObjScript = R"GD(# A small Wavefront OBJ reader (glint export --target godot): v, vt, vn and polygon faces
# (fans), into an ArrayMesh with float normals (no compression). OBJ faces are
# counter-clockwise; Godot's front faces are clockwise, so each triangle is reversed.
extends Reference

static func _index(token, count):
	var i = int(token)
	return i - 1 if i > 0 else count + i

static func load_mesh(path):
	var f = File.new()
	if f.open(path, File.READ) != OK:
		push_error("glint: cannot open " + path)
		return null
	var lines = f.get_as_text().split("\n")
	f.close()
	var pos = []
	var nor = []
	var tex = []
	var out_v = PoolVector3Array()
	var out_n = PoolVector3Array()
	var out_t = PoolVector2Array()
	var indices = PoolIntArray()
	var seen = {}
	var smooth = {}   # position index -> summed face normal, for files without vn
	var corners_of = []
	for line in lines:
		var p = line.strip_edges().replace("\t", " ").split(" ", false)
		if p.size() == 0:
			continue
		if p[0] == "v":
			pos.append(Vector3(float(p[1]), float(p[2]), float(p[3])))
		elif p[0] == "vn":
			nor.append(Vector3(float(p[1]), float(p[2]), float(p[3])))
		elif p[0] == "vt":
			tex.append(Vector2(float(p[1]), 1.0 - float(p[2])))
		elif p[0] == "f":
			var corners = []
			for k in range(1, p.size()):
				var token = p[k]
				if not seen.has(token):
					var parts = token.split("/")
					var vi = _index(parts[0], pos.size())
					seen[token] = out_v.size()
					out_v.append(pos[vi])
					out_t.append(tex[_index(parts[1], tex.size())] if parts.size() > 1 and parts[1] != "" else Vector2())
					if parts.size() > 2 and parts[2] != "":
						out_n.append(nor[_index(parts[2], nor.size())])
					else:
						out_n.append(Vector3())
						corners_of.append([seen[token], vi])
				corners.append(seen[token])
			for k in range(1, corners.size() - 1):
				indices.append(corners[0])
				indices.append(corners[k + 1])
				indices.append(corners[k])
	if corners_of.size() > 0:
		# No vn: area-weighted face normals summed per position.
		for t in range(0, indices.size(), 3):
			var a = out_v[indices[t]]
			var fn = (out_v[indices[t + 1]] - a).cross(out_v[indices[t + 2]] - a)   # reversed winding
			for k in range(3):
				var key = out_v[indices[t + k]]
				smooth[key] = smooth.get(key, Vector3()) - fn
		for c in corners_of:
			var s = smooth.get(pos[c[1]], Vector3(0, 0, 1))
			out_n[c[0]] = s.normalized() if s.length() > 0.0 else Vector3(0, 0, 1)
	var arrays = []
	arrays.resize(Mesh.ARRAY_MAX)
	arrays[Mesh.ARRAY_VERTEX] = out_v
	arrays[Mesh.ARRAY_NORMAL] = out_n
	arrays[Mesh.ARRAY_TEX_UV] = out_t
	arrays[Mesh.ARRAY_INDEX] = indices
	var mesh = ArrayMesh.new()
	mesh.add_surface_from_arrays(Mesh.PRIMITIVE_TRIANGLES, arrays, [], 0)   # 0: no compression
	return mesh
)GD";

// The demo's root: camera and light follow the package's shot of the frame shown.
constexpr const char* kDemoScript = R"GD(# The demo scene (glint export --target godot): the hair with the Glint highlight, the
# camera and the light placed from glint_params.json's shot of the frame shown (set
# follow_shot off to move the camera yourself: the ring follows whatever camera renders).
extends Spatial

export(bool) var follow_shot = true

func _process(_delta):
	place_shot()

# Camera and light from the current frame's "camera" and "light" (model-local), through
# the frame's model matrix into the scene.
func place_shot():
	if not follow_shot:
		return
	var hair = $Hair
	if hair.frames.size() == 0:
		return
	var f = hair.frames[hair.row_of(hair.current_frame())]
	var m = f["model_matrix"]
	var model = Transform(Vector3(m[0], m[1], m[2]), Vector3(m[4], m[5], m[6]), Vector3(m[8], m[9], m[10]), Vector3(m[12], m[13], m[14]))
	hair.transform = model
	var c = f["camera"]
	var eye = model.xform(Vector3(c["eye"][0], c["eye"][1], c["eye"][2]))
	var target = model.xform(Vector3(c["target"][0], c["target"][1], c["target"][2]))
	var up = model.basis.xform(Vector3(c["up"][0], c["up"][1], c["up"][2]))
	var forward = target - eye
	if forward.cross(up).length() < 1e-9 * forward.length():
		up = Vector3(0, 0, 1 if forward.y > 0 else -1)
	$Camera.fov = float(c["fov_y_deg"])
	$Camera.look_at_from_position(eye, target, up)
	var l = f["light"]
	if l["type"] == "directional" and has_node("Light"):
		var d = model.basis.xform(Vector3(l["direction"][0], l["direction"][1], l["direction"][2]))
		var at = hair.global_transform.origin
		var side = Vector3(0, 1, 0) if abs(d.normalized().y) < 0.99 else Vector3(1, 0, 0)
		$Light.look_at_from_position(at - d, at, side)
	elif has_node("Light"):
		$Light.translation = model.xform(Vector3(l["position"][0], l["position"][1], l["position"][2]))
)GD";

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

std::string demoScene(const Package& pkg, const std::string& meshFile) {
    const ExportFrame& f = pkg.frames.front();
    const glm::dmat4& m = f.model;
    const auto world = [&](const glm::dvec3& p, double w) { return glm::dvec3(m * glm::dvec4(p, w)); };
    std::ostringstream s;
    s << "[gd_scene load_steps=3 format=2]\n\n"
      << "[ext_resource path=\"res://glint_demo.gd\" type=\"Script\" id=1]\n"
      << "[ext_resource path=\"res://glint_highlight.gd\" type=\"Script\" id=2]\n\n"
      << "[node name=\"GlintDemo\" type=\"Spatial\"]\nscript = ExtResource( 1 )\n\n"
      << "[node name=\"Hair\" type=\"MeshInstance\" parent=\".\"]\n"
      << "transform = " << transformText(glm::dvec3(m[0]), glm::dvec3(m[1]), glm::dvec3(m[2]), glm::dvec3(m[3])) << "\n"
      << "script = ExtResource( 2 )\n"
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
           "[rendering]\n\nenvironment/default_clear_color=Color( 0, 0, 0, 1 )\n";
}

// Glint's float masks (what glint render samples), the atlas's layout: raw little-endian
// float32, row 0 = the top row of glint_masks.png.
std::string floatMasks(const Package& pkg) {
    SceneSpec scene;
    LayerMaskCache cache;
    const std::vector<PreparedLayer> prepared = cache.prepare(pkg.frames.front().sphere, scene, pkg.maskHeight);
    const int w = pkg.maskWidth, h = pkg.maskHeight;
    std::string bytes(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * pkg.layers.size() * 4, '\0');
    for (std::size_t i = 0; i < pkg.layers.size(); ++i) {
        const MaskRaster* mask = nullptr;
        for (const PreparedLayer& p : prepared)
            if (p.layer == pkg.layers[i]) mask = p.mask;
        if (mask == nullptr) throw std::logic_error("godot: a layer's mask is missing");
        for (int j = 0; j < h; ++j) {
            const std::size_t y = i * static_cast<std::size_t>(h) + static_cast<std::size_t>(h - 1 - j);
            for (int c = 0; c < w; ++c) {
                const float v = std::clamp(mask->at(c, j), 0.0f, 1.0f);
                unsigned char b[4];
                std::memcpy(b, &v, 4);   // the machines Glint builds on are little-endian
                std::memcpy(&bytes[(y * static_cast<std::size_t>(w) + static_cast<std::size_t>(c)) * 4], b, 4);
            }
        }
    }
    return bytes;
}

std::string readFile(const fs::path& p) {
    std::ifstream f(p, std::ios::binary);
    if (!f) throw InputError(Diagnostic{p.string(), "mesh", "cannot read the preset's mesh"});
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
}

}  // namespace

void writeGodotFiles(Package& pkg) {
    const bool baked = pkg.options.mode == ExportMode::Baked;
    // Godot 3's CubeMap sides go to GL's faces and its images' rows are uploaded as they
    // are (tested: docs/engines/godot.md, Baked mode), so OpenGL's orientation is Godot's.
    if (baked) writeBakedCubes(pkg, CubeOrientation::OpenGl);
    const std::string shaderFile = baked ? "glint_baked.shader" : "glint_highlight.shader";
    pkg.writeText(shaderFile, shaderSource(pkg, baked));
    pkg.writeText("glint_material.tres", materialText(shaderFile));
    pkg.writeText("glint_highlight.gd", kHighlightScript);
    pkg.writeText("glint_obj.gd", kObjScript);
    if (!baked) pkg.writeText("glint_masks.f32", floatMasks(pkg));
    std::string meshFile;
    const fs::path& mesh = pkg.options.mesh;
    std::string ext = mesh.extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    std::error_code ec;
    // Only a mesh that is where the preset names it (one found through --asset-path is
    // not copied: the demo then asks for a mesh, README.txt says so).
    if (!mesh.empty() && ext == ".obj" && fs::is_regular_file(mesh, ec)) {
        meshFile = mesh.filename().string();
        pkg.writeText(meshFile, readFile(mesh));
    }
    pkg.writeText("glint_demo.gd", kDemoScript);
    pkg.writeText("glint_demo.tscn", demoScene(pkg, meshFile));
    pkg.writeText("project.godot", projectFile(pkg));

    std::ostringstream r;
    const int vec4s = exportDataVec4Count(pkg.layerCount(), pkg.maxOps);
    r << "project.godot\n    A Godot 3 project (3.2 or later, GLES3): `godot3 --path THIS_FOLDER` plays glint_demo.tscn.\n";
    if (baked) {
        r << "glint_baked.shader\n    The baked spatial shader (unshaded, two-sided): the frame's cube map (glint_cube, sRGB\n"
          << "    decoded, bilinear) looked up at the gamma-blended pseudonormal (glintBakedHighlight), on the\n"
          << "    toon diffuse (glintBakedShade); Glint's lookup functions in Godot's shading language.\n"
          << "    Uniforms: glint_cube, glint_data (one row of " << vec4s << " RGBA float texels: a frame's \"data\",\n"
          << "    for O, gamma and the toon colours), glint_light (model-local), glint_highlight_only.\n"
          << "    The camera is baked into the cubes: the picture is right from the exported shot's camera.\n"
          << "cubes/frame_NNNN_{px,nx,py,ny,pz,nz}.png\n    Each frame's cube map (glint_params.json frames[i].cube): RGB the highlight on black,\n"
          << "    sRGB-encoded, A its coverage; OpenGL's faces, which glint_highlight.gd gives Godot's CubeMap\n"
          << "    as px SIDE_RIGHT, nx SIDE_LEFT, py SIDE_TOP, ny SIDE_BOTTOM, pz SIDE_BACK, nz SIDE_FRONT.\n";
    } else {
        r << "glint_highlight.shader\n    The spatial shader (unshaded, two-sided): Glint's per-texel rule and lookup (glintOffset,\n"
          << "    inverseOp, blendLayer, glintSampleMask, glintUv, glintLookupDirection, glintHighlight,\n"
          << "    glintToon, glintShade) in Godot's shading language. Uniforms: glint_masks (the mask atlas,\n"
          << "    texelFetch), glint_data (one row of " << vec4s << " RGBA float texels: a frame's \"data\"), glint_eye\n"
          << "    and glint_light (model-local), glint_highlight_only (the highlight term alone on black).\n";
    }
    r << "glint_material.tres\n    A ShaderMaterial with that shader (toon diffuse + highlight by default).\n"
      << "glint_highlight.gd\n    The MeshInstance's script: loads glint_params.json and " << (baked ? "each frame's cube faces" : "the masks")
      << ", and every frame puts the\n"
      << "    camera position and the light (DirectionalLight direction or OmniLight position) into the\n"
      << "    mesh's local frame and the frame's \"data\" row into glint_data" << (baked ? " and its cube into glint_cube" : "")
      << " (frame: `frame`, or the time\n"
      << "    * fps, or an AnimationPlayer's position), so keyed parameters play as sampled.\n"
      << "glint_obj.gd\n    A small OBJ reader (the mesh is loaded at run time, no import step).\n";
    if (!baked)
        r << "glint_masks.f32\n    The masks as Glint samples them: raw little-endian float32, the layout of glint_masks.png\n"
          << "    (" << pkg.maskWidth << " x " << pkg.maskHeight * pkg.layerCount() << ", row 0 = the top row). The script uses it (float_masks) before the PNG.\n";
    r << "glint_demo.tscn\n    The demo scene: the hair" << (meshFile.empty() ? " (the preset names no OBJ mesh: set Hair's mesh or mesh_obj)" : "")
      << " with the material, a Camera and the light.\n"
      << "glint_demo.gd\n    Places the camera and the light from each frame's \"camera\" and \"light\" (glint_params.json).\n";
    if (!meshFile.empty()) r << meshFile << "\n    The preset's mesh (model-local), as the preset names it.\n";
    pkg.readme = r.str();
}

}  // namespace glint::export_detail
