#!/usr/bin/env bash
# The compact glTF figures (issue #6): for every 198-frame model of ../shared/corpus, the
# output size of each mode against the MD2, gzip -9 sizes too, and the largest position error
# as a fraction of the MD2's own budget (half of each frame's step). Markdown on stdout; make
# bench puts it into docs/performance.md.
set -euo pipefail
md2tool=${1:-build/tools/md2tool}
c=${2:-../shared/corpus}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
[ -f "$c/MANIFEST.tsv" ] || { echo "(../shared/corpus is absent: no compact figures)"; exit 0; }
echo "| model | MD2 KB (gz) | mode | glTF KB | × MD2 | gz KB | gz × MD2 gz | max error / budget |"
echo "| --- | --- | --- | --- | --- | --- | --- | --- |"
while IFS=$'\t' read -r _ bytes repo _ path _ _ frames _; do
  [ "$frames" = 198 ] || continue
  f="$c/${repo/\//__}/$path"
  name=$(basename "$(dirname "$f")")/$(basename "$f")
  gz=$(gzip -9 -c "$f" | wc -c)
  for mode in "float:" "quantize:--quantize" "meshopt:--compress meshopt" "meshopt, no target normals:--compress meshopt --target-normals drop"; do
    label=${mode%%:*}; flags=${mode#*:}
    # shellcheck disable=SC2086
    err=$("$md2tool" -v convert "$f" -o "$work/o.glb" $flags 2>&1 | sed -n 's/.*(\([0-9.]*%\) of the MD2.*/\1/p' | head -1)
    out=$(stat -c %s "$work/o.glb"); ogz=$(gzip -9 -c "$work/o.glb" | wc -c)
    awk -v n="$name" -v b="$bytes" -v g="$gz" -v l="$label" -v o="$out" -v og="$ogz" -v e="${err:--}" \
      'BEGIN { printf "| %s | %d (%d) | %s | %d | %.2f | %d | %.2f | %s |\n", n, b/1024, g/1024, l, o/1024, o/b, og/1024, og/g, e }'
  done
done < <(tail -n +2 "$c/MANIFEST.tsv")
