#!/usr/bin/env bash
# Runs a GoogleTest program as shards side by side (GTEST_TOTAL_SHARDS / GTEST_SHARD_INDEX:
# each shard runs every Sth test), so a serial suite uses every core. N shards run at once;
# SHARD_SLICES=S (default N) cuts the suite into S shards handed to the N workers as each
# finishes, so one slow shard does not leave the other cores idle (gtest's shards are uneven).
# Each shard's output is printed once all are done; the run fails when any shard fails.
# Usage: [SHARD_SLICES=S] scripts/test-shards.sh N LOG_DIR PROGRAM [ARGS...]
set -uo pipefail
n=$1
logs=$2
shift 2
slices=${SHARD_SLICES:-$n}
mkdir -p "$logs"
rm -f "$logs"/shard_*.log
run_slice() {
  local i=$1
  shift
  GTEST_TOTAL_SHARDS=$slices GTEST_SHARD_INDEX=$i "$@" >"$logs/shard_$i.log" 2>&1 \
    || echo "test-shards: shard $i of $slices failed" >>"$logs/shard_$i.log"
}
for ((i = 0; i < slices; i++)); do
  while [ "$(jobs -rp | wc -l)" -ge "$n" ]; do wait -n; done
  run_slice "$i" "$@" &
done
wait
status=0
for ((i = 0; i < slices; i++)); do
  cat "$logs/shard_$i.log"
  grep -q "^test-shards: shard $i of $slices failed" "$logs/shard_$i.log" && status=1
done
exit $status
