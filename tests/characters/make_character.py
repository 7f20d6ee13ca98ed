# Builds the tests' Blender character and exports it (tests/characters/test_characters.cpp,
# docs/characters.md): a body, a face with a "smile" shape key, a hair cap, an armature
# (Hips, Spine, Neck, Head, HairBack) whose Head turns about the up axis over frames 1-24
# and whose HairBack sways, a camera in front of the head and a sun; every mesh skinned to
# the armature by vertex groups. The character faces Blender's -Y (its "Front" view), which
# the glTF exporter's +Y-up conversion makes +Z.
#
#   blender -b --factory-startup --python tests/characters/make_character.py -- OUT.glb [OUT.fbx]
#
# Writes OUT.glb (glTF binary: cameras, punctual lights, skins, shape keys, animation) and,
# when named, OUT.fbx. Debian's glTF exporter needs numpy.bool, which numpy 1.24 removed.
import math
import sys

import bpy
import numpy

if not hasattr(numpy, "bool"):
    numpy.bool = bool

argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
if not argv or not argv[0].endswith(".glb"):
    sys.exit("usage: blender -b --python make_character.py -- OUT.glb [OUT.fbx]")
glb_path = argv[0]
fbx_path = argv[1] if len(argv) > 1 else None

TURN_DEGREES = 60.0   # the head's yaw at frame 12 (a linear key: 0 at 1, 60 at 12, 0 at 24)

bpy.ops.wm.read_factory_settings(use_empty=True)
scene = bpy.context.scene
scene.render.fps = 24
scene.frame_start = 1
scene.frame_end = 24
scene.render.resolution_x = 640
scene.render.resolution_y = 480


def material(name, rgba):
    m = bpy.data.materials.new(name)
    m.use_nodes = True
    m.node_tree.nodes["Principled BSDF"].inputs["Base Color"].default_value = rgba
    return m


# ---- the armature (Blender's frame: Z up, the character looks along -Y) ----
armature_data = bpy.data.armatures.new("Armature")
armature = bpy.data.objects.new("Armature", armature_data)
scene.collection.objects.link(armature)
bpy.context.view_layer.objects.active = armature
bpy.ops.object.mode_set(mode="EDIT")
bones = {}
for name, head, tail, parent in [
    ("Hips", (0, 0, 1.0), (0, 0, 1.2), None),
    ("Spine", (0, 0, 1.2), (0, 0, 1.45), "Hips"),
    ("Neck", (0, 0, 1.45), (0, 0, 1.55), "Spine"),
    ("Head", (0, 0, 1.55), (0, 0, 1.8), "Neck"),
    ("HairBack", (0, 0.08, 1.61), (0, 0.12, 1.5), "Head"),
]:
    b = armature_data.edit_bones.new(name)
    b.head, b.tail = head, tail
    if parent:
        b.parent = bones[parent]
        b.use_connect = b.head == bones[parent].tail
    bones[name] = b
bpy.ops.object.mode_set(mode="OBJECT")


def skinned_mesh(name, build, material_, weights):
    """A mesh object from the operator `build`, named `name` (object and mesh), with vertex
    groups from weights(co) -> {bone: weight}, parented to the armature with a modifier."""
    build()
    obj = bpy.context.object
    obj.name = name
    obj.data.name = name
    obj.data.materials.append(material_)
    groups = {}
    for v in obj.data.vertices:
        co = obj.matrix_world @ v.co
        for bone, w in weights(co).items():
            if w <= 0.0:
                continue
            if bone not in groups:
                groups[bone] = obj.vertex_groups.new(name=bone)
            groups[bone].add([v.index], w, "REPLACE")
    obj.parent = armature
    mod = obj.modifiers.new("Armature", "ARMATURE")
    mod.object = armature
    return obj


body = skinned_mesh(
    "Body",
    lambda: bpy.ops.mesh.primitive_cube_add(size=1.0, location=(0, 0, 1.2), scale=(0.36, 0.22, 0.5)),
    material("Cloth", (0.3, 0.35, 0.6, 1.0)),
    lambda co: {"Hips": 1.0} if co.z < 1.2 else {"Spine": 1.0},
)
def sphere_with_nose():
    """The face: a sphere with a small cone for a nose (so the head's turn shows)."""
    bpy.ops.mesh.primitive_cone_add(vertices=8, radius1=0.018, depth=0.05, location=(0, -0.105, 1.63),
                                    rotation=(math.radians(90.0), 0.0, 0.0))
    nose = bpy.context.object
    bpy.ops.mesh.primitive_uv_sphere_add(segments=24, ring_count=12, radius=0.1, location=(0, 0, 1.65))
    nose.select_set(True)
    bpy.ops.object.join()


