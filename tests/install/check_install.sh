#!/bin/bash
# Installs a configured lucent build into a prefix and builds examples/
# against it twice, with find_package and with pkg-config, then runs both
# builds of the example (its own context, and lucent's display) so the
# caller can check their images.
#   check_install.sh BUILD_DIR WORK_DIR SCENE [TOOLCHAIN_FILE [EMULATOR]]
# Writes WORK_DIR/prefix, WORK_DIR/files.txt (the installed files),
# WORK_DIR/find_package.png and WORK_DIR/pkg_config.ppm.
set -euo pipefail
build=$1 work=$2 scene=$3 toolchain=${4:-} emulator=${5:-}
src=$(cd "$(dirname "$0")/../.." && pwd)
rm -rf "$work"; mkdir -p "$work"
# Absolute: CMake reads a relative CMAKE_PREFIX_PATH against the example's
# build folder, and then found the config but not its version file.
work=$(cd "$work" && pwd)
cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
(cd "$work/prefix" && find . -type f | sort) > "$work/files.txt"
tc=(); [ -n "$toolchain" ] && tc=(-DCMAKE_TOOLCHAIN_FILE="$toolchain")
cmake -S "$src/examples" -B "$work/find_package" "${tc[@]}" -DCMAKE_PREFIX_PATH="$work/prefix" \
  -DCMAKE_FIND_ROOT_PATH="$work/prefix" > "$work/find_package.log"
cmake --build "$work/find_package" -j2 >> "$work/find_package.log"
# pkg-config finds the installed lucent.pc first; a cross build's
# toolchain file keeps its own PKG_CONFIG_LIBDIR for the rest.
PKG_CONFIG_PATH="$work/prefix/lib/pkgconfig" \
  cmake -S "$src/examples" -B "$work/pkg_config" "${tc[@]}" -DLUCENT_USE_PKGCONFIG=ON > "$work/pkg_config.log"
cmake --build "$work/pkg_config" -j2 >> "$work/pkg_config.log"
run=(); [ -n "$emulator" ] && run=("$emulator")
"${run[@]}" "$work/find_package/lucent_example" "$scene" "$work/find_package.png"
"${run[@]}" "$work/pkg_config/lucent_example" "$scene" "$work/pkg_config.ppm" --own-context
echo "check_install: both builds ran"
