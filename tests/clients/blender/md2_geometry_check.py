#!/usr/bin/env python3
# Compares an MD2's frames with Blender's own evaluated geometry (what blender_make_rigged.py
# writes: blender_frames.bin, float32 [frames][vertices][3] in glTF axes and metres, and
# blender_mesh.json: the Blender frame of each, the triangles and each vertex's UVs). The MD2 is
# read here, byte by byte, as the format defines it (not through md2tool):
#
#   md2_geometry_check.py match MD2 DIR FIRST SCALE
#       MD2 frame k against Blender frame FIRST + k, for every MD2 frame: every MD2 vertex lies
#       on a Blender vertex and every Blender vertex on an MD2 vertex, within the MD2's half
#       step (the same geometry, no vertex lost).
#   md2_geometry_check.py fit MD2 DIR FIRST SCALE ERROR
#       a fitted (simplified) MD2: every MD2 vertex lies on a Blender vertex (within the half
#       step: the kept vertices are the source's own), every Blender vertex lies within ERROR
#       (Quake units, what md2tool reported) plus the half step of the MD2 frame's surface, and
#       the UV seams are not torn: an MD2 vertex on a Blender seam vertex keeps two or more st,
#       each the Blender UV scaled to the skin (within a texel).
#   md2_geometry_check.py same MD2 OTHER
#       two MD2s hold the same frames: equal counts, every frame's vertices within a step.
#
# SCALE is metres per Quake unit (convert's --scale, 1/32 by default). Prints the figures; exits
# 1 with a message on a failure.
import json
import math
import os
import struct
import sys

import numpy as np


def fail(msg):
    print("FAIL: " + msg, file=sys.stderr)
    sys.exit(1)


def read_md2(path):
    data = open(path, "rb").read()
    h = struct.unpack_from("<17i", data, 0)
    if data[:4] != b"IDP2" or h[1] != 8:
        fail("%s is not an MD2" % path)
    skinwidth, skinheight, framesize = h[2], h[3], h[4]
    num_xyz, num_st, num_tris, num_frames = h[6], h[7], h[8], h[10]
    ofs_st, ofs_tris, ofs_frames = h[12], h[13], h[14]
    st = np.frombuffer(data, dtype="<i2", count=2 * num_st, offset=ofs_st).reshape(num_st, 2)
    tris = np.frombuffer(data, dtype="<u2", count=6 * num_tris, offset=ofs_tris).reshape(num_tris, 6)
    frames = []
    for f in range(num_frames):
        at = ofs_frames + f * framesize
        scale = np.array(struct.unpack_from("<3f", data, at))
        translate = np.array(struct.unpack_from("<3f", data, at + 12))
        v = np.frombuffer(data, dtype=np.uint8, count=4 * num_xyz, offset=at + 40).reshape(num_xyz, 4)
        frames.append((v[:, :3].astype(np.float64) * scale + translate, scale))
    return {"skin": (skinwidth, skinheight), "st": st, "tris": tris, "frames": frames}


def to_gltf(quake, metres_per_unit):
    # convert's axes: glTF (x, y, z) = scale * Quake (y, z, x).
    return quake[:, [1, 2, 0]] * metres_per_unit


def half_step(scale, metres_per_unit):
    return 0.5 * math.sqrt(float(np.sum(scale * scale))) * metres_per_unit + 1e-5


def read_blender(folder):
    mesh = json.load(open(os.path.join(folder, "blender_mesh.json")))
    n = mesh["vertices"]
    frames = np.fromfile(os.path.join(folder, "blender_frames.bin"), dtype="<f4").astype(np.float64)
    frames = frames.reshape(len(mesh["frames"]), n, 3)
    return mesh, frames


def nearest(points, targets):
    # The distance from each point to its nearest target, in chunks (points x targets).
    out = np.empty(len(points))
    for i in range(0, len(points), 512):
        d = points[i:i + 512, None, :] - targets[None, :, :]
        out[i:i + 512] = np.sqrt(np.min(np.einsum("ijk,ijk->ij", d, d), axis=1))
    return out


