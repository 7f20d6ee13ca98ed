# The Godot side of tests/characters/test_character_godot.cpp: the head shot
# (tests/characters/character_kit.hpp) on the tests' Blender character, imported by Godot's
# own glTF importer (the editor, once, before this runs). Run in a project that holds
# res://kit.glb (imported), the add-on res://addons/glint/ and the exported highlights:
#   xvfb-run -a godot3 --audio-driver Dummy --path PROJECT -s res://render_character.gd
# (the test copies this file and shot_viewport.gd into the project). For each run of
# GLINT_CHARACTER_RUNS ("PACKAGE_DIR|OUT_DIR|STEM[|moved]", ";" between runs) it instances the
# character (moved: the whole character, and the shot with it, turned and moved by PLACE, so
# that only a package reading the engine's own skeleton draws the same picture), puts the add-on's script (glint_highlight.gd, highlight_only) on the Hair mesh
# and black unshaded on every other mesh, and at each frame of GLINT_CHARACTER_FRAMES
# ("1,6,9,12") seeks the character's animation to the frame's time (frame / fps), puts the
# camera and a DirectionalLight at the package's shot (GlintHighlight.apply_shot) and writes
# OUT_DIR/STEM.NNNN.png: 256x192, 8-bit sRGB (Godot's own pass), rounded, rows from the top.
# It prints, for the test to check, how far the engine's head frame is from the package's:
#   render_character: bind DIFF       (the head bone's rest in the world against bind_world)
#   render_character: frame F model DIFF  (the engine's M against the frame's model_matrix,
#                                          PLACE * model_matrix when moved)
extends SceneTree

const ShotViewport = preload("res://shot_viewport.gd")
const GlintHighlight = preload("res://addons/glint/glint_highlight.gd")

const WIDTH = 256
const HEIGHT = 192
const SETTLE = 3   # idle frames between setting a frame and reading it back
# A rigid placement of the character for the "moved" runs: 35 degrees about Y, moved.
var PLACE = Transform(Basis(Vector3(0, 1, 0), deg2rad(35.0)), Vector3(0.3, -0.2, 0.5))

var viewport
var runs = []        # [package_dir, out_dir, stem]
var frame_list = []
var run = -1
var row = 0
var wait = 0
var character = null
var hair = null
var player = null
var animation = ""
var camera = null
var light = null
var failed = false

func _init():
	for r in OS.get_environment("GLINT_CHARACTER_RUNS").split(";", false):
		var parts = r.split("|")
		if parts.size() != 3 and not (parts.size() == 4 and parts[3] == "moved"):
			printerr("render_character: a run is PACKAGE_DIR|OUT_DIR|STEM[|moved], not ", r)
			failed = true
			return
		runs.append(parts)
	for f in OS.get_environment("GLINT_CHARACTER_FRAMES").split(",", false):
		frame_list.append(int(f))
	if runs.size() == 0 or frame_list.size() == 0:
		printerr("render_character: GLINT_CHARACTER_RUNS and GLINT_CHARACTER_FRAMES must be set")
		failed = true
		return
	viewport = ShotViewport.make(root, WIDTH, HEIGHT)
	print("render_character: ", runs.size(), " runs, ", VisualServer.get_video_adapter_name())

func _meshes(node, out):
	if node is MeshInstance:
		out.append(node)
	for c in node.get_children():
		_meshes(c, out)
	return out

# The animation that moves the head bone (Godot names it after the glTF animation).
func _head_animation():
	var skeleton = hair.head_skeleton
	if player == null or skeleton == null or hair.head_bone < 0:
		return ""
	var bone = skeleton.get_bone_name(hair.head_bone)
	for name in player.get_animation_list():
		var a = player.get_animation(name)
		for t in range(a.get_track_count()):
			if str(a.track_get_path(t)).ends_with(":" + bone):
				return name
	return ""

