#!/usr/bin/env python3
"""Where the smoothness ratio (eq. 11) from pixels departs from the truth's: an error budget.

Usage: /usr/bin/python3 tools/error_budget.py OUT_DIR [OUT_DIR ...] --out RESULT_DIR
       /usr/bin/python3 tools/error_budget.py OUT_DIR --check-smoother

Each OUT_DIR is a `skiskill run` output folder of a synthetic ladder (report.json, and per skier
skiers/NAME/{track_raw,truth,truth_velocity,velocity,diagnostics}.csv). For every evaluated motion
(the 11 of eq. 11), every complete period the evaluator scored (report.json `periods`) and every
harmonic k, the amplitude S_k (eqs. 8-10) of five velocity series is taken:

  true         the generator's analytic velocity (truth_velocity.csv)
  fd_true      central differences of the true positions: a perfect track, differentiated
  kf_true      the tracker's Kalman/RTS smoother run on the true positions: a perfect track,
               smoothed (same model and options as tracker/smoother.cc, the solve's own standard
               errors): what the smoother alone does
  fd_raw       central differences of the raw per-frame track
  tracked      the smoothed velocity the evaluator scores (velocity.csv)
  kf_lik_true  the smoother with its process noise estimated from the raw track
               (tracker/smoother.h SmootherNoise::kLikelihood: per DOF, the accel sigma that
               maximises the Kalman filter's innovation likelihood of the raw track), run on the
               true positions: what that smoother alone does
  tracked_lik  the same smoother on the raw track: what `--smoother-noise likelihood` would score

The ratio's error, tracked - true, is split into the smoother's own effect on a perfect track
(kf_true - true) and what the tracking error adds through the smoother (tracked - kf_true). The
differentiation alternative (fd_raw, fd_true) is listed beside, and so is the same split for the
smoother whose noise is estimated from the track (kf_lik_true - true, tracked_lik - kf_lik_true).

--check-smoother: the Python smoother below, run on each skier's raw track and standard errors,
must give the velocity.csv that tracker/smoother.cc gave (to 1e-6), or exit 1: the kf_true column is
only meaningful while it does (CTest runs this on results/paper).

Writes RESULT_DIR/budget.csv (one row per skier, motion, period, harmonic), RESULT_DIR/ratios.csv
(one row per skier and motion: the ratio from each series) and RESULT_DIR/error_budget.png. Needs
numpy and matplotlib (Debian: python3-matplotlib) under /usr/bin/python3.
"""
import argparse
import csv
import json
import math
import os
import sys

import numpy as np

SMOOTHNESS = ["r_upper_leg.rx", "r_upper_leg.ry", "r_upper_leg.rz", "r_lower_leg.ry", "l_upper_leg.rx",
              "l_upper_leg.ry", "l_upper_leg.rz", "l_lower_leg.ry", "trunk.ty", "trunk.tz", "trunk.rz"]
SERIES = ["true", "fd_true", "kf_true", "fd_raw", "tracked", "kf_lik_true", "tracked_lik"]
MAIN_HARMONICS = 3  # eq. 11: the main components are k <= 3

# tracker/smoother.h's SmootherOptions defaults (the run's own options are not in report.json).
SMOOTHER = {"accel_sigma_rad": 3.0, "accel_sigma_m": 1.0, "strength": 1.0, "min_sigma_rad": 0.002,
            "min_sigma_m": 0.001, "min_accel_factor": 0.01, "max_accel_factor": 100.0}


