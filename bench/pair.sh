#!/usr/bin/env bash
# Two md2tool builds, run by turns: each round runs each job once with either binary, the
# order swapped every round, so a burst of noise on the VM hits both alike (ab.sh runs each
# binary's runs in a block). Per job: both medians, and the median of the paired differences
# (new - old), which is what the closing notes quote. Not part of make test.
# Usage: [ROUNDS=31] bench/pair.sh OLD NEW 'convert -q a.md2 [flags]'... (each job gets -o)
set -uo pipefail
old=$1 new=$2
shift 2
rounds=${ROUNDS:-31}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
ms() {  # binary, job words...: one run's wall time in microseconds
  local b=$1 s e
  shift
  s=${EPOCHREALTIME/[.,]/}
  "$b" "$@" -o "$work/o.glb" >/dev/null 2>&1
  e=${EPOCHREALTIME/[.,]/}
  echo $((e - s))
}
median() { sort -n | awk '{a[NR]=$1} END {printf "%.1f", a[int((NR+1)/2)] / 1000}'; }
for job in "$@"; do
  read -r -a words <<<"$job"
  a=() b=() d=()
  for ((r = 0; r < rounds; r++)); do
    if ((r % 2 == 0)); then
      x=$(ms "$old" "${words[@]}") y=$(ms "$new" "${words[@]}")
    else
      y=$(ms "$new" "${words[@]}") x=$(ms "$old" "${words[@]}")
    fi
    a+=("$x") b+=("$y") d+=("$((y - x))")
  done
  printf '| %s | %s | %s | %s |\n' "$job" "$(printf '%s\n' "${a[@]}" | median)" \
    "$(printf '%s\n' "${b[@]}" | median)" "$(printf '%s\n' "${d[@]}" | median)"
done
