#!/usr/bin/python3
"""Calibration of the score intervals and de-biased scores (issue #14, items 3 and 4).

For every run folder made by tools/score_interval_runs.py (each a `skiskill run` of one ladder at
one seed offset and frame rate), re-scores the tracked skiers with
`skiskill evaluate --track skiers/NAME ...` (the tracked velocity, noise draws from the solve's
standard errors: evaluator/README.md) and compares with the truth's scores in the run's
report.json. Writes OUT/skier_runs.csv (one row per skier-run and preset: truth, paper's tracked
score, de-biased, interval, covered), OUT/coverage.csv (per preset and set: n, coverage),
OUT/summary.txt and OUT/score_intervals.png. The tuning set (smoothness_s0_f30, the only one the
noise scale was measured on, and symmetry_s0_f30, which with it is the only data the model error
is measured on) is reported apart from the held-out sets. A skier whose track had weak
frames claims no coverage (the program reports measured_coverage null for it): such rows are kept
in skier_runs.csv (column `weak`) and left out of every coverage and error table.

usage: score_intervals.py SKISKILL RUNS OUT [--gate G] [--band H [--band-z Z]] [--pool-periods P]
       [--se-scale S]
       [--correlation PHI]
       [--min-velocity-gain G]
       [--smoother-noise fixed|likelihood [--smoother-estimate-scale]] [--recalibrate-model-error
       [--tuning RUN ...] [--model-error-per-fps]]

With --smoother-noise every track_raw.csv is smoothed again with that smoother
(`evaluate --resmooth`) and scored: the same raw tracks, another smoother (tracker/smoother.h).
"""
import argparse
import csv
import json
import math
import os
import subprocess
import sys

PRESETS = ["similarity", "smoothness", "combined"]
# The model error is measured on both; the noise scale and its correlation (tools/noise_scale.py)
# on the first only. The second, an asymmetry ladder, was added when eq. 7 undid the smoother's
# gain: the smoothness ladder's legs move alike, so it cannot show eq. 7's error on a skier whose
# legs do not (results/score_intervals/README.md).
TUNING = {"smoothness_s0_f30", "symmetry_s0_f30"}
# Held out and fresh: added after the model error's form was chosen on the other held-out runs.
FRESH = {"paper_s4000_f60", "trunk_s2000_f15", "symmetry_s2000_f60", "smoothness_s2000_f15",
         "stance_s1000_f60"}
# Held out and fresh again: added after the skiers stood on the snow and the model error was
# recalibrated, to measure that calibration on runs it had never seen.
FRESH3 = {"paper_s5000_f15", "stance_s2000_f15", "symmetry_s3000_f30", "trunk_s3000_f60",
          "smoothness_s3000_f60", "paper_s6000_f30"}
# Fresh a 4th time: added after eq. 7 undid the smoother's gain and the tuning set took the
# symmetry ladder, to measure that calibration on runs it had never seen.
# (The symmetry ladder's skiers are the same at every seed; it is fresh only at new frame rates, 20
# and 45 fps, which the 15 and 60 fps rows of the program's measured coverage stand for.)
FRESH4 = {"paper_s7000_f30", "symmetry_s0_f20", "stance_s3000_f30", "trunk_s4000_f15",
          "smoothness_s4000_f30", "symmetry_s0_f45"}
# The frame rates the program reports a measured coverage for (UncertaintyOptions::
# measured_coverage): each run counts in the row nearest its frame rate in ratio.
COVERAGE_FPS = [15, 30, 60]


