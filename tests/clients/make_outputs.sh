#!/usr/bin/env bash
# Writes the files the client tests read: the sample in every output form, and every valid
# model of ../shared/corpus when it is there. Usage: make_outputs.sh MD2TOOL OUT_DIR CORPUS_DIR
set -euo pipefail
md2tool=$1 out=$2 corpus=$3
rm -rf "$out" && mkdir -p "$out/sample" "$out/corpus" "$out/corpus_meshopt" "$out/player" "$out/vat"
"$md2tool" make-sample -q -o "$out/src"
s="$out/src/sample.md2"
"$md2tool" convert -q "$s" -o "$out/sample/sample.glb"
"$md2tool" convert -q "$s" -o "$out/sample/sample.gltf"
"$md2tool" convert -q "$s" -o "$out/sample/sample_step.glb" --interpolation step --fps 30
"$md2tool" convert -q "$s" -o "$out/sample/sample_dense.glb" --weights dense --uv engine
# A second skin: the same PCX with palette entry 2 (the body's blue) turned red.
cp "$out/src/skin.pcx" "$out/src/red.pcx"
size=$(stat -c %s "$out/src/red.pcx")
printf '\xd0\x20\x20' | dd of="$out/src/red.pcx" bs=1 seek=$((size - 768 + 6)) conv=notrunc status=none
"$md2tool" convert -q "$s" -o "$out/sample/sample_variants.glb" --skin "$out/src/skin.pcx" --skin "$out/src/red.pcx"
"$md2tool" convert -q "$s" -o "$out/sample/sample_none.glb" --clips none
"$md2tool" bake-frames -q "$s" --format gltf --rate 30 -o "$out/sample/sample_flipbook.glb"
"$md2tool" bake-frames -q "$s" --format gltf --rate 30 -o "$out/sample/sample_flipbook.gltf"
# Vertex animation textures: the static mesh with TEXCOORD_1, EXR and remapped PNG, wrapped rows.
"$md2tool" bake-frames -q "$s" --format vat --rate 30 -o "$out/vat/sample"
"$md2tool" bake-frames -q "$s" --format vat --rate 30 --vat-mode offset --vat-max-width 37 -o "$out/vat/sample_offset"
"$md2tool" bake-frames -q "$s" --format vat --rate 30 --vat-format png16 -o "$out/vat/sample_png16"
# Compact forms: KHR_mesh_quantization, and EXT_meshopt_compression on top of it.
"$md2tool" convert -q "$s" -o "$out/sample/sample_quantized.glb" --quantize
"$md2tool" convert -q "$s" -o "$out/sample/sample_meshopt.glb" --compress meshopt
"$md2tool" convert -q "$s" -o "$out/sample/sample_meshopt.gltf" --compress meshopt
"$md2tool" convert -q "$s" -o "$out/sample/sample_meshopt_posonly.glb" --compress meshopt --target-normals drop
"$md2tool" convert -q "$s" -o "$out/sample/sample_draco.glb" --compress draco --frame 4
# A Quake 2 player folder: body and weapon in one scene, three skins as variants.
"$md2tool" make-sample -q --player -o "$out/src"
p="$out/src/players/robot"
"$md2tool" convert -q "$p" -o "$out/player/robot.glb"
"$md2tool" convert -q "$p" -o "$out/player/robot.gltf"
"$md2tool" convert -q "$p" -o "$out/player/robot_quantized.glb" --quantize
"$md2tool" convert -q "$p" -o "$out/player/robot_meshopt.glb" --compress meshopt
"$md2tool" bake-frames -q "$p" --rate 30 -o "$out/player/robot_flipbook.glb"
"$md2tool" bake-frames -q "$p" --format vat --rate 30 -o "$out/vat/robot"
if [ -f "$corpus/MANIFEST.tsv" ]; then
  "$md2tool" convert -q "$corpus/adickin__Md2-Viewer/models-3/gekk" -o "$out/corpus/gekk_folder.glb" 2>/dev/null
  "$md2tool" convert -q "$corpus/netpipe__dirtyquake2/models/lag/blood/bpool.md2" -o "$out/corpus/bpool_palette.glb" 2>/dev/null
fi
if [ -f "$corpus/MANIFEST.tsv" ]; then
  n=0
  while IFS=$'\t' read -r _ _ repo _ path _; do
    case "$path" in *malformed_zero_numvertices.md2|*ratamahatta.md2) continue ;; esac
    f="$corpus/${repo/\//__}/$path"
    name=$(echo "${repo}_${path}" | tr '/' '_' | sed 's/\.[mM][dD]2$//')
    "$md2tool" convert -q "$f" -o "$out/corpus/$name.glb" 2>/dev/null
    "$md2tool" convert -q "$f" -o "$out/corpus_meshopt/$name.glb" --compress meshopt 2>/dev/null
    n=$((n + 1))
  done < <(tail -n +2 "$corpus/MANIFEST.tsv")
  echo "converted the sample 13 ways and $n corpus models (float and meshopt) into $out"
else
  echo "converted the sample 13 ways into $out; ../shared/corpus is absent, so no corpus models"
fi
