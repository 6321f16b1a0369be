#!/usr/bin/env bash
# Benchmark (not a test): md2tool convert against `assimp export` on the same MD2 files, side
# by side on this machine. Wall time is the median of RUNS runs; peak memory is the maximum
# resident set size from /usr/bin/time -v. assimp writes frame 0 only; md2tool writes every frame.
# Usage: bench/convert_vs_assimp.sh [MD2TOOL] [FILE.md2...]   (default: faerie-class corpus models)
set -euo pipefail
cd "$(dirname "$0")/.."
md2tool=${1:-build/tools/md2tool}
shift || true
RUNS=${RUNS:-7}
need=()
command -v assimp >/dev/null || need+=(assimp-utils)
[ -x /usr/bin/time ] || need+=(time)
if [ ${#need[@]} -gt 0 ]; then
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${need[@]}" >/dev/null
fi
files=("$@")
if [ ${#files[@]} -eq 0 ]; then
  c=../shared/corpus
  for f in "$c/assimp__assimp/test/models/MD2/faerie.md2" "$c/assimp__assimp/test/models/MD2/sydney.md2" \
           "$c/adickin__Md2-Viewer/models-3/gekk/tris.md2" "$c/hughperkins__osmp-cpp/tris.md2"; do
    [ -f "$f" ] && files+=("$f")
  done
fi
if [ ${#files[@]} -eq 0 ]; then
  "$md2tool" make-sample -q -o /tmp/md2bench-sample
  files=(/tmp/md2bench-sample/sample.md2)
fi
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

median() { sort -n | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
measure() {  # prints: median_milliseconds peak_kib
  local times=() peak=0 start end kib
  for _ in $(seq "$RUNS"); do
    start=${EPOCHREALTIME/[.,]/}
    "$@" >/dev/null 2>&1 || { echo "failed: $*" >&2; return 1; }
    end=${EPOCHREALTIME/[.,]/}
    times+=("$(( end - start ))")
  done
  /usr/bin/time -f '%M' -o "$out/t" "$@" >/dev/null 2>&1
  kib=$(tail -1 "$out/t")
  printf '%s %s\n' "$(printf '%s\n' "${times[@]}" | median | awk '{printf "%.1f", $1 / 1000}')" "$kib"
}

printf '%-28s %10s %10s %12s %10s %10s %12s %8s %8s\n' model md2tool_ms assimp_ms time_ratio md2tool_MB assimp_MB mem_ratio md2_KB glb_KB
for f in "${files[@]}"; do
  read -r mt mm < <(measure "$md2tool" convert -q "$f" -o "$out/m.glb")
  read -r at am < <(measure assimp export "$f" "$out/a.glb")
  printf '%-28s %10s %10s %12.2f %10.1f %10.1f %12.2f %8d %8d\n' "$(basename "$(dirname "$f")")/$(basename "$f")" \
    "$mt" "$at" "$(echo "$mt / $at" | bc -l 2>/dev/null || echo 0)" "$(echo "$mm / 1024" | bc -l)" "$(echo "$am / 1024" | bc -l)" \
    "$(echo "$mm / $am" | bc -l)" $(( $(stat -c %s "$f") / 1024 )) $(( $(stat -c %s "$out/m.glb") / 1024 ))
done
echo "runs per figure: $RUNS; machine: $(nproc) cores, $(awk '/MemTotal/ {printf "%.0f GiB", $2/1048576}' /proc/meminfo)"
