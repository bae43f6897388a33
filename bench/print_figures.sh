#!/usr/bin/env bash
# Builds the benchmarks and prints the figures the README and the notes quote: renderer ms/frame,
# tracker ms/frame beside DIS (the ratio), evaluator time per skier, the program's start-up, peak
# memory of tracking a 1000-frame sequence, and the default run's wall time split by stage.
# Usage: bash bench/print_figures.sh   (from the repository root, after the README's set-up)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build="$root/build-bench"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DSKISKILL_BUILD_BENCH=ON -DSKISKILL_BUILD_TESTS=OFF > /dev/null
cmake --build "$build" -j2 > /dev/null
json() { "$1" --benchmark_format=json 2>/dev/null; }
echo "== renderer (640x480, $("$build/skiskill" --version))"
json "$build/bench/render_bench" | /usr/bin/python3 -c '
import json, sys
for b in json.load(sys.stdin)["benchmarks"]:
    print("  %-34s %6.2f ms/frame  (draw %.2f, read colour %.2f, read ids+depth+flow %.2f; %d triangles)" % (
        b["name"].replace("/real_time", ""), b["real_time"], b["draw_ms"], b["read_grey_ms"], b["read_truth_ms"], b["triangles"]))'
echo "== tracker beside DISOpticalFlow PRESET_ULTRAFAST (same frames)"
json "$build/bench/tracker_bench" | /usr/bin/python3 -c '
import json, sys
b = {x["name"].replace("/real_time", ""): x for x in json.load(sys.stdin)["benchmarks"]}
dis, tracker = b["BM_DisUltrafast"]["real_time"], b["BM_Tracker"]["real_time"]
print("  DIS ultrafast %.2f ms/frame, tracker %.2f ms/frame (render %.2f, solve %.2f): %.1f x DIS" % (
    dis, tracker, b["BM_Tracker"]["render_ms"], b["BM_Tracker"]["solve_ms"], tracker / dis))'
echo "== evaluator"
json "$build/bench/evaluator_bench" | /usr/bin/python3 -c '
import json, sys
for b in json.load(sys.stdin)["benchmarks"]:
    print("  %-28s %8.3f %s" % (b["name"], b["real_time"], b["time_unit"]))'
echo "== start-up: skiskill --version, 20 runs (OpenCV's codecs and video reader load on first use)"
/usr/bin/python3 - "$build/skiskill" <<'PY'
import statistics, subprocess, sys, time
times = []
for _ in range(20):
    start = time.perf_counter()
    subprocess.run([sys.argv[1], "--version"], check=True, stdout=subprocess.DEVNULL)
    times.append(1000 * (time.perf_counter() - start))
print("  median %.1f ms, min %.1f ms" % (statistics.median(times), min(times)))
PY
echo "== peak memory, tracking 1000 frames"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# Gliding slowly toward the camera (5 m in 33 s): a skier who never leaves a pixel would be the
# background's mode there, and the hand fit would be refused (docs/tracker.md, "Short clips").
printf 'name: long\nduration_s: 33.3\nfps: 30\nslalom: {speed_mps: 0.15, start_x_m: -2.5}\n' > "$work/long.yaml"
"$build/skiskill" render "$work/long.yaml" --out "$work/frames" --no-ground-truth --quiet
/usr/bin/time -f "  %M KB peak resident, %e s wall for %C" "$build/skiskill" track "$work/frames" --init "$work/frames/init.csv" --out "$work/track" --quiet 2>&1 | sed "s|$work|TMP|g"
echo "== the default run (4 skiers, ~90 frames each, 640x480, 2 jobs)"
/usr/bin/time -f "  %e s wall" "$build/skiskill" run --out "$work/run" --quiet 2>&1
/usr/bin/python3 -c '
import json, sys
r = json.load(open(sys.argv[1]))
for t in r["tracking"]:
    s = t["seconds"]
    print("  %-13s render %.2f s, track %.2f s (%d frames, %.1f ms/frame)" % (t["name"], s["render"], s["track"], t["frames"], 1000 * s["track"] / t["frames"]))
print("  evaluation %.2f s, figures %.2f s, pipeline wall %.2f s" % (sum(t["seconds"]["evaluate"] for t in r["tracking"]), r["figures_s"], r["wall_s"]))' "$work/run/report.json"
