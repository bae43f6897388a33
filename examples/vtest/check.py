#!/usr/bin/env python3
"""The vtest example's report and assertions (examples/vtest/README.md).

check.py OUT SKISKILL: reads OUT/track/diagnostics.csv, OUT/track/track.csv and velocity.csv, and
OUT/blob_width.csv (blob_width.cc), runs `SKISKILL evaluate --track OUT/track --period STEP` into
OUT/scores.json, writes OUT/report.json and OUT/report.md, and exits 1 when an assertion of
issue #13 fails:
  - silhouette_iou >= 0.5 on at least 90% of the frames;
  - no frame lost;
  - the step period found in the track agrees within 10% with the one found, independently of the
    tracker, in the oscillation of the foreground blob's width.

Periods. The track's: the gait's stride period T is the lag of the highest autocorrelation peak,
between 0.6 and 2.0 s, of the difference of the two hip flexions (r_upper_leg.ry -
l_upper_leg.ry, the anti-phase part of the legs' swing); the step period is T / 2. The blob's: the
lag of the highest autocorrelation peak, between 0.3 and 1.6 s, of the blob's width (detrended by
a quadratic: the walker recedes). Both with parabolic interpolation of the peak. The human's: toe_offs.csv beside this script holds
the frames, marked by eye on the clip, at which a foot leaves the ground (its sole first seen from
behind); the step period is the least-squares slope of those of the steady walk (column `steady`)
against their count, with its standard error. It is reported beside the others, each estimate's
difference from it too, and checked like the blob width's (within 10%). A period counts
as found only where the autocorrelation at its peak is at least 0.2 (about 2 standard errors of an
autocorrelation of 100 samples of noise): a peak below that is no rhythm. Gait scores:
the left-right similarity at the half-period lag of walking (each leg pair's velocity correlation,
right at t against left at t + T/2, the legs being half a stride apart) and the smoothness (eq. 11)
of each motion over every complete step, from `skiskill evaluate --track` run with --period T/2.
"""
import csv
import json
import subprocess
import math
import os
import sys

import numpy as np

MIN_PEAK_AUTOCORRELATION = 0.2

PAIRS = [("edging", "r_upper_leg.rx", "l_upper_leg.rx"),
         ("hip_flexion", "r_upper_leg.ry", "l_upper_leg.ry"),
         ("hip_twist", "r_upper_leg.rz", "l_upper_leg.rz"),
         ("knee_flexion", "r_lower_leg.ry", "l_lower_leg.ry")]


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def peak_lag(x, lo, hi):
    """The lag (frames, interpolated) of the highest local autocorrelation maximum in [lo, hi]."""
    x = np.asarray(x, float) - np.mean(x)
    if not np.any(x):
        return None, None
    ac = np.correlate(x, x, "full")[len(x) - 1:]
    ac = ac / ac[0]
    best = None
    for k in range(max(1, lo), min(hi, len(ac) - 2) + 1):
        if ac[k] > ac[k - 1] and ac[k] >= ac[k + 1] and (best is None or ac[k] > ac[best]):
            best = k
    if best is None:
        return None, None
    a, b, c = ac[best - 1], ac[best], ac[best + 1]
    shift = 0.5 * (a - c) / (a - 2 * b + c) if (a - 2 * b + c) != 0 else 0.0
    return best + shift, float(b)


def lagged_correlation(right, left, lag):
    """Correlation of right[t] with left[t + lag] (lag in frames, rounded)."""
    k = int(round(lag))
    if k <= 0 or k >= len(right) - 3:
        return None
    a, b = np.asarray(right[:-k]), np.asarray(left[k:])
    if np.std(a) == 0 or np.std(b) == 0:
        return None
    return float(np.corrcoef(a, b)[0, 1])


