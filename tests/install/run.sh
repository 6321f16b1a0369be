#!/usr/bin/env bash
# Installs the build tree into a temporary DESTDIR with prefix /usr, as `make install` and the
# Debian package do, then uses only what was installed: md2tool (--version, make-sample,
# convert), and a consumer program built against the CMake package (shared and static) and
# against md2.pc (shared and static), each expected to print the sample's 19 frames.
# Usage: run.sh <build dir> <work dir>
set -euo pipefail
# (ldd's output is read whole before grep -q sees it: grep stopping early would SIGPIPE ldd,
# which pipefail reports as a failure.)
build=$1
work=$2
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$work"
mkdir -p "$work"
dest=$work/dest
root=$dest/usr
fail() { echo "install test: $*" >&2; exit 1; }

DESTDIR=$dest cmake --install "$build" --prefix /usr >"$work/install.log"
test -x "$root/bin/md2tool" || fail "no bin/md2tool"
for h in md2 core gltf image render; do test -f "$root/include/md2/$h.hpp" || fail "no include/md2/$h.hpp"; done
test -f "$root/share/doc/md2tool/README.md" || fail "no share/doc/md2tool/README.md"
libdir=$(dirname "$(find "$root" -name 'libmd2.so.*.*.*' -print -quit)")
[ "$libdir" != . ] || fail "no libmd2.so.<version>"
for f in libmd2.a libmd2.so libmd2-core.a libmd2-core.so pkgconfig/md2.pc pkgconfig/md2-core.pc cmake/md2tool/md2toolConfig.cmake; do
  test -e "$libdir/$f" || fail "no $libdir/$f"
done
# What another helper's generated files become, when they are in the tree.
src=$here/../..
for p in "$src"/docs/man/*.1; do
  [ -e "$p" ] || continue
  test -f "$root/share/man/man1/$(basename "$p").gz" || fail "no man page for $p"
done
[ ! -e "$src/completions/md2tool.bash" ] || test -f "$root/share/bash-completion/completions/md2tool" || fail "no bash completion"
[ ! -e "$src/completions/_md2tool" ] || test -f "$root/share/zsh/vendor-completions/_md2tool" || fail "no zsh completion"
[ ! -e "$src/completions/md2tool.fish" ] || test -f "$root/share/fish/vendor_completions.d/md2tool.fish" || fail "no fish completion"

# The installed tool needs no build tree and no LD_LIBRARY_PATH (it links the static core).
md2tool=$root/bin/md2tool
! grep -q libmd2 <<<"$(ldd "$md2tool")" || fail "md2tool links libmd2.so"
"$md2tool" --version
"$md2tool" make-sample -q -o "$work/x"
"$md2tool" convert -q "$work/x/sample.md2" -o "$work/x/s.glb"
test -s "$work/x/s.glb" || fail "convert wrote no s.glb"
# The OpenImageIO module where the installed binary looks for it (bin/../<libdir>/md2tool).
test -f "$libdir/md2tool/md2tool-oiio.so" || fail "no $libdir/md2tool/md2tool-oiio.so"
rc=0
env -u MD2TOOL_IMAGEIO "$md2tool" render-thumbnail -q "$work/x/sample.md2" -o "$work/x/s.jpg" 2>"$work/jpg.log" || rc=$?
if [ $rc -eq 0 ]; then
  test -s "$work/x/s.jpg" || fail "render-thumbnail wrote no s.jpg"
elif ! grep -q GL_UNAVAILABLE "$work/jpg.log"; then
  cat "$work/jpg.log"; fail "the installed md2tool cannot write a JPEG through its module"
fi

expect19() {
  local out
  out=$(LD_LIBRARY_PATH=$libdir "$1") || fail "$1 failed"
  [ "$out" = 19 ] || fail "$1 printed '$out', expected 19"
  echo "$(basename "$1"): $out"
}

cmake -S "$here/consumer" -B "$work/consumer" -DCMAKE_PREFIX_PATH="$root" -DCMAKE_BUILD_TYPE=Release \
  >"$work/consumer.log" 2>&1 || { cat "$work/consumer.log"; fail "consumer configure"; }
cmake --build "$work/consumer" -j 2 >>"$work/consumer.log" 2>&1 || { cat "$work/consumer.log"; fail "consumer build"; }
expect19 "$work/consumer/consumer_shared"
expect19 "$work/consumer/consumer_static"
# The shared consumer loads libmd2.so.<soversion> from the install tree, not the build tree.
grep -q "$libdir/libmd2.so" <<<"$(LD_LIBRARY_PATH=$libdir ldd "$work/consumer/consumer_shared")" || fail "consumer_shared does not load the installed libmd2"

# The decode-only consumers link libmd2-core and nothing of the other parts: no image, GL or
# glTF library appears in what they load.
expect19 "$work/consumer/consumer_core_shared"
expect19 "$work/consumer/consumer_core_static"
core_libs=$(LD_LIBRARY_PATH=$libdir ldd "$work/consumer/consumer_core_shared")
echo "$core_libs"
grep -q "$libdir/libmd2-core.so" <<<"$core_libs" || fail "consumer_core_shared does not load the installed libmd2-core"
! grep -Eq "libmd2\.so|png|epoxy|EGL|libGL|draco|meshoptimizer|stb|tinygltf|OpenImageIO|jpeg" <<<"$core_libs" \
  || fail "consumer_core_shared loads a library of another part"

# md2.pc names the prefix it was installed to (/usr); point it at the DESTDIR copy.
pc() { PKG_CONFIG_PATH=$libdir/pkgconfig pkg-config --define-variable=prefix="$root" "$@" md2; }
g++ -std=c++20 -O1 "$here/consumer/main.cpp" -o "$work/pc_shared" $(pc --cflags --libs)
expect19 "$work/pc_shared"
# Static: libmd2.a by -Bstatic, then Libs.private (-lstb ... -ldraco) as shared libraries.
g++ -std=c++20 -O1 "$here/consumer/main.cpp" -o "$work/pc_static" $(pc --cflags) $(pc --libs-only-L) \
  -Wl,-Bstatic -lmd2 -Wl,-Bdynamic $(pc --static --libs-only-l | sed 's/-lmd2 //')
! grep -q libmd2 <<<"$(ldd "$work/pc_static")" || fail "pc_static loads libmd2.so"
expect19 "$work/pc_static"
pc_core() { PKG_CONFIG_PATH=$libdir/pkgconfig pkg-config --define-variable=prefix="$root" "$@" md2-core; }
g++ -std=c++20 -O1 "$here/consumer/main_core.cpp" -o "$work/pc_core" $(pc_core --cflags --libs)
expect19 "$work/pc_core"
echo "install test: ok"
