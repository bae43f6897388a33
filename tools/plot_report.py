#!/usr/bin/env python3
"""Draws the figures of a `skiskill run` output folder, in the paper's style, and report.html.

Usage: /usr/bin/python3 tools/plot_report.py OUT_DIR
Reads OUT_DIR/report.json and OUT_DIR/skiers/NAME/{velocity,truth_velocity}.csv and overlay/;
writes OUT_DIR/figures/*.png and OUT_DIR/report.html (one self-contained page: the ranking table,
then the figures, then the diagnostics). Needs matplotlib (Debian: python3-matplotlib).
"""
import base64
import csv
import html
import json
import multiprocessing
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.image as mpimg  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402

LEG_PAIRS = [("edging", "r_upper_leg.rx", "l_upper_leg.rx"), ("hip_flexion", "r_upper_leg.ry", "l_upper_leg.ry"),
             ("hip_twist", "r_upper_leg.rz", "l_upper_leg.rz"), ("knee_flexion", "r_lower_leg.ry", "l_lower_leg.ry")]
SMOOTHNESS = ["r_upper_leg.rx", "r_upper_leg.ry", "r_upper_leg.rz", "r_lower_leg.ry", "l_upper_leg.rx",
              "l_upper_leg.ry", "l_upper_leg.rz", "l_lower_leg.ry", "trunk.ty", "trunk.tz", "trunk.rz"]
PAPER_RANKING = {  # eqs. 13 and 14 of the paper, best first
    "similarity": ["expert_b", "expert_a", "beginner", "intermediate"],
    "smoothness": ["expert_a", "expert_b", "intermediate", "beginner"],
    "combined": ["expert_a", "expert_b", "intermediate", "beginner"],
}


