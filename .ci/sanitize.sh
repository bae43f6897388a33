#!/usr/bin/env bash
# CI sanitizer jobs (run by .ci/run after the main tests; also runnable alone):
#   asan: build-asan with -DSKISKILL_SANITIZE=address,undefined, the module unit tests, the cli
#         tests and a reduced end-to-end set; any ASan/UBSan/LSan report fails the job.
#   tsan: build-tsan with -DSKISKILL_SANITIZE=thread, only the skiskill program, run on the --jobs
#         paths: `skiskill run --jobs 2` on tests/tsan/ladder.yaml (three short clips for two
#         workers), `skiskill sweep --jobs 2` on tests/tsan/sweep.yaml (two cells of that ladder);
#         any data race fails the job, but for those .ci/tsan.supp lists
#         (inside uninstrumented Mesa/LLVM/OpenCV/GDAL, and one open finding in assimp).
# LeakSanitizer: .ci/lsan.supp suppresses the 480 bytes Mesa keeps under OSMesaMakeCurrent.
# Usage: bash .ci/sanitize.sh [asan] [tsan]   (default: both)
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
# shellcheck source=.ci/ninja.sh
source .ci/ninja.sh
jobs=("$@")
[ ${#jobs[@]} -eq 0 ] && jobs=(asan tsan)

header() { printf '\n==== %s ====\n' "$*"; }

# Unit tests: every case of the modules' Catch2 executables and of the CLI (catch_discover_tests
# names them "common:<case>", the prefix's space lost).
asan_unit='^(common|body|render|scenarios|evaluator|tracker|cli|camera_cli|fit):'
# Reduced end-to-end set: two scenario files rendered by the program, and the sweep test case that
# runs a cell end to end.
asan_e2e='^scenario_file: (paper/expert_a|knobs/smoothness/jerk4) '
# Left out, to keep CI within its time (each still runs in the main job):
# - two cli:run cases that render and track a whole ladder (a plain-suit one of 4 skiers, 100 s
#   under ASan; a two-skier one run twice, 88 s). The lost-skier cli:run case runs the same
#   pipeline under ASan, and what the two add (run's summary, its exit status) is string
#   formatting;
# - bad_input (89 s: every subcommand on malformed files; not even built here): the readers it
#   reaches are fuzzed under ASan + UBSan by .ci/fuzz.sh, and their unit tests run here;
# - cli:evaluate's command-line-order case (32 s): the evaluator's unit tests run here.
asan_skip='^(cli:run (names the neighbours whose order may be wrong|exits 0 for a ladder that only ranks)|cli:evaluate takes skiers in command-line order)'

asan() {
  header "sanitizer job: AddressSanitizer + UndefinedBehaviorSanitizer (build-asan)"
  local start=$SECONDS
  # -O1 -g1: line tables for the reports (file:line in every frame), and less to compile: under
  # ASan tracker.cc took 84 s at -O2 -g, 52 s at -O2 -g1, 30 s at -O1 -g1; the build went from
  # 964 s (-O2 -g) to 803 s (-O2 -g1). The tests run 9-42 % slower at -O1 than at -O2 (two
  # tracker tests: 33.5 -> 36.7 s, 38.6 -> 54.9 s), less than the build saves. A unity build
  # (CMAKE_UNITY_BUILD: each target's sources compiled a few to a file, their headers parsed once)
  # with Ninja: 436 s, against 625 s without unity (Ninja) and 720 s unity with Make (.ci/ninja.sh).
  ninja_folder build-asan
  cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG" \
        -DSKISKILL_SANITIZE=address,undefined -DCMAKE_UNITY_BUILD=ON
  # Only what the selection below runs (not the pipeline/ tests): less to build.
  cmake --build build-asan -j2 --target skiskill test_common test_body test_render test_scenarios \
    test_evaluator test_tracker test_cli test_camera_cli test_fit
  echo "asan: built in $((SECONDS - start)) s"
  export ASAN_OPTIONS=abort_on_error=1:detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1
  export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
  export LSAN_OPTIONS="suppressions=$root/.ci/lsan.supp:print_suppressions=0"
  ctest --test-dir build-asan --output-on-failure -j2 --no-tests=error -R "$asan_unit|$asan_e2e" \
    -E "$asan_skip"
  echo "asan: done in $((SECONDS - start)) s"
}

# How build-tsan/skiskill is started: plainly, or under `setarch -R` (below).
tsan_launcher=()

# clang 14's ThreadSanitizer needs the address space of a kernel with at most 28 bits of mmap
# randomisation; on a kernel with more (vm.mmap_rnd_bits = 32, the default of many newer kernels)
# every instrumented program dies at start with "FATAL: ThreadSanitizer: unexpected memory
# mapping". Probe once; if that is what happens, run without address-space randomisation
# (setarch -R), or, as root, lower vm.mmap_rnd_bits to 28. If neither helps, the job fails and
# says why: it never passes without having run.
tsan_probe() {
  local probe=build-tsan/probe.log
  if build-tsan/skiskill --version >"$probe" 2>&1; then
    echo "tsan: probe ok (vm.mmap_rnd_bits=$(cat /proc/sys/vm/mmap_rnd_bits 2>/dev/null || echo '?'))"
    return 0
  fi
  cat "$probe"
  if ! grep -q "unexpected memory mapping" "$probe"; then
    echo "tsan: FAILED: the instrumented skiskill does not start (above)" >&2
    return 1
  fi
  echo "tsan: this kernel randomises mmap with $(cat /proc/sys/vm/mmap_rnd_bits 2>/dev/null || echo '?')" \
       "bits, more than clang 14's ThreadSanitizer supports; trying setarch -R"
  if setarch "$(uname -m)" -R build-tsan/skiskill --version >"$probe" 2>&1; then
    tsan_launcher=(setarch "$(uname -m)" -R)
    echo "tsan: running under setarch -R"
    return 0
  fi
  cat "$probe"
  if [ "$(id -u)" -eq 0 ] && sysctl -w vm.mmap_rnd_bits=28 && build-tsan/skiskill --version >"$probe" 2>&1; then
    echo "tsan: running with vm.mmap_rnd_bits lowered to 28"
    return 0
  fi
  cat "$probe"
  echo "tsan: FAILED: ThreadSanitizer cannot run on this kernel (no setarch -R, no sysctl)" >&2
  return 1
}

# Runs build-tsan/skiskill "$@". Exit 0, or 3 (a ranking disagreed: the pipeline ran, which is all
# this job asks) passes; anything else, a ThreadSanitizer report (exit 66) included, fails.
tsan_run() {
  local start=$SECONDS rc=0
  echo "tsan: skiskill $*"
  "${tsan_launcher[@]}" build-tsan/skiskill "$@" || rc=$?
  echo "tsan: exit $rc after $((SECONDS - start)) s"
  if [ "$rc" -ne 0 ] && [ "$rc" -ne 3 ]; then
    echo "tsan: FAILED: skiskill $* exited with $rc" >&2
    return 1
  fi
}

tsan() {
  header "sanitizer job: ThreadSanitizer on the --jobs paths (build-tsan, skiskill only)"
  local start=$SECONDS
  # -g1: line tables for the reports, less to compile than -g.
  ninja_folder build-tsan
  cmake -S . -B build-tsan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O2 -g1 -DNDEBUG" \
        -DSKISKILL_SANITIZE=thread -DSKISKILL_BUILD_TESTS=OFF -DCMAKE_UNITY_BUILD=ON
  cmake --build build-tsan -j2 --target skiskill
  echo "tsan: built in $((SECONDS - start)) s"
  export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$root/.ci/tsan.supp"
  export LP_NUM_THREADS=0  # no llvmpipe worker threads: the threads are skiskill's (.ci/tsan.supp)
  tsan_probe
  local out=build-tsan/runs
  rm -rf "$out"
  # Short clips (2 s at 15 fps): the threads are what is checked. The smooth-vs-jerky pair of 3 s
  # clips at 30 fps and tests/small_sweep.yaml, used until 2026-12-21, took 89 + 165 s here under
  # TSan; these 53 + 102 s.
  tsan_run run tests/tsan/ladder.yaml --jobs 2 --out "$out/run" --no-figures --quiet
  tsan_run sweep tests/tsan/sweep.yaml --jobs 2 --out "$out/sweep" --no-figures --quiet
  echo "tsan: done in $((SECONDS - start)) s"
}

for job in "${jobs[@]}"; do
  case "$job" in
    asan) asan ;;
    tsan) tsan ;;
    *) echo "sanitize.sh: unknown job '$job' (asan, tsan)" >&2; exit 2 ;;
  esac
done