face = skinned_mesh(
    "Face",
    sphere_with_nose,
    material("Skin", (0.95, 0.8, 0.7, 1.0)),
    lambda co: {"Head": 1.0},
)
hair = skinned_mesh(
    "Hair",
    lambda: bpy.ops.mesh.primitive_uv_sphere_add(segments=24, ring_count=12, radius=0.115, location=(0, 0, 1.67)),
    material("HairMat", (0.35, 0.2, 0.12, 1.0)),
    lambda co: {"Head": 0.8 if co.y > 0.02 else 1.0, "HairBack": 0.2 if co.y > 0.02 else 0.0},
)
# The hair is a cap: the vertices below 25 degrees under its centre go.
bpy.context.view_layer.objects.active = hair
bpy.ops.object.mode_set(mode="EDIT")
bpy.ops.mesh.select_all(action="DESELECT")
bpy.ops.object.mode_set(mode="OBJECT")
cut = 1.67 - 0.115 * math.sin(math.radians(25.0))
for v in hair.data.vertices:
    v.select = (hair.matrix_world @ v.co).z < cut
bpy.ops.object.mode_set(mode="EDIT")
bpy.ops.mesh.delete(type="VERT")
bpy.ops.object.mode_set(mode="OBJECT")
for obj in (body, face, hair):
    obj.select_set(False)

# The face's shape key: the lower front moves up and forward.
face.shape_key_add(name="Basis")
smile = face.shape_key_add(name="smile")
for i, v in enumerate(face.data.vertices):
    co = v.co
    if co.y < -0.05 and co.z < -0.02:
        smile.data[i].co = (co.x, co.y - 0.008, co.z + 0.012)
for frame, value in [(1, 0.0), (12, 1.0), (24, 0.0)]:
    smile.value = value
    smile.keyframe_insert("value", frame=frame)

# ---- the animation: the head turns about the up axis, the hair sways ----
head = armature.pose.bones["Head"]
head.rotation_mode = "XYZ"
back = armature.pose.bones["HairBack"]
back.rotation_mode = "XYZ"
for frame, yaw, sway in [(1, 0.0, 0.0), (12, TURN_DEGREES, 0.15), (24, 0.0, 0.0)]:
    # The Head bone points up (+Z): its own Y axis is the up axis.
    head.rotation_euler = (0.0, math.radians(yaw), 0.0)
    head.keyframe_insert("rotation_euler", frame=frame)
    back.rotation_euler = (sway, 0.0, 0.0)
    back.keyframe_insert("rotation_euler", frame=frame)
for action in bpy.data.actions:
    for fc in action.fcurves:
        for k in fc.keyframe_points:
            k.interpolation = "LINEAR"

# ---- camera and light ----
camera_data = bpy.data.cameras.new("Camera")
camera_data.lens = 50.0
camera_data.sensor_width = 36.0
camera_data.sensor_fit = "HORIZONTAL"
camera_data.clip_start = 0.05
camera_data.clip_end = 20.0
camera = bpy.data.objects.new("Camera", camera_data)
camera.location = (0.0, -1.3, 1.62)
camera.rotation_euler = (math.radians(90.0), 0.0, 0.0)   # looks along +Y, at the face
scene.collection.objects.link(camera)
scene.camera = camera
sun_data = bpy.data.lights.new("Sun", "SUN")
sun = bpy.data.objects.new("Sun", sun_data)
sun.rotation_euler = (math.radians(60.0), 0.0, 0.0)   # travels down and towards +Y
scene.collection.objects.link(sun)

scene.frame_set(1)
bpy.ops.export_scene.gltf(
    filepath=glb_path,
    export_format="GLB",
    export_cameras=True,
    export_lights=True,
    export_animations=True,
    export_skins=True,
    export_morph=True,
    export_yup=True,
)
if fbx_path:
    bpy.ops.export_scene.fbx(
        filepath=fbx_path,
        object_types={"ARMATURE", "MESH", "CAMERA", "LIGHT"},
        add_leaf_bones=False,
        bake_anim=True,
        apply_unit_scale=True,
        axis_forward="-Z",
        axis_up="Y",
    )
print("make_character: wrote", glb_path, fbx_path or "")
