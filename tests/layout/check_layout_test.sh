#!/usr/bin/env bash
# bash tests/layout/check_layout_test.sh <repo root> <scratch dir>
#
# Self-test of cmake/check_layout.cmake: builds small fake trees, one per case,
# and checks that the layout check passes the clean one and fails each broken
# one with a message that names what is wrong. The fake trees keep the test
# independent of the real tree, which changes whenever folders move.
set -u

repo=${1:?usage: check_layout_test.sh <repo root> <scratch dir>}
scratch=${2:?usage: check_layout_test.sh <repo root> <scratch dir>}
check="$repo/cmake/check_layout.cmake"
mkdir -p "$scratch"
failures=0

# The clean table: lib/src/core/format/ at the bottom, the imageio module, then
# base/, cli/ on base/, and the tool's own folder (main.cpp) on top.
clean_table='| `lib/src/core/format/` | reads | `lib/include/md2/core.hpp` |
| `tools/imageio/` | the module | nothing |
| `tools/md2tool/base/` | context, io | `lib/include/md2/` |
| `tools/md2tool/cli/` | the command line | `lib/include/md2/`, `tools/md2tool/base/` |
| `tools/md2tool/` | main | `lib/include/md2/`, `tools/md2tool/base/`, `tools/md2tool/cli/`, `tools/imageio/` |'

# write_doc <tree> <table rows>: docs/architecture.md with prose around the
# table (a semicolon and a lone bracket, which must not confuse the parser).
write_doc() {
  mkdir -p "$1/docs"
  cat > "$1/docs/architecture.md" <<EOF
# Architecture

Prose; with a semicolon and a [ lone bracket.

<!-- layout:begin -->
| folder | what it does | may include |
| --- | --- | --- |
$2
<!-- layout:end -->
EOF
}

# new_tree: a fresh clean tree under the scratch dir; prints its path.
new_tree() {
  local t
  t=$(mktemp -d "$scratch/tree.XXXXXX")
  mkdir -p "$t/lib/include/md2" "$t/lib/src/core/format" "$t/tools/imageio" \
    "$t/tools/md2tool/base" "$t/tools/md2tool/cli"
  echo '#pragma once' > "$t/lib/include/md2/core.hpp"
  echo '#pragma once' > "$t/tools/imageio/md2_imageio.h"
  printf '#pragma once\n#include "md2/core.hpp"\n#include <cstdint>\n' > "$t/lib/src/core/format/reader.hpp"
  echo '#pragma once' > "$t/tools/md2tool/base/io.hpp"
  # A bare sibling name, a rooted one, a system header and a commented-out
  # include that resolves nowhere (comment lines are not includes).
  printf '#include "io.hpp"\n#include "base/io.hpp"\n#include <string>\n// #include "gone.hpp"\n' \
    > "$t/tools/md2tool/base/io.cpp"
  printf '#pragma once\n#include "base/io.hpp"\n' > "$t/tools/md2tool/cli/app.hpp"
  printf '#include "cli/app.hpp"\n#include "md2/core.hpp"\n' > "$t/tools/md2tool/cli/app.cpp"
  printf '#include "cli/app.hpp"\n#include "base/io.hpp"\n#include "md2_imageio.h"\n' \
    > "$t/tools/md2tool/main.cpp"
  write_doc "$t" "$clean_table"
  echo "$t"
}

# expect <pass|fail> <case name> <tree> [text stderr must hold]...
expect() {
  local want=$1 name=$2 tree=$3 rc
  shift 3
  cmake -DSOURCE_DIR="$tree" -P "$check" > "$tree.out" 2> "$tree.err"
  rc=$?
  if [ "$want" = pass ] && [ $rc -ne 0 ]; then
    echo "FAIL: $name: exit $rc, expected 0"; sed 's/^/    /' "$tree.err"; failures=$((failures + 1)); return
  fi
  if [ "$want" = fail ] && [ $rc -eq 0 ]; then
    echo "FAIL: $name: exit 0, expected a failure"; failures=$((failures + 1)); return
  fi
  local text
  for text in "$@"; do
    if ! grep -qF -- "$text" "$tree.err"; then
      echo "FAIL: $name: stderr lacks '$text'"; sed 's/^/    /' "$tree.err"; failures=$((failures + 1)); return
    fi
  done
  echo "ok: $name"
}

t=$(new_tree)
expect pass "clean tree passes" "$t"

t=$(new_tree)
echo '#include "cli/app.hpp"' >> "$t/tools/md2tool/base/io.cpp"
expect fail "base including cli/ (a folder above) fails" "$t" \
  'tools/md2tool/base/io.cpp' '"cli/app.hpp"' 'above'

t=$(new_tree)
write_doc "$t" "${clean_table/context, io | \`lib\/include\/md2\/\`/context, io | \`lib/include/md2/\`, \`tools/md2tool/cli/\`}"
expect fail "a row that may include a later row fails" "$t" \
  'tools/md2tool/base/ may include tools/md2tool/cli/' 'above'

t=$(new_tree)
for k in $(seq 1 15); do touch "$t/tools/md2tool/base/extra_$k.txt"; done  # 2 + 15 = 17
expect fail "a folder of 17 files fails" "$t" 'tools/md2tool/base/: 17 files; split it'

t=$(new_tree)
mkdir -p "$t/tools/md2tool/stray"
echo 'int x;' > "$t/tools/md2tool/stray/x.cpp"
expect fail "a source folder missing from the table fails" "$t" \
  'tools/md2tool/stray/: holds sources but is not a row'

t=$(new_tree)
echo '#include "app.hpp"' >> "$t/tools/md2tool/main.cpp"  # a bare name from before a move
expect fail "an include no root holds fails" "$t" \
  'tools/md2tool/main.cpp: includes "app.hpp", which no include root holds'

t=$(new_tree)
write_doc "$t" "${clean_table/\`lib\/include\/md2\/core.hpp\`/\`lib/include/md2/gone.hpp\`}"
expect fail "a may-include entry missing on disk fails" "$t" 'lib/include/md2/gone.hpp, which does not exist'

t=$(new_tree)
printf '# Architecture\n\nNo table here.\n' > "$t/docs/architecture.md"
expect fail "a missing table fails" "$t" 'no layout table'

t=$(new_tree)
write_doc "$t" ""
expect fail "an empty table fails" "$t" 'no layout table'

if [ $failures -ne 0 ]; then
  echo "$failures case(s) did not behave as expected"
  exit 1
fi
echo "all cases behaved as expected"
