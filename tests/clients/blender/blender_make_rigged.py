# Builds a rigged, shape-keyed model in Blender and exports it for the glTF -> MD2 acceptance
# tests (blender_md2_check.sh, blender_fit_check.sh):
#   blender -b --factory-startup --python-exit-code 1 -P blender_make_rigged.py -- OUT_DIR [FRAME] [FLAGS]
# FLAGS: --big     the column cut 22 times along every edge (3,176 vertices, 6,348 triangles) with
#                  a 1024 x 1024 texture: over every engine's limits, for the fitting test;
#        --split   also rigged_split.glb, exported with one glTF animation per action ("bend"
#                  for the bone, "bulge" for the shape key), as Blender does by default;
#        --obj-seq also Blender's own OBJ animation export of frames 1..12 (seq/rs_000001.obj, ...);
#        --materials the column in three materials by height: the texture below z = 2/3, flat
#                  magenta (MATERIAL_COLOURS["paint"], no texture) above 4/3, flat cyan between,
#                  so the exporter writes three primitives (for the skin atlas test).
#
# From an empty scene: a 0.5 x 0.5 x 2 m column (a subdivided box, with a UV map and an image
# texture made here), a "bulge" shape key and a two-bone armature ("lower", "upper"; the rig
# object moved, turned and scaled) whose upper bone bends the top of the column; both animated
# over frames 1..11 at 10 fps and exported as one glTF animation. Writes into OUT_DIR:
#   rigged.glb          Blender's glTF exporter's output (shape keys as morph targets, the skin
#                       and its joint animation, the texture embedded)
#   skin.png            the texture (also embedded in rigged.glb)
#   blender_frame.obj   Blender's own evaluated geometry at FRAME (default 6): shape key and
#                       armature applied by Blender's depsgraph, in world space, triangulated as
#                       mesh.loop_triangles, in glTF axes (Y up) and metres: what md2tool reads
#                       (blender_frame.mtl beside it names skin.png)
#   blender_frame.txt   "CLIP SAMPLE": the name of the glTF animation and the sample of it (at
#                       10 fps from its first key, as md2tool samples) that shows FRAME, i.e. its MD2
#                       frame within that clip
#   rigged.json         what was built (vertex and triangle counts, animation names, key times)
#   blender_frames.bin  Blender's evaluated geometry at every frame 1..12: float32 [frame][vertex][xyz],
#                       world space, glTF axes, metres (vertex order as Blender's mesh)
#   blender_mesh.json   {"vertices", "frames": [1..12], "uvs": each vertex's distinct UVs}
import json
import math
import os
import struct
import sys

import numpy

# Debian's Blender 3.4 glTF add-on still uses numpy.bool, which numpy 1.24 removed.
if "bool" not in numpy.__dict__:
    numpy.bool = bool

import bmesh  # noqa: E402
import bpy  # noqa: E402

argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
flags = {a for a in argv if a.startswith("--")}
args = [a for a in argv if not a.startswith("--")]
if not args or flags - {"--big", "--split", "--obj-seq", "--materials"}:
    sys.exit("usage: blender ... -P blender_make_rigged.py -- OUT_DIR [FRAME] [--big] [--split] [--obj-seq] [--materials]")
out_dir = os.path.abspath(args[0])
frame_f = int(args[1]) if len(args) > 1 else 6
BIG = "--big" in flags
FPS, FIRST, LAST, SEQ_LAST = 10, 1, 11, 12
os.makedirs(out_dir, exist_ok=True)

bpy.ops.wm.read_factory_settings(use_empty=True)
scene = bpy.context.scene
scene.render.fps = FPS
scene.render.fps_base = 1.0
scene.frame_start, scene.frame_end = FIRST, LAST

# --- The mesh: a box 0.5 x 0.5 x 2 m standing on z = 0, cut 8 times along every edge, so the
# column has 10 rings of vertices up its height to bend with.
bm = bmesh.new()
uv_layer = bm.loops.layers.uv.new("UVMap")
bmesh.ops.create_cube(bm, size=1.0, calc_uvs=True)
bmesh.ops.scale(bm, vec=(0.5, 0.5, 2.0), verts=bm.verts)
bmesh.ops.translate(bm, vec=(0.0, 0.0, 1.0), verts=bm.verts)
bmesh.ops.subdivide_edges(bm, edges=bm.edges[:], cuts=22 if BIG else 8, use_grid_fill=True)
mesh = bpy.data.meshes.new("column")
bm.to_mesh(mesh)
bm.free()
column = bpy.data.objects.new("column", mesh)
scene.collection.objects.link(column)

