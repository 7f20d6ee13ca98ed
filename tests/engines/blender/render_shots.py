# Renders the engine test shots in Blender (tests/engines/test_blender.cpp), in one process:
#   blender -b --factory-startup --python-exit-code 1 -P render_shots.py -- \
#       --mesh hair_sample.obj --job PACKAGE_DIR OUT_PATTERN [--job PACKAGE_DIR OUT_PATTERN ...]
#       [--full OUT_PATTERN]
# The first job imports the mesh and builds the package's shot (setup_shot: camera, light,
# keyed per frame, drivers); each later job rebuilds only the material from its package
# and renders the same scene again. Cycles on the CPU, 1 sample, a box pixel filter of
# 0.01 px (each pixel sampled at its centre, as Glint's rasteriser does), no denoising,
# the view transform Standard (plain sRGB, as Glint's PNGs), no dither, a black world,
# the highlight term alone ("Highlight Only" on). It prints, per job, what the drivers
# are (simple expressions) and the Eye input at every frame (for a baked package, which has
# no Eye: the frame offset of each baked image node, i.e. which image it reads).
import argparse
import importlib.util
import sys

import bpy


def load_package(folder, index):
    spec = importlib.util.spec_from_file_location("glint_blender_%d" % index, folder + "/glint_blender.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def configure(scene, width, height, engine='CYCLES'):
    scene.render.engine = engine
    if engine == 'BLENDER_EEVEE':
        scene.eevee.taa_render_samples = 1
        # Normals as 16-bit per component on the GPU (Render > Performance > High Quality
        # Normals); by default EEVEE packs them into 10 bits, which moves the highlight where
        # the normal counts (gamma < 1) by several /255.
        scene.render.use_high_quality_normals = True
        scene.render.filter_size = 0.0
        scene.eevee.use_bloom = False
        scene.eevee.use_ssr = False
        scene.eevee.use_gtao = False
    scene.cycles.device = 'CPU'
    scene.cycles.samples = 1
    scene.cycles.use_adaptive_sampling = False
    scene.cycles.use_denoising = False
    scene.cycles.seed = 0
    scene.cycles.pixel_filter_type = 'BOX'
    scene.cycles.filter_width = 0.01
    scene.cycles.max_bounces = 0
    scene.cycles.caustics_reflective = False
    scene.cycles.caustics_refractive = False
    scene.render.resolution_x = width
    scene.render.resolution_y = height
    scene.render.resolution_percentage = 100
    scene.render.pixel_aspect_x = scene.render.pixel_aspect_y = 1.0
    scene.render.film_transparent = False
    scene.render.dither_intensity = 0.0
    scene.render.use_compositing = False
    scene.render.use_sequencer = False
    scene.render.threads_mode = 'FIXED'
    scene.render.threads = 2
    scene.display_settings.display_device = 'sRGB'
    scene.view_settings.view_transform = 'Standard'
    scene.view_settings.look = 'None'
    scene.view_settings.exposure = 0.0
    scene.view_settings.gamma = 1.0
    scene.render.image_settings.file_format = 'PNG'
    scene.render.image_settings.color_mode = 'RGB'
    scene.render.image_settings.color_depth = '8'
    world = bpy.data.worlds.new("Black")
    world.use_nodes = True
    world.node_tree.nodes["Background"].inputs["Color"].default_value = (0.0, 0.0, 0.0, 1.0)
    world.node_tree.nodes["Background"].inputs["Strength"].default_value = 0.0
    scene.world = world


def main(argv):
    ap = argparse.ArgumentParser()
    ap.add_argument("--mesh", required=True)
    ap.add_argument("--job", nargs=2, action="append", required=True, metavar=("PACKAGE", "OUT"))
    ap.add_argument("--full", action="append", default=[], metavar="OUT",
                    help="after the jobs, the last package's full shade (Highlight Only off) to OUT")
    ap.add_argument("--size", nargs=2, type=int, default=[160, 120])
    ap.add_argument("--engine", default='CYCLES', choices=['CYCLES', 'BLENDER_EEVEE'])
    args = ap.parse_args(argv)
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    obj = camera = light = None
    for index, (folder, out) in enumerate(args.job):
        mod = load_package(folder, index)
        if obj is None:
            obj, camera, light, mat = mod.setup_shot(mesh_path=args.mesh, highlight_only=True)
            # After the setup, which sets its own render defaults.
            configure(scene, args.size[0], args.size[1], args.engine)
        else:
            mat = mod.build_material(highlight_only=True)
            obj.data.materials.clear()
            obj.data.materials.append(mat)
            mod.connect(mat.node_tree.nodes[mod.GROUP_NAME], camera, light)
        node = mat.node_tree.nodes[mod.GROUP_NAME]
        drivers = mat.node_tree.animation_data.drivers
        print("GLINT drivers %d, all simple expressions: %s" %
              (len(drivers), all(fc.driver.is_simple_expression and fc.driver.is_valid for fc in drivers)))
        print("GLINT object space: rotation %s, first vertex %s" %
              (tuple(round(x, 6) for x in obj.rotation_euler), tuple(round(x, 6) for x in obj.data.vertices[0].co)))
        baked = mod.baked_images(node.node_tree) if mod.BAKED else []
        for f in range(scene.frame_start, scene.frame_end + 1):
            scene.frame_set(f)
            if baked:  # baked: which image each lookup node reads (no Eye, no layer inputs)
                print("GLINT frame %d camera %s light %s baked image offsets %s" %
                      (f, tuple(round(x, 4) for x in camera.matrix_world.translation),
                       tuple(round(x, 4) for x in node.inputs["Light"].default_value),
                       [n.image_user.frame_offset for n in baked]))
                continue
            print("GLINT frame %d camera %s eye %s light %s alpha_view %.4f" %
                  (f, tuple(round(x, 4) for x in camera.matrix_world.translation),
                   tuple(round(x, 4) for x in node.inputs["Eye"].default_value),
                   tuple(round(x, 4) for x in node.inputs["Light"].default_value),
                   node.inputs["L1 Alpha View"].default_value))
        scene.render.filepath = out
        bpy.ops.render.render(animation=True)
    for out in args.full:
        node.inputs["Highlight Only"].default_value = 0.0
        scene.render.filepath = out
        bpy.ops.render.render(animation=True)


if __name__ == "__main__":
    main(sys.argv[sys.argv.index("--") + 1:])
