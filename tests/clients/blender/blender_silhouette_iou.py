# Silhouette IoU of pairs of renders on a transparent background, read with Blender's image
# loader (for blender_md2_check.sh):
#   blender -b --factory-startup --python-exit-code 1 -P blender_silhouette_iou.py -- A.png B.png [C.png D.png ...]
# A pixel is in a silhouette when its alpha is at least 1/2 (anti-aliased edges count by their
# coverage). Prints one line per pair, "iou I A B (A: n px, B: m px, union u px)"; the caller
# judges the figures. Exits non-zero when an image cannot be read or the sizes differ.
import sys

import numpy
import bpy

args = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
if not args or len(args) % 2:
    sys.exit("usage: blender ... -P blender_silhouette_iou.py -- A.png B.png [C.png D.png ...]")


def silhouette(path):
    image = bpy.data.images.load(path, check_existing=False)
    w, h = image.size
    if w == 0 or h == 0:
        sys.exit("%s: could not be read" % path)
    if image.channels != 4:
        sys.exit("%s: no alpha channel (%d channels): render with --background transparent" % (path, image.channels))
    px = numpy.empty(w * h * 4, dtype=numpy.float32)
    image.pixels.foreach_get(px)
    return px.reshape(h, w, 4)[:, :, 3] >= 0.5


for pa, pb in zip(args[0::2], args[1::2]):
    a, b = silhouette(pa), silhouette(pb)
    if a.shape != b.shape:
        sys.exit("sizes differ: %s %s, %s %s" % (pa, a.shape, pb, b.shape))
    union = int(numpy.count_nonzero(a | b))
    iou = numpy.count_nonzero(a & b) / union if union else 0.0
    print("iou %.4f %s %s (A: %d px, B: %d px, union %d px)"
          % (iou, pa, pb, numpy.count_nonzero(a), numpy.count_nonzero(b), union))
sys.stdout.flush()
