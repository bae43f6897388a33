#!/usr/bin/python3
"""Where the de-biased scores' error comes from: the estimator, or the noise model (issue #14).

The de-biased scores (evaluator/README.md, "Noise, de-biased scores and intervals") remove the
tracking noise's expected share from eq. 7 and eq. 11, with the noise modelled from the solve's
standard errors (tracker/smoother.h, NoiseDrawOptions: an AR(1) per DOF whose frame-to-frame change
has the standard deviation se_scale x sqrt(2) x the frame's standard error). Their error against the
truth has two parts, which this script separates for every tracked skier of one or more
`skiskill run` folders:

- **estimator**: the error the de-biasing makes when its noise model is exactly right. Each draw
  replaces the skier's raw track (track_raw.csv) by the truth (truth.csv) plus one draw of that
  model, with the skier's own standard errors (diagnostics.csv's se.*), none at frame 0 (the given
  pose) as in the evaluator's own draws; `skiskill evaluate --track --resmooth` smooths and scores
  it as it does a real track. The mean de-biased score over the draws less the truth's is the
  estimator's bias at this skier's motion and noise; their standard deviation is its spread.
- **noise model**: the real track's de-biased score less that mean: what the real tracking error
  does that the model's noise does not (error the standard errors do not carry, such as slow
  wander or legs crossing in the image).

The paper's own eq. 11 score is done alike (`paper`: the simulated tracks' paper score less the
truth's, beside the real track's), which says whether the model's noise is as large as the real
error in what the paper's score sees.

  /usr/bin/python3 tools/debias_budget.py ./build/skiskill RUN [RUN ...] --out DIR [--draws 20]
      [--noise-band H]
  /usr/bin/python3 tools/debias_budget.py ./build/skiskill RUN --check-noise

Writes DIR/budget.csv (per run, skier and preset: truth, the real track's paper and de-biased
scores, the simulated tracks' mean and standard deviation, and the two parts) and DIR/summary.txt
(the table as markdown). The truth's scores are those of the run's report.json. Deterministic: the
draws' seeds come from the run, skier and draw number. --check-noise draws the noise of every
skier of RUN and checks that it is the model's (frame-to-frame change over sqrt(2) x standard error
within 3% of se_scale, and phi, from the lag-1 autocorrelation of the change as
tools/noise_scale.py fits it, within 0.03), exit 1 if not.
"""
import argparse
import csv
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import zlib
from concurrent.futures import ThreadPoolExecutor

import numpy as np

PRESETS = ["similarity", "smoothness", "combined"]
# tracker/smoother.h NoiseDrawOptions' defaults, passed to `evaluate` explicitly so that the real
# and the simulated tracks are scored with the noise model the draws were made with.
SE_SCALE = 1.09
CORRELATION = 0.575


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def draw_noise(se, rng, se_scale, phi):
    """One draw of the model's error, frames x DOFs, as tracker/smoother.cc DrawVelocityNoise makes
    it before smoothing: none at frame 0; from frame 1 a stationary unit AR(1) per DOF, scaled by
    se_scale x se / sqrt(1 - phi)."""
    n, dofs = se.shape
    e = np.zeros((n, dofs))
    state = np.zeros(dofs)
    for i in range(1, n):
        xi = rng.standard_normal(dofs)
        state = xi if i == 1 else phi * state + math.sqrt(1 - phi * phi) * xi
        e[i] = state * se_scale * se[i] / math.sqrt(1 - phi)
    return e


def skier_arrays(folder):
    """(dof names, truth q frames x DOFs, t column, standard errors frames x DOFs)."""
    truth = read_csv(os.path.join(folder, "truth.csv"))
    diag = read_csv(os.path.join(folder, "diagnostics.csv"))
    dofs = [c for c in truth[0] if c != "t"]
    if len(diag) != len(truth):
        sys.exit("debias_budget: %s: diagnostics.csv has %d frames, truth.csv %d" %
                 (folder, len(diag), len(truth)))
    q = np.array([[float(r[d]) for d in dofs] for r in truth])
    se = np.array([[float(r["se." + d]) for d in dofs] for r in diag])
    return dofs, q, [r["t"] for r in truth], se


