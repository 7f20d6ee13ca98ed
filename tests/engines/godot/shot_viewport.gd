# The viewport the Godot side of the engines tests renders into (render_shots.gd,
# render_matrix.gd; copied next to them): WIDTH x HEIGHT, no MSAA, HDR (the texture reads
# back as half floats, sRGB-encoded by Godot's own pass), redrawn every frame, on black.
extends Reference

static func make(root, width, height):
	var viewport = Viewport.new()
	viewport.size = Vector2(width, height)
	viewport.msaa = Viewport.MSAA_DISABLED
	viewport.hdr = true
	viewport.render_target_update_mode = Viewport.UPDATE_ALWAYS
	viewport.render_target_v_flip = false
	var env = Environment.new()
	env.background_mode = Environment.BG_COLOR
	env.background_color = Color(0, 0, 0)
	viewport.world = World.new()
	viewport.world.environment = env
	root.add_child(viewport)
	return viewport