def mark_duplicates(rows, tuning_runs):
    """Marks the rows of every (run, skier) whose ladder, frame rate, skier and scores (truth and
    tracked, every preset) equal those of one seen before, tuning runs first: set "duplicate",
    duplicate_of that run. Returns [(run, skier, duplicate_of)]."""
    by_skier = {}
    for r in rows:
        by_skier.setdefault((r["run"], r["skier"]), []).append(r)
    seen, duplicates = {}, []
    for (run, skier), skier_rows in sorted(by_skier.items(),
                                           key=lambda item: (item[0][0] not in tuning_runs,
                                                             item[0])):
        key = (run.rsplit("_s", 1)[0], fps_of(run), skier,
               tuple((r["preset"], r["truth"], r["tracked"]) for r in skier_rows))
        for r in skier_rows:
            r["duplicate_of"] = seen.get(key, "")
        if key in seen:
            for r in skier_rows:
                r["set"] = "duplicate"
            duplicates.append((run, skier, seen[key]))
        else:
            seen[key] = run
    return duplicates


def fps_of(tag):
    """The frame rate of a run folder named LADDER_sOFFSET_fFPS."""
    return int(tag.rsplit("_f", 1)[1])


def coverage_fps(tag):
    """The measured-coverage row (COVERAGE_FPS) a run counts in: the nearest in ratio."""
    return min(COVERAGE_FPS, key=lambda f: abs(math.log(fps_of(tag) / f)))