def point_triangle(p, a, b, c):
    # The distance from each point p[i] to its triangle (a[i], b[i], c[i]): the plane when the
    # projection falls inside, else the nearest edge.
    def segment(p, a, b):
        ab = b - a
        t = np.clip(np.einsum("ij,ij->i", p - a, ab) / np.maximum(np.einsum("ij,ij->i", ab, ab), 1e-30), 0.0, 1.0)
        return np.linalg.norm(p - (a + t[:, None] * ab), axis=1)
    normal = np.cross(b - a, c - a)
    area = np.linalg.norm(normal, axis=1)
    unit = normal / np.maximum(area, 1e-30)[:, None]
    d = np.einsum("ij,ij->i", p - a, unit)
    q = p - d[:, None] * unit
    inside = area > 1e-12
    for e0, e1 in ((a, b), (b, c), (c, a)):
        inside &= np.einsum("ij,ij->i", np.cross(e1 - e0, q - e0), normal) >= 0
    edge = np.minimum(np.minimum(segment(p, a, b), segment(p, b, c)), segment(p, c, a))
    return np.where(inside, np.abs(d), edge)


def surface_distance(points, pos, tris, bound):
    # The distance from each point to the MD2's surface, exact wherever it is over `bound`: first
    # against the triangles around the point's 4 nearest vertices (an upper bound of the true
    # distance), then, for the points that bound leaves over `bound`, against every triangle.
    around = [[] for _ in range(len(pos))]
    for t, tri in enumerate(tris):
        for v in tri:
            around[v].append(t)
    out = np.full(len(points), np.inf)
    for i in range(0, len(points), 512):
        d = points[i:i + 512, None, :] - pos[None, :, :]
        near = np.argpartition(np.einsum("ijk,ijk->ij", d, d), 4, axis=1)[:, :4]
        pi, ti = [], []
        for k, vs in enumerate(near):
            cand = sorted({t for v in vs for t in around[v]})
            pi.extend([i + k] * len(cand))
            ti.extend(cand)
        pi, ti = np.array(pi, dtype=np.int64), np.array(ti, dtype=np.int64)
        dist = point_triangle(points[pi], pos[tris[ti, 0]], pos[tris[ti, 1]], pos[tris[ti, 2]])
        np.minimum.at(out, pi, dist)
    for i in np.nonzero(out > bound)[0]:
        n = len(tris)
        out[i] = point_triangle(np.repeat(points[i:i + 1], n, axis=0), pos[tris[:, 0]], pos[tris[:, 1]],
                                pos[tris[:, 2]]).min()
    return out


def frame_pairs(md2, blender_frames, mesh, first):
    have = mesh["frames"]
    for k, (quake, scale) in enumerate(md2["frames"]):
        if first + k not in have:
            fail("MD2 frame %d would be Blender frame %d, which blender_mesh.json does not hold (%s)"
                 % (k, first + k, have))
        yield k, quake, scale, blender_frames[have.index(first + k)]


def check_match(args):
    md2, (mesh, frames) = read_md2(args[0]), read_blender(args[1])
    first, mpu = int(args[2]), float(args[3])
    worst = 0.0
    for k, quake, scale, blend in frame_pairs(md2, frames, mesh, first):
        tol = half_step(scale, mpu)
        pos = to_gltf(quake, mpu)
        a, b = nearest(pos, blend).max(), nearest(blend, pos).max()
        worst = max(worst, max(a, b) / tol)
        if a > tol or b > tol:
            fail("MD2 frame %d against Blender frame %d: farthest MD2 vertex %.6f m, farthest Blender vertex %.6f m "
                 "from the other, over the half step %.6f m" % (k, first + k, a, b, tol))
    print("match: %d frames, %d MD2 vertices against %d Blender vertices; worst distance %.3f of the half step"
          % (len(md2["frames"]), len(md2["frames"][0][0]), mesh["vertices"], worst))


