#!/usr/bin/env bash
# make bench: md2tool and the tools users would pick instead, side by side on the same inputs
# in one run, written to docs/performance.md. Not part of make test.
#   md2tool convert | assimp export (frame 0 only) | three.js MD2Loader + GLTFExporter |
#   glTF-Transform optimize --compress meshopt on the three.js output (size only)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${BUILD:-build}
RUNS=${RUNS:-5}
md2tool=$BUILD/tools/md2tool
nm=$BUILD/bench-npm/node_modules
need=()
command -v assimp >/dev/null || need+=(assimp-utils)
[ -x /usr/bin/time ] || need+=(time)
if [ ${#need[@]} -gt 0 ]; then DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${need[@]}" >/dev/null; fi
if [ ! -f "$nm/.installed" ] || [ bench/package.json -nt "$nm/.installed" ]; then
  mkdir -p "$BUILD/bench-npm" && cp bench/package.json "$BUILD/bench-npm/"
  (cd "$BUILD/bench-npm" && npm install --no-audit --no-fund --loglevel=error >/dev/null)
  touch "$nm/.installed"
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$md2tool" make-sample -q -o "$work/sample"
inputs=("$work/sample/sample.md2")
c=../shared/corpus
for f in "$c/assimp__assimp/test/models/MD2/faerie.md2" "$c/assimp__assimp/test/models/MD2/sydney.md2" \
         "$c/adickin__Md2-Viewer/models-3/gekk/tris.md2" "$c/Aidan-OConnor__ICT397GroupProject/ICT397GroupProject/MD2Models/Boss1/Boss1.md2"; do
  [ -f "$f" ] && inputs+=("$f")
done

# shellcheck source=bench/timing.sh
. bench/timing.sh
peak_mb() { /usr/bin/time -f '%M' -o "$work/t" "$@" >/dev/null 2>&1 || true; tail -1 "$work/t" | awk '{printf "%.1f", $1 / 1024}'; }

# Every valid corpus model, for the batch figures.
corpus=()
if [ -f "$c/MANIFEST.tsv" ]; then
  while IFS=$'\t' read -r _ _ repo _ path _; do
    case "$path" in *malformed_zero_numvertices.md2|*ratamahatta.md2) continue ;; esac
    corpus+=("$c/${repo/\//__}/$path")
  done < <(tail -n +2 "$c/MANIFEST.tsv")
fi
rows=()
for f in "${inputs[@]}"; do
  name=$(basename "$(dirname "$f")")/$(basename "$f")
  [ "$f" = "$work/sample/sample.md2" ] && name="sample (project's own)"
  kb=$(( $(stat -c %s "$f") / 1024 ))
  declare -A ms mb size frames errs
  run_tool() {  # tool output command...
    local tool=$1 out=$2; shift 2
    ms[$tool]=$(median_ms "$@"); mb[$tool]=$(peak_mb "$@")
    if [ -f "$out" ]; then
      size[$tool]=$(( $(stat -c %s "$out") / 1024 ))
      read -r frames[$tool] errs[$tool] < <(node bench/glb_stats.mjs "$nm" "$out")
    else size[$tool]=-; frames[$tool]=-; errs[$tool]=failed; fi
  }
  run_tool md2tool "$work/m.glb" "$md2tool" convert -q "$f" -o "$work/m.glb"
  run_tool md2tool-meshopt "$work/mo.glb" "$md2tool" convert -q "$f" -o "$work/mo.glb" --compress meshopt
  run_tool assimp "$work/a.glb" assimp export "$f" "$work/a.glb"
  run_tool three "$work/t.glb" node bench/three_md2_to_glb.mjs "$nm" "$f" "$work/t.glb"
  if [ -f "$work/t.glb" ]; then
    run_tool gltf-transform "$work/g.glb" node "$nm/@gltf-transform/cli/bin/cli.js" optimize "$work/t.glb" "$work/g.glb" --compress meshopt
  fi
  for tool in md2tool md2tool-meshopt assimp three gltf-transform; do
    [ -n "${ms[$tool]:-}" ] || continue
    ratio=$(awk -v a="${ms[md2tool]}" -v b="${ms[$tool]}" 'BEGIN { if (b > 0) printf "%.2f", a / b; else print "-" }')
    rows+=("| $name | $kb | $tool | ${ms[$tool]} | ${mb[$tool]} | ${size[$tool]} | ${frames[$tool]} | ${errs[$tool]} | $ratio |")
  done
  unset ms mb size frames errs
done

{
  echo "# Performance"
  echo
  echo "<!-- Written by \`make bench\` (bench/run.sh); do not edit by hand. -->"
  echo
  echo "One run of \`make bench\` on $(date -u +%Y-%m-%d), on this machine: $(nproc) cores"
  echo "($(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')), $(awk '/MemTotal/ {printf "%.0f GiB", $2/1048576}' /proc/meminfo),"
  echo "Debian $(cat /etc/debian_version). Wall time is the median of $RUNS runs of the whole process;"
  echo "peak memory is the maximum resident set (\`/usr/bin/time -v\`); frames are morph targets + 1;"
  echo "validator errors are the Khronos glTF-Validator's (three.js stores every frame as a target, so its count is one higher). The machine is shared and noisy: compare"
  echo "the ratios within a row group (md2tool time / peer time), not absolute times across runs."
  echo
  echo "assimp exports frame 0 only. three.js's exporter writes every frame unindexed and without"
  echo "the skin. glTF-Transform's \`optimize --compress meshopt\` runs on the three.js output (its"
  echo "time is its own step only). \`md2tool-meshopt\` is \`convert --compress meshopt\` (quantised, within"
  echo "half of each frame's MD2 step; see the compact table below)."
  echo
  echo "| input | MD2 KB | tool | wall ms | peak MB | output KB | frames | validator errors | md2tool time ratio |"
  echo "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"
  printf '%s\n' "${rows[@]}"
  echo
  echo "## Where convert's time goes, against assimp's (bench/floor.sh)"
  echo
  echo "Start-up is each tool's process doing nothing (\`md2tool --version\`, \`assimp version\`);"
  echo "writing the output alone is \`cp\` of the .glb md2tool wrote, over an existing copy, as a"
  echo "repeated convert writes (cp's own start-up, ~3 ms, included). md2tool writes every frame as"
  echo "float, assimp frame 0: on this virtual machine start-up plus writing md2tool's ~2.5 MB is"
  echo "already about assimp's whole run, so a float convert of every frame cannot match assimp's"
  echo "wall time here; \`--compress meshopt\` writes a quarter of the bytes."
  echo
  bench/floor.sh "$md2tool" "$work" "$(( RUNS > 15 ? RUNS : 15 ))" "${inputs[@]:1}"  # a ratio wants more runs
  echo
  cat bench/convert-profile.md
  echo
  echo "## md2tool alone (whole processes): start-up, and OpenImageIO kept off it"
  echo
  echo "OpenImageIO lives in md2tool-oiio.so, opened with dlopen only by what needs it (skins stb"
  echo "cannot read, previews that are not PNG, animations). \"Module missing\" runs with"
  echo "\`MD2TOOL_IMAGEIO\` pointing nowhere; shared objects are those \`LD_DEBUG=files\` shows opened."
  echo "The thumbnails are 256×256, GL context creation included."
  echo
  bench/startup.sh "$md2tool" "$work/sample/sample.md2" "$work" "$RUNS"
  echo
  if [ ${#corpus[@]} -gt 0 ]; then
    echo "## Batches over the corpus (\`-r ../shared/corpus\`, ${#corpus[@]} valid models and 2 broken ones)"
    echo
    echo "Whole processes, median of $RUNS runs; models per second counts the ${#corpus[@]} valid models."
    echo "Outputs are byte-identical for every \`-j\` (a test checks it)."
    echo
    echo "| command | -j 1 ms | -j 1 models/s | -j 2 ms | -j 2 models/s | speed-up |"
    echo "| --- | --- | --- | --- | --- | --- |"
    for cmd in "info" "convert --out-dir $work/all" "render-thumbnail --out-dir $work/thumbs" "bake-frames --format gltf --out-dir $work/baked"; do
      # shellcheck disable=SC2086
      one=$(median_ms "$md2tool" -q $cmd -r "$c" -j 1); two=$(median_ms "$md2tool" -q $cmd -r "$c" -j 2)
      awk -v c="${cmd%% *}" -v a="$one" -v b="$two" -v n="${#corpus[@]}" \
        'BEGIN { printf "| `%s` | %s | %.0f | %s | %.0f | %.2f× |\n", c, a, n * 1000 / a, b, n * 1000 / b, a / b }'
    done
    echo
    echo "render-thumbnail shares one GL context between the threads (draws are serialised; loading,"
    echo "skins and PNG encoding run in parallel), and llvmpipe already rasterises on every core."
  fi
  if [ -d "$c" ]; then
    echo
    echo "## A catalog of the corpus (bench/catalog.sh)"
    echo
    echo "\`md2tool catalog\` writes for each model what four commands would (a still, an animated GIF of"
    echo "every clip, the .glb, info's verdicts and diagnostics) plus its page, in one process that"
    echo "decodes each model once and keeps one GL context; a re-run on unchanged inputs redraws nothing."
    echo
    bench/catalog.sh "$md2tool" "$c" "$work"
  fi
  echo
  echo "## Compact glTF (\`--quantize\`, \`--compress meshopt\`) against the MD2"
  echo
  echo "Every 198-frame corpus model (bench/compact.sh). \`× MD2\` is the .glb's size over the MD2's;"
  echo "gz columns compare both after \`gzip -9\` (what a web server sends). The error is the largest"
  echo "position error over any frame, vertex and axis as a fraction of that frame's budget (half its"
  echo "MD2 step); 100% would be at the budget."
  echo
  bench/compact.sh "$md2tool" "$c"
  echo
  echo "## Vertex animation textures (\`bake-frames --format vat\`) against the MD2"
  echo
  echo "The sample and every 198-frame corpus model (bench/vat.sh): position texture + normal PNG +"
  echo "static .glb (with the skins, as the meshopt glTF has them; the JSON aside), × the MD2's bytes."
  echo "At 10 fps the texture holds the MD2's own keyframes (one row each: a looping clip of n keyframes"
  echo "is n rows), so it compares like with like; 30 fps is three rows a keyframe, for engines that play"
  echo "the rows without lerping. See docs/vat.md for each format's precision."
  echo
  bench/vat.sh "$md2tool" "$c"
  if [ -x "$BUILD/bench/md2-bench-stages" ]; then
    echo
    echo "## Library stages (in-process, Google Benchmark)"
    echo
    echo "On the sample, and on faerie.md2 (\`file\`) when the corpus is there. \`render\` is one 256×256"
    echo "frame on the context made once (llvmpipe here)."
    echo
    echo '```'
    MD2_BENCH_FILE="$c/assimp__assimp/test/models/MD2/faerie.md2" "$BUILD/bench/md2-bench-stages" --benchmark_min_time=0.5 2>/dev/null \
      | grep -E '^(Benchmark|-|[a-z_0-9]+/)' 
    echo '```'
  fi
} > docs/performance.md
cat docs/performance.md