# --- The texture: 64 x 64 (1024 x 1024 with --big) of four colour blocks, saved beside and
# embedded by the exporter.
size = 1024 if BIG else 64
image = bpy.data.images.new("skin", size, size, alpha=False)
blocks = [(0.8, 0.1, 0.1), (0.1, 0.6, 0.1), (0.1, 0.2, 0.8), (0.9, 0.8, 0.1)]
pixels = numpy.zeros((size, size, 4), dtype=numpy.float32)
for by in range(2):
    for bx in range(2):
        r, g, b = blocks[by * 2 + bx]
        half = size // 2
        pixels[by * half:(by + 1) * half, bx * half:(bx + 1) * half] = (r, g, b, 1.0)
image.pixels.foreach_set(pixels.ravel())
image.filepath_raw = os.path.join(out_dir, "skin.png")
image.file_format = "PNG"
image.save()

material = bpy.data.materials.new("skin")
material.use_nodes = True
nodes = material.node_tree.nodes
bsdf = nodes["Principled BSDF"]
tex = nodes.new("ShaderNodeTexImage")
tex.image = image
material.node_tree.links.new(tex.outputs["Color"], bsdf.inputs["Base Color"])
mesh.materials.append(material)

# --- --materials: two flat base colours (linear, as Blender and glTF hold them), each face by
# its centre's height.
MATERIAL_COLOURS = {"dye": (0.05, 0.7, 0.8), "paint": (0.8, 0.05, 0.7)}
if "--materials" in flags:
    for name in ("dye", "paint"):
        flat = bpy.data.materials.new(name)
        flat.use_nodes = True
        flat.node_tree.nodes["Principled BSDF"].inputs["Base Color"].default_value = (*MATERIAL_COLOURS[name], 1.0)
        mesh.materials.append(flat)
    for poly in mesh.polygons:
        z = poly.center.z
        poly.material_index = 0 if z < 2.0 / 3.0 else (1 if z < 4.0 / 3.0 else 2)

# --- The shape key: "bulge" pushes the sides out, most at mid-height.
column.shape_key_add(name="Basis", from_mix=False)
bulge = column.shape_key_add(name="bulge", from_mix=False)
for v, k in zip(mesh.vertices, bulge.data):
    s = 0.6 * math.sin(math.pi * min(max(v.co.z / 2.0, 0.0), 1.0))
    k.co = (v.co.x * (1.0 + s), v.co.y * (1.0 + s), v.co.z)

# --- The armature: "lower" from z = 0 to 1, "upper" from 1 to 2, the column's vertices weighted
# to them with a smooth blend between z = 0.75 and 1.25.
arm_data = bpy.data.armatures.new("rig")
rig = bpy.data.objects.new("rig", arm_data)
scene.collection.objects.link(rig)
bpy.context.view_layer.objects.active = rig
bpy.ops.object.mode_set(mode="EDIT")
lower = arm_data.edit_bones.new("lower")
lower.head, lower.tail = (0.0, 0.0, 0.0), (0.0, 0.0, 1.0)
upper = arm_data.edit_bones.new("upper")
upper.head, upper.tail = (0.0, 0.0, 1.0), (0.0, 0.0, 2.0)
upper.parent = lower
upper.use_connect = True
bpy.ops.object.mode_set(mode="OBJECT")

g_lower = column.vertex_groups.new(name="lower")
g_upper = column.vertex_groups.new(name="upper")
for v in mesh.vertices:
    u = min(max((v.co.z - 0.75) / 0.5, 0.0), 1.0)
    u = u * u * (3.0 - 2.0 * u)
    if u < 1.0:
        g_lower.add([v.index], 1.0 - u, "REPLACE")
    if u > 0.0:
        g_upper.add([v.index], u, "REPLACE")
