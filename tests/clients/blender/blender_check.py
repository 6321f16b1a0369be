# Imports each glTF with Blender's own importer and checks it against expectations:
#   blender -b --factory-startup -P blender_check.py -- FILE:targets:clips:images ...
# Prints "N passed, M failed"; exits non-zero on any failure.
import sys

import numpy

# Debian's Blender 3.4 importer still uses numpy.bool, which numpy 1.24 removed.
if "bool" not in numpy.__dict__:
    numpy.bool = bool

import bpy  # noqa: E402

specs = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
passed = failed = 0
for spec in specs:
    path, targets, clips, images = spec.rsplit(":", 3)
    targets, clips, images = int(targets), int(clips), int(images)
    bpy.ops.wm.read_factory_settings(use_empty=True)
    try:
        result = bpy.ops.import_scene.gltf(filepath=path)
        if "FINISHED" not in result:
            raise RuntimeError("import did not finish: %s" % result)
        meshes = [o for o in bpy.context.scene.objects if o.type == "MESH"]
        if len(meshes) != 1:
            raise RuntimeError("%d mesh objects" % len(meshes))
        mesh = meshes[0]
        keys = mesh.data.shape_keys.key_blocks if mesh.data.shape_keys else []
        problems = []
        if not mesh.data.vertices:
            problems.append("no vertices")
        if len(keys) != (targets + 1 if targets else 0):
            problems.append("shape keys %d != %d targets + basis" % (len(keys), targets))
        shape_actions = [a for a in bpy.data.actions if any("key_blocks" in fc.data_path for fc in a.fcurves)]
        if len(shape_actions) != clips:
            problems.append("shape-key actions %d != %d clips" % (len(shape_actions), clips))
        for a in shape_actions:  # the weights (sparse in the file) must arrive as keyframes of 1
            peak = max((k.co[1] for fc in a.fcurves for k in fc.keyframe_points), default=0.0)
            if abs(peak - 1.0) > 1e-6:
                problems.append("action %s peaks at %.3f, not 1" % (a.name, peak))
        tex_images = [i for i in bpy.data.images if i.size[0] > 0]
        if len(tex_images) != images:
            problems.append("images %d != %d" % (len(tex_images), images))
        # Upright: Blender is Z-up, so the model's height is along Z.
        zs = [v.co.z for v in mesh.data.vertices]
        ys = [v.co.y for v in mesh.data.vertices]
        if max(zs) - min(zs) < max(ys) - min(ys):
            problems.append("not upright (z extent %.2f < y extent %.2f)" % (max(zs) - min(zs), max(ys) - min(ys)))
        if problems:
            raise RuntimeError("; ".join(problems))
        print("ok   %s: %d vertices, %d shape keys, %d actions, %d images"
              % (path, len(mesh.data.vertices), len(keys), len(shape_actions), len(tex_images)))
        passed += 1
    except Exception as e:  # report and go on to the next file
        print("FAIL %s: %s" % (path, e))
        failed += 1

print("%d passed, %d failed" % (passed, failed))
sys.stdout.flush()
sys.exit(1 if failed else 0)