def read_csv(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    if not rows:
        sys.exit(f"error_budget: {path}: empty file")
    header = rows[0]
    columns = {}
    for i, name in enumerate(header):
        values = []
        for r in rows[1:]:
            try:
                values.append(float(r[i]))
            except (ValueError, IndexError):
                values.append(math.nan)
        columns[name] = np.array(values)
    return columns


def log_likelihood(dt, q, sigma, floor, accel):
    """tracker/smoother.cc's InnovationLogLikelihood (measurement scale 1), in plain floats."""
    q11, q12, q22 = accel * accel * dt ** 3 / 3, accel * accel * dt * dt / 2, accel * accel * dt
    x0, x1 = q[0], 0.0
    p00, p01, p11 = floor * floor, 0.0, 1e4
    total = 0.0
    for i in range(len(q)):
        if i > 0:
            x0 += dt * x1
            p00, p01, p11 = (p00 + 2 * dt * p01 + dt * dt * p11 + q11, p01 + dt * p11 + q12,
                             p11 + q22)
        r = floor * floor if i == 0 else max(sigma[i], floor) ** 2 * SMOOTHER["strength"]
        s = p00 + r
        v = q[i] - x0
        if i >= 2:
            total -= 0.5 * (math.log(2 * math.pi * s) + v * v / s)
        g0, g1 = p00 / s, p01 / s
        x0, x1 = x0 + g0 * v, x1 + g1 * v
        p00, p01, p11 = p00 - g0 * p00, p01 - g0 * p01, p11 - g1 * p01
    return total


def golden_maximum(f, a, b):
    """tracker/smoother.cc's GoldenMaximum: 30 steps."""
    ratio = (math.sqrt(5.0) - 1) / 2
    c, d = b - ratio * (b - a), a + ratio * (b - a)
    fc, fd = f(c), f(d)
    for _ in range(30):
        if fc > fd:
            b, d, fd = d, c, fc
            c = b - ratio * (b - a)
            fc = f(c)
        else:
            a, c, fc = c, d, fd
            d = a + ratio * (b - a)
            fd = f(d)
    return c if fc > fd else d


def estimated_accel(dt, q, sigma, translation):
    """tracker/smoother.cc's EstimateSmootherNoise (kLikelihood, no measurement scale), one DOF."""
    fixed = SMOOTHER["accel_sigma_m" if translation else "accel_sigma_rad"]
    floor = SMOOTHER["min_sigma_m" if translation else "min_sigma_rad"]
    if len(q) < 8:
        return fixed
    low = math.log(fixed * SMOOTHER["min_accel_factor"])
    high = math.log(fixed * SMOOTHER["max_accel_factor"])

    def f(log_accel):
        return log_likelihood(dt, q, sigma, floor, math.exp(log_accel))

    grid = 41
    step = (high - low) / (grid - 1)
    values = [f(low + step * g) for g in range(grid)]
    best = max(range(grid), key=lambda g: (values[g], -g))
    x = golden_maximum(f, low + step * max(0, best - 1), low + step * min(grid - 1, best + 1))
    return math.exp(x) if f(x) >= values[best] else math.exp(low + step * best)


def rts_velocity(dt, q, sigma, translation, accel=None):
    """tracker/smoother.cc's SmoothTrajectory for one DOF: the smoothed velocity (with the fixed
    accel sigma, or the one given)."""
    if accel is None:
        accel = SMOOTHER["accel_sigma_m" if translation else "accel_sigma_rad"]
    floor = SMOOTHER["min_sigma_m" if translation else "min_sigma_rad"]
    n = len(q)
    F = np.array([[1.0, dt], [0.0, 1.0]])
    Q = accel * accel * np.array([[dt ** 3 / 3, dt * dt / 2], [dt * dt / 2, dt]])
    x = np.array([q[0], 0.0])
    P = np.diag([floor * floor, 1e4])
    xf, pf, xp, pp = [], [], [], []
    for i in range(n):
        if i > 0:
            x = F @ x
            P = F @ P @ F.T + Q
        xp.append(x.copy())
        pp.append(P.copy())
        s = max(sigma[i], floor)
        r = floor * floor if i == 0 else s * s * SMOOTHER["strength"]
        gain = P[:, 0] / (P[0, 0] + r)
        x = x + gain * (q[i] - x[0])
        P = P - np.outer(gain, P[0, :])
        xf.append(x.copy())
        pf.append(P.copy())
    xs = xf[-1]
    velocity = np.empty(n)
    velocity[-1] = xs[1]
    for i in range(n - 2, -1, -1):
        C = pf[i] @ F.T @ np.linalg.inv(pp[i + 1])
        xs = xf[i] + C @ (xs - xp[i + 1])
        velocity[i] = xs[1]
    return velocity


def amplitudes(x):
    """Eqs. 8-10 over one period of samples: S_k for k = 1 .. floor(n/2)."""
    n = len(x)
    j = np.arange(n)
    k = np.arange(1, n // 2 + 1)[:, None]
    a = 2.0 / n * (x * np.cos(2 * np.pi * k * j / n)).sum(axis=1)
    b = 2.0 / n * (x * np.sin(2 * np.pi * k * j / n)).sum(axis=1)
    return np.hypot(a, b) / 2


def ratio(s):
    return s[:MAIN_HARMONICS].sum() / s.sum()


def skier_series(folder, name):
    base = os.path.join(folder, "skiers", name)
    raw = read_csv(os.path.join(base, "track_raw.csv"))
    truth = read_csv(os.path.join(base, "truth.csv"))
    truth_velocity = read_csv(os.path.join(base, "truth_velocity.csv"))
    tracked = read_csv(os.path.join(base, "velocity.csv"))
    diagnostics = read_csv(os.path.join(base, "diagnostics.csv"))
    n = len(raw["t"])
    dt = raw["t"][1] - raw["t"][0]
    series = {}
    for motion in SMOOTHNESS:
        sigma = diagnostics["se." + motion][:n]
        translation = motion.startswith("trunk.t")
        accel = estimated_accel(dt, list(raw[motion]), list(sigma), translation)
        series[motion] = {
            "true": truth_velocity[motion][:n],
            "fd_true": np.gradient(truth[motion][:n], dt),
            "kf_true": rts_velocity(dt, truth[motion][:n], sigma, translation),
            "fd_raw": np.gradient(raw[motion], dt),
            "tracked": tracked[motion][:n],
            "kf_lik_true": rts_velocity(dt, truth[motion][:n], sigma, translation, accel),
            "tracked_lik": rts_velocity(dt, raw[motion], sigma, translation, accel),
        }
    return dt, series


def check_smoother(folders, tolerance=1e-6):
    """0 when rts_velocity reproduces every skier's velocity.csv from its raw track, else 1."""
    worst = 0.0
    for folder in folders:
        with open(os.path.join(folder, "report.json")) as f:
            names = [s["name"] for s in json.load(f)["skiers"]]
        for name in names:
            base = os.path.join(folder, "skiers", name)
            raw = read_csv(os.path.join(base, "track_raw.csv"))
            tracked = read_csv(os.path.join(base, "velocity.csv"))
            diagnostics = read_csv(os.path.join(base, "diagnostics.csv"))
            n = len(raw["t"])
            dt = raw["t"][1] - raw["t"][0]
            for motion in SMOOTHNESS:
                mine = rts_velocity(dt, raw[motion], diagnostics["se." + motion][:n],
                                    motion.startswith("trunk.t"))
                error = float(np.max(np.abs(mine - tracked[motion][:n])))
                worst = max(worst, error)
                if not error <= tolerance:
                    print(f"error_budget: {base}: {motion}: the smoother differs from velocity.csv by "
                          f"{error:.3g} (tolerance {tolerance:g})")
                    return 1
    print(f"error_budget: the smoother reproduces velocity.csv (largest difference {worst:.3g})")
    return 0


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs", nargs="+", help="skiskill run output folders")
    parser.add_argument("--out", help="folder for budget.csv, ratios.csv, the figure")
    parser.add_argument("--check-smoother", action="store_true",
                        help="compare this script's smoother with the run's velocity.csv, and exit")
    args = parser.parse_args()
    if args.check_smoother:
        sys.exit(check_smoother(args.runs))
    if not args.out:
        parser.error("--out is required")
    os.makedirs(args.out, exist_ok=True)
    budget_rows, ratio_rows = [], []
    for folder in args.runs:
        report_path = os.path.join(folder, "report.json")
        try:
            with open(report_path) as f:
                report = json.load(f)
        except (OSError, ValueError) as e:
            sys.exit(f"error_budget: {report_path}: {e}")
        ladder = os.path.basename(os.path.normpath(folder))
        for skier in report["skiers"]:
            name = skier["name"]
            if not os.path.exists(os.path.join(folder, "skiers", name, "truth.csv")):
                sys.exit(f"error_budget: {folder}/skiers/{name}: no truth.csv (a synthetic run is needed)")
            dt, series = skier_series(folder, name)
            for motion in SMOOTHNESS:
                ratios = {s: [] for s in SERIES}
                for p, period in enumerate(skier.get("periods", [])):
                    start = int(round(period["start_s"] / dt))
                    n = int(round(period["length_s"] / dt))
                    s = {k: amplitudes(v[start:start + n]) for k, v in series[motion].items()}
                    for key in SERIES:
                        ratios[key].append(ratio(s[key]))
                    for k in range(len(s["true"])):
                        budget_rows.append([ladder, name, motion, p, k + 1] +
                                           [f"{s[key][k]:.6g}" for key in SERIES])
                if ratios["true"]:
                    ratio_rows.append([ladder, name, motion] +
                                      [f"{np.mean(ratios[key]):.4f}" for key in SERIES])
    with open(os.path.join(args.out, "budget.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["ladder", "skier", "motion", "period", "k"] + ["S_" + s for s in SERIES])
        w.writerows(budget_rows)
    with open(os.path.join(args.out, "ratios.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["ladder", "skier", "motion"] + ["ratio_" + s for s in SERIES])
        w.writerows(ratio_rows)
    summarise(ratio_rows, budget_rows, args.out)


def summarise(ratio_rows, budget_rows, out):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    skiers = []
    for r in ratio_rows:
        if (r[0], r[1]) not in skiers:
            skiers.append((r[0], r[1]))
    print(f"{'skier':28s} " + " ".join(f"{s:>11s}" for s in SERIES) +
          "   smoother  tracking  smoother_lik  tracking_lik")
    mean_ratio = {}
    for ladder, name in skiers:
        rows = [r for r in ratio_rows if (r[0], r[1]) == (ladder, name)]
        m = {s: np.mean([float(r[3 + i]) for r in rows]) for i, s in enumerate(SERIES)}
        mean_ratio[(ladder, name)] = m
        print(f"{ladder + '/' + name:28s} " + " ".join(f"{m[s]:11.3f}" for s in SERIES) +
              f"   {m['kf_true'] - m['true']:+8.3f}  {m['tracked'] - m['kf_true']:+8.3f}"
              f"  {m['kf_lik_true'] - m['true']:+12.3f}  {m['tracked_lik'] - m['kf_lik_true']:+12.3f}")

    fig, axes = plt.subplots(1, 2, figsize=(13, 4.8))
    # Left: per skier, the ratio's error split into the smoother's and the tracking's share.
    labels = [f"{ladder}/{name}" for ladder, name in skiers]
    x = np.arange(len(skiers))
    smoother = [mean_ratio[s]["kf_true"] - mean_ratio[s]["true"] for s in skiers]
    tracking = [mean_ratio[s]["tracked"] - mean_ratio[s]["kf_true"] for s in skiers]
    fd = [mean_ratio[s]["fd_raw"] - mean_ratio[s]["true"] for s in skiers]
    axes[0].bar(x - 0.27, smoother, 0.27, label="smoother on a perfect track (kf_true - true)")
    axes[0].bar(x, tracking, 0.27, label="tracking error through it (tracked - kf_true)")
    axes[0].bar(x + 0.27, fd, 0.27, label="alternative: central differences (fd_raw - true)")
    axes[0].axhline(0, color="k", lw=0.8)
    axes[0].set_xticks(x)
    axes[0].set_xticklabels(labels, rotation=40, ha="right", fontsize=8)
    axes[0].set_ylabel("error of the mean smoothness ratio (eq. 11)")
    axes[0].legend(fontsize=7)
    axes[0].set_title("where the ratio's error comes from")
    # Right: the amplitude error per harmonic, mean over motions, periods and skiers.
    kmax = max(int(r[4]) for r in budget_rows)
    for key, style in [("kf_true", "-"), ("tracked", "-"), ("fd_raw", "--"), ("fd_true", ":"),
                       ("tracked_lik", "-.")]:
        i = 5 + SERIES.index(key)
        err = []
        for k in range(1, kmax + 1):
            d = [float(r[i]) - float(r[5]) for r in budget_rows if int(r[4]) == k]
            err.append(np.mean(d) if d else np.nan)
        axes[1].plot(range(1, kmax + 1), err, style, label=f"S_k({key}) - S_k(true)")
    axes[1].axvline(MAIN_HARMONICS + 0.5, color="grey", lw=0.8)
    axes[1].axhline(0, color="k", lw=0.8)
    axes[1].set_xlabel("harmonic k (k <= 3: main components)")
    axes[1].set_ylabel("mean amplitude error (rad/s, m/s)")
    axes[1].legend(fontsize=7)
    axes[1].set_title("per harmonic")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "error_budget.png"), dpi=110)


if __name__ == "__main__":
    main()
