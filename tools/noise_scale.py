#!/usr/bin/python3
"""The tracking noise's scale against the solve's standard errors, and its correlation from frame
to frame (tracker/smoother.h, NoiseDrawOptions se_scale and error_correlation).

For each `skiskill run` output folder given (a synthetic ladder, noise-free frames: each skier's
skiers/NAME/{track_raw,truth,diagnostics}.csv), and each of the 11 motions eq. 11 scores: the raw
track's frame-to-frame error std(diff(q_raw - q_true)) / sqrt(2) over the RMS of the solve's
standard error (diagnostics.csv `se.DOF`, frames that have one), and the AR(1) coefficient phi
of the error, 1 + 2 x the lag-1 autocorrelation of diff(q_raw - q_true) (an AR(1) error's
differences have lag-1 autocorrelation -(1 - phi) / 2). Prints every pair and the medians, the
values se_scale and error_correlation are set to when measured on the tuning set:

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
        out[dof] = (frame_to_frame / math.sqrt(sum(x * x for x in se) / len(se)),
                    1 + 2 * lag1_autocorrelation([error[i + 1] - error[i] for i in range(n - 1)]))
    return out


def lag1_autocorrelation(x):
    mean = sum(x) / len(x)
    d = [v - mean for v in x]
    variance = sum(v * v for v in d)
    if variance == 0:
        return 0.0
    return sum(d[i] * d[i + 1] for i in range(len(d) - 1)) / variance


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    ratios, phis = [], []
    for run in sys.argv[1:]:
        skiers = os.path.join(run, "skiers")
        if not os.path.isdir(skiers):
            sys.exit("%s: not a skiskill run output folder (no skiers/)" % run)
        for name in sorted(os.listdir(skiers)):
            for dof, (ratio, phi) in ratios_of(os.path.join(skiers, name)).items():
                print("%s %s %s se_scale %.3f phi %.3f" % (run, name, dof, ratio, phi))
                ratios.append(ratio)
                phis.append(phi)
    print("se_scale: median %.3f over %d (skier, motion) pairs; range %.2f-%.2f" %
          (statistics.median(ratios), len(ratios), min(ratios), max(ratios)))
    print("error_correlation phi: median %.3f; range %.2f-%.2f" %
          (statistics.median(phis), min(phis), max(phis)))


if __name__ == "__main__":
    main()
