#!/usr/bin/env python3
"""The generated study meshes, written in one place: the bumped torus and the bumpy sphere of
scripts/heldout-study.py, and the torus of the test ObjectiveNeverWorse.
FrontLightBoundsTheBakeOnABumpedTorus (tests/pipeline), which runs this script.

    python3 scripts/study_meshes.py torus PATH.obj
    python3 scripts/study_meshes.py bumpy PATH.obj
"""
import math
import random
import sys


def write_torus(path):
    """Major radius 1, tube 0.35 bumped by 15 % x sin 3u x cos 2v; 96 x 48 quads."""
    nu, nv = 96, 48
    with open(path, "w") as f:
        for i in range(nu):
            for j in range(nv):
                u, v = 2 * math.pi * i / nu, 2 * math.pi * j / nv
                r = 0.35 * (1 + 0.15 * math.sin(3 * u) * math.cos(2 * v))
                f.write("v %.6f %.6f %.6f\n" % ((1 + r * math.cos(v)) * math.cos(u), r * math.sin(v),
                                                (1 + r * math.cos(v)) * math.sin(u)))
        idx = lambda i, j: (i % nu) * nv + (j % nv) + 1  # noqa: E731
        for i in range(nu):
            for j in range(nv):
                a, b, c, d = idx(i, j), idx(i + 1, j), idx(i + 1, j + 1), idx(i, j + 1)
                f.write("f %d %d %d\nf %d %d %d\n" % (a, c, b, a, d, c))


def write_bumpy(path):
    """A unit sphere (128 x 64) with 14 seeded Gaussian bumps and dents."""
    rnd = random.Random(7)
    bumps = [(rnd.uniform(0, 2 * math.pi), rnd.uniform(-1, 1), rnd.uniform(0.1, 0.3), rnd.uniform(-0.15, 0.2))
             for _ in range(14)]
    nu, nv = 128, 64
    verts = []
    for j in range(1, nv):
        th = math.pi * j / nv
        for i in range(nu):
            ph = 2 * math.pi * i / nu
            p = (math.sin(th) * math.cos(ph), math.cos(th), math.sin(th) * math.sin(ph))
            h = 1.0
            for bp, bz, w, a in bumps:
                q = (math.sqrt(1 - bz * bz) * math.cos(bp), bz, math.sqrt(1 - bz * bz) * math.sin(bp))
                h += a * math.exp(-sum((p[k] - q[k]) ** 2 for k in range(3)) / (w * w))
            verts.append(tuple(h * x for x in p))
    with open(path, "w") as f:
        for v in verts + [(0, 1, 0), (0, -1, 0)]:
            f.write("v %.6f %.6f %.6f\n" % v)
        top, bot = len(verts) + 1, len(verts) + 2
        V = lambda j, i: (j - 1) * nu + (i % nu) + 1  # noqa: E731
        for j in range(1, nv - 1):
            for i in range(nu):
                a, b, c, d = V(j, i), V(j, i + 1), V(j + 1, i + 1), V(j + 1, i)
                f.write("f %d %d %d\nf %d %d %d\n" % (a, b, c, a, c, d))
        for i in range(nu):
            f.write("f %d %d %d\nf %d %d %d\n" % (top, V(1, i + 1), V(1, i), bot, V(nv - 1, i), V(nv - 1, i + 1)))


WRITERS = {"torus": write_torus, "bumpy": write_bumpy}

if __name__ == "__main__":
    if len(sys.argv) != 3 or sys.argv[1] not in WRITERS:
        raise SystemExit(__doc__)
    WRITERS[sys.argv[1]](sys.argv[2])
