#!/usr/bin/env python3
"""Writes tests/bazel/example/assets/models/trefoil.obj: a tube (radius 0.28) swept along a
(2,3) trefoil knot with a rotation-minimizing frame, 160 x 16 quads, closed, genus 1. The
file is committed; this script records how it was made (ours, no third-party licence)."""
import math
import os

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, "example", "assets", "models", "trefoil.obj")
N, M, R = 160, 16, 0.28


def curve(t):
    return (math.sin(t) + 2 * math.sin(2 * t), math.cos(t) - 2 * math.cos(2 * t), -math.sin(3 * t))


def sub(a, b):
    return tuple(x - y for x, y in zip(a, b))


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def unit(a):
    n = math.sqrt(sum(x * x for x in a))
    return tuple(x / n for x in a)


def main():
    pts = [curve(2 * math.pi * i / N) for i in range(N)]
    tangents = [unit(sub(pts[(i + 1) % N], pts[i - 1])) for i in range(N)]
    # Rotation-minimizing frame by projection, then the closing twist spread over the loop.
    normals = [unit(cross(tangents[0], (0.0, 0.0, 1.0)))]
    for i in range(1, N + 1):
        t = tangents[i % N]
        n = normals[-1]
        d = sum(a * b for a, b in zip(n, t))
        normals.append(unit(tuple(a - d * b for a, b in zip(n, t))))
    end, start = normals[N], normals[0]
    twist = math.atan2(sum(a * b for a, b in zip(cross(start, end), tangents[0])),
                       sum(a * b for a, b in zip(start, end)))
    lines = ["# trefoil knot tube, tests/bazel/make_example_mesh.py"]
    for i in range(N):
        t, n = tangents[i], normals[i]
        b = cross(t, n)
        for j in range(M):
            a = 2 * math.pi * j / M - twist * i / N
            c, s = math.cos(a), math.sin(a)
            p = tuple(pts[i][k] + R * (c * n[k] + s * b[k]) for k in range(3))
            lines.append("v %.5f %.5f %.5f" % p)
    for i in range(N):
        for j in range(M):
            a = i * M + j + 1
            b_ = i * M + (j + 1) % M + 1
            c = ((i + 1) % N) * M + (j + 1) % M + 1
            d = ((i + 1) % N) * M + j + 1
            lines.append("f %d %d %d" % (a, d, c))
            lines.append("f %d %d %d" % (a, c, b_))
    with open(OUT, "w", newline="\n") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