EVALUATE_FLAGS = []  # --noise-band: passed to every evaluate


def evaluate(skiskill, folder, extra):
    out = subprocess.run([skiskill, "evaluate", "--track", folder, "--name", "x",
                          "--noise-se-scale", str(SE_SCALE), "--noise-correlation",
                          str(CORRELATION)] + EVALUATE_FLAGS + extra, capture_output=True,
                         text=True)
    if out.returncode != 0:
        sys.exit("debias_budget: evaluate --track %s failed: %s" % (folder, out.stderr.strip()))
    skier = json.loads(out.stdout)["skiers"][0]
    debiased = skier.get("debiased", {}).get("scores", {})
    return ({p: skier["scores"][p] for p in PRESETS},
            {p: debiased.get(p, float("nan")) for p in PRESETS})


def seed_of(run, skier, b):
    return zlib.crc32(("%s/%s/%d" % (run, skier, b)).encode())


def simulate(skiskill, run, skier, folder, draws, scratch):
    """The simulated tracks' paper and de-biased scores, one dict per draw."""
    dofs, q, t, se = skier_arrays(folder)
    results = []
    for b in range(draws):
        work = os.path.join(scratch, "%s_%s_%d" % (os.path.basename(run), skier, b))
        shutil.copytree(folder, work, ignore=shutil.ignore_patterns("overlay", "*.png"))
        noisy = q + draw_noise(se, np.random.default_rng(seed_of(run, skier, b)), SE_SCALE,
                               CORRELATION)
        with open(os.path.join(work, "track_raw.csv"), "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["t"] + dofs)
            for i in range(len(t)):
                w.writerow([t[i]] + ["%.10g" % v for v in noisy[i]])
        results.append(evaluate(skiskill, work, ["--resmooth"]))
        shutil.rmtree(work)
    return results


def check_noise(run):
    """Draws the model's noise for every skier of `run` and measures it as tools/noise_scale.py
    measures a real track's error; True when it is the model's."""
    ratios, rhos = [], []
    for skier in sorted(os.listdir(os.path.join(run, "skiers"))):
        folder = os.path.join(run, "skiers", skier)
        _, _, _, se = skier_arrays(folder)
        for b in range(20):
            e = draw_noise(se, np.random.default_rng(seed_of(run, skier, b)), SE_SCALE,
                           CORRELATION)
            d = np.diff(e[1:], axis=0)  # from frame 1, where the draw starts
            s = 0.5 * (se[1:-1] + se[2:])
            for j in range(e.shape[1]):
                if np.all(s[:, j] > 0):
                    ratios.append(np.std(d[:, j] / s[:, j]) / math.sqrt(2))
                    x = d[:, j] / s[:, j]
                    rhos.append(np.corrcoef(x[:-1], x[1:])[0, 1])
    ratio, phi = float(np.median(ratios)), 1 + 2 * float(np.median(rhos))
    ok = abs(ratio / SE_SCALE - 1) <= 0.03 and abs(phi - CORRELATION) <= 0.03
    print("noise drawn: frame-to-frame change / (sqrt 2 x se) median %.3f (model %.3f), phi %.3f "
          "(model %.3f) over %d DOF draws: %s" %
          (ratio, SE_SCALE, phi, CORRELATION, len(ratios), "ok" if ok else "NOT the model"))
    return ok


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("skiskill")
    parser.add_argument("runs", nargs="+")
    parser.add_argument("--out")
    parser.add_argument("--draws", type=int, default=20)
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--check-noise", action="store_true")
    parser.add_argument("--noise-band", type=int,
                        help="evaluate --noise-band for the real and the simulated tracks alike "
                        "(-1: the gate alone; default: the program's)")
    args = parser.parse_args()
    if args.noise_band is not None:
        EVALUATE_FLAGS.extend(["--noise-band", str(args.noise_band)])
    if args.check_noise:
        sys.exit(0 if all(check_noise(run) for run in args.runs) else 1)
    if not args.out:
        parser.error("--out is required (or --check-noise)")
    if args.draws < 2:
        parser.error("--draws must be at least 2")

    jobs = []
    for run in args.runs:
        report = json.load(open(os.path.join(run, "report.json")))
        truth = {s["name"]: s["scores"] for s in report["truth"]["skiers"]}
        for skier in report["skiers"]:
            jobs.append((run, skier["name"], truth[skier["name"]]))
    scratch = tempfile.mkdtemp(prefix="debias_budget_")

    def one(job):
        run, skier, truth = job
        folder = os.path.join(run, "skiers", skier)
        real = evaluate(args.skiskill, folder, [])
        sims = simulate(args.skiskill, run, skier, folder, args.draws, scratch)
        return run, skier, truth, real, sims

    try:
        with ThreadPoolExecutor(args.jobs) as pool:
            done = list(pool.map(one, jobs))
    finally:
        shutil.rmtree(scratch, ignore_errors=True)

    os.makedirs(args.out, exist_ok=True)
    rows = []
    for run, skier, truth, (real_paper, real_debiased), sims in done:
        for p in PRESETS:
            sim_paper = np.array([s[0][p] for s in sims])
            sim_debiased = np.array([s[1][p] for s in sims])
            rows.append({
                "run": os.path.basename(os.path.normpath(run)), "skier": skier, "preset": p,
                "truth": truth[p], "paper": real_paper[p], "debiased": real_debiased[p],
                "sim_paper_mean": sim_paper.mean(), "sim_debiased_mean": sim_debiased.mean(),
                "sim_debiased_sd": sim_debiased.std(ddof=1),
                "estimator": sim_debiased.mean() - truth[p],
                "noise_model": real_debiased[p] - sim_debiased.mean(), "draws": len(sims)})
    with open(os.path.join(args.out, "budget.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        for r in rows:
            w.writerow({k: ("%.6f" % v if isinstance(v, float) else v) for k, v in r.items()})

    lines = ["De-biased score error split (tools/debias_budget.py, %d draws per skier; noise model "
             "se_scale %.3f, phi %.3f; evaluate flags: %s)" %
             (args.draws, SE_SCALE, CORRELATION, " ".join(EVALUATE_FLAGS) or "none"), ""]
    for p in PRESETS:
        lines += ["### %s" % p, "",
                  "| run | skier | truth | paper − truth: real / simulated | de-biased − truth: "
                  "real | simulated (sd) | estimator | noise model |",
                  "| --- | --- | --- | --- | --- | --- | --- | --- |"]
        sel = [r for r in rows if r["preset"] == p]
        for r in sel:
            lines.append("| %s | %s | %.3f | %+.3f / %+.3f | %+.3f | %+.3f (%.3f) | %+.3f | %+.3f |" %
                         (r["run"], r["skier"], r["truth"], r["paper"] - r["truth"],
                          r["sim_paper_mean"] - r["truth"], r["debiased"] - r["truth"],
                          r["sim_debiased_mean"] - r["truth"], r["sim_debiased_sd"],
                          r["estimator"], r["noise_model"]))
        real_in = sum(abs(r["debiased"] - r["truth"]) <= 0.02 for r in sel)
        sim_in = sum(abs(r["estimator"]) <= 0.02 for r in sel)
        lines += ["", "%s: within 0.02 of the truth, real tracks %d of %d; simulated (the "
                  "estimator's bias alone) %d of %d. Mean |part|: estimator %.4f, noise model "
                  "%.4f." % (p, real_in, len(sel), sim_in, len(sel),
                             np.mean([abs(r["estimator"]) for r in sel]),
                             np.mean([abs(r["noise_model"]) for r in sel])), ""]
    with open(os.path.join(args.out, "summary.txt"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