def main():
    out = sys.argv[1]
    diagnostics = read_csv(os.path.join(out, "track", "diagnostics.csv"))
    track = read_csv(os.path.join(out, "track", "track.csv"))
    velocity = read_csv(os.path.join(out, "track", "velocity.csv"))
    blob = read_csv(os.path.join(out, "blob_width.csv"))
    with open(os.path.join(out, "track", "camera.json")) as f:
        fps = json.load(f)["fps"]
    frames = len(diagnostics)
    statuses = [r["status"] for r in diagnostics]
    iou = [float(r["silhouette_iou"]) if r["silhouette_iou"] else 0.0 for r in diagnostics]
    share_iou = float(sum(v >= 0.5 for v in iou) / frames)
    col = lambda rows, k: np.array([float(r[k]) for r in rows])
    hips = col(track, "r_upper_leg.ry") - col(track, "l_upper_leg.ry")
    stride_lag, stride_ac = peak_lag(hips, int(0.6 * fps), int(2.0 * fps))
    width = col(blob, "width_px")
    t = np.arange(len(width))
    width_detrended = width - np.polyval(np.polyfit(t, width, 2), t)
    blob_lag, blob_ac = peak_lag(width_detrended, int(0.3 * fps), int(1.6 * fps))
    found = lambda lag, ac: lag is not None and ac >= MIN_PEAK_AUTOCORRELATION
    track_step_s = float(stride_lag / 2 / fps) if found(stride_lag, stride_ac) else None
    blob_period_s = float(blob_lag / fps) if found(blob_lag, blob_ac) else None
    # Also tracker-free: the blob's height bobs once per step (the pelvis rises at mid-stance).
    height = col(blob, "height_px")
    height_detrended = height - np.polyval(np.polyfit(t, height, 2), t)
    height_lag, height_ac = peak_lag(height_detrended, int(0.3 * fps), int(1.6 * fps))
    blob_height_period_s = float(height_lag / fps) if found(height_lag, height_ac) else None
    # Seen from behind, a walker's legs hardly spread sideways, and the blob's width swings with
    # the body's sway, once per stride: compared with the track's stride too (reported only; the
    # check is the issue's, step against width).
    stride_vs_width = (abs(2 * track_step_s - blob_period_s) / blob_period_s
                       if track_step_s and blob_period_s else None)
    agreement = (abs(track_step_s - blob_period_s) / blob_period_s
                 if track_step_s and blob_period_s else None)
    # The human's: the toe-offs marked by eye (README), the steady walk's.
    marks = [float(r["frame"]) for r in read_csv(os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                                              "toe_offs.csv")) if r["steady"] == "1"]
    count = np.arange(len(marks), dtype=float)
    slope, intercept = np.polyfit(count, marks, 1)
    residual = np.asarray(marks) - (slope * count + intercept)
    slope_se = math.sqrt(residual @ residual / (len(marks) - 2) / np.sum((count - count.mean()) ** 2))
    hand_step_s, hand_step_se_s = float(slope / fps), float(slope_se / fps)
    against_hand = lambda period_s, per_step=1: (abs(period_s / per_step - hand_step_s) / hand_step_s
                                                 if period_s else None)
    hand = {"step_s": hand_step_s, "step_standard_error_s": hand_step_se_s, "steps": len(marks) - 1,
            "from_frame": marks[0], "to_frame": marks[-1],
            "relative_difference": {"track_step": against_hand(track_step_s),
                                    "blob_height_as_step": against_hand(blob_height_period_s),
                                    "blob_width_as_step": against_hand(blob_period_s),
                                    "blob_width_as_stride": against_hand(blob_period_s, 2)}}
    similarity = {}
    for name, r, l in PAIRS:
        similarity[name] = (lagged_correlation(col(velocity, r), col(velocity, l), stride_lag / 2)
                            if track_step_s else None)
    scores_path = os.path.join(out, "scores.json")
    # Smoothness over every step; where eq. 11 cannot resolve a step (too few frames per step for
    # its harmonics at 10 fps, evaluate refuses), over every stride, and the report says which.
    smoothness_unit, refusals = None, []
    for unit, period in (("step", track_step_s), ("stride", 2 * track_step_s if track_step_s else None)):
        if not period:
            break
        command = [sys.argv[2], "evaluate", "--track", os.path.join(out, "track"), "--name",
                   "vtest_walker", "--period", "%.6f" % period]
        with open(scores_path, "w") as f:
            evaluated = subprocess.run(command, stdout=f, stderr=subprocess.PIPE, text=True)
        if evaluated.returncode == 0:
            smoothness_unit = unit
            break
        refusals.append(unit + ": " + evaluated.stderr.strip())
        os.remove(scores_path)
    smoothness, smoothness_refusals = None, refusals
    if os.path.exists(scores_path) and track_step_s:  # without a step period, no steps to score
        with open(scores_path) as f:
            skier = json.load(f)["skiers"][0]
        smoothness = {"over_every": smoothness_unit, "per_motion": skier["smoothness"],
                      "mean_over_periods": skier["scores"]["smoothness"],
                      "each_period": [p["smoothness"] for p in skier.get("periods", [])],
                      "periods_scored": skier.get("periods_scored"),
                      "period_s": skier.get("period_s"),
                      "segmentation": skier.get("period_segmentation")}
    smoothness_refusals = refusals
    checks = {
        "silhouette_iou_at_least_0.5_on_90_percent": bool(share_iou >= 0.9),
        "no_frame_lost": "lost" not in statuses,
        "step_period_within_10_percent_of_blob_width": bool(agreement is not None and agreement <= 0.1),
        "step_period_within_10_percent_of_hand_marked": bool(
            hand["relative_difference"]["track_step"] is not None
            and hand["relative_difference"]["track_step"] <= 0.1),
    }
    report = {
        "frames": frames, "fps": fps,
        "status_counts": {s: statuses.count(s) for s in ("ok", "weak", "lost")},
        "reacquired_frames": [int(r["frame"]) for r in diagnostics
                              if r["message"].startswith("re-acquired")],
        "limb_search_frames": sum("searched back onto it" in r["message"] for r in diagnostics),
        "silhouette_iou": {"share_at_least_0.5": share_iou, "min": min(iou),
                           "median": float(np.median(iou))},
        "pelvis_height_m": {"min": float(col(track, "trunk.tz").min()),
                            "max": float(col(track, "trunk.tz").max())},
        "step_period": {"track_s": track_step_s, "track_stride_autocorrelation": stride_ac,
                        "track_stride_peak_s": float(stride_lag / fps) if stride_lag else None,
                        "blob_width_s": blob_period_s, "blob_width_autocorrelation": blob_ac,
                        "relative_difference": agreement,
                        "blob_height_s": blob_height_period_s,
                        "blob_height_autocorrelation": height_ac,
                        "track_stride_vs_blob_width_relative_difference": stride_vs_width,
                        "hand_marked": hand},
        "similarity_at_half_stride_lag": similarity,
        "smoothness": smoothness,
        "smoothness_refused": smoothness_refusals,
        "checks": checks,
    }
    with open(os.path.join(out, "report.json"), "w") as f:
        json.dump(report, f, indent=2)
    fmt = lambda v: "-" if v is None else ("%.3f" % v if isinstance(v, float) else str(v))
    lines = ["# vtest walker: report", "",
             "| what | value |", "| --- | --- |",
             "| frames | %d at %g fps |" % (frames, fps),
             "| status ok / weak / lost | %d / %d / %d |" % tuple(report["status_counts"][s] for s in ("ok", "weak", "lost")),
             "| re-acquired at | %s |" % (report["reacquired_frames"] or "none"),
             "| frames where the limb search moved a limb | %d |" % report["limb_search_frames"],
             "| silhouette IoU >= 0.5 | %.0f%% of frames (min %.2f, median %.2f) |" % (100 * share_iou, min(iou), np.median(iou)),
             "| pelvis height | %.2f - %.2f m |" % (report["pelvis_height_m"]["min"], report["pelvis_height_m"]["max"]),
             "| step period, track (half the hip-flexion stride) | %s s (highest peak at %s s stride, autocorrelation %s) |" % (fmt(track_step_s), fmt(report["step_period"]["track_stride_peak_s"]), fmt(stride_ac)),
             "| step period, blob width | %s s (autocorrelation %s) |" % (fmt(blob_period_s), fmt(blob_ac)),
             "| relative difference (the check) | %s |" % fmt(agreement),
             "| step period, blob height (tracker-free) | %s s (autocorrelation %s) |" % (fmt(blob_height_period_s), fmt(height_ac)),
             "| track stride (2 x step) against blob width, relative difference (not a check) | %s |" % fmt(stride_vs_width),
             "| step period, hand-marked toe-offs (%d steps, frames %g-%g) | %s s (standard error %s s) |" % (
                 hand["steps"], hand["from_frame"], hand["to_frame"], fmt(hand_step_s), fmt(hand_step_se_s)),
             "| against the hand-marked step: track step / blob height / blob width as a step / blob width as a stride | %s |" % (
                 " / ".join(fmt(hand["relative_difference"][k]) for k in
                            ("track_step", "blob_height_as_step", "blob_width_as_step", "blob_width_as_stride"))),
             ] + ["| similarity at T/2 lag, %s | %s |" % (k, fmt(v)) for k, v in similarity.items()]
    if not smoothness:
        lines.append("| smoothness (eq. 11) over every step | not scored: no step period found in the track |")
    else:
        lines.append("| smoothness (eq. 11), mean over every %s (%s scored, %s s, %s) | %s |" % (
            smoothness["over_every"], smoothness["periods_scored"], fmt(smoothness["period_s"]),
            smoothness["segmentation"], fmt(smoothness["mean_over_periods"])))
        lines.append("| smoothness, each %s | %s |" % (smoothness["over_every"], " ".join(fmt(v) for v in smoothness["each_period"])))
        lines += ["| smoothness, %s | %s |" % (k, fmt(v)) for k, v in smoothness["per_motion"].items()]
    lines += ["| evaluate refused, %s |  |" % r.replace("|", "/") for r in smoothness_refusals]
    lines += ["", "| check (issue #13) | passed |", "| --- | --- |"] + [
        "| %s | %s |" % (k, "yes" if v else "**no**") for k, v in checks.items()]
    with open(os.path.join(out, "report.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))
    # VTEST_REQUIRED_CHECKS (comma-separated names of `checks`): only those decide the exit status,
    # for the CTest that holds the checks that pass while another is known to fail (the report
    # still says which failed). Unset: every check.
    required = [c for c in os.environ.get("VTEST_REQUIRED_CHECKS", "").split(",") if c]
    unknown = [c for c in required if c not in checks]
    if unknown:
        sys.stderr.write("check.py: VTEST_REQUIRED_CHECKS names no such check: %s (checks: %s)\n"
                         % (", ".join(unknown), ", ".join(checks)))
        return 2
    return 0 if all(checks[c] for c in (required or checks)) else 1


if __name__ == "__main__":
    sys.exit(main())
