# Sourced by bench/run.sh and bench/startup.sh: the one timing helper they share.
median_ms() {  # command...: the median wall time of RUNS runs, in milliseconds
  local t=() s e
  for _ in $(seq "$RUNS"); do
    # $EPOCHREALTIME (bash 5) costs no process of its own, unlike date.
    s=${EPOCHREALTIME/[.,]/}; "$@" >/dev/null 2>&1; e=${EPOCHREALTIME/[.,]/}
    t+=("$(( e - s ))")
  done
  printf '%s\n' "${t[@]}" | sort -n | awk '{a[NR]=$1} END {printf "%.1f", a[int((NR+1)/2)] / 1000}'
}
