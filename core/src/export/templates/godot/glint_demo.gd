# The demo scene (glint export --target godot): the hair with the Glint highlight, the
# camera and the light placed from glint_params.json's shot of the frame shown (set
# follow_shot off to move the camera yourself: the ring follows whatever camera renders).
extends Spatial

export(bool) var follow_shot = true

func _process(_delta):
	place_shot()

# Camera and light from the current frame's "camera" and "light" (model-local), through
# the frame's model matrix into the scene.
func place_shot():
	if not follow_shot:
		return
	var hair = $Hair
	if hair.frames.size() == 0:
		return
	var f = hair.frames[hair.row_of(hair.current_frame())]
	var m = f["model_matrix"]
	var model = Transform(Vector3(m[0], m[1], m[2]), Vector3(m[4], m[5], m[6]), Vector3(m[8], m[9], m[10]), Vector3(m[12], m[13], m[14]))
	hair.transform = model
	var c = f["camera"]
	var eye = model.xform(Vector3(c["eye"][0], c["eye"][1], c["eye"][2]))
	var target = model.xform(Vector3(c["target"][0], c["target"][1], c["target"][2]))
	var up = model.basis.xform(Vector3(c["up"][0], c["up"][1], c["up"][2]))
	var forward = target - eye
	if forward.cross(up).length() < 1e-9 * forward.length():
		up = Vector3(0, 0, 1 if forward.y > 0 else -1)
	$Camera.fov = float(c["fov_y_deg"])
	$Camera.look_at_from_position(eye, target, up)
	var l = f["light"]
	if l["type"] == "directional" and has_node("Light"):
		var d = model.basis.xform(Vector3(l["direction"][0], l["direction"][1], l["direction"][2]))
		var at = hair.global_transform.origin
		var side = Vector3(0, 1, 0) if abs(d.normalized().y) < 0.99 else Vector3(1, 0, 0)
		$Light.look_at_from_position(at - d, at, side)
	elif has_node("Light"):
		$Light.translation = model.xform(Vector3(l["position"][0], l["position"][1], l["position"][2]))