# The next run: a fresh instance of the character with that package on its hair.
func _start_run():
	for n in [character, camera, light]:
		if n != null:
			n.queue_free()
	run += 1
	row = 0
	wait = 0
	if run >= runs.size():
		return false
	character = load("res://kit.glb").instance()
	hair = null
	var black = SpatialMaterial.new()
	black.flags_unshaded = true
	black.albedo_color = Color(0, 0, 0)
	for m in _meshes(character, []):
		if m.name == "Hair":
			hair = m
		else:
			m.material_override = black
	if hair == null:
		printerr("render_character: the character has no Hair mesh")
		return false
	if _moved():
		character.transform = PLACE
	hair.set_script(GlintHighlight)
	hair.package_dir = runs[run][0]
	hair.highlight_only = true
	viewport.add_child(character)   # the scripts' _ready
	if hair.frames.size() == 0:
		printerr("render_character: ", runs[run][0], " is not a Glint package")
		return false
	player = character.find_node("AnimationPlayer", true, false)
	for c in character.get_children():
		if c is Camera or c is Light:
			c.visible = false
	camera = Camera.new()
	light = hair.make_light()
	viewport.add_child(camera)
	viewport.add_child(light)
	camera.current = true
	animation = _head_animation()
	if player != null and animation == "" and not hair.head.empty():
		printerr("render_character: no animation moves the head bone")
		return false
	if player != null and animation == "":
		animation = "ArmatureAction"   # the package without a head: the file's armature animation
	if player != null:
		player.assigned_animation = animation
	if not hair.head.empty() and hair.head_skeleton != null and hair.head_bone >= 0:
		var s = hair.head_skeleton
		var rest = s.global_transform * _global_rest(s, hair.head_bone)
		var bind = hair.matrix_transform(hair.head["bind_world"])
		print("render_character: bind ", _difference(rest, PLACE * bind if _moved() else bind))
	print("render_character: ", runs[run][0], " animation ", animation)
	return true

func _moved():
	return runs[run].size() == 4

# A bone's rest in its skeleton's frame (Godot 3.2 has no get_bone_global_rest).
func _global_rest(skeleton, bone):
	var t = Transform()
	while bone >= 0:
		t = skeleton.get_bone_rest(bone) * t
		bone = skeleton.get_bone_parent(bone)
	return t

# The largest difference of two transforms' 12 numbers.
func _difference(a, b):
	var d = 0.0
	for v in [a.basis.x - b.basis.x, a.basis.y - b.basis.y, a.basis.z - b.basis.z, a.origin - b.origin]:
		d = max(d, max(abs(v.x), max(abs(v.y), abs(v.z))))
	return d

# glint render's planes: around the drawn meshes' bounds seen from the eye.
func _set_planes():
	var box = null
	for m in _meshes(character, []):
		var b = m.global_transform.xform(m.get_aabb())
		box = b if box == null else box.merge(b)
	var centre = box.position + 0.5 * box.size
	var radius = max(0.5 * box.size.length(), 1e-6)
	var d = centre.distance_to(camera.global_transform.origin)
	camera.far = d + 2.0 * radius
	camera.near = max(max(d - 2.0 * radius, camera.far * 1e-3), 1e-6)

func _idle(_delta):
	if failed:
		quit(1)
		return false
	if character == null or row >= frame_list.size():
		if not _start_run():
			quit(1 if run < runs.size() else 0)
			return false
	var f = frame_list[row]
	if wait == 0:
		hair.frame = f
		if player != null:
			player.seek(f / hair.fps, true)
		hair.apply_shot(camera, light)   # in the file's world
		if _moved():
			camera.global_transform = PLACE * camera.global_transform
			light.global_transform = PLACE * light.global_transform
		_set_planes()
	wait += 1
	if wait < SETTLE:
		return false
	if not hair.head.empty():
		var m = hair.matrix_transform(hair.frames[hair.row_of(f)]["model_matrix"])
		print("render_character: frame ", f, " model ", _difference(hair.model_frame(), PLACE * m if _moved() else m))
	var path = "%s/%s.%04d.png" % [runs[run][1], runs[run][2], f]
	if ShotViewport.save_png(viewport, path) != OK:
		printerr("render_character: cannot write ", path)
		quit(1)
		return false
	print("render_character: ", path)
	row += 1
	wait = 0
	return false
