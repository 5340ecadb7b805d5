#!/usr/bin/env bash
# README command 2: the whole test suite. Native release build, the
# ASan+UBSan build, and the aarch64 cross build run under qemu-user, each
# through ctest (labels unit and gl); the release build's GL suite runs twice
# more, on a GLES2-minimum device (LUCENT_GLES2_MINIMUMS and the optional
# extensions hidden) and on Mesa's softpipe; then the fuzz targets under
# ASan + UBSan, LUCENT_FUZZ_SECONDS (60) each (tools/fuzz.sh). .ci/run runs
# exactly this.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/deps.sh

status=0
run_preset() {
  local preset=$1 start=$SECONDS
  echo "=== $preset: configure and build"
  # Every step checks its own status: set -e does not apply inside a
  # function called with ||.
  cmake --preset "$preset" > "build-$preset.configure.log" 2>&1 || { cat "build-$preset.configure.log"; return 1; }
  cmake --build --preset "$preset" > "build-$preset.build.log" 2>&1 || { tail -n 40 "build-$preset.build.log"; return 1; }
  echo "=== $preset: ctest"
  ctest --preset "$preset" || return 1
  echo "=== $preset: $((SECONDS - start)) s"
}

# The optional extensions lucent has fallbacks for; GL_OES_texture_half_float_linear
# and the rest go with GL_OES_texture_half_float.
minimum_device=(LUCENT_GLES2_MINIMUMS=1
  LUCENT_DISABLE_EXTENSIONS=GL_OES_texture_half_float,GL_OES_texture_half_float_linear,GL_EXT_color_buffer_half_float,GL_OES_texture_npot,GL_OES_texture_3D,GL_OES_standard_derivatives)
rerun_gl() {  # name, then environment assignments
  local name=$1 start=$SECONDS
  shift
  echo "=== release gl suite, $name"
  env "$@" ctest --preset release -L gl || return 1
  echo "=== release gl suite, $name: $((SECONDS - start)) s"
}

for preset in release asan aarch64; do
  if run_preset "$preset"; then
    if [ "$preset" = release ]; then
      rerun_gl "GLES2 minimums" "${minimum_device[@]}" || { echo "=== GLES2 minimums: FAILED"; status=1; }
      rerun_gl softpipe GALLIUM_DRIVER=softpipe || { echo "=== softpipe: FAILED"; status=1; }
    fi
  else
    echo "=== $preset: FAILED"; status=1
  fi
done
start=$SECONDS
if bash tools/fuzz.sh; then
  echo "=== fuzz: $((SECONDS - start)) s"
else
  echo "=== fuzz: FAILED after $((SECONDS - start)) s"; status=1
fi
rm -f build-*.configure.log build-*.build.log
[ $status -eq 0 ] && echo "=== all presets passed" || echo "=== FAILED"
exit $status
