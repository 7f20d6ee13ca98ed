# Frame time of the exported material against a plain toon material on the same mesh and
# view (docs/engines/godot.md, "Performance"). Not a test: it prints the numbers.
#   cd PACKAGE && cp .../tests/engines/godot/perf.gd . &&
#   xvfb-run -a godot3 --audio-driver Dummy --path . -s res://perf.gd
# Renders the demo scene into a 640x480 viewport, frame 1's shot; each round draws FRAMES
# frames with one material then the other (alternating, ROUNDS times), timed with
# VisualServer.force_draw() and a read-back at the end of each batch. Printed: the mean
# and the fastest batch per material (on a machine shared with other jobs the fastest is
# the steadier number).
# GLINT_PERF_SHADER=FILE (a .shader file, any path) adds a third material, the package's
# with that shader text, to the same alternation: an edited shader against the exported
# one in one run. GLINT_PERF_ROUNDS and GLINT_PERF_FRAMES override ROUNDS and FRAMES.
extends SceneTree

const FRAMES = 20
const ROUNDS = 3
const TOON = """shader_type spatial;
render_mode unshaded, cull_disabled;
uniform vec4 light = vec4(-0.4, -0.6, -0.7, 0.0);
uniform vec3 base = vec3(0.36, 0.24, 0.2);
varying vec3 n_local;
void vertex() { n_local = NORMAL; }
void fragment() {
	vec3 n = normalize(n_local);
	if (!FRONT_FACING) n = -n;
	float k = smoothstep(0.45, 0.55, dot(n, normalize(-light.xyz)));
	ALBEDO = base * mix(vec3(0.55, 0.45, 0.55), vec3(1.0), k);
}
"""

var viewport
var demo
var hair
var started = false
var frames = FRAMES

func _init():
	OS.vsync_enabled = false
	viewport = Viewport.new()
	viewport.size = Vector2(640, 480)
	viewport.msaa = Viewport.MSAA_DISABLED
	viewport.render_target_update_mode = Viewport.UPDATE_ALWAYS
	root.add_child(viewport)
	demo = load("res://glint_demo.tscn").instance()
	hair = demo.get_node("Hair")
	hair.frame = 1
	viewport.add_child(demo)
	if OS.get_environment("GLINT_PERF_FRAMES") != "":
		frames = int(OS.get_environment("GLINT_PERF_FRAMES"))

func batch(material):
	hair.material_override = material
	VisualServer.force_draw()
	viewport.get_texture().get_data()
	var t0 = OS.get_ticks_usec()
	for i in range(frames):
		VisualServer.force_draw()
	viewport.get_texture().get_data()
	return (OS.get_ticks_usec() - t0) / 1000.0 / frames

func _idle(_delta):
	if started:
		return false
	started = true
	var rounds = int(OS.get_environment("GLINT_PERF_ROUNDS")) if OS.get_environment("GLINT_PERF_ROUNDS") != "" else ROUNDS
	var names = ["glint material", "plain toon"]
	var materials = [hair.glint_material, ShaderMaterial.new()]
	materials[1].shader = Shader.new()
	materials[1].shader.code = TOON
	var other = OS.get_environment("GLINT_PERF_SHADER")
	if other != "":
		var f = File.new()
		if f.open(other, File.READ) != OK:
			printerr("perf: cannot open ", other)
			quit(1)
			return false
		var m = hair.glint_material.duplicate()
		m.shader = Shader.new()
		m.shader.code = f.get_as_text()
		f.close()
		names.append(other.get_file())
		materials.append(m)
	var sums = []
	var mins = []
	for k in range(materials.size()):
		sums.append(0.0)
		mins.append(1e30)
	for r in range(rounds):
		for k in range(materials.size()):
			var t = batch(materials[k])
			sums[k] += t
			mins[k] = min(mins[k], t)
	var line = "perf: %s, 640x480, %d triangles, %d rounds x %d frames:" % [VisualServer.get_video_adapter_name(), hair.mesh.get_faces().size() / 3, rounds, frames]
	for k in range(materials.size()):
		line += " %s %.2f ms/frame (fastest %.2f)," % [names[k], sums[k] / rounds, mins[k]]
	line += " ratio to the plain toon %.3f (fastest %.3f)" % [sums[0] / sums[1], mins[0] / mins[1]]
	if materials.size() > 2:
		line += ", %s %.3f (fastest %.3f)" % [names[2], sums[2] / sums[1], mins[2] / mins[1]]
	print(line)
	quit(0)
	return false
