# The Godot side of tests/engines/test_godot.cpp's matrix: run in a fresh project that holds
# the Glint add-on (addons/glint/, copied from an export, its plugin enabled) and the
# highlights of every package of the matrix (addons/glint/highlights/NAME/), as
#   xvfb-run -a godot3 --audio-driver Dummy --path PROJECT -s res://render_matrix.gd
# For each job it adds a GlintHighlight node (a MeshInstance with the add-on's script, as a
# user adds one) on the job's mesh, a light of the shot's kind (make_light) and a camera,
# and for every frame of its table puts the shot on them (apply_shot), the near and far
# planes as glint render sets them, renders the highlight term alone at 320x240 (no MSAA)
# and writes the viewport's texels as they read back: OUT/NAME.NNNN.rgbah, RGBA half floats
# (sRGB-encoded by Godot's own pass), rows from the bottom.
# Environment: GLINT_SHOT_DIR (the output folder), GLINT_MATRIX: jobs "NAME|DATA_DIR|MESH"
# separated by ";" (res:// paths).
extends SceneTree

const ShotViewport = preload("res://shot_viewport.gd")

const WIDTH = 320
const HEIGHT = 240
const SETTLE = 3   # idle frames between setting a frame and reading it back

var viewport
var camera
var jobs = []
var job = -1
var node = null
var light = null
var row = 0
var wait = 0
var out_dir = ""

func _init():
	out_dir = OS.get_environment("GLINT_SHOT_DIR")
	for j in OS.get_environment("GLINT_MATRIX").split(";", false):
		jobs.append(j.split("|"))
	if out_dir == "" or jobs.size() == 0:
		printerr("render_matrix: GLINT_SHOT_DIR and GLINT_MATRIX must be set")
		quit(2)
		return
	viewport = ShotViewport.make(root, WIDTH, HEIGHT)
	camera = Camera.new()
	viewport.add_child(camera)
	camera.current = true
	print("render_matrix: ", jobs.size(), " packages, ", VisualServer.get_video_adapter_name())

# The next job's node, light and first frame; false when there is none.
func start_job():
	if node != null:
		node.queue_free()
		light.queue_free()
	job += 1
	row = 0
	wait = 0
	if job >= jobs.size():
		return false
	node = MeshInstance.new()
	node.set_script(load("res://addons/glint/glint_highlight.gd"))
	node.package_dir = jobs[job][1]
	node.mesh_obj = jobs[job][2]
	node.highlight_only = true
	viewport.add_child(node)   # _ready: the table, the shader, the masks or cubes
	if node.frames.size() == 0:
		printerr("render_matrix: ", jobs[job][1], " gave no frames")
		return false
	light = node.make_light()
	viewport.add_child(light)
	node.camera_path = node.get_path_to(camera)
	node.light_path = node.get_path_to(light)
	return true

# glint render's planes: around the mesh's bounds as its model matrix places them, seen
# from the eye (Renderer::projectionMatrix).
func set_planes():
	var box = node.global_transform.xform(node.get_aabb())
	var centre = box.position + 0.5 * box.size
	var radius = max(0.5 * box.size.length(), 1e-6)
	var d = centre.distance_to(camera.global_transform.origin)
	var far = d + 2.0 * radius
	camera.far = far
	camera.near = max(max(d - 2.0 * radius, far * 1e-3), 1e-6)

func _idle(_delta):
	if out_dir == "":
		return false
	if job < 0 or row >= node.frames.size():
		if not start_job():
			quit(0 if job >= jobs.size() else 1)
			return false
	if wait == 0:
		node.frame = int(node.frames[row]["frame"])
		node.apply_shot(camera, light)
		set_planes()
	wait += 1
	if wait < SETTLE:
		return false
	var image = viewport.get_texture().get_data()
	if image.get_format() != Image.FORMAT_RGBAH or image.get_width() != WIDTH or image.get_height() != HEIGHT:
		printerr("render_matrix: the viewport reads back as format ", image.get_format(), ", not RGBA half floats")
		quit(1)
		return false
	var path = "%s/%s.%04d.rgbah" % [out_dir, jobs[job][0], int(node.frames[row]["frame"])]
	var f = File.new()
	if f.open(path, File.WRITE) != OK:
		printerr("render_matrix: cannot write ", path)
		quit(1)
		return false
	f.store_buffer(image.get_data())
	f.close()
	row += 1
	wait = 0
	return false
