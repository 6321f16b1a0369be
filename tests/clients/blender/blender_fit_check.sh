#!/usr/bin/env bash
# Acceptance of fitting glTF -> MD2 to the engines with a real client, Blender (Debian's 3.4):
#   blender_fit_check.sh MD2TOOL OUT_DIR
# blender_make_rigged.py --big builds the skinned, shape-keyed column over every engine's limits
# (3,176 vertices, 6,348 triangles, a 1024 x 1024 texture, UV seams on the box's edges, flat
# shaded so Blender's exporter splits every corner by its normal), exports it and writes its own
# evaluated geometry at every frame. Then:
#   - default `convert` writes an MD2 that Quake 2, Yamagi and q2pro all load (info's verdicts),
#     with the IMPORT_FIT_MESH and IMPORT_FIT_SKIN warnings and --json's fit figures;
#   - the skin is within 640 x 480 and keeps its 1:1 aspect;
#   - every frame's vertices are Blender's at the same time (within the MD2's half step), every
#     Blender vertex lies within the reported error (plus the half step) of the MD2's surface, and
#     the seams keep their st (md2_geometry_check.py fit);
#   - --no-fit is refused (IMPORT_ENGINE_REFUSES) and --strict turns the fitting into errors,
#     both writing nothing.
set -u
md2tool=$(readlink -f "$1")
out=$2
here=$(cd "$(dirname "$0")" && pwd)
python=/usr/bin/python3  # Debian's, with python3-numpy

fail() { echo "FAIL: $*" >&2; exit 1; }

rm -rf "$out" && mkdir -p "$out" || fail "cannot make $out"
out=$(cd "$out" && pwd)
cd "$out" || fail "cannot enter $out"

blender -b --factory-startup --python-exit-code 1 -P "$here/blender_make_rigged.py" -- "$out" 6 --big \
  >blender_make.log 2>&1 || { cat blender_make.log; fail "blender_make_rigged.py --big failed"; }
jq -c '{vertices, triangles, images}' rigged.json
jq -e '.vertices >= 3000 and .triangles >= 6000' rigged.json >/dev/null || fail "the column is not over the limits"

"$md2tool" convert rigged.glb -o fit.md2 --json >fit.json 2>fit.err || { cat fit.err; fail "convert exited $?"; }
cat fit.err
grep -q 'warning\[IMPORT_FIT_MESH\]' fit.err || fail "no IMPORT_FIT_MESH warning"
grep -q 'warning\[IMPORT_FIT_SKIN\]' fit.err || fail "no IMPORT_FIT_SKIN warning"
jq -c .fit fit.json
"$md2tool" info --json fit.md2 >info.json || fail "info fit.md2 exited $?"
for engine in quake2 yamagi q2pro; do
  jq -e --arg e "$engine" '[.engines[] | select(.engine == $e and .loads)] | length == 1' info.json >/dev/null \
    || fail "$engine does not load fit.md2: $(jq -c --arg e "$engine" '.engines[] | select(.engine == $e)' info.json)"
done
jq -e '.header.skinwidth <= 640 and .header.skinheight <= 480 and .header.skinwidth == .header.skinheight' info.json \
  >/dev/null || fail "the skin is $(jq -r '"\(.header.skinwidth)x\(.header.skinheight)"' info.json): not within 640x480 at 1:1"
echo "fit.md2: $(jq -c '{xyz: .header.num_xyz, tris: .header.num_tris, skin: "\(.header.skinwidth)x\(.header.skinheight)", frames: .header.num_frames}' info.json)"

# Blender frame 1 is the animation's first sample (md2tool samples from the first key).
"$python" "$here/md2_geometry_check.py" fit fit.md2 "$out" 1 0.03125 "$(jq .fit.max_error fit.json)" \
  || fail "fit.md2's frames are not Blender's geometry within the reported error"

"$md2tool" convert rigged.glb --no-fit -o nofit.md2 2>nofit.err
rc=$?
[ $rc -eq 2 ] && grep -q 'error\[IMPORT_ENGINE_REFUSES\]' nofit.err || { cat nofit.err; fail "--no-fit: exit $rc"; }
"$md2tool" convert rigged.glb --strict -o strict.md2 2>strict.err
rc=$?
[ $rc -eq 2 ] && grep -q 'error\[IMPORT_FIT_MESH\]' strict.err || { cat strict.err; fail "--strict: exit $rc"; }
[ ! -e nofit.md2 ] && [ ! -e strict.md2 ] && [ ! -e nofit.pcx ] && [ ! -e strict.pcx ] || fail "a refused convert wrote a file"
echo "PASS: Blender's over-limit column fits every engine, its frames within the reported error of Blender's"
