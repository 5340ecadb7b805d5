#!/usr/bin/env bash
# README command 2: the whole test suite. Native release build, the
# ASan+UBSan build, and the aarch64 cross build run under qemu-user, each
# through ctest (labels unit and gl); then the fuzz targets under ASan +
# UBSan, LUCENT_FUZZ_SECONDS (60) each (tools/fuzz.sh). .ci/run runs exactly
# this.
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

for preset in release asan aarch64; do
  run_preset "$preset" || { echo "=== $preset: FAILED"; status=1; }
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
