# GlintHighlight: Glint's highlight on a MeshInstance (glint export --target godot; the
# Godot add-on addons/glint/, docs/engines/godot.md). Add it to a scene as the node type
# GlintHighlight (with the plugin enabled) or put this script on a MeshInstance, and point
# `package_dir` at an exported highlight (addons/glint/highlights/NAME/).
# Every frame: the camera and the light in the model frame, the frame's row of the frame
# table (glint_frames.tres: GlintFrames) into the shader's data texture; in a baked package
# also the frame's six cube faces into glint_cube. The model frame is the mesh's local frame,
# or, when the package has a head (glint_params.json "head"), the head bone's frame taken
# from the mesh's Skeleton every frame: M = Skeleton.global_transform *
# get_bone_global_pose(head) * F (docs/engines/godot.md, "On a skinned character").
extends MeshInstance

const GlintObj = preload("glint_obj.gd")

export(String, DIR) var package_dir = ""          # the highlight's folder: glint_frames.tres, the shader, the masks
export(NodePath) var camera_path = NodePath("")   # empty: the viewport's current camera
export(NodePath) var light_path = NodePath("")    # a DirectionalLight or OmniLight; empty: the package's light of the frame
export(NodePath) var animation_player_path = NodePath("")   # set: the time is its current_animation_position
export(float) var fps = 24.0                      # frames per second of the time
export(int) var frame = 0                         # > 0: this frame of the table; 0: play by time (looping)
export(bool) var highlight_only = false           # the highlight term alone, on black
export(String, FILE, "*.obj") var mesh_obj = ""   # a Wavefront OBJ loaded at run time when the node has no mesh
export(bool) var float_masks = true               # glint_masks.f32 (Glint's float masks) when there, else glint_masks.png

var table = null             # the frame table (GlintFrames)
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
var head = {}                # the table's head (joint, front F, bind_world); empty: the model frame is the mesh's
var front = Transform()      # F: the head bone's frame -> the model frame
var bind_front = Transform() # bind_world * F: the model frame at the bind pose, in the file's world
var head_skeleton = null     # the Skeleton the head bone is read from (the mesh's `skeleton`); null: none
var head_bone = -1           # the head's bone index in it
var head_error = ""          # why the head could not be followed, if it could not

# Glint's face tokens (glTexImage2D's +X -X +Y -Y +Z -Z) as Godot's CubeMap sides
# (Godot 3 uploads SIDE_LEFT .. SIDE_BACK to GL's -X +X -Y +Y -Z +Z, rows as they are).
const CUBE_SIDES = {"px": CubeMap.SIDE_RIGHT, "nx": CubeMap.SIDE_LEFT, "py": CubeMap.SIDE_TOP,
		"ny": CubeMap.SIDE_BOTTOM, "pz": CubeMap.SIDE_BACK, "nz": CubeMap.SIDE_FRONT}

func _ready():
	if not package_dir.ends_with("/"):
		package_dir += "/"
	table = load(package_dir + "glint_frames.tres")
	if table == null or not ("frames" in table):
		push_error("glint: " + package_dir + "glint_frames.tres is not a Glint frame table")
		return
	frames = table.frames
	baked = table.mode == "baked"
	if mesh == null and mesh_obj != "":
		mesh = GlintObj.load_mesh(mesh_obj)
	_find_head()
	glint_material = ShaderMaterial.new()
	glint_material.shader = load(package_dir + table.shader)
	material_override = glint_material
	if baked:
		cube.flags = CubeMap.FLAG_FILTER   # bilinear, no mipmaps, no sRGB (as glint render samples its cube)
	else:
		mask_texture.create_from_image(_load_masks(), 0)   # flags 0: no filter, mipmaps, repeat or sRGB
		glint_material.set_shader_param("glint_masks", mask_texture)
	data_image.create(int(table.data_vec4s), 1, false, Image.FORMAT_RGBAF)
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

# The row of the table for frame f: the last exported frame at or before f.
func row_of(f):
	var best = 0
	for i in range(frames.size()):
		if int(frames[i]["frame"]) <= f and int(frames[i]["frame"]) >= int(frames[best]["frame"]):
			best = i
	return best

# A column-major 4x4 (glint_params.json) as a Transform (its last row is 0 0 0 1).
static func matrix_transform(m):
	return Transform(Vector3(m[0], m[1], m[2]), Vector3(m[4], m[5], m[6]), Vector3(m[8], m[9], m[10]), Vector3(m[12], m[13], m[14]))

# A bone name as a key that survives importers' renaming (Godot 3.2's glTF importer writes
# "HairBack" as "hair_back"): lower case, letters and digits only.
static func bone_key(name):
	var key = ""
	for c in name.to_lower():
		if (c >= "a" and c <= "z") or (c >= "0" and c <= "9"):
			key += c
	return key

