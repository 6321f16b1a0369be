#!/usr/bin/env bash
# catalog over the corpus against doing its work one process at a time: for every model
# `info --json`, `convert` to .glb, `render-thumbnail` (256 px still) and
# `render-thumbnail --animate` (every clip, 160 px GIF), which is what a catalog page holds.
# One run each (the catalog takes tens of seconds); the re-run is the same catalog again,
# nothing changed. Markdown on stdout.
# Usage: catalog.sh <md2tool> <corpus> <work dir>
set -euo pipefail
md2tool=$1 corpus=$2 work=$3
now_ms() { echo $(( ${EPOCHREALTIME/[.,]/} / 1000 )); }
mapfile -t models < <(find "$corpus" -iname '*.md2' | sort)  # what catalog -r lists (.MD2 too)
n=${#models[@]}
# The site's bytes over the models: what a model costs on disk (the page, still, GIF, .glb).
site_mb() { du -sb "$work/site" 2>/dev/null | awk -v n="$n" '{ printf "%.2f", $1 / n / 1048576 }'; }
row() { awk -v c="$1" -v ms="$2" -v n="$n" -v mb="${3:--}" 'BEGIN { printf "| %s | %d | %.0f | %s |\n", c, ms, ms / n, mb }'; }
echo "| $n models (\`-r\` over the corpus) | ms | ms per model | MB per model |"
echo "| --- | --- | --- | --- |"
for j in 1 2; do
  rm -rf "$work/site"
  s=$(now_ms); "$md2tool" -q catalog -r "$corpus" -o "$work/site" -j "$j" >/dev/null 2>&1 || true; e=$(now_ms)
  row "\`catalog -j $j\`" $(( e - s )) "$(site_mb)"
done
s=$(now_ms); "$md2tool" -q catalog -r "$corpus" -o "$work/site" -j 2 >/dev/null 2>&1 || true; e=$(now_ms)
row "\`catalog -j 2\` again, nothing changed" $(( e - s ))
s=$(now_ms)
for f in "${models[@]}"; do
  "$md2tool" -q info --json "$f" >/dev/null 2>&1 || true
  "$md2tool" -q convert "$f" -o "$work/one.glb" >/dev/null 2>&1 || true
  "$md2tool" -q render-thumbnail "$f" --size 256 -o "$work/one.png" >/dev/null 2>&1 || true
  "$md2tool" -q render-thumbnail "$f" --animate --all-clips --size 160 -o "$work/one.gif" >/dev/null 2>&1 || true
done
e=$(now_ms)
row "one by one: \`info\`, \`convert\`, \`render-thumbnail\` still and \`--animate\`" $(( e - s ))
