#!/usr/bin/env bash
# Fuzzing (libFuzzer, clang, ASan + UBSan): builds the fuzz preset
# (build-fuzz/), replays the saved findings in tests/data/fuzz/, then runs
# each target for a bounded time on a corpus made from the seeds. Exits
# non-zero on any crash, sanitizer report, leak, timeout or out-of-memory,
# printing the input's path. tools/test.sh runs it after the presets.
#   tools/fuzz.sh [scene|drc|glb]...   the targets (default: all three)
# Environment:
#   LUCENT_FUZZ_SECONDS   seconds per target (default 60)
#   LUCENT_FUZZ_JOBS      build parallelism (default: the build preset's)
#   LUCENT_FUZZ_KEEP_CORPUS=1   keep build-fuzz/corpus-NAME from the last
#                         run (default: start again from the seeds)
#   LUCENT_DRACO_SAMPLES  the Draco samples (default ../shared/data/draco)
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
seconds=${LUCENT_FUZZ_SECONDS:-60}
samples=${LUCENT_DRACO_SAMPLES:-$root/../shared/data/draco}
out=$root/build-fuzz
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(scene drc glb)

if [ ! -d "$samples" ]; then
  echo "fuzz: warning: no Draco samples at $samples (the drc and glb corpora start from in-repo seeds only)"
fi

echo "=== fuzz: configure and build (preset fuzz)"
mkdir -p "$out"
cmake --preset fuzz > "$out/fuzz.configure.log" 2>&1 || { cat "$out/fuzz.configure.log"; exit 1; }
cmake --build --preset fuzz ${LUCENT_FUZZ_JOBS:+-j "$LUCENT_FUZZ_JOBS"} > "$out/fuzz.build.log" 2>&1 ||
  { tail -n 40 "$out/fuzz.build.log"; exit 1; }

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=0:symbolize=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
if command -v llvm-symbolizer > /dev/null; then export ASAN_SYMBOLIZER_PATH=${ASAN_SYMBOLIZER_PATH:-$(command -v llvm-symbolizer)}; fi

# Per target: seeds (files or folders; missing ones skipped), -max_len, dictionary.
seeds_scene=("$root"/assets/scenes/*.json "$root"/tests/scenes/*.json "$root"/tests/fuzz/seeds/scene/*.json)
seeds_drc=("$samples"/*.drc "$root"/tests/data/draco/*.drc)
seeds_glb=("$samples"/*.glb "$root"/tests/data/gltf/* "$root"/assets/meshes/room.glb)
max_len_scene=16384 max_len_drc=8192 max_len_glb=32768
dict_scene=$root/tests/fuzz/scene.dict dict_drc="" dict_glb=$root/tests/fuzz/gltf.dict

status=0
for t in "${targets[@]}"; do
  case $t in scene|drc|glb) ;; *) echo "fuzz: unknown target $t (scene, drc or glb)"; exit 2 ;; esac
  bin=$out/bin/fuzz_$t
  seeds_var="seeds_$t[@]"; max_len_var="max_len_$t"; dict_var="dict_$t"
  corpus=$out/corpus-$t artifacts=$out/artifacts-$t log=$out/fuzz-$t.log
  failed=0

  # Saved findings first: each must now pass (tests/data/fuzz/NAME-*).
  regress=()
  for f in "$root"/tests/data/fuzz/"$t"-*; do [ -f "$f" ] && regress+=("$f"); done
  if [ ${#regress[@]} -gt 0 ]; then
    if "$bin" -rss_limit_mb=2048 -timeout=10 "${regress[@]}" > "$out/fuzz-$t.regress.log" 2>&1; then
      echo "=== fuzz $t: ${#regress[@]} saved finding(s) in tests/data/fuzz pass"
    else
      tail -n 60 "$out/fuzz-$t.regress.log"
      echo "=== fuzz $t: FAILED on a saved finding (tests/data/fuzz/$t-*; log $out/fuzz-$t.regress.log)"
      failed=1
    fi
  fi

  [ "${LUCENT_FUZZ_KEEP_CORPUS:-}" = 1 ] || rm -rf "$corpus"
  rm -rf "$artifacts"
  mkdir -p "$corpus" "$artifacts"
  for s in "${!seeds_var}"; do [ -f "$s" ] && cp "$s" "$corpus/"; done
  args=(-max_len="${!max_len_var}" -rss_limit_mb=2048 -timeout=10 -max_total_time="$seconds"
        -print_final_stats=1 -artifact_prefix="$artifacts/")
  [ -n "${!dict_var}" ] && args+=(-dict="${!dict_var}")
  echo "=== fuzz $t: $seconds s, $(ls "$corpus" | wc -l) seeds, -max_len=${!max_len_var} (log $log)"
  rc=0
  "$bin" "${args[@]}" "$corpus" > "$log" 2>&1 || rc=$?
  # libFuzzer's summary: its last status line (executions, cov:, corpus) and
  # "Done N runs in S second(s)" (after a finding: the executions until then).
  grep -E '^#[0-9]+[[:space:]]' "$log" | tail -n 1 || true
  grep -E '^Done [0-9]+ runs in ' "$log" ||
    sed -n 's/^stat::number_of_executed_units: *\([0-9]*\)/Stopped after \1 runs/p' "$log"
  if [ $rc -ne 0 ]; then
    # The report (the sanitizer's or libFuzzer's) from its first line.
    first=$(grep -n -m 1 -E '^==[0-9]+==|runtime error:|^fuzz: broken|^ERROR: libFuzzer' "$log" | cut -d: -f1 || true)
    if [ -n "$first" ]; then sed -n "$first,\$p" "$log" | head -n 80; else tail -n 40 "$log"; fi
    input=$(sed -n 's/.*Test unit written to \(.*\)$/\1/p' "$log" | tail -n 1)
    echo "=== fuzz $t: FAILED (exit $rc); input: ${input:-none written, see $log}"
    failed=1
  else
    echo "=== fuzz $t: no findings"
  fi
  [ $failed -eq 0 ] || status=1
done
[ $status -eq 0 ] && echo "=== fuzz: passed" || echo "=== fuzz: FAILED"
exit $status