def evaluate(skiskill, run_dir, names, extra):
    command = [skiskill, "evaluate"]
    for name in names:
        command += ["--track", os.path.join(run_dir, "skiers", name)]
    out = subprocess.run(command + extra, check=True, capture_output=True, text=True).stdout
    return json.loads(out)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("skiskill")
    parser.add_argument("runs")
    parser.add_argument("out")
    parser.add_argument("--gate", type=float)
    parser.add_argument("--band", type=int,
                        help="the gate's neighbourhood half width (evaluate --noise-band; -1: none)")
    parser.add_argument("--band-z", type=float, help="its test's z (evaluate --noise-band-z)")
    parser.add_argument("--pool-periods", type=int,
                        help="clips of at least this many periods decide eq. 11's harmonics on "
                        "the periods' pooled power (evaluate --pool-periods; 0: never)")
    parser.add_argument("--se-scale", type=float)
    parser.add_argument("--correlation", type=float,
                        help="the noise draws' frame-to-frame correlation (0: white)")
    parser.add_argument("--min-velocity-gain", type=float,
                        help="the smoother's attenuation undone down to this gain (1: not undone)")
    parser.add_argument("--no-figure", action="store_true")
    parser.add_argument("--smoother-noise", choices=["fixed", "likelihood"],
                        help="re-smooth each track_raw.csv with this smoother (evaluate --resmooth)")
    parser.add_argument("--smoother-estimate-scale", action="store_true",
                        help="with --smoother-noise likelihood: estimate the measurement scale too")
    parser.add_argument("--compare", metavar="OUT_BEFORE",
                        help="another output of this script on the same runs: paired errors")
    parser.add_argument("--recalibrate-model-error", action="store_true",
                        help="widen the noise's intervals by a model error measured on the tuning "
                        "set of this very run (the floor: the de-biased score's RMS error; per "
                        "correction: sqrt(sum error^2 / sum correction^2)), as evaluator/"
                        "uncertainty.h does, in place of the reported ones (for a smoother other "
                        "than the one the defaults were measured with)")
    parser.add_argument("--tuning", nargs="+", metavar="RUN",
                        help="with --recalibrate-model-error: these run folders are the tuning set "
                        "(default: %s)" % " ".join(sorted(TUNING)))
    parser.add_argument("--model-error-per-fps", action="store_true",
                        help="with --recalibrate-model-error: calibrate each frame rate on the "
                        "tuning runs at that frame rate only")
    args = parser.parse_args()
    tuning_runs = set(args.tuning) if args.tuning else TUNING
    extra = []
    if args.smoother_noise is not None:
        extra += ["--resmooth", "--smoother-noise", args.smoother_noise]
        if args.smoother_estimate_scale:
            extra += ["--smoother-estimate-scale"]
    if args.gate is not None:
        extra += ["--noise-gate", str(args.gate)]
    if args.band is not None:
        extra += ["--noise-band", str(args.band)]
    if args.band_z is not None:
        extra += ["--noise-band-z", str(args.band_z)]
    if args.pool_periods is not None:
        extra += ["--pool-periods", str(args.pool_periods)]
    if args.se_scale is not None:
        extra += ["--noise-se-scale", str(args.se_scale)]
    if args.correlation is not None:
        extra += ["--noise-correlation", str(args.correlation)]
    if args.min_velocity_gain is not None:
        extra += ["--min-velocity-gain", str(args.min_velocity_gain)]
    rows, orders, rankings = [], [], []
    for tag in sorted(os.listdir(args.runs)):
        report_path = os.path.join(args.runs, tag, "report.json")
        if not os.path.exists(report_path):
            continue
        report = json.load(open(report_path))
        truth = {s["name"]: s for s in report["truth"]["skiers"]}
        names = [s["name"] for s in report["skiers"]]
        weak = set(report.get("rests_on_weak_tracks", []))
        scored = evaluate(args.skiskill, os.path.join(args.runs, tag), names, extra)
        for s in scored["skiers"]:
            for preset in PRESETS:
                interval = s["intervals"]["scores"][preset]
                true = truth[s["name"]]["scores"][preset]
                rows.append({
                    "set": "tuning" if tag in tuning_runs else "held_out", "run": tag,
                    "skier": s["name"], "weak": int(s["name"] in weak), "preset": preset,
                    "truth": true,
                    "tracked": s["scores"][preset], "debiased": interval["estimate"],
                    "lower": interval["noise_only"]["lower"],
                    "upper": interval["noise_only"]["upper"],
                    "covered": int(interval["noise_only"]["lower"] <= true <=
                                   interval["noise_only"]["upper"]),
                    "lower_m": interval["lower"],
                    "upper_m": interval["upper"],
                    "covered_m": int(interval["lower"] <= true <= interval["upper"]),
                })
        truth_rank = report["truth"]["ranking"]
        for preset in PRESETS:
            rankings.append({"run": tag, "preset": preset,
                             "same_as_truth": int(scored["ranking"][preset] == truth_rank[preset])})
        for preset, pairs in scored.get("order_probability", {}).items():
            order = truth_rank[preset]
            for pair in pairs:
                right = order.index(pair["better"]) < order.index(pair["worse"])
                orders.append({"run": tag, "preset": preset, "better": pair["better"],
                               "worse": pair["worse"], "probability": pair["probability"],
                               "rests_on_weak_track": int(pair["rests_on_weak_track"]),
                               "right_in_truth": int(right)})
    # A skier-run identical to one already counted (a skier whose motion the seed does not reach:
    # every symmetry knob skier, and jerk0, stance0, wobble0, at the same frame rate) is the same
    # data twice, not another measurement: its rows are marked "duplicate" and left out of every
    # table (tuning runs first, so that no held-out row repeats a tuning one).
    duplicates = mark_duplicates(rows, tuning_runs)
    duplicate_runs = {run for run in {r["run"] for r in rows}
                      if all(r["set"] == "duplicate" for r in rows if r["run"] == run)}
    orders = [o for o in orders if o["run"] not in duplicate_runs]
    rankings = [r for r in rankings if r["run"] not in duplicate_runs]
    recalibrated = {}
    if args.recalibrate_model_error:
        # evaluator/uncertainty.cc's WithModelError on the noise's interval, with the sd measured
        # on this run's tuning set only; upper at most 1 as the program clamps it.
        # Per frame rate (--model-error-per-fps): each row's from the tuning runs at its frame rate.
        def calibration(preset, fps):
            tuning = [r for r in rows if r["set"] == "tuning" and r["preset"] == preset and
                      not r["weak"] and (not args.model_error_per_fps or
                                         fps_of(r["run"]) == fps)]
            if not tuning:
                sys.exit("score_intervals: no tuning skier-run without weak frames for %s%s: give "
                         "--tuning runs that exist in RUNS%s" %
                         (preset, " at %d fps" % fps if args.model_error_per_fps else "",
                          ", at every frame rate" if args.model_error_per_fps else ""))
            errors = sum((r["debiased"] - r["truth"]) ** 2 for r in tuning)
            corrections = sum((r["tracked"] - r["debiased"]) ** 2 for r in tuning)
            floor = (errors / len(tuning)) ** 0.5
            per_correction = (errors / corrections) ** 0.5 if corrections > 0 else 0.0
            return floor, per_correction
        all_fps = sorted({fps_of(r["run"]) for r in rows})
        for preset in PRESETS:
            # One calibration per frame rate, or one for all (the same for every frame rate).
            if args.model_error_per_fps:
                by_fps = {fps: calibration(preset, fps) for fps in all_fps}
                for fps in sorted({fps_of(r["run"]) for r in rows if r["set"] == "tuning"}):
                    recalibrated["%s at %d fps" % (preset, fps)] = by_fps[fps]
            else:
                pooled = calibration(preset, None)
                by_fps = {fps: pooled for fps in all_fps}
                recalibrated[preset] = pooled
            for r in rows:
                if r["preset"] != preset:
                    continue
                floor, per_correction = by_fps[fps_of(r["run"])]
                sd = max(floor, per_correction * abs(r["tracked"] - r["debiased"]))
                z = 1.959964 * sd
                r["lower_m"] = r["debiased"] - math.hypot(r["debiased"] - r["lower"], z)
                r["upper_m"] = min(1.0, r["debiased"] + math.hypot(r["upper"] - r["debiased"], z))
                r["covered_m"] = int(r["lower_m"] <= r["truth"] <= r["upper_m"])
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, "skier_runs.csv"), "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        writer.writeheader()
        writer.writerows(rows)
    with open(os.path.join(args.out, "order_probability.csv"), "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(orders[0].keys()))
        writer.writeheader()
        writer.writerows(orders)
    lines = ["noise gate %s, band %s, band z %s, se scale %s, correlation %s, min velocity gain %s, "
             "smoother %s%s (defaults when '-')" %
             (args.gate if args.gate is not None else "-",
              args.band if args.band is not None else "-",
              args.band_z if args.band_z is not None else "-",
              args.se_scale if args.se_scale is not None else "-",
              args.correlation if args.correlation is not None else "-",
              args.min_velocity_gain if args.min_velocity_gain is not None else "-",
              args.smoother_noise or "- (velocity.csv as tracked)",
              " with measurement scale" if args.smoother_estimate_scale else "")]
    if args.pool_periods is not None:
        lines[0] += "; pool periods %d" % args.pool_periods
    if recalibrated:
        lines.append("model error recalibrated on the tuning set (floor sd, per correction): " +
                     ", ".join("%s %.4f, %.3f" % (p, *c) for p, c in recalibrated.items()))
        lines.append("(the intervals and their coverage only: the neighbour-order probabilities "
                     "below are the program's, with its default model error)")
    lines.append("")
    lines.append("| set | preset | skier-runs | coverage, noise | coverage, with model error | "
                 "mean abs error tracked | mean abs error de-biased | max abs error de-biased | "
                 "mean width, noise | mean width, with model error |")
    lines.append("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    coverage_rows = []
    groups = [("tuning", lambda r: r["set"] == "tuning"),
              ("held_out", lambda r: r["set"] == "held_out"),
              ("of which fresh", lambda r: r["set"] == "held_out" and r["run"] in FRESH),
              ("of which fresh (3rd)", lambda r: r["set"] == "held_out" and r["run"] in FRESH3),
              ("of which fresh (4th)", lambda r: r["set"] == "held_out" and r["run"] in FRESH4)]
    for group, member in groups:
        for preset in PRESETS:
            sel = [r for r in rows if member(r) and r["preset"] == preset and not r["weak"]]
            if not sel:
                continue
            n = len(sel)
            cov = sum(r["covered"] for r in sel) / n
            e_tr = sum(abs(r["tracked"] - r["truth"]) for r in sel) / n
            e_db = sum(abs(r["debiased"] - r["truth"]) for r in sel) / n
            m_db = max(abs(r["debiased"] - r["truth"]) for r in sel)
            width = sum(r["upper"] - r["lower"] for r in sel) / n
            cov_m = sum(r["covered_m"] for r in sel) / n
            width_m = sum(r["upper_m"] - r["lower_m"] for r in sel) / n
            coverage_rows.append({"set": group, "preset": preset, "n": n, "coverage": cov,
                                  "coverage_with_model_error": cov_m,
                                  "mean_abs_error_tracked": e_tr, "mean_abs_error_debiased": e_db,
                                  "max_abs_error_debiased": m_db, "mean_width": width,
                                  "mean_width_with_model_error": width_m})
            lines.append("| %s | %s | %d | %.1f%% | %.1f%% | %.4f | %.4f | %.4f | %.4f | %.4f |" %
                         (group, preset, n, 100 * cov, 100 * cov_m, e_tr, e_db, m_db, width,
                          width_m))
    with open(os.path.join(args.out, "coverage.csv"), "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(coverage_rows[0].keys()))
        writer.writeheader()
        writer.writerows(coverage_rows)
    lines.append("")
    lines.append("Left out, identical to a skier-run counted already (%d): %s" % (
        len(duplicates), ", ".join("%s/%s = %s" % d for d in duplicates) or "none"))
    weak_runs = sorted({(r["run"], r["skier"]) for r in rows if r["weak"]})
    lines.append("Left out, tracks with weak frames (no coverage claimed): %s" %
                 (", ".join("%s/%s" % w for w in weak_runs) or "none"))
    lines.append("")
    lines.append("Held out by frame rate (each run in the row of COVERAGE_FPS nearest its own: "
                 "20 fps in 15's, 45 in 60's):")
    lines.append("")
    lines.append("| fps | preset | skier-runs | coverage, noise | coverage, with model error | "
                 "mean abs error tracked | mean abs error de-biased | max abs error de-biased |")
    lines.append("| --- | --- | --- | --- | --- | --- | --- | --- |")
    for fps in sorted({coverage_fps(r["run"]) for r in rows}):
        for preset in PRESETS:
            sel = [r for r in rows if r["set"] == "held_out" and r["preset"] == preset and
                   coverage_fps(r["run"]) == fps and not r["weak"]]
            if not sel:
                continue
            n = len(sel)
            lines.append("| %d | %s | %d | %.1f%% | %.1f%% | %.4f | %.4f | %.4f |" % (
                fps, preset, n, 100 * sum(r["covered"] for r in sel) / n,
                100 * sum(r["covered_m"] for r in sel) / n,
                sum(abs(r["tracked"] - r["truth"]) for r in sel) / n,
                sum(abs(r["debiased"] - r["truth"]) for r in sel) / n,
                max(abs(r["debiased"] - r["truth"]) for r in sel)))
    lines.append("")
    lines.append("Rankings from pixels (paper's eq. 12) equal to the truth's: " + ", ".join(
        "%s %s" % (r["run"], "".join(p[:2] if r2["same_as_truth"] else "--"
                                     for p in PRESETS
                                     for r2 in rankings if r2["run"] == r["run"] and
                                     r2["preset"] == p))
        for r in rankings if r["preset"] == PRESETS[0]) +
        " (si sm co: similarity, smoothness, combined; -- differs); %d of %d" %
        (sum(r["same_as_truth"] for r in rankings), len(rankings)))
    if args.compare:
        before = {}
        with open(os.path.join(args.compare, "skier_runs.csv")) as f:
            for r in csv.DictReader(f):
                before[(r["run"], r["skier"], r["preset"])] = r
        lines.append("")
        lines.append("Against %s, the same skier-runs, held out (error = |score − truth|):" %
                     args.compare)
        lines.append("")
        lines.append("| preset | score | mean error before | mean error now | better | worse |")
        lines.append("| --- | --- | --- | --- | --- | --- |")
        for preset in PRESETS:
            sel = [r for r in rows if r["set"] == "held_out" and r["preset"] == preset and
                   not r["weak"]]
            for key in ["tracked", "debiased"]:
                now = [abs(r[key] - r["truth"]) for r in sel]
                was = [abs(float(before[(r["run"], r["skier"], preset)][key]) - r["truth"])
                       for r in sel]
                lines.append("| %s | %s | %.4f | %.4f | %d | %d |" % (
                    preset, "paper's" if key == "tracked" else "de-biased", sum(was) / len(was),
                    sum(now) / len(now), sum(n < w - 1e-9 for n, w in zip(now, was)),
                    sum(n > w + 1e-9 for n, w in zip(now, was))))
    held = [o for o in orders if o["run"] not in tuning_runs and not o["rests_on_weak_track"]]
    if held:
        right = [o for o in held if o["right_in_truth"]]
        lines.append("")
        lines.append("neighbour orders (held out, not resting on a weak track): %d pairs, %d right "
                     "in the truth; mean stated probability %.3f, share right %.3f" %
                     (len(held), len(right), sum(o["probability"] for o in held) / len(held),
                      len(right) / len(held)))
    lines.append("")
    lines.append("| run | skier | preset | truth | tracked | de-biased | interval, noise | "
                 "with model error |")
    lines.append("| --- | --- | --- | --- | --- | --- | --- | --- |")
    for r in rows:
        lines.append("| %s | %s | %s | %.3f | %.3f | %.3f | [%.3f, %.3f]%s | [%.3f, %.3f]%s |" %
                     (r["run"], r["skier"], r["preset"], r["truth"], r["tracked"], r["debiased"],
                      r["lower"], r["upper"], "" if r["covered"] else " miss", r["lower_m"],
                      r["upper_m"], "" if r["covered_m"] else " miss"))
    open(os.path.join(args.out, "summary.txt"), "w").write("\n".join(lines) + "\n")
    print("\n".join(line for line in lines if not line.startswith("| ") or
                    not any(line.startswith("| %s_" % l) for l in
                            ["paper", "smoothness", "stance", "symmetry", "trunk"])))
    if not args.no_figure:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, axes = plt.subplots(1, 3, figsize=(12, 4))
        for ax, preset in zip(axes, PRESETS):
            sel = [r for r in rows if r["preset"] == preset and r["set"] != "duplicate"]
            for key, color, label in [("tracked", "tab:orange", "paper's, from pixels"),
                                      ("debiased", "tab:blue", "de-biased, the noise's interval alone")]:
                xs = [r["truth"] for r in sel]
                ys = [r[key] for r in sel]
                if key == "debiased":
                    ax.errorbar(xs, ys, yerr=[[r["debiased"] - r["lower_m"] for r in sel],
                                              [r["upper_m"] - r["debiased"] for r in sel]],
                                fmt="none", color="tab:blue", alpha=0.4, elinewidth=0.8,
                                label="interval with model error (nominal 95%)")
                    ax.errorbar(xs, ys, yerr=[[r["debiased"] - r["lower"] for r in sel],
                                              [r["upper"] - r["debiased"] for r in sel]],
                                fmt="o", ms=3, color=color, label=label, elinewidth=1.6)
                else:
                    ax.plot(xs, ys, "x", ms=4, color=color, label=label)
            lo = min(min(r["truth"], r["lower_m"]) for r in sel) - 0.02
            ax.plot([lo, 1.01], [lo, 1.01], "k-", lw=0.6)
            ax.set_title(preset)
            ax.set_xlabel("score from the truth")
        axes[0].set_ylabel("score from pixels")
        axes[0].legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(os.path.join(args.out, "score_intervals.png"), dpi=90)
    return 0


if __name__ == "__main__":
    sys.exit(main())
