#!/usr/bin/env python3
# The skin atlas of a multi-material MD2 against the materials Blender gave its source
# (blender_make_rigged.py --materials: the texture below a third of the column's height, flat cyan
# "dye" to two thirds, flat magenta "paint" above). The MD2 and its PCX skin are read here, byte
# by byte, as the formats define them (not through md2tool):
#
#   md2_atlas_check.py skin MD2 PCX
#       every triangle of frame 0 (the rest pose) well inside one material's band samples, at its
#       st centroid (the nearest texel, as the software renderers sample), that material's colour
#       as the skin's palette holds it: the flat colours' nearest palette entry, or one of the
#       texture's four blocks'.
#   md2_atlas_check.py picture PNG PCX
#       render-thumbnail's drawing of the MD2, each drawn pixel taken as the material whose
#       colour (as the skin's palette holds it) has the nearest chromaticity: the paint and the
#       dye both drawn, the paint above the dye (the top of the column, then the middle).
import struct
import sys
import zlib

import numpy as np

sys.path.insert(0, __file__.rsplit("/", 1)[0])
from md2_geometry_check import fail, read_md2  # noqa: E402

# Blender's linear base colours (blender_make_rigged.py MATERIAL_COLOURS) and the texture's
# blocks as its PNG holds them (Blender writes the float pixels it was given as 8-bit values).
DYE, PAINT = (0.05, 0.7, 0.8), (0.8, 0.05, 0.7)
BLOCKS = [tuple(round(255 * c) for c in b) for b in [(0.8, 0.1, 0.1), (0.1, 0.6, 0.1), (0.1, 0.2, 0.8), (0.9, 0.8, 0.1)]]


def srgb(linear):
    return tuple(round(255 * (12.92 * c if c <= 0.0031308 else 1.055 * c ** (1 / 2.4) - 0.055)) for c in linear)


def read_pcx(path):
    data = open(path, "rb").read()
    if data[0] != 10 or data[3] != 8 or data[65] != 1:
        fail("%s is not an 8-bit one-plane PCX" % path)
    xmin, ymin, xmax, ymax = struct.unpack_from("<4H", data, 4)
    w, h, line = xmax - xmin + 1, ymax - ymin + 1, struct.unpack_from("<H", data, 66)[0]
    out, at = bytearray(), 128
    while len(out) < line * h and at < len(data) - 769:
        b = data[at]
        at += 1
        if b >= 0xC0:
            out += bytes([data[at]]) * (b & 0x3F)
            at += 1
        else:
            out.append(b)
    idx = np.frombuffer(bytes(out[:line * h]), dtype=np.uint8).reshape(h, line)[:, :w]
    palette = np.frombuffer(data[-768:], dtype=np.uint8).reshape(256, 3).astype(int)
    return palette[idx], palette


def nearest_entry(palette, rgb):
    return palette[int(np.argmin(((palette - np.array(rgb)) ** 2).sum(axis=1)))]  # as md2tool quantises


def check_skin(md2_path, pcx_path):
    md2 = read_md2(md2_path)
    skin, palette = read_pcx(pcx_path)
    sw, sh = md2["skin"]
    pos = md2["frames"][0][0]
    z = pos[:, 2]
    lo, hi = z.min(), z.max()
    want = {"dye": [nearest_entry(palette, srgb(DYE))], "paint": [nearest_entry(palette, srgb(PAINT))],
            "texture": [nearest_entry(palette, b) for b in BLOCKS]}
    counts = {k: 0 for k in want}
    for t in md2["tris"]:
        h = (pos[t[:3], 2].mean() - lo) / (hi - lo)
        band = "texture" if h < 0.27 else "dye" if 0.4 < h < 0.6 else "paint" if h > 0.73 else None
        if band is None:
            continue
        s, tt = md2["st"][t[3:]].mean(axis=0)
        x, y = min(int(s * skin.shape[1] / sw), skin.shape[1] - 1), min(int(tt * skin.shape[0] / sh), skin.shape[0] - 1)
        got = skin[y, x]
        if min(np.abs(got - w).sum() for w in want[band]) > 24:
            fail("a %s triangle at height %.2f samples %s, not %s" % (band, h, tuple(got), [tuple(w) for w in want[band]]))
        counts[band] += 1
    if min(counts.values()) < 4:
        fail("too few triangles checked in a band: %s" % counts)
    print("skin: every triangle samples its material's colour (%s)" % counts)


