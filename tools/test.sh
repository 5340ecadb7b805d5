#!/usr/bin/env bash
# README command 2: the whole test suite. Native release build, the
# ASan+UBSan build, and the aarch64 and armhf cross builds run under
# qemu-user, each through ctest (labels unit, gl and, natively, display:
# Xvfb, weston and a QEMU VM for KMS); armhf runs the unit suite and the GL subset ARMHF_GL_TESTS
# names, and each cross build is installed and examples/ built against it
# and run under qemu; the release build's GL suite runs twice
# more, on a GLES2-minimum device (LUCENT_GLES2_MINIMUMS and the optional
# extensions hidden) and on Mesa's softpipe; then the fuzz targets under
# ASan + UBSan, LUCENT_FUZZ_SECONDS (40 here) each (tools/fuzz.sh). .ci/run
# runs exactly this.
#
# `bash tools/test.sh quick`: the release build's whole suite and its GL
# suite again as a GLES2-minimum device, nothing else (minutes, not the
# full run's three quarters of an hour: README, "Two commands", and docs/testing.md).
set -euo pipefail
cd "$(dirname "$0")/.."
tier=${1:-full}
case $tier in
  full|quick) ;;
  *) echo "tools/test.sh: unknown tier '$tier' (quick, or nothing for the full run)" >&2; exit 2 ;;
esac
bash tools/deps.sh

status=0
# armhf under qemu-arm: the unit suite, and the GL suites of the reference,
# the demo against the CPU evaluator, unlit and caps on softpipe. llvmpipe's
# armhf JIT under qemu-arm draws wrong frames (textures missing, 215 levels
# off on the demo's reference; the same binary on softpipe is within 1 level
# of x86), and runs about 6x slower than aarch64's. The packaged example runs
# the API there too. The whole GL suite runs on aarch64.
ARMHF_GL_TESTS='^(Reference|Caps|Unlit|Demo)\.'
run_preset() {
  local preset=$1 start=$SECONDS
  echo "=== $preset: configure and build"
  # Every step checks its own status: set -e does not apply inside a
  # function called with ||.
  cmake --preset "$preset" > "build-$preset.configure.log" 2>&1 || { cat "build-$preset.configure.log"; return 1; }
  cmake --build --preset "$preset" > "build-$preset.build.log" 2>&1 || { tail -n 40 "build-$preset.build.log"; return 1; }
  echo "=== $preset: ctest"
  if [ "$preset" = armhf ]; then
    ctest --preset armhf -L unit || return 1
    GALLIUM_DRIVER=softpipe ctest --preset armhf -L gl -R "$ARMHF_GL_TESTS" || return 1
  else
    ctest --preset "$preset" || return 1
  fi
  echo "=== $preset: $((SECONDS - start)) s"
}

# An app cross-built against the installed cross lucent, run under qemu.
cross_install() {
  local preset=$1 triple=$2 qemu=$3 start=$SECONDS
  echo "=== $preset: install, cross-build examples/ both ways, run under $qemu"
  bash tests/install/check_install.sh "build-$preset" "build-$preset-install" assets/scenes/demo.json \
    "$PWD/toolchains/$triple.cmake" "$(command -v "$qemu")" || return 1
  echo "=== $preset install: $((SECONDS - start)) s"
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

if [ "$tier" = quick ]; then
  start=$SECONDS
  run_preset release || { echo "=== release: FAILED"; exit 1; }
  rerun_gl "GLES2 minimums" "${minimum_device[@]}" || { echo "=== GLES2 minimums: FAILED"; exit 1; }
  rm -f build-*.configure.log build-*.build.log
  echo "=== quick tier passed in $((SECONDS - start)) s (the full run: bash tools/test.sh)"
  exit 0
fi

for preset in release asan aarch64 armhf; do
  if run_preset "$preset"; then
    if [ "$preset" = release ]; then
      rerun_gl "GLES2 minimums" "${minimum_device[@]}" || { echo "=== GLES2 minimums: FAILED"; status=1; }
      rerun_gl softpipe GALLIUM_DRIVER=softpipe || { echo "=== softpipe: FAILED"; status=1; }
    fi
    case $preset in
      armhf) GALLIUM_DRIVER=softpipe cross_install armhf arm-linux-gnueabihf qemu-arm-static || { echo "=== armhf install: FAILED"; status=1; } ;;
    esac
  else
    echo "=== $preset: FAILED"; status=1
  fi
done
start=$SECONDS
# 40 s a target keeps the whole run inside CI's budget with armhf added.
export LUCENT_FUZZ_SECONDS=${LUCENT_FUZZ_SECONDS:-40}
if bash tools/fuzz.sh; then
  echo "=== fuzz: $((SECONDS - start)) s"
else
  echo "=== fuzz: FAILED after $((SECONDS - start)) s"; status=1
fi
rm -f build-*.configure.log build-*.build.log
[ $status -eq 0 ] && echo "=== all presets passed" || echo "=== FAILED"
exit $status
