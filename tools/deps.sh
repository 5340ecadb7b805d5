#!/usr/bin/env bash
# Installs the Debian packages lucent needs, only those missing.
#   tools/deps.sh          native build, tests and the aarch64 cross build
#   tools/deps.sh native   native only
set -euo pipefail

native=(build-essential cmake pkg-config git
        libegl-dev libgles-dev libegl-mesa0 libgl1-mesa-dri
        libglm-dev nlohmann-json3-dev libpng-dev libcli11-dev
        libgtest-dev libgmock-dev libbenchmark-dev python3-matplotlib
        libdraco-dev draco libtinygltf-dev libstb-dev clang libclang-rt-dev apitrace)
cross=(crossbuild-essential-arm64 qemu-user-static
       libegl-dev:arm64 libgles-dev:arm64 libegl-mesa0:arm64 libgl1-mesa-dri:arm64
       libpng-dev:arm64 libgtest-dev:arm64
       libdraco-dev:arm64 libtinygltf-dev:arm64 libstb-dev:arm64)

want=("${native[@]}")
if [ "${1:-all}" != native ]; then want+=("${cross[@]}"); fi

sudo=""
if [ "$(id -u)" != 0 ]; then sudo="sudo"; fi

if [ "${1:-all}" != native ] && ! dpkg --print-foreign-architectures | grep -qx arm64; then
  $sudo dpkg --add-architecture arm64
  need_update=1
fi

host=$(dpkg --print-architecture)
installed() {  # name or name:arch; a plain name must be the host's or arch all
  local name=${1%%:*} arch=${1#*:}
  [ "$arch" = "$1" ] && arch="($host|all)"
  dpkg-query -W -f='${db:Status-Abbrev} ${Architecture}\n' "$name" 2>/dev/null |
    grep -qE "^ii +$arch\$"
}
missing=()
for p in "${want[@]}"; do
  installed "$p" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ] && [ -z "${need_update:-}" ]; then
  echo "deps: all ${#want[@]} packages present"
  exit 0
fi
echo "deps: installing ${missing[*]}"
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
