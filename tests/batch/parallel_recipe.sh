#!/usr/bin/env bash
# The GNU parallel recipe of docs/batch.md, run over the corpus: shards of a file list, each
# converted by its own md2tool, must give what one `md2tool convert -r` run gives — the same
# output tree, byte for byte, and summaries whose merged totals agree.
# Usage: parallel_recipe.sh MD2TOOL CORPUS_DIR OUT
set -euo pipefail
md2tool=$1 corpus=$2 out=$3

if [ ! -f "$corpus/MANIFEST.tsv" ]; then
  echo "SKIP: no corpus at $corpus (MANIFEST.tsv absent)"
  exit 0
fi
if ! parallel --version 2>/dev/null | grep -q 'GNU parallel'; then
  echo "SKIP: GNU parallel is not installed (scripts/install-deps.sh test installs it)"
  exit 0
fi
command -v jq >/dev/null || { echo "SKIP: jq is not installed (scripts/install-deps.sh test installs it)"; exit 0; }

rm -rf "$out"
mkdir -p "$out"

# One run over the whole tree: the reference.
set +e
"$md2tool" -q convert -r "$corpus" --out-dir "$out/whole" --json >"$out/whole.jsonl"
whole_exit=$?
set -e

# The recipe: the list of models, in shards of 5 (docs/batch.md uses 500), two at a time, each
# shard one md2tool with one thread; --relative-to keeps the tree below the corpus.
set +e
find "$corpus" -type f \( -iname '*.md2' -o -iname '*.pak' \) | sort |
  parallel --will-cite --pipe -N 5 -j 2 \
    "$md2tool" -q convert --files-from - --relative-to "$corpus" --out-dir "$out/sharded" -j 1 --json >"$out/sharded.jsonl"
parallel_exit=$?
set -e

fail() { echo "FAIL: $*"; exit 1; }

# Every line of both outputs is one JSON object.
for f in whole sharded; do
  jq -e -c 'type == "object"' "$out/$f.jsonl" >/dev/null || fail "$f.jsonl: a line is not a JSON object"
  [ "$(jq -c . "$out/$f.jsonl" | wc -l)" -eq "$(wc -l <"$out/$f.jsonl")" ] || fail "$f.jsonl: not one JSON object a line"
done

# The same files, byte for byte.
diff -r "$out/whole" "$out/sharded" >"$out/tree.diff" || { head -20 "$out/tree.diff"; fail "the output trees differ"; }
[ -n "$(find "$out/whole" -type f | head -1)" ] || fail "no outputs written"

# Merged summaries (docs/batch.md's jq) agree with the one run's summary.
merge='[.[] | .summary | select(.)] | {shards: length, inputs: (map(.inputs) | add), ok: (map(.ok) | add),
  failed: (map(.failed) | add), failures: ([.[].failures[].file] | sort)}'
whole=$(jq -s -c "$merge | del(.shards)" "$out/whole.jsonl")
sharded=$(jq -s -c "$merge | del(.shards)" "$out/sharded.jsonl")
shards=$(jq -s "$merge | .shards" "$out/sharded.jsonl")
echo "one run:  $whole (exit $whole_exit)"
echo "$shards shards: $sharded (parallel exit $parallel_exit)"
[ "$whole" = "$sharded" ] || fail "the merged summaries differ"
[ "$shards" -gt 1 ] || fail "expected several shards, got $shards"
# The per-input lines say the same: one per input, the same files ok and failed.
per_input='[.[] | select(.summary | not) | {file, ok}] | sort_by(.file)'
[ "$(jq -s -c "$per_input" "$out/whole.jsonl")" = "$(jq -s -c "$per_input" "$out/sharded.jsonl")" ] ||
  fail "the per-input objects differ"

# The corpus's two broken models fail in both, and nothing else does.
expected='["malformed_zero_numvertices.md2","ratamahatta.md2"]'
for f in whole sharded; do
  got=$(jq -s -c '[.[] | .summary | select(.) | .failures[].file | split("/") | last] | sort' "$out/$f.jsonl")
  [ "$got" = "$expected" ] || fail "$f: failed inputs $got, expected $expected"
done
# Exit codes: 2 (an invalid input) for the one run; parallel counts the shards that failed.
[ "$whole_exit" -eq 2 ] || fail "one run exited $whole_exit, expected 2"
failed_shards=$(jq -s '[.[] | .summary | select(.) | select(.exit != 0)] | length' "$out/sharded.jsonl")
[ "$parallel_exit" -eq "$failed_shards" ] || fail "parallel exited $parallel_exit, but $failed_shards shards report a failure"
echo "OK: the sharded run matches the single run"
