#!/usr/bin/env bash
# CI fuzzing job: builds build-fuzz (clang, libFuzzer, ASan + UBSan), runs the regression and seed
# CTests, then fuzzes each target for FUZZ_SECONDS (default 10) from its seed corpus. Any crash,
# leak, timeout or broken property fails the job; the input that did it is kept under
# build-fuzz/artifacts/<target>/ (copy it to fuzz/regressions/<target>/open/, see fuzz/README.md).
# Prints per target: executions, exec/s, cov (edges) and ft (features) at the end of its run.
# Usage: bash .ci/fuzz.sh [target...]   (default: all)   FUZZ_SECONDS=600 for a longer run.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${FUZZ_SECONDS:-10}
all=(scenario ladder sweep body_model trajectory_csv trajectory_roundtrip camera_json cell_json)
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=("${all[@]}")

printf '\n==== fuzzing job: libFuzzer, %s s per target (build-fuzz) ====\n' "$seconds"
start=$SECONDS
# shellcheck source=.ci/ninja.sh
source .ci/ninja.sh
ninja_folder build-fuzz
CC=clang CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -gline-tables-only" -DSKISKILL_FUZZ=ON \
  -DSKISKILL_SANITIZE=address,undefined -DSKISKILL_BUILD_TESTS=OFF -DCMAKE_UNITY_BUILD=ON
cmake --build build-fuzz -j2 --target skiskill_fuzz
echo "fuzz: built in $((SECONDS - start)) s"

export ASAN_OPTIONS=abort_on_error=1:detect_leaks=1
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
export SKISKILL_FUZZ_TOLERATE_OPEN=1  # fuzz past the open findings (fuzz/regressions/README.md)
ctest --test-dir build-fuzz --output-on-failure -j2 --no-tests=error -L fuzz

work=build-fuzz/run
rm -rf "$work"
failed=()
summary=()
for target in "${targets[@]}"; do
  printf '\n---- fuzz_%s ----\n' "$target"
  corpus=$work/corpus/$target
  artifacts=$work/../artifacts/$target
  mkdir -p "$corpus" "$artifacts"
  bash fuzz/seed_corpus.sh "$target" "$corpus"
  case "$target" in
    scenario | ladder | sweep | body_model) dict=(-dict=fuzz/dicts/yaml.dict) ;;
    trajectory_csv) dict=(-dict=fuzz/dicts/csv.dict) ;;
    camera_json | cell_json) dict=(-dict=fuzz/dicts/json.dict) ;;
    *) dict=() ;;
  esac
  log=$work/$target.log
  rc=0
  build-fuzz/fuzz/fuzz_"$target" "$corpus" -max_total_time="$seconds" -timeout=20 \
    -rss_limit_mb=2560 -max_len=16384 -print_final_stats=1 -artifact_prefix="$artifacts/" "${dict[@]}" \
    >"$log" 2>&1 || rc=$?
  # The end of the log without libFuzzer's progress lines: final stats, or the finding.
  grep -av -E 'NEW_FUNC|^#[0-9]+.*(NEW|REDUCE|pulse)|# Uses: ' "$log" | tail -n 30 || true
  last=$(grep -aE '^#[0-9]+' "$log" | tail -n 1 || true)
  runs=$(grep -aE '^stat::number_of_executed_units:' "$log" | awk '{print $2}' || true)
  speed=$(grep -aE '^stat::average_exec_per_sec:' "$log" | awk '{print $2}' || true)
  cov=$(sed -nE 's/.* cov: ([0-9]+).*/\1/p' <<<"$last")
  ft=$(sed -nE 's/.* ft: ([0-9]+).*/\1/p' <<<"$last")
  summary+=("$(printf '%-22s %10s %8s %7s %7s  %s' "$target" "${runs:-?}" "${speed:-?}" "${cov:-?}" \
    "${ft:-?}" "$([ $rc -eq 0 ] && echo ok || echo "FAILED (exit $rc)")")")
  [ $rc -eq 0 ] || failed+=("$target")
done

printf '\n==== fuzzing summary (%s s per target) ====\n' "$seconds"
printf '%-22s %10s %8s %7s %7s  %s\n' target executions exec/s cov ft result
printf '%s\n' "${summary[@]}"
echo "fuzz: done in $((SECONDS - start)) s"
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz: FAILED: ${failed[*]} (inputs under build-fuzz/artifacts/)" >&2
  exit 1
fi
