#!/usr/bin/env bash
# Acceptance of glTF -> MD2 with a real client, Blender (Debian's 3.4):
#   blender_md2_check.sh MD2TOOL OUT_DIR
# blender_make_rigged.py builds a column with a "bulge" shape key and a two-bone armature bend,
# animated over frames 1..11 at 10 fps, exports it with Blender's glTF exporter (rigged.glb) and
# writes Blender's own evaluated geometry at frame F (blender_frame.obj). Then:
#   - `md2tool convert rigged.glb -o rigged.md2` succeeds, and `info --json` says the file
#     decodes and Quake 2, Yamagi and q2pro all load it;
#   - the animation is real: more than one frame, frames whose bounds differ, and the MD2 frame
#     that shows Blender's frame F is not frame 0's pose;
#   - `md2tool convert blender_frame.obj -o reference.md2` (Blender's geometry through the OBJ
#     path) succeeds, and the two MD2s rendered untextured at that frame, from two views, have
#     silhouettes whose IoU is at least 0.98, while rigged.md2's frame 0 and the frames either
#     side of F do not (so the comparison can tell the poses apart);
#   - every frame of rigged.md2 is Blender's evaluated geometry at that frame (all vertices,
#     within the MD2's half step: md2_geometry_check.py match);
#   - rigged_split.glb (Blender's default export: one animation per action, "bend" and "bulge")
#     gives two clips, and with --merge-animations=all one that is rigged.md2's;
#   - Blender's own OBJ animation export (seq/rs1.obj .. rs12.obj: Blender 3.4 numbers frames
#     without padding) converts to 12 frames that are Blender's geometry at frames 1..12.
# Exits 77 (skipped) when render-thumbnail finds no OpenGL; non-zero with a message on failure.
set -u
md2tool=$(readlink -f "$1")
out=$2
here=$(cd "$(dirname "$0")" && pwd)
python=/usr/bin/python3  # Debian's, with python3-numpy
min_iou=0.98
frame_f=6

fail() { echo "FAIL: $*" >&2; exit 1; }
blender_run() { blender -b --factory-startup --python-exit-code 1 -P "$@"; }

rm -rf "$out" && mkdir -p "$out" || fail "cannot make $out"
out=$(cd "$out" && pwd)
cd "$out" || fail "cannot enter $out"

# 1. Blender builds and exports the model, and writes its own geometry at frame F.
blender_run "$here/blender_make_rigged.py" -- "$out" "$frame_f" --split --obj-seq >blender_make.log 2>&1 \
  || { cat blender_make.log; fail "blender_make_rigged.py failed"; }
for f in rigged.glb rigged_split.glb rigged.json blender_frame.obj blender_frame.txt blender_frames.bin seq/rs1.obj seq/rs12.obj; do
  [ -s "$f" ] || { cat blender_make.log; fail "Blender wrote no $f"; }
done
jq -c . rigged.json
jq -e '.morph_targets >= 1 and .skins == 1 and .images == 1' rigged.json >/dev/null \
  || fail "rigged.glb lacks a morph target, the skin or the image"
# Each glTF animation is one MD2 clip, and Blender's frame F shows the bend and the bulge at
# once: one animation must hold both (the exporter merges them with export_nla_strips=False).
jq -e '[.animations[].channels | select(index("weights") != null and index("rotation") != null)] | length >= 1' \
  rigged.json >/dev/null \
  || fail "no glTF animation holds both the bone rotation and the shape-key weights (did the exporter split them?): no MD2 clip can show Blender's frame"
read -r anim sample <blender_frame.txt
echo "Blender frame $frame_f is sample $sample of glTF animation '$anim'"

# 2. glTF -> MD2, and what info says of it.
"$md2tool" convert rigged.glb -o rigged.md2 || fail "convert rigged.glb exited $?"
"$md2tool" info --json --frames rigged.md2 >rigged_info.json || fail "info rigged.md2 exited $?"
jq -e '.ok' rigged_info.json >/dev/null || fail "info: rigged.md2 does not decode"
for engine in quake2 yamagi q2pro; do
  jq -e --arg e "$engine" '[.engines[] | select(.engine == $e and .loads)] | length == 1' rigged_info.json >/dev/null \
    || fail "info: $engine does not load rigged.md2: $(jq -c --arg e "$engine" '.engines[] | select(.engine == $e)' rigged_info.json)"
done
echo "engines: $(jq -c '[.engines[] | "\(.engine)=\(.loads)"]' rigged_info.json)"
jq -c '{frames: .header.num_frames, vertices: .header.num_xyz, triangles: .header.num_tris, skins, clips: [.clips[] | {name, first, frames}]}' rigged_info.json
[ -s rigged.pcx ] || fail "convert wrote no skin rigged.pcx beside rigged.md2"

# The MD2 frame of Blender's frame F: the clip md2tool made of that animation (its name cut to
# the 15 characters of an MD2 frame name, less the frame number), from its first frame on.
frame=$(jq -r --arg a "$anim" --argjson s "$sample" \
  '[.clips[] | . as $c | select($c.name == $a or ($a | startswith($c.name))) | select($s < $c.frames) | $c.first + $s][0] // empty' rigged_info.json)
[ -n "$frame" ] || fail "no clip of rigged.md2 for animation '$anim' with a sample $sample: $(jq -c .clips rigged_info.json)"
echo "rigged.md2 frame $frame shows Blender frame $frame_f"

