# The viewport the Godot side of the engines tests renders into (render_shots.gd,
# render_matrix.gd, render_character.gd; copied next to them): WIDTH x HEIGHT, no MSAA, HDR
# (the texture reads back as half floats, sRGB-encoded by Godot's own pass), redrawn every
# frame, on black; save_png writes what it shows.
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

# The viewport's picture as an 8-bit PNG at `path`: rows from the top, each value rounded.
static func save_png(viewport, path):
	var image = viewport.get_texture().get_data()
	image.flip_y()   # GL's rows start at the bottom
	image.lock()
	var out = Image.new()
	out.create(image.get_width(), image.get_height(), false, Image.FORMAT_RGBA8)
	out.lock()
	for y in range(image.get_height()):
		for x in range(image.get_width()):
			var c = image.get_pixel(x, y)
			# set_pixel truncates c * 255: put each value half a step up so that it rounds.
			out.set_pixel(x, y, Color(_byte(c.r), _byte(c.g), _byte(c.b), 1.0))
	out.unlock()
	image.unlock()
	return out.save_png(path)

static func _byte(v):
	return (clamp(round(v * 255.0), 0.0, 255.0) + 0.5) / 255.0
