# Glint Highlight: a Blender add-on that puts a Glint package (glint export --target blender)
# or a Glint preset onto the selected object's material (docs/engines/blender.md, "The
# add-on"). Edit > Preferences > Add-ons > Install..., pick glint_blender_addon.zip, enable
# "Material: Glint Highlight"; then Properties > Material > Glint Highlight.
import importlib.util
import json
import os
import subprocess
import tempfile

import bpy
from bpy.props import BoolProperty, CollectionProperty, IntProperty, StringProperty

bl_info = {
    "name": "Glint Highlight",
    "author": "Glint",
    "version": (1, 0, 0),
    "blender": (3, 4, 0),
    "location": "Properties > Material > Glint Highlight",
    "description": "Glint's stylized anime highlight on a mesh, from a glint export package or a Glint preset",
    "category": "Material",
}

ADDON = __name__


def _prefs(context):
    return context.preferences.addons[ADDON].preferences


class GlintPreferences(bpy.types.AddonPreferences):
    bl_idname = ADDON
    glint_executable: StringProperty(
        name="glint executable", subtype='FILE_PATH', default="glint",
        description="The glint command line program (a name on PATH or a path): exports presets to packages")
    export_folder: StringProperty(
        name="Export folder", subtype='DIR_PATH', default="",
        description="Where a preset's package is written (empty: a temporary folder)")

    def draw(self, context):
        self.layout.prop(self, "glint_executable")
        self.layout.prop(self, "export_folder")


class GlintFrameItem(bpy.types.PropertyGroup):
    frame: IntProperty(name="Frame")
    eye: StringProperty(name="Camera")
    light: StringProperty(name="Light")


def _vec(v):
    return "(%s)" % ", ".join("%.3g" % x for x in v)


def _resolve(context, path):
    """The package folder for `path`: a package folder, a file in one (glint_blender.py,
    glint_params.json), or a Glint preset (exported with the glint executable first).
    Returns (folder, the preset it came from or "")."""
    path = bpy.path.abspath(path)
    if os.path.isdir(path):
        folder = path
    elif os.path.basename(path) in ("glint_blender.py", "glint_params.json"):
        folder = os.path.dirname(path)
    elif path.lower().endswith(".json") and os.path.isfile(path):
        return _export_preset(context, path), path
    else:
        raise RuntimeError("%s: not a Glint package folder, glint_blender.py, glint_params.json or preset" % path)
    if not os.path.isfile(os.path.join(folder, "glint_blender.py")):
        raise RuntimeError("%s: no glint_blender.py here (export the preset with glint export --target blender)" % folder)
    return folder, ""


def _export_preset(context, preset):
    """glint export PRESET --target blender over the preset's frame range."""
    prefs = _prefs(context)
    with open(preset, "r", encoding="utf-8") as f:
        try:
            doc = json.load(f)
        except ValueError as e:
            raise RuntimeError("%s: not JSON (%s)" % (preset, e))
    if doc.get("format") != "glint-preset":
        raise RuntimeError("%s: not a Glint preset (format is %r)" % (preset, doc.get("format")))
    first, last = doc.get("frame_range", [doc.get("frame", 1), doc.get("frame", 1)])
    stem = os.path.splitext(os.path.basename(preset))[0]
    base = bpy.path.abspath(prefs.export_folder) if prefs.export_folder else tempfile.gettempdir()
    out = os.path.join(base, "glint_" + stem + "_blender")
    cmd = [bpy.path.abspath(prefs.glint_executable) if os.sep in prefs.glint_executable else prefs.glint_executable,
           "export", preset, "--target", "blender", "--out", out, "--frames", "%d-%d" % (first, last), "--force", "-q"]
    try:
        done = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    except OSError as e:
        raise RuntimeError("cannot run %s (%s): set the glint executable in the add-on's preferences" % (cmd[0], e))
    if done.returncode != 0:
        raise RuntimeError(done.stdout.decode("utf-8", "replace").strip() or "glint export failed (exit %d)" % done.returncode)
    return out


