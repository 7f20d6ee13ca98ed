# A small Wavefront OBJ reader (glint export --target godot): v, vt, vn and polygon faces
# (fans), into an ArrayMesh with float normals (no compression). OBJ faces are
# counter-clockwise; Godot's front faces are clockwise, so each triangle is reversed.
extends Reference

static func _index(token, count):
	var i = int(token)
	return i - 1 if i > 0 else count + i

static func load_mesh(path):
	var f = File.new()
	if f.open(path, File.READ) != OK:
		push_error("glint: cannot open " + path)
		return null
	var lines = f.get_as_text().split("\n")
	f.close()
	var pos = []
	var nor = []
	var tex = []
	var out_v = PoolVector3Array()
	var out_n = PoolVector3Array()
	var out_t = PoolVector2Array()
	var indices = PoolIntArray()
	var seen = {}
	var smooth = {}   # position index -> summed face normal, for files without vn
	var corners_of = []
	for line in lines:
		var p = line.strip_edges().replace("\t", " ").split(" ", false)
		if p.size() == 0:
			continue
		if p[0] == "v":
			pos.append(Vector3(float(p[1]), float(p[2]), float(p[3])))
		elif p[0] == "vn":
			nor.append(Vector3(float(p[1]), float(p[2]), float(p[3])))
		elif p[0] == "vt":
			tex.append(Vector2(float(p[1]), 1.0 - float(p[2])))
		elif p[0] == "f":
			var corners = []
			for k in range(1, p.size()):
				var token = p[k]
				if not seen.has(token):
					var parts = token.split("/")
					var vi = _index(parts[0], pos.size())
					seen[token] = out_v.size()
					out_v.append(pos[vi])
					out_t.append(tex[_index(parts[1], tex.size())] if parts.size() > 1 and parts[1] != "" else Vector2())
					if parts.size() > 2 and parts[2] != "":
						out_n.append(nor[_index(parts[2], nor.size())])
					else:
						out_n.append(Vector3())
						corners_of.append([seen[token], vi])
				corners.append(seen[token])
			for k in range(1, corners.size() - 1):
				indices.append(corners[0])
				indices.append(corners[k + 1])
				indices.append(corners[k])
	if corners_of.size() > 0:
		# No vn: area-weighted face normals summed per position.
		for t in range(0, indices.size(), 3):
			var a = out_v[indices[t]]
			var fn = (out_v[indices[t + 1]] - a).cross(out_v[indices[t + 2]] - a)   # reversed winding
			for k in range(3):
				var key = out_v[indices[t + k]]
				smooth[key] = smooth.get(key, Vector3()) - fn
		for c in corners_of:
			var s = smooth.get(pos[c[1]], Vector3(0, 0, 1))
			out_n[c[0]] = s.normalized() if s.length() > 0.0 else Vector3(0, 0, 1)
	var arrays = []
	arrays.resize(Mesh.ARRAY_MAX)
	arrays[Mesh.ARRAY_VERTEX] = out_v
	arrays[Mesh.ARRAY_NORMAL] = out_n
	arrays[Mesh.ARRAY_TEX_UV] = out_t
	arrays[Mesh.ARRAY_INDEX] = indices
	var mesh = ArrayMesh.new()
	mesh.add_surface_from_arrays(Mesh.PRIMITIVE_TRIANGLES, arrays, [], 0)   # 0: no compression
	return mesh
