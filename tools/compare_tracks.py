#!/usr/bin/env python3
"""Prints tracked-vs-true accuracy per DOF for one skier: velocity correlation and RMSE of
positions. Usage: compare_tracks.py TRUTH_DIR TRACK_DIR  (reads truth.csv, velocity.csv of the
first, track.csv, velocity.csv of the second). No numpy needed."""
import csv
import math
import sys


def read(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    header = rows[0]
    return {name: [float(r[i]) for r in rows[1:]] for i, name in enumerate(header)}


def corr(a, b):
    n = min(len(a), len(b))
    a, b = a[:n], b[:n]
    ma, mb = sum(a) / n, sum(b) / n
    sab = sum((x - ma) * (y - mb) for x, y in zip(a, b))
    saa = sum((x - ma) ** 2 for x in a)
    sbb = sum((y - mb) ** 2 for y in b)
    return sab / math.sqrt(saa * sbb) if saa > 0 and sbb > 0 else float("nan")


def rmse(a, b):
    n = min(len(a), len(b))
    return math.sqrt(sum((x - y) ** 2 for x, y in zip(a[:n], b[:n])) / n)


def main():
    truth_dir, track_dir = sys.argv[1], sys.argv[2]
    tq, tv = read(truth_dir + "/truth.csv"), read(truth_dir + "/velocity.csv")
    kq, kv = read(track_dir + "/track.csv"), read(track_dir + "/velocity.csv")
    evaluated = ["r_upper_leg.rx", "r_upper_leg.ry", "r_upper_leg.rz", "r_lower_leg.ry", "l_upper_leg.rx",
                 "l_upper_leg.ry", "l_upper_leg.rz", "l_lower_leg.ry", "trunk.ty", "trunk.tz", "trunk.rz"]
    joints = [n for n in tq if n != "t" and not n.startswith("trunk.t")]
    print("%-16s %8s %10s" % ("dof", "vel_corr", "rmse"))
    for name in [n for n in tq if n != "t"]:
        unit = "m" if name.startswith("trunk.t") else "deg"
        err = rmse(tq[name], kq[name]) * (1 if unit == "m" else 180 / math.pi)
        mark = "*" if name in evaluated else " "
        print("%s%-15s %8.4f %8.3f %s" % (mark, name, corr(tv[name], kv[name]), err, unit))
    joint_rmse = [rmse(tq[n], kq[n]) * 180 / math.pi for n in joints if not n.startswith("trunk")]
    print("min evaluated vel corr: %.4f" % min(corr(tv[n], kv[n]) for n in evaluated))
    print("mean joint RMSE (16 joint DOFs): %.3f deg, max %.3f" % (sum(joint_rmse) / len(joint_rmse), max(joint_rmse)))
    pelvis = math.sqrt(sum(rmse(tq[n], kq[n]) ** 2 for n in ["trunk.tx", "trunk.ty", "trunk.tz"]))
    print("pelvis position RMSE: %.4f m" % pelvis)


if __name__ == "__main__":
    main()