# The bone of `skeleton` that is the joint `joint`: the bone of that name, else the one bone
# whose bone_key is the joint's; -1 when there is none (or several).
static func find_head_bone(skeleton, joint):
	var exact = skeleton.find_bone(joint)
	if exact >= 0:
		return exact
	var found = -1
	for b in range(skeleton.get_bone_count()):
		if bone_key(skeleton.get_bone_name(b)) == bone_key(joint):
			if found >= 0:
				return -1
			found = b
	return found

# The package's head (glint_frames.tres "head"), when it has one: the Skeleton of this mesh
# (its `skeleton` path) and the head bone in it. A mesh with no Skeleton (the demo's OBJ,
# the bind pose) is carried rigidly by the table's head transform instead (apply_shot).
func _find_head():
	head = table.head if "head" in table and table.head != null else {}
	if head.empty():
		return
	front = matrix_transform(head["front"])
	bind_front = matrix_transform(head["bind_world"]) * front
	var s = get_node_or_null(skeleton) if skeleton != NodePath("") else null
	if not (s is Skeleton):
		if skin != null:   # skinned, but to nothing this node can find
			head_error = "glint: " + str(get_path()) + " is skinned but its skeleton " + str(skeleton) + " is not a Skeleton: the highlight cannot follow the head joint \"" + head["joint"] + "\""
			push_error(head_error)
		return
	head_skeleton = s
	head_bone = find_head_bone(s, head["joint"])
	if head_bone < 0:
		var names = []
		for b in range(s.get_bone_count()):
			names.append(s.get_bone_name(b))
		head_error = "glint: the package's head joint \"" + head["joint"] + "\" (" + package_dir + "glint_frames.tres) is not a bone of " + str(s.get_path()) + " (its bones: " + PoolStringArray(names).join(", ") + ")"
		push_error(head_error)

# The model frame in the world: the mesh's global transform without a head; with one, the
# head bone's world transform now (the engine's skeleton, as the animation has posed it)
# times F, or, on a mesh with no Skeleton, this node's transform times bind_world * F.
func model_frame():
	if head.empty():
		return global_transform
	if head_skeleton != null and head_bone >= 0:
		return head_skeleton.global_transform * head_skeleton.get_bone_global_pose(head_bone) * front
	return global_transform * bind_front

# THE PER-FRAME INPUTS of the shader, in one place: the camera position and the light in
# the model frame (the inverse of model_frame(): without a head this mesh's global
# transform, the model matrix and any transform above it; docs/conventions.md, "The model
# transform"). The light is (position, 1) for an OmniLight or SpotLight, (the direction it
# travels, its -Z, 0) for a DirectionalLight, or the table's light of the frame
# (model-local) when none is given.
# Returns [eye (Vector3), light (Quat as a vec4), the model frame in the world (Transform;
# the shader takes the skinned positions and normals into it only with a head:
# glint_from_world)].
func frame_inputs(row):
	var model = model_frame()
	var to_local = model.affine_inverse()
	var camera = get_node(camera_path) if camera_path != NodePath("") else get_viewport().get_camera()
	var eye = Vector3(0, 0, 5)
	if camera != null:
		eye = to_local.xform(camera.global_transform.origin)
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
	return [eye, l, model]

func update_uniforms():
	if glint_material == null:
		return
	var row = row_of(current_frame())
	if row != shown_row:
		_show_row(row)
		data_texture.set_data(data_image)
	var inputs = frame_inputs(row)
	glint_material.set_shader_param("glint_eye", inputs[0])
	glint_material.set_shader_param("glint_light", inputs[1])
	glint_material.set_shader_param("glint_from_world", not head.empty())
	glint_material.set_shader_param("glint_head_x", inputs[2].basis.x)
	glint_material.set_shader_param("glint_head_y", inputs[2].basis.y)
	glint_material.set_shader_param("glint_head_z", inputs[2].basis.z)
	glint_material.set_shader_param("glint_head_t", inputs[2].origin)
	glint_material.set_shader_param("glint_highlight_only", highlight_only)

# A light of the kind the package's shot has (an OmniLight for a point light, else a
# DirectionalLight), for a scene that has none yet.
func make_light():
	if frames.size() > 0 and frames[0]["light"]["type"] == "point":
		return OmniLight.new()
	return DirectionalLight.new()

