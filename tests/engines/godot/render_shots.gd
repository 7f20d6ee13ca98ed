# The Godot side of tests/engines/test_godot.cpp: run in an exported package folder as
#   xvfb-run -a godot3 --audio-driver Dummy --path PACKAGE -s res://render_shots.gd
# (the test copies this file into the package). It instances the package's demo scene in a
# 160x120 viewport (no MSAA), and for each frame of glint_params.json puts the camera and
# the light of the frame's shot (the demo's follow_shot) with the near and far planes
# glint render uses (the mesh's bounds), renders the highlight term alone and writes
# shot.NNNN.png: 8-bit sRGB (Godot's own linear -> sRGB pass), rounded, rows from the top.
# Environment: GLINT_SHOT_DIR (where the PNGs go), GLINT_SHOT_MASKS ("png" to use
# glint_masks.png instead of glint_masks.f32), GLINT_SHOT_VIEW ("final": the material's
# default, toon diffuse + highlight, instead of the highlight term alone).
extends SceneTree

const ShotViewport = preload("res://shot_viewport.gd")

const WIDTH = 160
const HEIGHT = 120
const SETTLE = 3   # idle frames between setting a frame and reading it back

var viewport
var demo
var hair
var rows = []
var row = 0
var wait = 0
var out_dir = ""

func _init():
	out_dir = OS.get_environment("GLINT_SHOT_DIR")
	if out_dir == "":
		printerr("render_shots: GLINT_SHOT_DIR is not set")
		quit(2)
		return
	viewport = ShotViewport.make(root, WIDTH, HEIGHT)
	demo = load("res://glint_demo.tscn").instance()
	hair = demo.get_node("Hair")
	if hair == null or hair.get_script() == null or not ("highlight_only" in hair):
		printerr("render_shots: the package's Hair node has no working glint_highlight.gd")
		out_dir = ""
		return
	hair.highlight_only = OS.get_environment("GLINT_SHOT_VIEW") != "final"
	hair.float_masks = OS.get_environment("GLINT_SHOT_MASKS") != "png"
	viewport.add_child(demo)   # runs the scripts' _ready
	for f in hair.frames:
		rows.append(int(f["frame"]))
	print("render_shots: ", rows.size(), " frames, ", VisualServer.get_video_adapter_name())

# glint render's planes: around the mesh's bounds seen from the eye (Renderer::projectionMatrix).
func set_planes():
	var camera = demo.get_node("Camera")
	var box = hair.global_transform.xform(hair.get_aabb())   # the mesh's box as its model matrix places it
	var centre = box.position + 0.5 * box.size
	var radius = max(0.5 * box.size.length(), 1e-6)
	var d = centre.distance_to(camera.global_transform.origin)
	var far = d + 2.0 * radius
	camera.far = far
	camera.near = max(max(d - 2.0 * radius, far * 1e-3), 1e-6)

func _idle(_delta):
	if rows.size() == 0 or out_dir == "":
		printerr("render_shots: nothing to render")
		quit(1)
		return false
	if row >= rows.size():
		quit(0)
		return false
	if wait == 0:
		hair.frame = rows[row]
		demo.place_shot()
		set_planes()
	wait += 1
	if wait < SETTLE:
		return false
	var path = "%s/shot.%04d.png" % [out_dir, rows[row]]
	if ShotViewport.save_png(viewport, path) != OK:
		printerr("render_shots: cannot write ", path)
		quit(1)
		return false
	print("render_shots: ", path)
	row += 1
	wait = 0
	return false
