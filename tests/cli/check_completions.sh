#!/usr/bin/env bash
# Shell-level checks of the generated completions (tests/CMakeLists.txt):
#   check_completions.sh bash SOURCE_DIR WORK_DIR  sources completions/md2tool.bash and completes
#                                                  command lines through _md2tool
#   check_completions.sh zsh|fish SOURCE_DIR       a syntax check; exit 77 (skipped) when that
#                                                  shell is not installed
set -u
shell=$1 src=$2
fail=0

# expect WANT WORD...: completes the words (the last one is the word being completed) and
# compares the sorted candidates with WANT (space separated).
expect() {
  local want=$1
  shift
  COMP_WORDS=("$@")
  COMP_CWORD=$((${#COMP_WORDS[@]} - 1))
  COMPREPLY=()
  _md2tool
  local got
  got=$(printf '%s\n' "${COMPREPLY[@]}" | sort | tr '\n' ' ')
  got=${got% }
  want=$(printf '%s\n' $want | sort | tr '\n' ' ')
  want=${want% }
  if [ "$got" != "$want" ]; then
    echo "FAIL: '$*' completed to [$got], expected [$want]"
    fail=1
  else
    echo "ok: '$*' -> [$got]"
  fi
}

case $shell in
  bash)
    work=$3
    # shellcheck source=/dev/null
    source "$src/completions/md2tool.bash" || exit 1
    complete -p md2tool | grep -q -- '-F _md2tool' || { echo "FAIL: complete -F _md2tool not registered"; exit 1; }
    expect "convert" md2tool con
    expect "none meshopt draco" md2tool convert --compress ""
    expect "meshopt" md2tool convert x.md2 --compress m
    expect "meshopt" md2tool convert --compress = m
    expect "glb gltf obj" md2tool convert --format ""
    expect "obj gltf md2 vat" md2tool bake-frames --format ""
    expect "exr png16 png8" md2tool bake-frames --vat-format ""
    expect "absolute offset" md2tool bake-frames --vat-mode ""
    expect "linear step" md2tool -v convert --interpolation ""
    expect "--compress" md2tool convert --compr
    expect "--verbose" md2tool info --verb
    expect "bake-frames" md2tool -q bak
    # Files: models (any case) and folders for the inputs, images for --skin, folders for
    # --game-dir and --out-dir, clip modes and files for --clips.
    rm -rf "$work" && mkdir -p "$work/sub" && cd "$work" || exit 1
    touch a.md2 B.PAK c.txt skin.PCX d.png
    expect "a.md2 B.PAK sub" md2tool convert ""
    expect "a.md2 B.PAK sub" md2tool info --json ""
    expect "skin.PCX d.png sub" md2tool convert --skin ""
    expect "sub" md2tool convert --game-dir ""
    expect "sub" md2tool render-thumbnail --out-dir ""
    expect "auto stem q2player none a.md2 B.PAK c.txt skin.PCX d.png sub" md2tool info --clips ""
    expect "" md2tool convert --fps ""
    ;;
  zsh|fish)
    command -v "$shell" >/dev/null 2>&1 || { echo "$shell is not installed: skipped"; exit 77; }
    file=$src/completions/md2tool.fish
    [ "$shell" = zsh ] && file=$src/completions/_md2tool
    "$shell" -n "$file" || fail=1
    ;;
  *) echo "usage: check_completions.sh bash|zsh|fish SOURCE_DIR [WORK_DIR]"; exit 2 ;;
esac
exit $fail
