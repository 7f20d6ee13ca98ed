# The demo scene (glint export --target godot): the mesh with the Glint highlight, the
# camera and the light placed from the frame table's shot of the frame shown (set
# follow_shot off to move the camera yourself: the ring follows whatever camera renders).
extends Spatial

export(bool) var follow_shot = true

func _process(_delta):
	place_shot()

# Camera and light from the current frame's shot (GlintHighlight.apply_shot).
func place_shot():
	if not follow_shot:
		return
	var mesh = $Hair
	if mesh.frames.size() == 0:
		return
	mesh.apply_shot($Camera, $Light if has_node("Light") else null)