def load_package_module(folder):
    """The package's glint_blender.py as a module of its own (its data and its node builder)."""
    path = os.path.join(folder, "glint_blender.py")
    spec = importlib.util.spec_from_file_location("glint_package_%x" % (hash(os.path.abspath(path)) & 0xffffffff), path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def apply_package(context, obj, path, setup_shot=False, highlight_only=False):
    """The package at `path` (folder, file in it, or preset) onto `obj`'s material: the
    node group and material built by the package's script, the Eye and Light inputs driven
    by the scene camera and the first light (or, with setup_shot, the package's own camera
    and light keyed per frame). Fills the object's frame table. Returns the module."""
    folder, preset = _resolve(context, path)
    mod = load_package_module(folder)
    scene = context.scene
    if setup_shot:
        # A camera and a light made by an earlier load of this mesh's shot go first.
        for name in (obj.glint_shot_camera, obj.glint_shot_light):
            old = bpy.data.objects.get(name) if name else None
            if old is not None:
                bpy.data.objects.remove(old, do_unlink=True)
        _, camera, light, mat = mod.setup_shot(obj=obj, highlight_only=highlight_only)
        obj.glint_shot_camera, obj.glint_shot_light = camera.name, light.name
    else:
        mod.store_normals(obj.data)   # the mesh's normals as the group reads them (object space)
        mat = mod.build_material(highlight_only)
        lights = [o for o in scene.objects if o.type == 'LIGHT']
        if scene.camera is None or not lights:
            raise RuntimeError("the scene has no camera or no light to drive the highlight (or load with 'Set up the shot')")
        obj.data.materials.clear()
        obj.data.materials.append(mat)
        mod.connect(mat.node_tree.nodes[mod.GROUP_NAME], scene.camera, lights[0])
    obj.glint_package = preset or folder
    obj.glint_setup_shot = setup_shot
    obj.glint_highlight_only = highlight_only
    obj.glint_frames.clear()
    for f in mod.GLINT["frames"]:
        item = obj.glint_frames.add()
        item.frame = f["frame"]
        item.eye = _vec(f["camera"]["eye"])
        light = f["light"]
        item.light = ("point " + _vec(light["position"])) if light["type"] == "point" else ("sun " + _vec(light["direction"]))
    return mod


class GLINT_OT_load_package(bpy.types.Operator):
    """Load a Glint package (or a preset, exported with the glint executable) onto the active mesh"""
    bl_idname = "glint.load_package"
    bl_label = "Load Glint Package"
    bl_options = {'REGISTER', 'UNDO'}
    filepath: StringProperty(subtype='FILE_PATH', description="A package folder, its glint_params.json, or a Glint preset")
    setup_shot: BoolProperty(name="Set up the shot", default=False,
                             description="Key the package's camera, light and model matrix per frame")
    highlight_only: BoolProperty(name="Highlight only", default=False)

    @classmethod
    def poll(cls, context):
        return context.active_object is not None and context.active_object.type == 'MESH'

    def invoke(self, context, event):
        context.window_manager.fileselect_add(self)
        return {'RUNNING_MODAL'}

    def execute(self, context):
        try:
            apply_package(context, context.active_object, self.filepath, self.setup_shot, self.highlight_only)
        except (RuntimeError, OSError, ValueError, KeyError) as e:
            self.report({'ERROR'}, "Glint: %s" % e)
            return {'CANCELLED'}
        return {'FINISHED'}


class GLINT_OT_reload_package(bpy.types.Operator):
    """Read the active mesh's Glint package again (a preset is exported again)"""
    bl_idname = "glint.reload_package"
    bl_label = "Reload"
    bl_options = {'REGISTER', 'UNDO'}

    @classmethod
    def poll(cls, context):
        o = context.active_object
        return o is not None and o.type == 'MESH' and bool(o.glint_package)

    def execute(self, context):
        o = context.active_object
        try:
            apply_package(context, o, o.glint_package, o.glint_setup_shot, o.glint_highlight_only)
        except (RuntimeError, OSError, ValueError, KeyError) as e:
            self.report({'ERROR'}, "Glint: %s" % e)
            return {'CANCELLED'}
        return {'FINISHED'}


class GLINT_UL_frames(bpy.types.UIList):
    def draw_item(self, context, layout, data, item, icon, active_data, active_propname, index):
        row = layout.row()
        row.label(text=str(item.frame))
        row.label(text=item.eye)
        row.label(text=item.light)


class GLINT_PT_material(bpy.types.Panel):
    bl_label = "Glint Highlight"
    bl_space_type = 'PROPERTIES'
    bl_region_type = 'WINDOW'
    bl_context = "material"

    @classmethod
    def poll(cls, context):
        return context.active_object is not None and context.active_object.type == 'MESH'

    def draw(self, context):
        o = context.active_object
        col = self.layout.column()
        col.operator(GLINT_OT_load_package.bl_idname, icon='FILE_FOLDER')
        if o.glint_package:
            col.label(text=o.glint_package)
            col.operator(GLINT_OT_reload_package.bl_idname, icon='FILE_REFRESH')
            mat = o.active_material
            node = mat.node_tree.nodes.get("Glint Highlight") if mat and mat.node_tree else None
            if node is not None:
                col.prop(node.inputs["Highlight Only"], "default_value", text="Highlight only")
            col.label(text="Frames (camera eye, light; model-local):")
            col.template_list("GLINT_UL_frames", "", o, "glint_frames", o, "glint_frame_index", rows=4)


CLASSES = (GlintPreferences, GlintFrameItem, GLINT_OT_load_package, GLINT_OT_reload_package, GLINT_UL_frames,
           GLINT_PT_material)


def register():
    for c in CLASSES:
        bpy.utils.register_class(c)
    bpy.types.Object.glint_package = StringProperty(name="Glint package", subtype='FILE_PATH')
    bpy.types.Object.glint_setup_shot = BoolProperty(name="Glint: the package's shot", default=False)
    bpy.types.Object.glint_highlight_only = BoolProperty(name="Glint: highlight only", default=False)
    bpy.types.Object.glint_shot_camera = StringProperty(name="Glint: the shot's camera")
    bpy.types.Object.glint_shot_light = StringProperty(name="Glint: the shot's light")
    bpy.types.Object.glint_frames = CollectionProperty(type=GlintFrameItem)
    bpy.types.Object.glint_frame_index = IntProperty(name="Glint frame")


def unregister():
    for name in ("glint_frame_index", "glint_frames", "glint_shot_light", "glint_shot_camera", "glint_highlight_only",
                 "glint_setup_shot", "glint_package"):
        delattr(bpy.types.Object, name)
    for c in reversed(CLASSES):
        bpy.utils.unregister_class(c)
