#!/usr/bin/env python3
"""Writes meshes/coat_trunk.obj: the trunk of the vtest walker, who wears a coat to mid-thigh.

The default trunk (tools/make_body_meshes.py) ends at the hips, 0.13 m below the pelvis, and the
legs below it are what the silhouette shows. The walker's coat hides her upper legs: the
silhouette is a bell from the shoulders to a hem 0.30 m below the pelvis, 0.40 m wide. This trunk
is that bell (and a head 0.23 m across for her hair); arms and legs are the default meshes. The
fitted frame-0 IoU rose from 0.68 (default trunk) to 0.76 with it (examples/vtest/README.md).
"""
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "tools"))
import make_body_meshes as mb  # noqa: E402

HEM = -0.30        # the coat's hem below the pelvis, m
HEM_HALF = 0.20    # the coat's half-width at the hem, m


def coat_trunk():
    m = mb.Mesh()
    # z, half-depth (x), half-width (y), from the hem up to the shoulders.
    profile = [(HEM - 0.005, 0.0, 0.0), (HEM, 0.13, HEM_HALF), (HEM * 0.5, 0.125, HEM_HALF * 0.97),
               (-0.04, 0.12, 0.185), (0.04, 0.115, 0.175), (0.12, 0.105, 0.165),
               (0.20, 0.10, 0.165), (0.28, 0.105, 0.17), (0.36, 0.11, 0.185), (0.44, 0.115, 0.20),
               (0.50, 0.105, 0.21), (0.54, 0.085, 0.195), (0.575, 0.05, 0.13), (0.59, 0.0, 0.0)]
    m.add_revolution(list(reversed(profile)), 24)
    neck = [(0.63, 0.05, 0.05), (0.60, 0.055, 0.055), (0.57, 0.06, 0.06)]
    m.add_revolution([(0.64, 0.0, 0.0)] + neck + [(0.56, 0.0, 0.0)], 12)
    m.add_revolution(mb.ellipsoid_rings(0.70, 0.115, 0.115, 0.115, 10), 16)  # head and hair
    m.add_revolution(mb.ellipsoid_rings(0.095, 0.025, 0.012, 0.012, 4), 6, axis="x",
                     center=(0.0, 0.0, 0.69))
    return m


def main():
    out = os.path.join(HERE, "meshes")
    os.makedirs(out, exist_ok=True)
    coat_trunk().write(os.path.join(out, "coat_trunk.obj"), "vtest walker in a coat: trunk")
    return 0


if __name__ == "__main__":
    sys.exit(main())