column.parent = rig
# The rig stands off the origin, turned and scaled, so the joints' world matrices carry the
# armature object's transform (the skinned node's own is ignored in glTF).
rig.location = (1.0, 0.5, 0.25)
rig.rotation_euler = (0.0, 0.0, 0.5)
rig.scale = (1.2, 1.2, 1.2)
modifier = column.modifiers.new("rig", "ARMATURE")
modifier.object = rig

# --- The animation, frames 1..11 (Bezier keys; the exporter samples every frame): the upper
# bone bends about its X to 70 degrees at frame 8 and back to 30 at 11, and 25 degrees about
# its Z (sideways), so the pose is not planar; the bulge rises to 1 at frame 6 and falls to 0.3.
pose_upper = rig.pose.bones["upper"]
pose_upper.rotation_mode = "XYZ"
for frame, angle, twist in ((1, 0.0, 0.0), (8, 70.0, 25.0), (11, 30.0, 10.0)):
    pose_upper.rotation_euler = (math.radians(angle), 0.0, math.radians(twist))
    pose_upper.keyframe_insert("rotation_euler", frame=frame)
for frame, value in ((1, 0.0), (6, 1.0), (11, 0.3)):
    bulge.value = value
    bulge.keyframe_insert("value", frame=frame)
rig.animation_data.action.name = "bend"
mesh.shape_keys.animation_data.action.name = "bulge"

# --- Export. export_nla_strips=False asks Blender 3.4's exporter to merge every action of the
# scene into one animation (named "Animation"); whatever it writes, rigged.json lists it. True
# (Blender's default) writes one animation per action: "bend" and "bulge" (rigged_split.glb).
def export_glb(path, one_animation):
    result = bpy.ops.export_scene.gltf(
        filepath=path, export_format="GLB", export_animations=True, export_morph=True,
        export_morph_normal=True, export_skins=True, export_apply=False, export_yup=True,
        export_texcoords=True, export_normals=True, export_materials="EXPORT", export_image_format="AUTO",
        export_frame_range=True, export_force_sampling=True, export_nla_strips=not one_animation,
        export_current_frame=False, export_reset_pose_bones=True)
    if "FINISHED" not in result:
        sys.exit("glTF export of %s did not finish: %s" % (path, result))


glb = os.path.join(out_dir, "rigged.glb")
export_glb(glb, True)
if "--split" in flags:
    export_glb(os.path.join(out_dir, "rigged_split.glb"), False)

# --- Blender's own OBJ animation export (File > Export > Wavefront OBJ, "Animation"): one
# rs_NNNNNN.obj (and .mtl) per frame 1..12, the armature and shape key applied, Y up, -Z forward.
if "--obj-seq" in flags:
    os.makedirs(os.path.join(out_dir, "seq"), exist_ok=True)
    result = bpy.ops.wm.obj_export(
        filepath=os.path.join(out_dir, "seq", "rs.obj"), export_animation=True, start_frame=FIRST,
        end_frame=SEQ_LAST, forward_axis="NEGATIVE_Z", up_axis="Y", apply_modifiers=True,
        export_eval_mode="DAG_EVAL_VIEWPORT", export_selected_objects=False, export_uv=True, export_normals=True,
        export_materials=True, path_mode="COPY")
    if "FINISHED" not in result:
        sys.exit("OBJ export did not finish: %s" % result)

# --- Blender's evaluated geometry at every frame FIRST..SEQ_LAST (world space, glTF axes,
# metres), and each vertex's distinct UVs: what md2_geometry_check.py compares an MD2 with.
uv_of = [set() for _ in mesh.vertices]
for loop, uv in zip(mesh.loops, mesh.uv_layers.active.data):
    uv_of[loop.vertex_index].add((round(uv.uv.x, 6), round(uv.uv.y, 6)))
dump = []
for frame in range(FIRST, SEQ_LAST + 1):
    scene.frame_set(frame)
    ev = column.evaluated_get(bpy.context.evaluated_depsgraph_get())
    em = ev.to_mesh()
    for v in em.vertices:
        p = ev.matrix_world @ v.co
        dump.extend((p.x, p.z, -p.y))
    ev.to_mesh_clear()
numpy.array(dump, dtype="<f4").tofile(os.path.join(out_dir, "blender_frames.bin"))
with open(os.path.join(out_dir, "blender_mesh.json"), "w") as f:
    json.dump({"vertices": len(mesh.vertices), "frames": list(range(FIRST, SEQ_LAST + 1)),
               "uvs": [sorted(u) for u in uv_of]}, f)