# 3. The animation is real.
jq -e '.header.num_frames > 1' rigged_info.json >/dev/null || fail "rigged.md2 has one frame"
distinct=$(jq '[.frames[] | [.min, .max]] | unique | length' rigged_info.json)
[ "$distinct" -ge 2 ] || fail "every frame of rigged.md2 has the same bounds"
jq -e --argjson f "$frame" '(.frames[0] | [.min, .max]) != (.frames[$f] | [.min, .max])' rigged_info.json >/dev/null \
  || fail "frame $frame of rigged.md2 has frame 0's bounds: the bend does not show"
echo "frames with distinct bounds: $distinct of $(jq .header.num_frames rigged_info.json)"
# Every frame against Blender's own geometry (frame k is Blender frame k + 1).
"$python" "$here/md2_geometry_check.py" match rigged.md2 "$out" 1 0.03125 || fail "rigged.md2 is not Blender's geometry"

# 3b. One animation per action, as Blender exports by default: two clips, or one with
# --merge-animations=all, the same as Blender's own merged export.
"$md2tool" convert rigged_split.glb -o split_apart.md2 || fail "convert rigged_split.glb exited $?"
clips=$("$md2tool" info --json split_apart.md2 | jq -c '[.clips[].name]')
[ "$clips" = '["bend","bulge"]' ] || fail "rigged_split.glb gives clips $clips, not bend and bulge"
"$md2tool" convert rigged_split.glb --merge-animations=all -o split.md2 2>split.err || { cat split.err; fail "convert --merge-animations=all exited $?"; }
grep -q 'note\[IMPORT_ANIMATIONS_MERGED\]' split.err || { cat split.err; fail "no IMPORT_ANIMATIONS_MERGED note"; }
"$python" "$here/md2_geometry_check.py" same rigged.md2 split.md2 || fail "the merged animations are not Blender's merged export"

# 3c. Blender's own OBJ animation export of frames 1..12.
"$md2tool" convert seq/rs1.obj -o seq.md2 || fail "convert seq/rs1.obj exited $?"
"$md2tool" info --json seq.md2 | jq -e '.ok and .header.num_frames == 12' >/dev/null || fail "seq.md2 is not 12 good frames"
"$python" "$here/md2_geometry_check.py" match seq.md2 "$out" 1 0.03125 || fail "seq.md2 is not Blender's geometry"

# 4. Blender's own geometry -> MD2 through the OBJ path.
"$md2tool" convert blender_frame.obj -o reference.md2 || fail "convert blender_frame.obj exited $?"
"$md2tool" info --json --frames reference.md2 >reference_info.json || fail "info reference.md2 exited $?"
jq -e '.ok and .header.num_frames == 1' reference_info.json >/dev/null || fail "reference.md2 is not one good frame"
echo "reference bounds $(jq -c '.frames[0] | [.min, .max]' reference_info.json)," \
  "rigged frame $frame $(jq -c --argjson f "$frame" '.frames[$f] | [.min, .max]' rigged_info.json)"

# 5. Render both, untextured, same size and view, on a transparent background. A still fits the
# camera to the one frame drawn, so equal geometry gives equal framing.
render() {  # MODEL FRAME YAW PITCH OUTPUT
  "$md2tool" render-thumbnail "$1" --frame "$2" --yaw "$3" --pitch "$4" --no-texture \
    --background transparent --size 256x256 -o "$5" 2>render.err
  local rc=$?
  if [ $rc -eq 3 ] && grep -q 'GL_UNAVAILABLE' render.err; then
    cat render.err; echo "SKIP: render-thumbnail has no OpenGL"; exit 77
  fi
  [ $rc -eq 0 ] || { cat render.err; fail "render-thumbnail $1 --frame $2 exited $rc"; }
}
pairs=()
for view in "35 20" "-90 0"; do
  set -- $view
  tag="y$1p$2"
  render reference.md2 0 "$1" "$2" "ref_$tag.png"
  for f in "$frame" 0 $((frame - 1)) $((frame + 1)); do
    render rigged.md2 "$f" "$1" "$2" "rig${f}_$tag.png"
    pairs+=("$out/rig${f}_$tag.png" "$out/ref_$tag.png")
  done
done

# 6. Silhouette IoU: frame F must match Blender's geometry, frame 0 and F's neighbours must not.
blender_run "$here/blender_silhouette_iou.py" -- "${pairs[@]}" >iou.log 2>&1 || { cat iou.log; fail "blender_silhouette_iou.py failed"; }
grep '^iou ' iou.log | sed "s|$out/||g"
status=0
while read -r _ iou a _; do
  f=${a#$out/rig}; f=${f%%_*}
  if [ "$f" = "$frame" ]; then
    awk -v i="$iou" -v m="$min_iou" 'BEGIN { exit !(i >= m) }' \
      || { echo "FAIL: ${a#$out/} against Blender's geometry: IoU $iou < $min_iou" >&2; status=1; }
  else
    awk -v i="$iou" -v m="$min_iou" 'BEGIN { exit !(i < m) }' \
      || { echo "FAIL: ${a#$out/} (not Blender's frame) matches it too (IoU $iou): the check cannot tell poses apart" >&2; status=1; }
  fi
done < <(grep '^iou ' iou.log)
[ "$(grep -c '^iou ' iou.log)" -eq $((${#pairs[@]} / 2)) ] || fail "blender_silhouette_iou.py gave $(grep -c '^iou ' iou.log) figures for $((${#pairs[@]} / 2)) pairs"
[ $status -eq 0 ] || exit 1
echo "PASS: rigged.md2 frame $frame matches Blender's frame $frame_f (IoU >= $min_iou in both views)"
