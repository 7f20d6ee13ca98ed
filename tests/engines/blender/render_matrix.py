# The Blender side of tests/engines/test_blender.cpp's matrix, in one process (under
# xvfb-run, for EEVEE):
#   blender -b --factory-startup --python-exit-code 1 -P render_matrix.py -- \
#       --addon glint_blender_addon.zip --glint GLINT --out DIR \
#       --job NAME PACKAGE_OR_PRESET MESH.obj [--job ...]
# It installs and enables the add-on as a user does (Preferences > Add-ons > Install), sets
# its preference for the glint executable, imports each mesh with Blender's OBJ importer,
# and for each job makes the mesh the active object and loads the job's package (or preset:
# the add-on exports it with glint) with the add-on's operator, the package's shot set up
# ("Set up the shot"), the highlight term alone (the first job then reloaded with the
# add-on's Reload); then renders the job's frames in Cycles
# (1 sample at pixel centres, no denoising) to DIR/cycles/NAME.####.png and in EEVEE to
# DIR/eevee/NAME.####.png, 320x240, 8-bit sRGB like Glint's PNGs. It prints the add-on's
# frame table of each job.
import argparse
import os
import sys

import bpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from render_shots import configure  # noqa: E402  (the render settings of the other tests)


def main(argv):
    ap = argparse.ArgumentParser()
    ap.add_argument("--addon", required=True)
    ap.add_argument("--glint", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--job", nargs=3, action="append", required=True, metavar=("NAME", "PACKAGE", "MESH"))
    ap.add_argument("--size", nargs=2, type=int, default=[320, 240])
    args = ap.parse_args(argv)
    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.ops.preferences.addon_install(filepath=args.addon, overwrite=True)
    bpy.ops.preferences.addon_enable(module="glint_highlight")
    prefs = bpy.context.preferences.addons["glint_highlight"].preferences
    prefs.glint_executable = args.glint
    prefs.export_folder = os.path.join(args.out, "exports")
    os.makedirs(prefs.export_folder, exist_ok=True)
    print("GLINT add-on", bpy.context.preferences.addons["glint_highlight"].module, "enabled")

    scene = bpy.context.scene
    meshes = {}
    for _, _, mesh in args.job:
        if mesh in meshes:
            continue
        before = set(bpy.data.objects)
        bpy.ops.wm.obj_import(filepath=mesh)
        obj = [o for o in bpy.data.objects if o not in before and o.type == 'MESH'][0]
        meshes[mesh] = obj
    for name, package, mesh in args.job:
        obj = meshes[mesh]
        for o in meshes.values():
            o.hide_render = o is not obj
        for o in [o for o in scene.objects if o.type in ('CAMERA', 'LIGHT')]:
            bpy.data.objects.remove(o, do_unlink=True)
        for o in bpy.context.selected_objects:
            o.select_set(False)
        obj.select_set(True)
        bpy.context.view_layer.objects.active = obj
        result = bpy.ops.glint.load_package(filepath=package, setup_shot=True, highlight_only=True)
        if result != {'FINISHED'}:
            raise RuntimeError("glint.load_package failed for " + package)
        if name == args.job[0][0]:
            # Reload (a preset is exported again): the same material comes back.
            if bpy.ops.glint.reload_package() != {'FINISHED'}:
                raise RuntimeError("glint.reload_package failed for " + package)
            print("GLINT reloaded", obj.glint_package)
        print("GLINT %s: %d frames, package %s" % (name, len(obj.glint_frames), obj.glint_package))
        for item in obj.glint_frames:
            print("GLINT %s frame %d camera %s light %s" % (name, item.frame, item.eye, item.light))
        for engine, folder in (('CYCLES', "cycles"), ('BLENDER_EEVEE', "eevee")):
            configure(scene, args.size[0], args.size[1], engine)
            scene.render.filepath = os.path.join(args.out, folder, name + ".####")
            bpy.ops.render.render(animation=True)


main(sys.argv[sys.argv.index("--") + 1:])