def read_csv(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    return {name: [float(r[i]) for r in rows[1:]] for i, name in enumerate(rows[0])}


def save(fig, out, name):
    path = os.path.join(out, "figures", name)
    fig.savefig(path, dpi=80)
    plt.close(fig)
    return path


def grouped_bars(ax, labels, groups, values, ylabel):
    width = 0.8 / max(1, len(groups))
    for g, group in enumerate(groups):
        xs = [i + (g - (len(groups) - 1) / 2) * width for i in range(len(labels))]
        ax.bar(xs, [values[group].get(l) or 0 for l in labels], width, label=group)
    ax.set_xticks(range(len(labels)))
    ax.set_xticklabels(labels, rotation=30, ha="right")
    ax.set_ylabel(ylabel)
    ax.legend(fontsize=8)


def load(out):
    report = json.load(open(os.path.join(out, "report.json")))
    skiers = [s["name"] for s in report["skiers"]]
    tracked = {n: read_csv(os.path.join(out, "skiers", n, "velocity.csv")) for n in skiers}
    truth = {n: read_csv(os.path.join(out, "skiers", n, "truth_velocity.csv")) for n in skiers}
    return report, skiers, tracked, truth


def leg_velocities(out):
    """Figs. 10-13: right and left leg velocities per skier."""
    report, skiers, tracked, truth = load(out)
    fig, axes = plt.subplots(len(skiers), 4, figsize=(14, 2.4 * len(skiers)), squeeze=False)
    for r, name in enumerate(skiers):
        for c, (motion, right, left) in enumerate(LEG_PAIRS):
            ax = axes[r][c]
            t = tracked[name]["t"]
            ax.plot(t, tracked[name][right], "r-", lw=1.2, label="right (tracked)")
            ax.plot(t, tracked[name][left], "b-", lw=1.2, label="left (tracked)")
            ax.plot(truth[name]["t"], truth[name][right], "r:", lw=0.8, label="right (true)")
            ax.plot(truth[name]["t"], truth[name][left], "b:", lw=0.8, label="left (true)")
            ax.set_title("%s: %s" % (name, motion), fontsize=9)
            if c == 0:
                ax.set_ylabel("rad/s")
    axes[0][0].legend(fontsize=7)
    fig.tight_layout()
    return [("Left and right leg angular velocities (paper Figs. 10-13)", save(fig, out, "leg_velocities.png"))]


def bars_and_lines(out):
    """Figs. 14-18: similarity, trunk lateral velocity, smoothness ratios, scores per preset."""
    report, skiers, tracked, truth = load(out)
    truth_by_name = {s["name"]: s for s in report["truth"]["skiers"]}
    figures = []
    fig, ax = plt.subplots(figsize=(8, 3.5))
    grouped_bars(ax, [m for m, _, _ in LEG_PAIRS], skiers, {s["name"]: s["similarity"] for s in report["skiers"]},
                 "correlation (eq. 7)")
    ax.set_title("Leg similarity from tracked data")
    fig.tight_layout()
    figures.append(("Similarity per motion and skier (paper Fig. 14)", save(fig, out, "similarity.png")))

    fig, ax = plt.subplots(figsize=(8, 3.5))
    for name in skiers:
        line, = ax.plot(tracked[name]["t"], tracked[name]["trunk.ty"], lw=1.4, label=name)
        ax.plot(truth[name]["t"], truth[name]["trunk.ty"], ":", color=line.get_color(), lw=0.8)
    ax.set_xlabel("t (s)")
    ax.set_ylabel("trunk.ty velocity (m/s)")
    ax.legend(fontsize=8)
    ax.set_title("Trunk lateral velocity (solid: tracked, dotted: true)")
    fig.tight_layout()
    figures.append(("Trunk lateral velocity (paper Fig. 15)", save(fig, out, "trunk_lateral_velocity.png")))

    fig, axes = plt.subplots(2, 1, figsize=(10, 6.5))
    grouped_bars(axes[0], SMOOTHNESS, skiers, {s["name"]: s["smoothness"] for s in report["skiers"]}, "ratio (tracked)")
    grouped_bars(axes[1], SMOOTHNESS, skiers, {n: truth_by_name[n]["smoothness"] for n in skiers}, "ratio (true)")
    axes[0].set_title("Main-component ratio (eq. 11)")
    fig.tight_layout()
    figures.append(("Smoothness ratios, tracked and true (paper Figs. 16-17)", save(fig, out, "smoothness.png")))

    presets = list(report["skiers"][0]["scores"].keys())
    fig, ax = plt.subplots(figsize=(9, 3.5))
    grouped_bars(ax, presets, skiers, {s["name"]: s["scores"] for s in report["skiers"]}, "score")
    ax.set_title("Scores per preset (tracked)")
    fig.tight_layout()
    figures.append(("Scores per preset (paper Fig. 18)", save(fig, out, "scores.png")))
    if all("intervals" in s for s in report["skiers"]):
        figures.append(score_intervals_figure(out, report, truth_by_name))
    return figures


def score_intervals_figure(out, report, truth_by_name):
    """The eq. 12 presets per skier: the paper's value from pixels, the de-biased value with its 95%
    intervals, of the noise alone and with the model error (evaluator/README.md), and the truth's
    value."""
    presets = list(report["skiers"][0]["intervals"]["scores"].keys())
    fig, axes = plt.subplots(1, len(presets), figsize=(4 * len(presets), 3.5))
    for ax, preset in zip(axes, presets):
        for i, s in enumerate(report["skiers"]):
            interval = s["intervals"]["scores"][preset]
            noise = interval["noise_only"]
            ax.errorbar([i + 0.1], [interval["estimate"]],
                        yerr=[[interval["estimate"] - interval["lower"]],
                              [interval["upper"] - interval["estimate"]]],
                        fmt="none", color="tab:blue", alpha=0.4, capsize=3,
                        label="de-biased, with model error (%s)" % coverage_text(interval)
                        if i == 0 else None)
            ax.errorbar([i + 0.1], [interval["estimate"]],
                        yerr=[[interval["estimate"] - noise["lower"]],
                              [noise["upper"] - interval["estimate"]]],
                        fmt="o", color="tab:blue", capsize=3, elinewidth=2,
                        label="noise only (%s)" % coverage_text(noise) if i == 0 else None)
            ax.plot([i - 0.1], [s["scores"][preset]], "x", color="tab:orange",
                    label="paper's (eq. 12)" if i == 0 else None)
            ax.plot([i], [truth_by_name[s["name"]]["scores"][preset]], "_", ms=14, color="k",
                    label="truth" if i == 0 else None)
        ax.set_xticks(range(len(report["skiers"])))
        ax.set_xticklabels([s["name"] for s in report["skiers"]], rotation=30, ha="right")
        ax.set_title(preset)
    axes[0].set_ylabel("score")
    axes[0].legend(fontsize=7)
    fig.tight_layout()
    return ("De-biased scores with intervals (nominal 95%; measured held-out coverage in the legend)",
            save(fig, out, "score_intervals.png"))


def coverage_text(interval):
    """What an interval's measured coverage of the truth was, as a legend or table says it."""
    coverage = interval.get("measured_coverage")
    return "coverage not measured" if coverage is None else "covered %.0f%% held out" % (100 * coverage)


def tracked_vs_true(out, name):
    """Tracked against true velocity per evaluated DOF, one skier."""
    report, skiers, tracked, truth = load(out)
    fig, axes = plt.subplots(3, 4, figsize=(14, 7))
    for ax, dof in zip(axes.flat, SMOOTHNESS):
        ax.plot(truth[name]["t"], truth[name][dof], "k-", lw=1.0, label="true")
        ax.plot(tracked[name]["t"], tracked[name][dof], "r--", lw=1.0, label="tracked")
        ax.set_title(dof, fontsize=9)
    axes.flat[-1].axis("off")
    axes.flat[0].legend(fontsize=7)
    fig.suptitle("%s: tracked vs true velocity" % name)
    fig.tight_layout()
    return [("Tracked vs true velocity: %s" % name, save(fig, out, "tracked_vs_true_%s.png" % name))]


def overlays(out):
    """Figs. 5-8: the model's outline over frames."""
    report, skiers, _, _ = load(out)
    fig, axes = plt.subplots(len(skiers), 4, figsize=(12, 2.6 * len(skiers)), squeeze=False)
    for r, name in enumerate(skiers):
        folder = os.path.join(out, "skiers", name, "overlay")
        files = sorted(os.listdir(folder)) if os.path.isdir(folder) else []
        for c in range(4):
            ax = axes[r][c]
            ax.axis("off")
            if c < len(files):
                image = mpimg.imread(os.path.join(folder, files[c]))
                h, w = image.shape[:2]
                ax.imshow(image[int(h * 0.2):int(h * 0.85), int(w * 0.25):int(w * 0.75)])
                ax.set_title("%s frame %d" % (name, int(files[c][:6])), fontsize=8)
    fig.tight_layout()
    return [("Tracked model over the frames (paper Figs. 5-8)", save(fig, out, "overlays.png"))]


def run_task(task):
    function, arguments = task
    return function(*arguments)


def main(out):
    os.makedirs(os.path.join(out, "figures"), exist_ok=True)
    report, skiers, _, _ = load(out)
    tasks = [(bars_and_lines, (out,)), (leg_velocities, (out,)), (overlays, (out,))]
    tasks += [(tracked_vs_true, (out, name)) for name in skiers]
    # The figures are independent: draw them on every core.
    with multiprocessing.Pool(min(len(tasks), os.cpu_count() or 1)) as pool:
        figures = [figure for result in pool.map(run_task, tasks) for figure in result]
    write_html(out, report, figures)


def write_html(out, report, figures):
    def order(names):
        return " &gt; ".join(html.escape(n) for n in names)

    rows = []
    expected = report.get("expected_order", [])
    checked = report.get("check_presets", [])
    for preset in ["similarity", "smoothness", "combined", "beginner_observer", "intermediate_observer",
                   "expert_observer", "smoothness_resampled"]:
        found = report["ranking"].get(preset, [])
        true = report["truth"]["ranking"].get(preset, [])
        agreement = report["agreement"].get(preset, {})
        ok = found == expected
        rows.append("<tr><td>%s</td><td>%s</td><td>%s</td><td>%s</td><td>%s</td><td class='%s'>%s</td></tr>" % (
            preset + (" <b>(checked)</b>" if preset in checked else ""), order(found), order(true), order(PAPER_RANKING.get(preset, [])) or "&ndash;",
            "%.2f / %.2f" % (agreement.get("kendall_tau", 0), agreement.get("spearman_rho", 0)) if agreement else "",
            ("ok" if ok else "bad") if preset in checked else "", "yes" if ok else "no"))
    score_rows = []
    for s in report["skiers"]:
        t = next(x for x in report["truth"]["skiers"] if x["name"] == s["name"])
        def interval(k):
            if "intervals" not in s:
                return ""
            i = s["intervals"]["scores"][k]
            noise = i["noise_only"]
            return ("<br>de-biased %.3f [%.3f, %.3f] (%s)<br><small>noise only [%.3f, %.3f] (%s): "
                    "not a %g%% interval of the true score</small>") % (
                i["estimate"], i["lower"], i["upper"], coverage_text(i), noise["lower"],
                noise["upper"], coverage_text(noise), 100 * s["intervals"]["nominal_level"])
        score_rows.append("<tr><td>%s</td>%s</tr>" % (html.escape(s["name"]), "".join(
            "<td>%.3f <span class='true'>(%.3f)</span>%s</td>" % (s["scores"][k], t["scores"][k],
                                                                  interval(k))
            for k in ["similarity", "smoothness", "combined"])))
    for preset, pairs in report.get("order_probability", {}).items():
        score_rows.append("<tr><td colspan='4'>%s: %s</td></tr>" % (html.escape(preset), ", ".join(
            "P(%s above %s) = %.2f%s" % (
                html.escape(p["better"]), html.escape(p["worse"]), p["probability"],
                " (on a weak track: not calibrated)" if p.get("rests_on_weak_track") else "")
            for p in pairs)))
    def number(value, form, scale=1.0):
        return "&ndash;" if value is None else form % (value * scale)

    accuracy_rows = []
    for a in report.get("tracking", []):
        status = a.get("status", "ok")
        note = {"ok": "ok", "weak": "weak: %d weak frames" % a.get("frames_weak", 0),
                "lost": "LOST after %d of %d frames: %s" % (a["frames"], a.get("frames_total", 0),
                                                           a.get("message", ""))}.get(status, status)
        accuracy_rows.append("<tr><td>%s</td><td class='%s'>%s</td><td>%d</td><td>%s</td><td>%s</td><td>%s</td>"
                             "<td>%s</td><td>%.1f / %.1f</td></tr>" % (
                                 html.escape(a["name"]), "ok" if status == "ok" else "bad", html.escape(note),
                                 a["frames"], number(a["min_velocity_correlation"], "%.4f"),
                                 number(a["mean_joint_rmse_deg"], "%.2f"), number(a["max_joint_rmse_deg"], "%.2f"),
                                 number(a["pelvis_rmse_m"], "%.1f", 100),
                                 a["seconds"]["render"], a["seconds"]["track"]))
    warnings = []
    if report.get("lost"):
        warnings.append("<p class='bad'>The track was lost for %s: ranked without them (the run failed, exit 1).</p>"
                        % ", ".join(html.escape(n) for n in report["lost"]))
    if report.get("rests_on_weak_tracks"):
        warnings.append("<p class='bad'>These rankings rest on tracks with weak frames: %s.</p>"
                        % ", ".join(html.escape(n) for n in report["rests_on_weak_tracks"]))
    images = []
    for title, path in figures:
        with open(path, "rb") as f:
            data = base64.b64encode(f.read()).decode("ascii")
        images.append("<h3>%s</h3><img src='data:image/png;base64,%s' alt='%s'>" % (html.escape(title), data,
                                                                                   html.escape(title)))
    page = """<!DOCTYPE html><html><head><meta charset="utf-8"><title>skiskill report</title>
<style>body{font-family:sans-serif;max-width:1200px;margin:2em auto;color:#222}
table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #bbb;padding:4px 8px;text-align:left}
th{background:#eee}.ok{color:#070;font-weight:bold}.bad{color:#b00;font-weight:bold}.true{color:#777}
img{max-width:100%%;border:1px solid #ddd}</style></head><body>
<h1>skiskill: skill ranking</h1>
<p>Expected order (best first): <b>%s</b>. Status: <b class='%s'>%s</b>.</p>%s
<h2>Rankings</h2>
<table><tr><th>preset</th><th>from tracked data</th><th>from ground truth</th><th>paper (eqs. 13, 14)</th>
<th>Kendall &tau; / Spearman &rho;</th><th>as expected</th></tr>%s</table>
<h2>Scores (tracked, <span class='true'>true</span>)</h2>
<table><tr><th>skier</th><th>similarity</th><th>smoothness</th><th>combined</th></tr>%s</table>
<h2>Figures</h2>%s
<h2>Diagnostics</h2>
<table><tr><th>skier</th><th>track</th><th>frames</th><th>min velocity correlation (11 motions)</th><th>mean joint RMSE (deg)</th>
<th>max joint RMSE (deg)</th><th>pelvis RMSE (cm)</th><th>render / track (s)</th></tr>%s</table>
<p>Pipeline wall time %.1f s before the figures. Per-frame tracker diagnostics:
skiers/NAME/diagnostics.csv; per-DOF accuracy: skiers/NAME/accuracy.csv.</p>
</body></html>
""" % (order(expected), "ok" if report.get("agrees_with_expected_order") else "bad",
       "every checked ranking agrees" if report.get("agrees_with_expected_order") else "a checked ranking disagrees",
       "".join(warnings),
       "".join(rows), "".join(score_rows), "".join(images), "".join(accuracy_rows), report.get("wall_s", 0))
    tmp = os.path.join(out, ".report.html.tmp")
    with open(tmp, "w") as f:
        f.write(page)
    os.replace(tmp, os.path.join(out, "report.html"))


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
