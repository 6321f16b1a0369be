#!/usr/bin/env bash
# Where convert's time goes against assimp's, whole processes (median of RUNS): each tool's
# start-up alone (`md2tool --version`, `assimp version`), writing md2tool's output bytes alone
# (`cp` of the .glb it wrote, over an existing file, as a repeated convert writes), and the rest.
# assimp writes frame 0 (~25 KB); md2tool every frame as float (~2.5 MB): on a virtual machine
# start-up plus writing those bytes is already about assimp's whole run. Then each input's
# convert, float and --compress meshopt, against its own floor: start-up plus writing the bytes
# it wrote (issue 29's target: at most 1.5x for float, 2x for meshopt). Markdown on stdout.
# Usage: floor.sh <md2tool> <work dir> [runs] file.md2...
set -euo pipefail
# shellcheck disable=SC2034 # RUNS is read by timing.sh
md2tool=$1 work=$2 RUNS=${3:-5}
shift 3
# shellcheck source=bench/timing.sh
. "$(dirname "$0")/timing.sh"
echo "| input | md2tool convert ms | its start-up ms | writing its output alone ms | the rest ms | output KB | assimp export ms | its start-up ms | the rest ms | output KB |"
echo "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"
start_m=$(median_ms "$md2tool" --version)
start_a=$(median_ms assimp version)
for f in "$@"; do
  name=$(basename "$(dirname "$f")")/$(basename "$f")
  conv=$(median_ms "$md2tool" convert -q "$f" -o "$work/floor.glb")
  cp "$work/floor.glb" "$work/floor-copy.glb"
  copy=$(median_ms cp "$work/floor.glb" "$work/floor-copy.glb")
  exp=$(median_ms assimp export "$f" "$work/floor-a.glb")
  awk -v n="$name" -v c="$conv" -v s="$start_m" -v w="$copy" -v k="$(( $(stat -c %s "$work/floor.glb") / 1024 ))" \
      -v e="$exp" -v sa="$start_a" -v ka="$(( $(stat -c %s "$work/floor-a.glb") / 1024 ))" \
    'BEGIN { printf "| %s | %s | %s | %s | %.1f | %d | %s | %s | %.1f | %d |\n", n, c, s, w, c - s - w, k, e, sa, e - sa, ka }'
done
echo
echo "convert against its floor (start-up + writing its own output alone), float and --compress meshopt:"
echo
echo "| input | mode | convert ms | floor ms | × floor | output KB |"
echo "| --- | --- | --- | --- | --- | --- |"
for f in "$@"; do
  name=$(basename "$(dirname "$f")")/$(basename "$f")
  for mode in float meshopt; do
    args=()
    [ "$mode" = meshopt ] && args=(--compress meshopt)
    conv=$(median_ms "$md2tool" convert -q "$f" "${args[@]}" -o "$work/floor.glb")
    cp "$work/floor.glb" "$work/floor-copy.glb"
    copy=$(median_ms cp "$work/floor.glb" "$work/floor-copy.glb")
    awk -v n="$name" -v m="$mode" -v c="$conv" -v s="$start_m" -v w="$copy" -v k="$(( $(stat -c %s "$work/floor.glb") / 1024 ))" \
      'BEGIN { printf "| %s | %s | %s | %.1f | %.2f | %d |\n", n, m, c, s + w, c / (s + w), k }'
  done
done
