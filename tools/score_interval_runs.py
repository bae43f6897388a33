#!/usr/bin/python3
"""Tracks the ladders that measure the calibration of the score intervals (issue #14, item 4).

Each (ladder, seed offset, fps) is a copy of a committed ladder whose scenarios have `seed` raised
by the offset and `fps` set, tracked from pixels by `skiskill run --no-figures` (noise-free frames,
perfect first pose, as the committed scenarios are). The runs are left in OUT/<ladder>_s<offset>_f<fps>
for tools/score_intervals.py. Deterministic: the scenarios' seeds are fixed.

usage: score_interval_runs.py SKISKILL OUT [--sets ladder:offset:fps ... | --long]
"""
import argparse
import os
import re
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
LADDERS = {
    "paper": "scenarios/paper",
    "smoothness": "scenarios/knobs/smoothness",
    "stance": "scenarios/knobs/stance",
    "symmetry": "scenarios/knobs/symmetry",
    "trunk": "scenarios/knobs/trunk",
    # Clips of many periods (3-12), scored each period on its own and, with --pool-periods 2,
    # pooled (UncertaintyOptions::pool_min_periods): --long.
    "paper_8s": "scenarios/long/paper_8s",
    "smoothness_8s": "scenarios/long/smoothness_8s",
    "paper_20s": "scenarios/long/paper_20s",
    "smoothness_20s": "scenarios/long/smoothness_20s",
}
DEFAULT_SETS = [
    "smoothness:0:30",  # the tuning set (the only one the method was looked at on) ...
    "symmetry:0:30",    # ... and, for the model error only, this one (results/score_intervals)
    "paper:0:30", "paper:1000:30", "paper:2000:15", "paper:3000:60",
    "stance:0:30", "trunk:0:30",
    "smoothness:1000:30", "symmetry:1000:15", "trunk:1000:60",
    # Added after the model error's form was chosen on the sets above: a fresh held-out set that
    # nothing was chosen or tuned on (results/score_intervals/README.md).
    "paper:4000:60", "trunk:2000:15", "symmetry:2000:60", "smoothness:2000:15", "stance:1000:60",
    # Fresh again: added after the skiers stood on the snow and the model error was recalibrated,
    # to measure that calibration on runs it had never seen.
    "paper:5000:15", "stance:2000:15", "symmetry:3000:30", "trunk:3000:60", "smoothness:3000:60",
    "paper:6000:30",
    # Fresh a 4th time: added after eq. 7 undid the smoother's gain and the model error was
    # calibrated on a tuning set with an asymmetry ladder beside the smoothness one.
    # The symmetry ladder's skiers are the same at every seed (no random motion): fresh only at
    # frame rates not tracked before.
    "paper:7000:30", "symmetry:0:20", "stance:3000:30", "trunk:4000:15", "smoothness:4000:30",
    "symmetry:0:45",
]
# The long clips' sets (--long), for the coverage of clips of many periods, pooled or not: all held
# out (the pooling was looked at on the committed long ladders, seed offset 0, only).
LONG_SETS = [
    "paper_8s:1000:15", "smoothness_8s:1000:15", "paper_20s:1000:15", "smoothness_20s:1000:15",
    "paper_8s:2000:15", "smoothness_8s:2000:15",
    "paper_8s:1000:30", "smoothness_8s:1000:30", "paper_20s:1000:30", "smoothness_20s:1000:30",
    "paper_8s:2000:30", "smoothness_8s:2000:30",
    "paper_8s:1000:60", "smoothness_8s:1000:60", "paper_20s:1000:60", "smoothness_20s:1000:60",
    "paper_8s:2000:60", "smoothness_8s:2000:60",
]
# Not in the default sets: "smoothness:0:15" and "smoothness:0:60", the tuning set's twins at the
# other frame rates, for a model error calibrated per frame rate (score_intervals.py --tuning ...
# --model-error-per-fps; results/score_intervals/README.md). Track them into a folder of their own
# with the default sets: score_intervals.py counts every run it finds outside --tuning as held out.


def make_ladder(ladder, offset, fps, folder):
    src = os.path.join(ROOT, LADDERS[ladder])
    os.makedirs(folder, exist_ok=True)
    for name in sorted(os.listdir(src)):
        if not name.endswith(".yaml"):
            continue
        text = open(os.path.join(src, name)).read()
        if name != "ladder.yaml":
            seed = re.search(r"^seed: *(\d+)", text, re.M)
            text = re.sub(r"^seed: *\d+", "seed: %d" % (int(seed.group(1)) + offset), text,
                          flags=re.M)
            text = re.sub(r"^fps: *[0-9.]+", "fps: %s" % fps, text, flags=re.M)
            # Band-limited noise must stay below the frames' Nyquist frequency (scenarios/README).
            top = 0.45 * float(fps)
            text = re.sub(r"high_hz: *([0-9.]+)",
                          lambda m: "high_hz: %g" % min(float(m.group(1)), top), text)
            text = re.sub(r"low_hz: *([0-9.]+)",
                          lambda m: "low_hz: %g" % min(float(m.group(1)), 0.5 * top), text)
        with open(os.path.join(folder, name), "w") as f:
            f.write(text)
    return os.path.join(folder, "ladder.yaml")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("skiskill")
    parser.add_argument("out")
    parser.add_argument("--sets", nargs="*", default=DEFAULT_SETS)
    parser.add_argument("--long", action="store_true",
                        help="the long clips' sets (LONG_SETS) in place of --sets")
    args = parser.parse_args()
    if args.long:
        args.sets = LONG_SETS
    for spec in args.sets:
        ladder, offset, fps = spec.split(":")
        tag = "%s_s%s_f%s" % (ladder, offset, fps)
        run_dir = os.path.join(args.out, tag)
        if os.path.exists(os.path.join(run_dir, "report.json")):
            continue
        ladder_path = make_ladder(ladder, int(offset), fps, os.path.join(args.out, "ladders", tag))
        print("tracking", tag, flush=True)
        subprocess.run([args.skiskill, "run", ladder_path, "--out", run_dir, "--no-figures",
                        "--force"], check=False, stdout=subprocess.DEVNULL)
    return 0


if __name__ == "__main__":
    sys.exit(main())
