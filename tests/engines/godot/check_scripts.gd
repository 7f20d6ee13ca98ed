# Loads each GDScript named after "--" (res:// paths) with Godot's own parser and prints
# PARSED or FAILED for each; exits 1 when one fails (tests/engines/test_templates.cpp).
#   godot3 --no-window --path PROJECT -s check_scripts.gd -- res://a.gd res://b.gd
extends SceneTree

func _init():
	var args = OS.get_cmdline_args()
	var paths = []
	var seen = false
	for a in args:
		if seen:
			paths.append(a)
		elif a == "--":
			seen = true
	var failed = false
	for p in paths:
		var s = load(p)
		if s == null or not s.can_instance():
			print("FAILED " + p)
			failed = true
		else:
			print("PARSED " + p)
	quit(1 if failed else 0)