def check_seams(md2, mesh, pos0, blend0, tol):
    w, h = md2["skin"]
    st_of = {}
    for t in md2["tris"]:
        for c in range(3):
            st_of.setdefault(int(t[c]), set()).add(tuple(int(x) for x in md2["st"][t[3 + c]]))
    uvs = mesh["uvs"]
    seam = [v for v in range(len(uvs)) if len(uvs[v]) > 1]
    kept = 0
    for i in range(len(pos0)):
        d = np.linalg.norm(blend0 - pos0[i], axis=1)
        v = int(np.argmin(d))
        if d[v] > tol or len(uvs[v]) < 2:
            continue
        kept += 1
        sts = st_of.get(i, set())
        if len(sts) < 2:
            fail("MD2 vertex %d lies on Blender seam vertex %d (UVs %s) but has one st %s: the seam is torn"
                 % (i, v, uvs[v], sts))
        for s, t in sts:
            if not any(abs(s - u * w) <= 1.0 and abs(t - (1.0 - vv) * h) <= 1.0 for u, vv in uvs[v]):
                fail("MD2 vertex %d st (%d, %d) is none of Blender vertex %d's UVs %s scaled to %dx%d"
                     % (i, s, t, v, uvs[v], w, h))
    if kept == 0:
        fail("no MD2 vertex lies on any of Blender's %d seam vertices" % len(seam))
    print("seams: %d of Blender's %d seam vertices kept, each with its UVs as st" % (kept, len(seam)))


def check_fit(args):
    md2, (mesh, frames) = read_md2(args[0]), read_blender(args[1])
    first, mpu, error = int(args[2]), float(args[3]), float(args[4])
    tris = md2["tris"][:, :3].astype(np.int64)
    worst_kept, worst_surface = 0.0, 0.0
    for k, quake, scale, blend in frame_pairs(md2, frames, mesh, first):
        tol = half_step(scale, mpu)
        pos = to_gltf(quake, mpu)
        kept = nearest(pos, blend).max()
        if kept > tol:
            fail("MD2 frame %d: a vertex is %.6f m from every Blender vertex (half step %.6f m)" % (k, kept, tol))
        bound = error * mpu + tol
        surface = surface_distance(blend, pos, tris, bound).max()
        if surface > bound:
            fail("MD2 frame %d (Blender frame %d): a Blender vertex is %.6f m off the MD2's surface, over the reported "
                 "%.4f units + the half step (%.6f m)" % (k, first + k, surface, error, bound))
        worst_kept, worst_surface = max(worst_kept, kept / tol), max(worst_surface, surface / bound)
    print("fit: %d frames; MD2 vertices within %.3f of the half step of Blender's; every Blender vertex within the "
          "bound of the MD2's surface (the reported %.4f units + the half step; at most %.3f of it found)"
          % (len(md2["frames"]), worst_kept, error, worst_surface))
    check_seams(md2, mesh, to_gltf(md2["frames"][0][0], mpu), frames[mesh["frames"].index(first)],
                half_step(md2["frames"][0][1], mpu))


def check_same(args):
    a, b = read_md2(args[0]), read_md2(args[1])
    if len(a["frames"]) != len(b["frames"]) or len(a["tris"]) != len(b["tris"]):
        fail("%s has %d frames and %d triangles, %s %d and %d" % (args[0], len(a["frames"]), len(a["tris"]), args[1],
                                                                 len(b["frames"]), len(b["tris"])))
    worst = 0.0
    for k, ((pa, sa), (pb, sb)) in enumerate(zip(a["frames"], b["frames"])):
        step = 2 * max(half_step(sa, 1.0), half_step(sb, 1.0))
        d = max(nearest(pa, pb).max(), nearest(pb, pa).max())
        worst = max(worst, d / step)
        if d > step:
            fail("frame %d: the two MD2s differ by %.4f units, over a step (%.4f)" % (k, d, step))
    print("same: %d frames of %d triangles; worst distance %.3f of a step" % (len(a["frames"]), len(a["tris"]), worst))


if __name__ == "__main__":
    commands = {"match": (check_match, 4), "fit": (check_fit, 5), "same": (check_same, 2)}
    if len(sys.argv) < 2 or sys.argv[1] not in commands or len(sys.argv) != 2 + commands[sys.argv[1]][1]:
        sys.exit(__doc__ if __doc__ else "usage: md2_geometry_check.py match|fit|same ...")
    commands[sys.argv[1]][0](sys.argv[2:])
