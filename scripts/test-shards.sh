#!/usr/bin/env bash
# Runs a GoogleTest program as N shards side by side (GTEST_TOTAL_SHARDS / GTEST_SHARD_INDEX:
# each shard runs every Nth test), so a serial suite uses every core. Each shard's output is
# printed once all are done; the run fails when any shard fails.
# Usage: scripts/test-shards.sh N LOG_DIR PROGRAM [ARGS...]
set -uo pipefail
n=$1
logs=$2
shift 2
mkdir -p "$logs"
pids=()
for ((i = 0; i < n; i++)); do
  GTEST_TOTAL_SHARDS=$n GTEST_SHARD_INDEX=$i "$@" >"$logs/shard_$i.log" 2>&1 &
  pids+=($!)
done
status=0
for i in "${!pids[@]}"; do
  wait "${pids[$i]}" || { status=1; echo "test-shards: shard $i of $n failed" >>"$logs/shard_$i.log"; }
  cat "$logs/shard_$i.log"
done
exit $status
