#!/usr/bin/env bash
# Installs the Debian packages md2tool needs that are missing, and nothing else.
# Quiet and quick when everything is present; safe to run again (idempotent).
# Usage: scripts/install-deps.sh [build|test|demo|deb]
set -euo pipefail
profile="${1:-build}"

build_pkgs=(cmake make g++ pkg-config libglm-dev libcli11-dev nlohmann-json3-dev
            libtinygltf-dev libstb-dev libpng-dev libdeflate-dev libepoxy-dev libegl-dev libegl-mesa0 libgl1-mesa-dri
            libmeshoptimizer-dev libdraco-dev libopenimageio-dev libgif-dev)
test_pkgs=(libgtest-dev nodejs npm blender python3-numpy clang libclang-rt-14-dev clang-format groff-base parallel jq
           glslang-tools chromium)
# make deb: dpkg-shlibdeps computes the packages' dependencies; lintian checks them.
deb_pkgs=(dpkg-dev lintian)

pkgs=("${build_pkgs[@]}")
case "$profile" in
  build|demo) ;;
  test) pkgs+=("${test_pkgs[@]}") ;;
  deb) pkgs+=("${deb_pkgs[@]}") ;;
  *) echo "install-deps: unknown profile '$profile' (build, demo, test, deb)" >&2; exit 1 ;;
esac

missing=()
for p in "${pkgs[@]}"; do
  # Tools that came from outside Debian (node from nodesource, say) count as present.
  case "$p" in
    nodejs) command -v node >/dev/null 2>&1 && continue ;;
    npm) command -v npm >/dev/null 2>&1 && continue ;;
  esac
  status=$(dpkg-query -W -f='${db:Status-Status}' "$p" 2>/dev/null || true)
  [ "$status" = installed ] || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0

echo "install-deps: installing ${missing[*]}" >&2
sudo=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null 2>&1 || { echo "install-deps: need root (or sudo) to install: ${missing[*]}" >&2; exit 1; }
  sudo=sudo
fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq >/dev/null
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