# The exported shot of the shown frame on this mesh, `camera` and `light`: the camera and
# the light are put at their model-local places in the frame's model matrix (model-local ->
# world). Without a head this node's transform becomes that matrix (a non-uniform scale
# stretches the mesh). With a head and a Skeleton the mesh is left where the skeleton puts it
# (the matrix is in the file's world: the character's scene placed as imported, its
# animation at the frame's time); with a head and no Skeleton (the demo's bind-pose OBJ) the
# mesh is carried rigidly to the matrix (model * (bind_world * F)^-1). The light must be of
# the shot's kind (make_light). Near and far are left as they are.
func apply_shot(camera, light):
	if frames.size() == 0:
		return
	var f = frames[row_of(current_frame())]
	var model = matrix_transform(f["model_matrix"])
	if head.empty() or head_skeleton == null:
		var place = model if head.empty() else model * bind_front.affine_inverse()
		var parent = get_parent() as Spatial
		transform = parent.global_transform.affine_inverse() * place if parent != null else place
	var c = f["camera"]
	var eye = model.xform(Vector3(c["eye"][0], c["eye"][1], c["eye"][2]))
	var target = model.xform(Vector3(c["target"][0], c["target"][1], c["target"][2]))
	var up = model.basis.xform(Vector3(c["up"][0], c["up"][1], c["up"][2]))
	var forward = target - eye
	if forward.cross(up).length() < 1e-9 * forward.length():
		up = Vector3(0, 0, 1 if forward.y > 0 else -1)
	if camera != null:
		camera.fov = float(c["fov_y_deg"])
		camera.look_at_from_position(eye, target, up)
	if light == null:
		return
	var l = f["light"]
	if l["type"] == "directional":
		if not (light is DirectionalLight):
			push_error("glint: frame %d's light is directional: give apply_shot a DirectionalLight (make_light)" % int(f["frame"]))
			return
		var d = model.basis.xform(Vector3(l["direction"][0], l["direction"][1], l["direction"][2]))
		var at = model.origin
		var side = Vector3(0, 1, 0) if abs(d.normalized().y) < 0.99 else Vector3(1, 0, 0)
		light.look_at_from_position(at - d, at, side)
	else:
		if light is DirectionalLight:
			push_error("glint: frame %d's light is a point light: give apply_shot an OmniLight (make_light)" % int(f["frame"]))
			return
		light.global_transform.origin = model.xform(Vector3(l["position"][0], l["position"][1], l["position"][2]))

func _show_row(row):
	var d = frames[row]["data"]
	data_image.lock()
	for i in range(data_image.get_width()):
		data_image.set_pixel(i, 0, Color(d[4 * i], d[4 * i + 1], d[4 * i + 2], d[4 * i + 3]))
	data_image.unlock()
	if baked:
		_load_cube(row)
	shown_row = row

# Baked: frames[row].cube (six files, in the table's cube "faces" order: RGBA half floats,
# one zlib stream each) into the CubeMap.
func _load_cube(row):
	var names = frames[row]["cube"]
	var tokens = table.cube["faces"]
	var n = int(table.cube["size"])
	for k in range(6):
		var path = package_dir + names[k]
		var f = File.new()
		if f.open(path, File.READ) != OK:
			cube_error = path
			push_error("glint: cannot open " + path + " (frame %d's cube face %s)" % [int(frames[row]["frame"]), tokens[k]])
			continue
		var raw = f.get_buffer(f.get_len()).decompress(int(table.cube["bytes"]), File.COMPRESSION_DEFLATE)
		f.close()
		if raw.size() != n * n * 8:
			cube_error = path
			push_error("glint: " + path + " does not hold %dx%d RGBA half floats (frame %d's cube face %s)" % [n, n, int(frames[row]["frame"]), tokens[k]])
			continue
		var image = Image.new()
		image.create_from_data(n, n, false, Image.FORMAT_RGBAH, raw)
		cube.set_side(CUBE_SIDES[tokens[k]], image)

# The mask atlas, row 0 = the file's top row (as texelFetch reads it).
func _load_masks():
	var w = int(table.mask["width"])
	var h = int(table.mask["rows"]) * int(table.layers)
	var image = Image.new()
	var f = File.new()
	var floats = package_dir + "glint_masks.f32"
	if float_masks and f.file_exists(floats) and f.open(floats, File.READ) == OK:
		image.create_from_data(w, h, false, Image.FORMAT_RF, f.get_buffer(f.get_len()))
		f.close()
		return image
	# Godot 3 reads PNGs at 8 bits: the soft edges lose precision (docs/engines/godot.md).
	if f.open(package_dir + "glint_masks.png", File.READ) != OK:
		push_error("glint: cannot open " + package_dir + "glint_masks.png")
		return image
	image.load_png_from_buffer(f.get_buffer(f.get_len()))
	f.close()
	return image
