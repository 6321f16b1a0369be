#!/usr/bin/env bash
# Acceptance of the skin atlas (glTF -> MD2 for characters of several materials) with a real
# client, Blender (Debian's 3.4):
#   blender_atlas_check.sh MD2TOOL OUT_DIR
# blender_make_rigged.py --materials builds the rigged, shape-keyed column in three materials
# (its texture below a third of its height, flat cyan to two thirds, flat magenta above) and
# exports it: three primitives. Then:
#   - `convert` notes IMPORT_ATLAS (three materials, one skin), and Quake 2, Yamagi and q2pro all
#     load the MD2 (info's verdicts);
#   - every frame is Blender's evaluated geometry at that frame (md2_geometry_check.py match);
#   - every triangle samples its own material's colour at its st (md2_atlas_check.py skin);
#   - render-thumbnail's drawing of the MD2 shows the magenta paint above the cyan dye, each
#     pixel by its hue (md2_atlas_check.py picture).
# Exits 77 (skipped) when render-thumbnail finds no OpenGL.
set -u
md2tool=$(readlink -f "$1")
out=$2
here=$(cd "$(dirname "$0")" && pwd)
python=/usr/bin/python3  # Debian's, with python3-numpy

fail() { echo "FAIL: $*" >&2; exit 1; }

rm -rf "$out" && mkdir -p "$out" || fail "cannot make $out"
out=$(cd "$out" && pwd)
cd "$out" || fail "cannot enter $out"

blender -b --factory-startup --python-exit-code 1 -P "$here/blender_make_rigged.py" -- "$out" 6 --materials \
  >blender_make.log 2>&1 || { cat blender_make.log; fail "blender_make_rigged.py --materials failed"; }
"$md2tool" convert rigged.glb -o atlas.md2 2>convert.err || { cat convert.err; fail "convert exited $?"; }
cat convert.err
grep -q 'note\[IMPORT_ATLAS\]: 3 materials are packed into one ' convert.err || fail "no IMPORT_ATLAS note of 3 materials"
"$md2tool" info --json atlas.md2 >info.json || fail "info atlas.md2 exited $?"
for engine in quake2 yamagi q2pro; do
  jq -e --arg e "$engine" '[.engines[] | select(.engine == $e and .loads)] | length == 1' info.json >/dev/null \
    || fail "$engine does not load atlas.md2: $(jq -c --arg e "$engine" '.engines[] | select(.engine == $e)' info.json)"
done
"$python" "$here/md2_geometry_check.py" match atlas.md2 "$out" 1 0.03125 || fail "atlas.md2's frames are not Blender's"
"$python" "$here/md2_atlas_check.py" skin atlas.md2 atlas.pcx || fail "a triangle samples another material's colour"
"$md2tool" render-thumbnail atlas.md2 --size 256 --yaw 0 --pitch 0 -o front.png 2>render.err
rc=$?
[ $rc -eq 3 ] && { cat render.err; echo "skipped: no OpenGL"; exit 77; }
[ $rc -eq 0 ] || { cat render.err; fail "render-thumbnail exited $rc"; }
"$python" "$here/md2_atlas_check.py" picture front.png atlas.pcx || fail "the drawing does not show each material in its place"
echo "PASS: Blender's three-material column converts to one skin that gives each triangle its material's colour"
