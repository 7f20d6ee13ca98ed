# Frame time of the exported material against a plain toon material on the same mesh and
# view (docs/engines/godot.md, "Performance"). Not a test: it prints the numbers.
#   cd PACKAGE && cp .../tests/engines/godot/perf.gd . &&
#   xvfb-run -a godot3 --audio-driver Dummy --path . -s res://perf.gd
# Renders the demo scene into a 640x480 viewport, frame 1's shot; each round draws FRAMES
# frames with one material then the other (alternating, ROUNDS times), timed with
# VisualServer.force_draw() and a read-back at the end of each batch.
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

func batch(material):
	hair.material_override = material
	VisualServer.force_draw()
	viewport.get_texture().get_data()
	var t0 = OS.get_ticks_usec()
	for i in range(FRAMES):
		VisualServer.force_draw()
	viewport.get_texture().get_data()
	return (OS.get_ticks_usec() - t0) / 1000.0 / FRAMES

func _idle(_delta):
	if started:
		return false
	started = true
	var glint = hair.glint_material
	var toon = ShaderMaterial.new()
	toon.shader = Shader.new()
	toon.shader.code = TOON
	var tg = 0.0
	var tt = 0.0
	for r in range(ROUNDS):
		tg += batch(glint)
		tt += batch(toon)
	tg /= ROUNDS
	tt /= ROUNDS
	print("perf: %s, 640x480, %d triangles: glint material %.2f ms/frame, plain toon %.2f ms/frame, ratio %.3f" % [VisualServer.get_video_adapter_name(), hair.mesh.get_faces().size() / 3, tg, tt, tg / tt])
	quit(0)
	return false
