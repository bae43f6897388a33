#!/usr/bin/env python3
"""Draws a sweep's figures from OUT_DIR/sweep.csv: heat maps of ranking agreement (Kendall tau) for
two-factor grids, curves per factor otherwise, and the tracked-vs-true velocity correlation.

Usage: /usr/bin/python3 tools/plot_sweep.py OUT_DIR   (needs matplotlib)
"""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

PRESETS = ["similarity", "smoothness", "combined", "smoothness_resampled", "expert_observer"]


def main(out):
    with open(os.path.join(out, "sweep.csv")) as f:
        rows = list(csv.DictReader(f))
    header = list(rows[0].keys()) if rows else []
    factors = header[1:header.index("skier")]
    os.makedirs(os.path.join(out, "figures"), exist_ok=True)
    cells = {}
    for r in rows:
        cell = cells.setdefault(r["cell"], {"values": tuple(float(r[f]) for f in factors), "metrics": {}, "corr": []})
        if r["skier"] == "*":
            cell["metrics"][r["metric"]] = float(r["value"]) if r["value"] else None
        elif r["metric"].startswith("velocity_correlation.") and r["value"]:
            cell["corr"].append(float(r["value"]))
    for cell in cells.values():
        cell["metrics"]["min_velocity_correlation"] = min(cell["corr"]) if cell["corr"] else None

    def value(cell, metric):
        if cell["metrics"].get("failed"):
            return float("nan")
        v = cell["metrics"].get(metric)
        return float("nan") if v is None else v

    if len(factors) == 2:
        xs = sorted({c["values"][1] for c in cells.values()})
        ys = sorted({c["values"][0] for c in cells.values()})
        metrics = ["kendall_tau.%s" % p for p in PRESETS] + ["min_velocity_correlation"]
        fig, axes = plt.subplots(1, len(metrics), figsize=(4.2 * len(metrics), 3.8))
        for ax, metric in zip(axes, metrics):
            grid = [[float("nan")] * len(xs) for _ in ys]
            for c in cells.values():
                grid[ys.index(c["values"][0])][xs.index(c["values"][1])] = value(c, metric)
            image = ax.imshow(grid, origin="lower", cmap="RdYlGn", vmin=-1 if "tau" in metric else 0.5, vmax=1,
                              aspect="auto")
            for i in range(len(ys)):
                for j in range(len(xs)):
                    ax.text(j, i, "%.2f" % grid[i][j], ha="center", va="center", fontsize=7)
            ax.set_xticks(range(len(xs)))
            ax.set_xticklabels(["%g" % x for x in xs])
            ax.set_yticks(range(len(ys)))
            ax.set_yticklabels(["%g" % y for y in ys])
            ax.set_xlabel(factors[1])
            ax.set_ylabel(factors[0])
            ax.set_title(metric.replace("kendall_tau.", "tau: "), fontsize=9)
            fig.colorbar(image, ax=ax, fraction=0.046)
        fig.tight_layout()
        fig.savefig(os.path.join(out, "figures", "heatmaps.png"), dpi=80)
        plt.close(fig)
    for f, factor in enumerate(factors):
        others = [sorted({c["values"][g] for c in cells.values()})[0] for g in range(len(factors))]
        line = sorted((c for c in cells.values() if all(c["values"][g] == others[g] for g in range(len(factors)) if g != f)),
                      key=lambda c: c["values"][f])
        fig, axes = plt.subplots(1, 2, figsize=(10, 3.6))
        levels = [c["values"][f] for c in line]
        for preset in PRESETS:
            axes[0].plot(levels, [value(c, "kendall_tau.%s" % preset) for c in line], "o-", label=preset)
        axes[0].set_xlabel(factor)
        axes[0].set_ylabel("Kendall tau with expected order")
        axes[0].set_ylim(-1.05, 1.05)
        axes[0].legend(fontsize=7)
        axes[1].plot(levels, [value(c, "min_velocity_correlation") for c in line], "ko-")
        axes[1].set_xlabel(factor)
        axes[1].set_ylabel("min tracked-vs-true velocity correlation")
        fig.suptitle("%s (other factors at their first level)" % factor)
        fig.tight_layout()
        fig.savefig(os.path.join(out, "figures", "curve_%s.png" % factor), dpi=80)
        plt.close(fig)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
