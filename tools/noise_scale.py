#!/usr/bin/python3
"""The tracking noise's scale against the solve's standard errors (tracker/smoother.h, se_scale).

For each `skiskill run` output folder given (a synthetic ladder, noise-free frames: each skier's
skiers/NAME/{track_raw,truth,diagnostics}.csv), and each of the 11 motions eq. 11 scores: the raw
track's frame-to-frame error std(diff(q_raw - q_true)) / sqrt(2) over the RMS of the solve's
standard error (diagnostics.csv `se.DOF`, frames that have one). Prints every ratio and their
median, the value `NoiseDrawOptions::se_scale` is set to when measured on the tuning set:

  ./build/skiskill run scenarios/knobs/smoothness/ladder.yaml --out /tmp/smoothness --no-figures
  /usr/bin/python3 tools/noise_scale.py /tmp/smoothness
"""
import csv
import math
import os
import statistics
import sys

MOTIONS = ["r_upper_leg.rx", "r_upper_leg.ry", "r_upper_leg.rz", "r_lower_leg.ry",
           "l_upper_leg.rx", "l_upper_leg.ry", "l_upper_leg.rz", "l_lower_leg.ry",
           "trunk.ty", "trunk.tz", "trunk.rz"]


def read(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def ratios_of(skier_dir):
    raw = read(os.path.join(skier_dir, "track_raw.csv"))
    truth = read(os.path.join(skier_dir, "truth.csv"))
    diagnostics = read(os.path.join(skier_dir, "diagnostics.csv"))
    n = min(len(raw), len(truth))
    if n < 3:
        raise ValueError("%s: fewer than 3 tracked frames" % skier_dir)
    out = {}
    for dof in MOTIONS:
        error = [float(raw[i][dof]) - float(truth[i][dof]) for i in range(n)]
        frame_to_frame = statistics.pstdev(
            [error[i + 1] - error[i] for i in range(n - 1)]) / math.sqrt(2)
        se = [float(r["se." + dof]) for r in diagnostics
              if r.get("se." + dof, "") not in ("", "nan")]
        if not se:
            raise ValueError("%s: diagnostics.csv has no se.%s" % (skier_dir, dof))
        out[dof] = frame_to_frame / math.sqrt(sum(x * x for x in se) / len(se))
    return out


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    ratios = []
    for run in sys.argv[1:]:
        skiers = os.path.join(run, "skiers")
        if not os.path.isdir(skiers):
            sys.exit("%s: not a skiskill run output folder (no skiers/)" % run)
        for name in sorted(os.listdir(skiers)):
            for dof, ratio in ratios_of(os.path.join(skiers, name)).items():
                print("%s %s %s %.3f" % (run, name, dof, ratio))
                ratios.append(ratio)
    print("median %.3f over %d (skier, motion) pairs; range %.2f-%.2f" %
          (statistics.median(ratios), len(ratios), min(ratios), max(ratios)))


if __name__ == "__main__":
    main()
