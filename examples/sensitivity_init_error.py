#!/usr/bin/env python3
"""Notebook-style example: redraws the sensitivity study of the first pose's error from its
committed sweep.csv with numpy and matplotlib (the figure of results/sensitivity/init_error/figures/
curve_init_error_rad.png: ranking agreement and tracking quality against the error).

Usage (build tree):  PYTHONPATH=build/python /usr/bin/python3 examples/sensitivity_init_error.py \
                         [results/sensitivity/init_error/sweep.csv] [OUT.png]
Installed:           /usr/bin/python3 examples/sensitivity_init_error.py SWEEP.csv OUT.png
Each `# %%` block runs as a cell in an editor that knows them (VS Code, Spyder, Jupytext).
"""
# %% Read the sweep: one row per cell, skier and metric (docs/python.md).
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import skiskill  # noqa: E402

sweep_csv = sys.argv[1] if len(sys.argv) > 1 else "results/sensitivity/init_error/sweep.csv"
out_png = sys.argv[2] if len(sys.argv) > 2 else "curve_init_error_rad.png"
sweep = skiskill.read_sweep(sweep_csv)
factor = "init_error_rad"
levels = np.unique(sweep[factor])
print("levels of %s: %s" % (factor, levels))


# %% One number per cell: a whole-ladder metric (skier "*"), NaN where the cell failed.
def per_level(metric):
    values = []
    for level in levels:
        at = sweep[factor] == level
        failed = sweep["value"][at & (sweep["skier"] == "*") & (sweep["metric"] == "failed")]
        picked = sweep["value"][at & (sweep["skier"] == "*") & (sweep["metric"] == metric)]
        values.append(np.nan if (failed.size and failed[0]) or not picked.size else picked[0])
    return np.array(values)


# The worst skier's tracked-vs-true velocity correlation over the 11 evaluated motions.
def min_velocity_correlation():
    values = []
    for level in levels:
        rows = (sweep[factor] == level) & (sweep["skier"] != "*")
        rows &= np.array([m.startswith("velocity_correlation.") for m in sweep["metric"]])
        values.append(np.nanmin(sweep["value"][rows]) if rows.any() else np.nan)
    return np.array(values)


presets = ["similarity", "smoothness", "combined", "smoothness_resampled", "expert_observer"]
tau = {preset: per_level("kendall_tau." + preset) for preset in presets}
correlation = min_velocity_correlation()
for preset in presets:
    print("kendall tau, %-21s %s" % (preset + ":", np.round(tau[preset], 3)))
print("min velocity correlation:      %s" % np.round(correlation, 3))

# %% The figure.
fig, axes = plt.subplots(1, 2, figsize=(10, 3.6))
for preset in presets:
    axes[0].plot(levels, tau[preset], "o-", label=preset)
axes[0].set_xlabel(factor)
axes[0].set_ylabel("Kendall tau with expected order")
axes[0].set_ylim(-1.05, 1.05)
axes[0].legend(fontsize=7)
axes[1].plot(levels, correlation, "ko-")
axes[1].set_xlabel(factor)
axes[1].set_ylabel("min tracked-vs-true velocity correlation")
fig.suptitle("error of the first pose: ranking and tracking")
fig.tight_layout()
fig.savefig(out_png, dpi=80)
print("wrote", out_png)
