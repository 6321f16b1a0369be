#!/usr/bin/env bash
# Writes what one md2tool makes of the sample and every corpus model, through every convert,
# bake and render mode, into OUT: compare two such folders (diff -r, or cmp per file) to show
# that a refactor changed no output byte.
# Usage: scripts/output-matrix.sh MD2TOOL OUT [CORPUS]
set -uo pipefail
tool=$(realpath "$1")
out=$2
corpus=${3:-$(dirname "$0")/../../shared/corpus}
rm -rf "$out"
mkdir -p "$out/in"
"$tool" make-sample -q -o "$out/in"
"$tool" make-sample -q --player -o "$out/in"
inputs=("$out/in/sample.md2" "$out/in/players/robot")
if [ -d "$corpus" ]; then
  while IFS= read -r f; do inputs+=("$f"); done < <(find "$corpus" -iname '*.md2' -size -4M | sort)
fi
n=0
for f in "${inputs[@]}"; do
  n=$((n + 1))
  d=$out/$n
  mkdir -p "$d"
  run() { "$tool" "$@" >/dev/null 2>>"$d/stderr.txt" || echo "exit $? for: $*" >>"$d/stderr.txt"; }
  run info --json "$f"
  "$tool" info --json "$f" >"$d/info.json" 2>/dev/null
  run convert -q "$f" -o "$d/float.glb"
  run convert -q "$f" -o "$d/text.gltf"
  run convert -q "$f" -o "$d/quant.glb" --quantize
  run convert -q "$f" -o "$d/meshopt.glb" --compress meshopt
  run convert -q "$f" -o "$d/draco.glb" --compress draco
  run convert -q "$f" -o "$d/step.glb" --interpolation step --weights dense --uv engine
  run convert -q "$f" -o "$d/frame0.glb" --frame 0
  run convert -q "$f" --format obj -o "$d/frame0.obj" --frame 0
  run bake-frames -q "$f" --out-dir "$d/obj" --rate 20
  run bake-frames -q "$f" --format gltf -o "$d/baked.glb" --rate 20
  run bake-frames -q "$f" --format md2 -o "$d/baked.md2" --rate 20
  run bake-frames -q "$f" --format vat --vat-format png16 -o "$d/vat" --rate 20
  run render-thumbnail -q "$f" -o "$d/thumb.png" --size 96
  run render-thumbnail -q "$f" -o "$d/sheet.png" --sheet --size 64
  # Back to MD2 from the glTF and the OBJ sequence this tool wrote.
  mkdir -p "$d/back" "$d/back_obj"
  [ -f "$d/float.glb" ] && run convert -q "$d/float.glb" -o "$d/back/tris.md2"
  first_obj=$(ls "$d/obj"/*_0000.obj 2>/dev/null | head -1)
  [ -n "$first_obj" ] && run convert -q "$first_obj" -o "$d/back_obj/tris.md2"
done
# Paths in messages name the output folder; make them relative so two folders compare.
find "$out" -name stderr.txt -exec sed -i -e "s|$out/||g" -e 's|\.md2tool-\([^ ]*\)\.[0-9]*\.tmp|.md2tool-\1.N.tmp|g' {} +
find "$out" -name info.json -exec sed -i "s|$out/||g" {} +
echo "$n inputs, $(find "$out" -type f | wc -l) files in $out"