# --- Blender's own geometry at frame_f, as an OBJ in glTF axes: (x, y, z)_glTF = (x, z, -y)_Blender.
scene.frame_set(frame_f)
depsgraph = bpy.context.evaluated_depsgraph_get()
evaluated = column.evaluated_get(depsgraph)
emesh = evaluated.to_mesh()
world = evaluated.matrix_world
emesh.calc_loop_triangles()
uvs = emesh.uv_layers.active.data
lines = ["# Blender %s: %s at frame %d (shape key and armature evaluated), glTF axes, metres"
         % (bpy.app.version_string, column.name, frame_f), "mtllib blender_frame.mtl", "usemtl skin"]
for v in emesh.vertices:
    p = world @ v.co
    lines.append("v %.6f %.6f %.6f" % (p.x, p.z, -p.y))
for tri in emesh.loop_triangles:
    for li in tri.loops:
        uv = uvs[li].uv
        lines.append("vt %.6f %.6f" % (uv.x, uv.y))
for t, tri in enumerate(emesh.loop_triangles):
    lines.append("f " + " ".join("%d/%d" % (tri.vertices[c] + 1, 3 * t + c + 1) for c in range(3)))
with open(os.path.join(out_dir, "blender_frame.obj"), "w") as f:
    f.write("\n".join(lines) + "\n")
with open(os.path.join(out_dir, "blender_frame.mtl"), "w") as f:
    f.write("newmtl skin\nmap_Kd skin.png\n")
n_tris = len(emesh.loop_triangles)
evaluated.to_mesh_clear()

# --- What the exporter wrote: the animations, their channels and key times, from the GLB's JSON.
with open(glb, "rb") as f:
    data = f.read()
magic, _, _ = struct.unpack_from("<III", data, 0)
length, kind = struct.unpack_from("<II", data, 12)
if magic != 0x46546C67 or kind != 0x4E4F534A:
    sys.exit("rigged.glb is not a GLB")
gltf = json.loads(data[20:20 + length])
animations = []
for a in gltf.get("animations", []):
    times = set()
    for s in a["samplers"]:
        acc = gltf["accessors"][s["input"]]
        times.add((acc["min"][0], acc["max"][0], acc["count"]))
    animations.append({"name": a.get("name", ""), "channels": [c["target"]["path"] for c in a["channels"]],
                       "time_ranges": sorted(times)})
if not animations:
    sys.exit("the exporter wrote no animation")

# md2tool samples every animation at k / FPS from its first key. Blender 3.4's exporter puts
# frame n at t = n / fps (frame FIRST = 1 at 0.1 s, not at 0), so Blender frame frame_f is at
# t_first + (frame_f - FIRST) / FPS: sample round((t - t_first) * FPS) of the animation that
# moves the bone (every animation covers the scene's range when they are split).
bend = next((a for a in animations if {"rotation", "weights"} <= set(a["channels"])),
            next((a for a in animations if "rotation" in a["channels"]), animations[0]))
t_first = min(r[0] for r in bend["time_ranges"])
t_f = t_first + (frame_f - FIRST) / FPS
sample_f = round((t_f - t_first) * FPS)
if abs(sample_f - (t_f - t_first) * FPS) > 1e-3:
    sys.exit("frame %d is at t = %g s, between md2tool's samples at %d fps" % (frame_f, t_f, FPS))
with open(os.path.join(out_dir, "blender_frame.txt"), "w") as f:
    f.write("%s %d\n" % (bend["name"], sample_f))
report = {"blender": bpy.app.version_string, "vertices": len(mesh.vertices), "faces": len(mesh.polygons),
          "triangles": n_tris, "frame": frame_f, "frame_time": t_f, "sample": sample_f, "animations": animations,
          "meshes": len(gltf.get("meshes", [])), "skins": len(gltf.get("skins", [])),
          "morph_targets": len(gltf["meshes"][0]["primitives"][0].get("targets", [])),
          "images": len(gltf.get("images", []))}
with open(os.path.join(out_dir, "rigged.json"), "w") as f:
    json.dump(report, f, indent=1)
print(json.dumps(report))
sys.stdout.flush()
