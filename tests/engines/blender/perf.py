# Frame time of the exported material against a plain toon material on the same mesh and
# view, in one Blender run (not a test; no timing asserts; docs/engines/blender.md):
#   xvfb-run -a -s '-screen 0 640x480x24' blender -b --factory-startup -P perf.py -- \
#       --package PACKAGE --mesh hair_sample.obj [--engine BLENDER_EEVEE|CYCLES] [--size W H] [--runs N]
# The plain material: base * mix(shadow, lit, smoothstep(t - s, t + s, n.l)) as Emission
# (Glint's toon diffuse, the same nodes as the group's, without the highlight).
import argparse
import importlib.util
import statistics
import sys
import time

import bpy


def plain_toon(frame):
    mat = bpy.data.materials.new("Plain Toon")
    mat.use_nodes = True
    nt = mat.node_tree
    for n in list(nt.nodes):
        nt.nodes.remove(n)
    geo = nt.nodes.new('ShaderNodeNewGeometry')
    dot = nt.nodes.new('ShaderNodeVectorMath')
    dot.operation = 'DOT_PRODUCT'
    nt.links.new(geo.outputs['Normal'], dot.inputs[0])
    d = frame["light"].get("direction", [0.0, -1.0, -1.0])
    # Towards the light, Blender world (x, y, z) -> (x, -z, y).
    dot.inputs[1].default_value = (-d[0], d[2], -d[1])
    t, s = frame["toon"]["threshold"], frame["toon"]["softness"]
    ramp = nt.nodes.new('ShaderNodeMapRange')
    ramp.interpolation_type = 'SMOOTHSTEP'
    ramp.inputs['From Min'].default_value = t - s
    ramp.inputs['From Max'].default_value = t + s
    nt.links.new(dot.outputs['Value'], ramp.inputs['Value'])
    mix = nt.nodes.new('ShaderNodeMixRGB')
    mix.inputs['Color1'].default_value = tuple(frame["toon"]["shadow"]) + (1.0,)
    mix.inputs['Color2'].default_value = tuple(frame["toon"]["lit"]) + (1.0,)
    nt.links.new(ramp.outputs['Result'], mix.inputs['Fac'])
    mul = nt.nodes.new('ShaderNodeMixRGB')
    mul.blend_type = 'MULTIPLY'
    mul.inputs['Fac'].default_value = 1.0
    mul.inputs['Color1'].default_value = tuple(frame["toon"]["base"]) + (1.0,)
    nt.links.new(mix.outputs[0], mul.inputs['Color2'])
    em = nt.nodes.new('ShaderNodeEmission')
    nt.links.new(mul.outputs[0], em.inputs['Color'])
    out = nt.nodes.new('ShaderNodeOutputMaterial')
    nt.links.new(em.outputs[0], out.inputs['Surface'])
    return mat


def main(argv):
    ap = argparse.ArgumentParser()
    ap.add_argument("--package", required=True)
    ap.add_argument("--mesh", required=True)
    ap.add_argument("--engine", default='BLENDER_EEVEE', choices=['BLENDER_EEVEE', 'CYCLES'])
    ap.add_argument("--size", nargs=2, type=int, default=[480, 360])
    ap.add_argument("--runs", type=int, default=7)
    args = ap.parse_args(argv)
    bpy.ops.wm.read_factory_settings(use_empty=True)
    spec = importlib.util.spec_from_file_location("glint_blender", args.package + "/glint_blender.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    scene = bpy.context.scene
    obj, camera, light, glint = mod.setup_shot(mesh_path=args.mesh)
    plain = plain_toon(mod.GLINT["frames"][0])
    scene.render.engine = args.engine
    scene.render.resolution_x, scene.render.resolution_y = args.size
    scene.render.resolution_percentage = 100
    if args.engine == 'CYCLES':
        scene.cycles.samples = 4
        scene.cycles.use_denoising = False
        scene.cycles.max_bounces = 0
    else:
        scene.eevee.taa_render_samples = 4
    scene.frame_set(scene.frame_start)
    times = {"glint": [], "plain": []}
    for run in range(args.runs + 1):
        for name, mat in (("glint", glint), ("plain", plain)):
            obj.data.materials.clear()
            obj.data.materials.append(mat)
            bpy.ops.render.render()  # warm: shader compile, BVH
            t0 = time.perf_counter()
            bpy.ops.render.render()
            if run > 0:
                times[name].append(time.perf_counter() - t0)
    g, p = statistics.median(times["glint"]), statistics.median(times["plain"])
    print("GLINT PERF %s %dx%d: glint %.1f ms, plain toon %.1f ms, ratio %.3f (median of %d)" %
          (args.engine, args.size[0], args.size[1], 1000 * g, 1000 * p, g / p, args.runs))


main(sys.argv[sys.argv.index("--") + 1:])