def read_png(path):
    data = open(path, "rb").read()
    at, chunks = 8, {}
    while at < len(data):
        n, kind = struct.unpack_from(">I4s", data, at)
        chunks.setdefault(kind, []).append(data[at + 8:at + 8 + n])
        at += 12 + n
    w, h, depth, ctype = struct.unpack_from(">IIBB", chunks[b"IHDR"][0])
    if depth != 8 or ctype not in (2, 3, 6):
        fail("%s: a PNG layout this reader does not read" % path)
    bpp = {2: 3, 3: 1, 6: 4}[ctype]
    raw, rows, prev = zlib.decompress(b"".join(chunks[b"IDAT"])), [], bytearray(w * bpp)
    for y in range(h):
        f, line = raw[y * (w * bpp + 1)], bytearray(raw[y * (w * bpp + 1) + 1:(y + 1) * (w * bpp + 1)])
        for i in range(len(line)):
            a = line[i - bpp] if i >= bpp else 0
            b, c = prev[i], prev[i - bpp] if i >= bpp else 0
            p = a + b - c
            pred = [0, a, b, (a + b) // 2,
                    a if abs(p - a) <= abs(p - b) and abs(p - a) <= abs(p - c) else b if abs(p - b) <= abs(p - c) else c][f]
            line[i] = (line[i] + pred) & 255
        rows.append(bytes(line))
        prev = line
    px = np.frombuffer(b"".join(rows), dtype=np.uint8).reshape(h, w, bpp).astype(int)
    if ctype == 3:
        px = np.frombuffer(chunks[b"PLTE"][0], dtype=np.uint8).reshape(-1, 3).astype(int)[px[:, :, 0]]
    return px[:, :, :3]


def chroma(rgb):
    rgb = np.asarray(rgb, dtype=float)
    return rgb / np.maximum(rgb.sum(axis=-1, keepdims=True), 1.0)


def check_picture(png_path, pcx_path):
    img = read_png(png_path)
    _, palette = read_pcx(pcx_path)
    # Each drawn pixel by the nearest chromaticity (shading scales brightness, not hue) among
    # the materials' colours as the skin holds them; the background is the corner's colour.
    named = {"paint": nearest_entry(palette, srgb(PAINT)), "dye": nearest_entry(palette, srgb(DYE))}
    names = list(named) + ["block%d" % i for i in range(len(BLOCKS))]
    refs = chroma([named["paint"], named["dye"]] + [nearest_entry(palette, b) for b in BLOCKS])
    drawn = np.abs(img - img[0, 0]).sum(axis=2) > 24
    c = chroma(img[drawn])
    which = np.argmin(((c[:, None, :] - refs[None, :, :]) ** 2).sum(axis=2), axis=1)
    rows = np.nonzero(drawn)[0]
    ym, yc = rows[which == 0], rows[which == 1]
    if len(ym) < 100 or len(yc) < 100:
        fail("the drawing lacks a material: %d paint and %d dye pixels of %d" % (len(ym), len(yc), drawn.sum()))
    if not ym.mean() < yc.mean():
        fail("the paint (row %.1f) is not above the dye (row %.1f)" % (ym.mean(), yc.mean()))
    print("picture: %d paint pixels above %d dye ones (rows %.1f, %.1f; %s)" %
          (len(ym), len(yc), ym.mean(), yc.mean(), ", ".join(names)))


if __name__ == "__main__":
    if len(sys.argv) == 4 and sys.argv[1] == "skin":
        check_skin(sys.argv[2], sys.argv[3])
    elif len(sys.argv) == 4 and sys.argv[1] == "picture":
        check_picture(sys.argv[2], sys.argv[3])
    else:
        sys.exit("usage: md2_atlas_check.py skin MD2 PCX | picture PNG PCX")
