#!/usr/bin/env python3
"""Writes the default skier's part meshes (OBJ, UV-mapped) into body/model/meshes/.

Each part is built in its own frame (docs/contracts.md: x forward, y left, z up; origin at the joint with
its parent; limbs hang along -z). Shapes are closed surfaces of revolution with elliptic rings:
tapered limbs, a trunk wider at the shoulders than at the waist, a neck and a head, hands, and feet
that point forward. UVs: u runs once around each surface (0..1, seam duplicated), v along it.

Run:  /usr/bin/python3 tools/make_body_meshes.py      (the output is committed)
"""
import math
import os
import sys

OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "body", "model", "meshes")


class Mesh:
    def __init__(self):
        self.v, self.vt, self.f = [], [], []

    def add_revolution(self, rings, segments, axis="z", center=(0.0, 0.0, 0.0)):
        """rings: list of (s, half_width_a, half_width_b) along the axis; the first and last ring
        are closed with a pole. For axis z, a is the half-width along x, b along y. For axis x (a
        foot), s runs along x, a is along y and b along z."""
        cx, cy, cz = center
        base = len(self.v)
        n = len(rings)
        length = sum(abs(rings[i + 1][0] - rings[i][0]) for i in range(n - 1)) or 1.0
        arc = 0.0
        for i, (s, a, b) in enumerate(rings):
            if i > 0:
                arc += abs(s - rings[i - 1][0])
            for j in range(segments + 1):
                th = 2.0 * math.pi * j / segments
                c, si = math.cos(th), math.sin(th)
                if axis == "z":
                    p = (cx + a * c, cy + b * si, cz + s)
                else:
                    p = (cx + s, cy + a * c, cz + b * si)
                self.v.append(p)
                self.vt.append((j / segments, arc / length))
        for i in range(n - 1):
            for j in range(segments):
                p00 = base + i * (segments + 1) + j
                p01 = p00 + 1
                p10 = p00 + segments + 1
                p11 = p10 + 1
                # Winding chosen so that normals point outward for rings ordered by decreasing s
                # along z or increasing s along x; degenerate triangles at the poles are skipped.
                if rings[i][1] > 1e-9 or rings[i][2] > 1e-9:
                    self.f.append((p00, p01, p10))
                if rings[i + 1][1] > 1e-9 or rings[i + 1][2] > 1e-9:
                    self.f.append((p01, p11, p10))

    def triangles(self):
        return len(self.f)

    def write(self, path, comment):
        with open(path, "w") as out:
            out.write("# %s\n# written by tools/make_body_meshes.py; part frame, metres\n" % comment)
            for p in self.v:
                out.write("v %.5f %.5f %.5f\n" % p)
            for t in self.vt:
                out.write("vt %.5f %.5f\n" % t)
            for a, b, c in self.f:
                out.write("f %d/%d %d/%d %d/%d\n" % (a + 1, a + 1, b + 1, b + 1, c + 1, c + 1))


def capsule_rings(top, bottom, r_top, r_bottom, depth_ratio, n_body, n_cap, top_cap=True,
                  bottom_cap=True):
    """Rings from z=top down to z=bottom with a tapered body and rounded caps (a, b half-widths)."""
    rings = []
    if top_cap:
        for k in range(n_cap, 0, -1):
            phi = 0.5 * math.pi * k / n_cap
            rings.append((top + r_top * math.sin(phi) * 0.9, r_top * math.cos(phi) * depth_ratio,
                          r_top * math.cos(phi)))
    for k in range(n_body + 1):
        s = k / n_body
        r = r_top + (r_bottom - r_top) * s
        # A gentle bulge (muscle) a third of the way down.
        r *= 1.0 + 0.12 * math.sin(math.pi * min(1.0, s * 1.5))
        rings.append((top + (bottom - top) * s, r * depth_ratio, r))
    if bottom_cap:
        for k in range(1, n_cap + 1):
            phi = 0.5 * math.pi * k / n_cap
            rings.append((bottom - r_bottom * math.sin(phi) * 0.9,
                          r_bottom * math.cos(phi) * depth_ratio, r_bottom * math.cos(phi)))
    return rings


def ellipsoid_rings(center_s, half_length, a, b, n):
    rings = []
    for k in range(n + 1):
        phi = math.pi * k / n
        rings.append((center_s + half_length * math.cos(phi), a * math.sin(phi), b * math.sin(phi)))
    return rings


def trunk():
    m = Mesh()
    # z (m), half-depth along x, half-width along y: hips, waist, chest, shoulders.
    profile = [(-0.13, 0.0, 0.0), (-0.125, 0.05, 0.09), (-0.10, 0.085, 0.145), (-0.04, 0.10, 0.165),
               (0.04, 0.095, 0.155), (0.12, 0.085, 0.14), (0.20, 0.085, 0.14), (0.28, 0.095, 0.155),
               (0.36, 0.105, 0.175), (0.44, 0.11, 0.195), (0.50, 0.10, 0.205), (0.54, 0.08, 0.19),
               (0.575, 0.05, 0.13), (0.59, 0.0, 0.0)]
    m.add_revolution(list(reversed(profile)), 24)
    neck = [(0.63, 0.045, 0.045), (0.60, 0.05, 0.05), (0.57, 0.055, 0.055)]
    m.add_revolution([(0.64, 0.0, 0.0)] + neck + [(0.56, 0.0, 0.0)], 12)
    m.add_revolution(ellipsoid_rings(0.695, 0.105, 0.095, 0.085, 10), 16)
    # A nose so that twist is visible on the head.
    m.add_revolution(ellipsoid_rings(0.095, 0.025, 0.012, 0.012, 4), 6, axis="x",
                     center=(0.0, 0.0, 0.69))
    return m


def upper_leg():
    m = Mesh()
    m.add_revolution(capsule_rings(0.0, -0.42, 0.085, 0.055, 0.95, 9, 3), 14)
    return m


def lower_leg():
    m = Mesh()
    m.add_revolution(capsule_rings(0.0, -0.38, 0.055, 0.035, 0.9, 8, 3), 14)
    # Boot: from the heel forward, its sole at z = -0.45.
    m.add_revolution(ellipsoid_rings(0.06, 0.14, 0.05, 0.04, 8), 12, axis="x",
                     center=(0.0, 0.0, -0.41))
    return m


def upper_arm():
    m = Mesh()
    m.add_revolution(capsule_rings(0.0, -0.30, 0.05, 0.04, 1.0, 7, 3), 12)
    return m


def lower_arm():
    m = Mesh()
    m.add_revolution(capsule_rings(0.0, -0.25, 0.04, 0.03, 1.0, 6, 3), 12)
    m.add_revolution(ellipsoid_rings(-0.285, 0.045, 0.02, 0.04, 6), 10)  # hand
    return m


def main():
    os.makedirs(OUT, exist_ok=True)
    makers = {"trunk": trunk, "upper_leg": upper_leg, "lower_leg": lower_leg,
              "upper_arm": upper_arm, "lower_arm": lower_arm}
    total = 0
    for name, make in makers.items():
        mesh = make()
        mesh.write(os.path.join(OUT, name + ".obj"), "skiskill default skier: " + name)
        count = mesh.triangles() * (1 if name == "trunk" else 2)
        total += count
        print("%-10s %5d triangles%s" % (name, mesh.triangles(), "" if name == "trunk" else " (x2)"))
    print("total      %5d triangles" % total)
    return 0


if __name__ == "__main__":
    sys.exit(main())
