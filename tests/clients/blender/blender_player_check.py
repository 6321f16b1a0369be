# Imports player glTFs (a body and its weapon) with Blender's own importer:
#   blender -b --factory-startup -P blender_player_check.py -- FILE:variants ...
# Each must give two mesh objects with shape keys, one material per variant on the body and the
# variants themselves. Prints "N passed, M failed"; exits non-zero on any failure.
import sys

import numpy

if "bool" not in numpy.__dict__:  # Debian's Blender 3.4 importer still uses numpy.bool
    numpy.bool = bool

import bpy  # noqa: E402

specs = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
passed = failed = 0
for spec in specs:
    path, variants = spec.rsplit(":", 1)
    variants = int(variants)
    bpy.ops.wm.read_factory_settings(use_empty=True)
    try:
        if "FINISHED" not in bpy.ops.import_scene.gltf(filepath=path):
            raise RuntimeError("import did not finish")
        meshes = sorted((o for o in bpy.context.scene.objects if o.type == "MESH"), key=lambda o: o.name)
        problems = []
        if len(meshes) != 2:
            problems.append("%d mesh objects, not 2" % len(meshes))
        for o in meshes:
            keys = o.data.shape_keys.key_blocks if o.data.shape_keys else []
            if len(keys) < 2:
                problems.append("%s has %d shape keys" % (o.name, len(keys)))
        # The importer creates every variant's material and records the variants on the scene.
        scene_variants = getattr(bpy.context.scene, "gltf2_KHR_materials_variants_variants", None)
        if scene_variants is not None and len(scene_variants) != variants:
            problems.append("scene variants %d != %d" % (len(scene_variants), variants))
        textured = [m for m in bpy.data.materials if m.use_nodes and any(n.type == "TEX_IMAGE" for n in m.node_tree.nodes)]
        if len(textured) != variants + 1:  # the body's variants and the weapon's own
            problems.append("textured materials %d != %d + 1" % (len(textured), variants))
        if problems:
            raise RuntimeError("; ".join(problems))
        print("ok   %s: meshes %s, %d textured materials, variants %s"
              % (path, [o.name for o in meshes], len(textured),
                 "n/a" if scene_variants is None else [v.name for v in scene_variants]))
        passed += 1
    except Exception as e:
        print("FAIL %s: %s" % (path, e))
        failed += 1

print("%d passed, %d failed" % (passed, failed))
sys.stdout.flush()
sys.exit(1 if failed else 0)
