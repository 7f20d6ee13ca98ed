# Glint highlight on a MeshInstance (glint export --target godot; docs/engines/godot.md).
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
