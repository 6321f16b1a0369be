#!/usr/bin/env bash
# Two (or more) md2tool builds side by side in one run, interleaved as given (pass A B A B for
# two rounds): the median wall time of RUNS whole processes for --version, and for each input
# convert float, --compress meshopt and --frame 0; then a -j 2 batch of CORPUS (median of 5).
# What issue 29's before/after figures in docs/performance.md come from. Not part of make test.
# Usage: [RUNS=21] bench/ab.sh md2tool... (inputs: AB_INPUTS, default faerie and gekk)
set -uo pipefail
RUNS=${RUNS:-21}
here=$(dirname "$0")
# shellcheck source=bench/timing.sh
. "$here/timing.sh"
corpus=${CORPUS:-$here/../../shared/corpus}
inputs=${AB_INPUTS:-"$corpus/assimp__assimp/test/models/MD2/faerie.md2 $corpus/adickin__Md2-Viewer/models-3/gekk/tris.md2"}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for m in "$@"; do
  printf '%s: --version %s' "$m" "$(median_ms "$m" --version)"
  for f in $inputs; do
    printf ' | %s float %s meshopt %s frame0 %s' "$(basename "$(dirname "$f")")" \
      "$(median_ms "$m" convert -q "$f" -o "$work/o.glb")" \
      "$(median_ms "$m" convert -q "$f" --compress meshopt -o "$work/o.glb")" \
      "$(median_ms "$m" convert -q "$f" --frame 0 -o "$work/o.glb")"
  done
  printf ' | batch -j 2 %s\n' "$(RUNS=5 median_ms "$m" convert -q -r "$corpus" -j 2 --out-dir "$work/batch")"
done
