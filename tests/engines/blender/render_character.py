# Renders the head shot (tests/characters/character_kit.hpp) on the tests' Blender character
# with a Blender package that follows the head bone (tests/characters/test_character_blender.cpp),
# in one process:
#   blender -b --factory-startup --python-exit-code 1 -P render_character.py -- \
#       --glb kit.glb --frames 1,6,9,12 --job PACKAGE_DIR OUT_PATTERN [--frozen-job PACKAGE_DIR OUT_PATTERN]
# Each job starts from an empty scene: the GLB imported by Blender's glTF importer (default
# options), the package's setup_character (the material on the hair, the head empty on the
# armature's head bone, the shot's camera and light keyed per frame), the body and face an
# emission of black (the highlight term alone, the rest hiding what it covers), Cycles as
# render_shots.py sets it up. A --frozen-job is the same package whose head empty is taken
# off the bone and left where it is at the first frame: a package that ignores the head
# bone's motion, which the test shows failing where the head has turned.
import argparse
import importlib.util
import os
import sys

import bpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from render_shots import configure, load_package  # noqa: E402


def black(name):
    m = bpy.data.materials.new(name)
    m.use_nodes = True
    nt = m.node_tree
    for n in list(nt.nodes):
        nt.nodes.remove(n)
    e = nt.nodes.new('ShaderNodeEmission')
    e.inputs['Color'].default_value = (0.0, 0.0, 0.0, 1.0)
    out = nt.nodes.new('ShaderNodeOutputMaterial')
    nt.links.new(e.outputs[0], out.inputs['Surface'])
    return m


def render_job(index, glb, folder, out, frames, size, frozen):
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    mod = load_package(folder, index)
    hair, camera, light, mat, head = mod.setup_character(glb_path=glb, hair="Hair", highlight_only=True)
    configure(scene, size[0], size[1])
    dark = black("Glint Test Black")
    for ob in scene.objects:
        if ob.type == 'MESH' and ob not in hair:
            ob.data.materials.clear()
            ob.data.materials.append(dark)
    if frozen:
        scene.frame_set(frames[0])
        world = head.matrix_world.copy()
        head.parent = None
        head.matrix_world = world
    node = mat.node_tree.nodes[mod.GROUP_NAME]
    drivers = mat.node_tree.animation_data.drivers
    print("GLINT drivers %d, all simple expressions: %s" %
          (len(drivers), all(fc.driver.is_simple_expression and fc.driver.is_valid for fc in drivers)))
    for f in frames:
        scene.frame_set(f)
        print("GLINT frame %d head %s rotation %s eye %s" %
              (f, tuple(round(x, 4) for x in node.inputs["Head Location"].default_value),
               tuple(round(x, 4) for x in node.inputs["Head Rotation"].default_value),
               tuple(round(x, 4) for x in node.inputs["Eye"].default_value)))
        scene.render.filepath = out.replace("####", "%04d" % f)
        bpy.ops.render.render(write_still=True)


def main(argv):
    ap = argparse.ArgumentParser()
    ap.add_argument("--glb", required=True)
    ap.add_argument("--frames", required=True, help="comma-separated frame numbers")
    ap.add_argument("--job", nargs=2, action="append", default=[], metavar=("PACKAGE", "OUT"))
    ap.add_argument("--frozen-job", nargs=2, action="append", default=[], metavar=("PACKAGE", "OUT"))
    ap.add_argument("--size", nargs=2, type=int, default=[256, 192])
    args = ap.parse_args(argv)
    frames = [int(x) for x in args.frames.split(",")]
    jobs = [(j, False) for j in args.job] + [(j, True) for j in args.frozen_job]
    for index, ((folder, out), frozen) in enumerate(jobs):
        render_job(index, args.glb, folder, out, frames, args.size, frozen)


if __name__ == "__main__":
    main(sys.argv[sys.argv.index("--") + 1:])
