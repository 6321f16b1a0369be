#!/usr/bin/env bash
# The VAT figures (issue #14): for the sample and every 198-frame model of ../shared/corpus, the
# bytes of bake-frames --format vat (position + normal textures + static .glb; the JSON aside)
# in each texture format, beside the MD2 and the meshopt glTF of the same model. At --rate 10
# the VAT holds the MD2's own keyframes (one row a keyframe: a looping clip of n keyframes is n rows),
# so the sizes compare like with like; at --rate 30 (3 rows a keyframe) it is what an engine
# that does not lerp would play. Markdown on stdout; make bench puts it into docs/performance.md.
set -euo pipefail
md2tool=${1:-build/tools/md2tool}
c=${2:-../shared/corpus}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
kb() { awk -v b="$1" 'BEGIN { printf "%.0f", b / 1024 }'; }
set_bytes() {  # PREFIX: the two textures and the mesh
  local total=0
  for f in "$1"_pos.* "$1"_nrm.* "$1".glb; do total=$((total + $(stat -c %s "$f"))); done
  echo "$total"
}
row() {  # NAME FILE
  local name=$1 f=$2 md2 glb cells=""
  md2=$(stat -c %s "$f")
  "$md2tool" convert -q "$f" -o "$work/m.glb" --compress meshopt
  glb=$(stat -c %s "$work/m.glb")
  for v in "10 exr" "10 png16" "10 png8" "30 exr" "30 png16"; do
    set -- $v
    rm -f "$work"/v*
    "$md2tool" bake-frames -q "$f" --format vat --rate "$1" --vat-format "$2" -o "$work/v" 2>/dev/null
    local b; b=$(set_bytes "$work/v")
    cells="$cells | $(kb "$b") ($(awk -v b="$b" -v m="$md2" 'BEGIN { printf "%.2f", b / m }')×)"
  done
  echo "| $name | $(kb "$md2") | $(kb "$glb") ($(awk -v b="$glb" -v m="$md2" 'BEGIN { printf "%.2f", b / m }')×)$cells |"
}
echo "| model | MD2 KB | meshopt glTF KB | VAT exr, 10 fps | png16, 10 fps | png8, 10 fps | exr, 30 fps | png16, 30 fps |"
echo "| --- | --- | --- | --- | --- | --- | --- | --- |"
"$md2tool" make-sample -q -o "$work/sample"
row "sample (robot)" "$work/sample/sample.md2"
[ -f "$c/MANIFEST.tsv" ] || { echo; echo "(../shared/corpus is absent: the sample only)"; exit 0; }
while IFS=$'\t' read -r _ _ repo _ path _ _ frames _; do
  [ "$frames" = 198 ] || continue
  f="$c/${repo/\//__}/$path"
  row "$(basename "$(dirname "$f")")/$(basename "$f")" "$f"
done < <(tail -n +2 "$c/MANIFEST.tsv")
