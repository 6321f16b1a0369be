#!/usr/bin/env bash
# Start-up of the paths that must not load OpenImageIO, beside one that does: the median wall
# time of whole processes with the module installed and with it missing, and how many shared
# objects the dynamic loader opened. Prints a Markdown table (bench/run.sh puts it in
# docs/performance.md). Usage: startup.sh <md2tool> <sample.md2> <work dir> [runs]
set -euo pipefail
md2tool=$1 sample=$2 work=$3 RUNS=${4:-5}
# shellcheck source=bench/timing.sh
. "$(dirname "$0")/timing.sh"
objects() { LD_DEBUG=files "$@" 2>&1 >/dev/null | grep -c 'file=.*\[0\];  \(needed\|dynamically loaded\)' || true; }
missing() { MD2TOOL_IMAGEIO=/nonexistent/md2tool-oiio.so "$@"; }
row() {  # label, then the command
  local label=$1; shift
  echo "| $label | $(median_ms "$@") | $(median_ms missing "$@") | $(objects "$@") |"
}
echo "| command | wall ms, module installed | wall ms, module missing | shared objects loaded |"
echo "| --- | --- | --- | --- |"
row "\`info\` on the sample" "$md2tool" info -q "$sample"
row "\`convert\` of the sample (PCX skin)" "$md2tool" convert -q "$sample" -o "$work/s.glb"
row "\`render-thumbnail -o s.png\`" "$md2tool" render-thumbnail -q "$sample" -o "$work/s.png"
echo "| \`render-thumbnail -o s.jpg\` (loads OpenImageIO) | $(median_ms "$md2tool" render-thumbnail -q "$sample" -o "$work/s.jpg") | fails (exit 3) | $(objects "$md2tool" render-thumbnail -q "$sample" -o "$work/s.jpg") |"
