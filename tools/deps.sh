#!/usr/bin/env bash
# Installs the Debian packages lucent needs, only those missing.
#   tools/deps.sh          native build, tests and the aarch64 and armhf cross builds
#   tools/deps.sh native   native only
# Also fetches the Debian kernel the KMS test boots in QEMU (tests/kms/kmsvm.sh)
# into /var/tmp/lucent-kmsvm, once.
set -euo pipefail

native=(build-essential cmake pkg-config git
        libegl-dev libgles-dev libegl-mesa0 libgl1-mesa-dri
        libglm-dev nlohmann-json3-dev libpng-dev libcli11-dev
        libgtest-dev libgmock-dev libbenchmark-dev python3-matplotlib python3-jsonschema
        libdraco-dev draco libtinygltf-dev libstb-dev clang libclang-rt-dev apitrace
        libx11-dev libwayland-dev libwayland-bin wayland-protocols libxkbcommon-dev libgbm-dev libdrm-dev
        xvfb xdotool weston qemu-system-x86 busybox-static cpio kmod)
cross=(qemu-user-static)
for arch in arm64 armhf; do
  cross+=(crossbuild-essential-$arch
          libegl-dev:$arch libgles-dev:$arch libegl-mesa0:$arch libgl1-mesa-dri:$arch
          libpng-dev:$arch libgtest-dev:$arch
          libdraco-dev:$arch libtinygltf-dev:$arch libstb-dev:$arch
          libx11-dev:$arch libwayland-dev:$arch libxkbcommon-dev:$arch libgbm-dev:$arch libdrm-dev:$arch)
done

want=("${native[@]}")
if [ "${1:-all}" != native ]; then want+=("${cross[@]}"); fi

sudo=""
if [ "$(id -u)" != 0 ]; then sudo="sudo"; fi

if [ "${1:-all}" != native ]; then
  for arch in arm64 armhf; do
    if ! dpkg --print-foreign-architectures | grep -qx $arch; then
      $sudo dpkg --add-architecture $arch
      need_update=1
    fi
  done
fi

# The KMS test's kernel: Debian's, as tests/kms/kmsvm.sh boots it.
fetch_kernel() {
  local dir=/var/tmp/lucent-kmsvm
  ls "$dir"/linux-image-*.deb >/dev/null 2>&1 && return 0
  mkdir -p "$dir"
  local pkg
  pkg=$(apt-cache depends linux-image-amd64 2>/dev/null | awk '/Depends: linux-image-/{print $2; exit}')
  [ -n "$pkg" ] && (cd "$dir" && apt-get download "$pkg" >/dev/null 2>&1) || echo "deps: could not fetch $pkg (the KMS test will try)"
}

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
  fetch_kernel
  exit 0
fi
echo "deps: installing ${missing[*]}"
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fetch_kernel
