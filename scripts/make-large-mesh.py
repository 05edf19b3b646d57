#!/usr/bin/env python3
"""Writes a Loop-subdivided copy of an OBJ mesh (the benchmark's large meshes, issue 20).

    python3 scripts/make-large-mesh.py IN.obj STEPS OUT.{obj,ply,stl}

Loop (1987) rules on a closed or open triangle mesh: new edge points 3/8 (a + b) + 1/8 (c + d)
on interior edges, the midpoint on boundary edges; old vertices (1 - n beta) v + beta sum with
Loop's beta, boundary vertices 3/4 v + 1/8 (the two boundary neighbours). Coordinates are
written with 6 decimals, faces as plain `f a b c` (what most exporters write), so that
`spot.obj` twice subdivided (369k triangles) is a 13 MB file like the issue's armadillo.
OUT.ply is binary little-endian PLY (float x y z, uchar/int lists), OUT.stl binary STL (zero
facet normals): the binary readers' benchmark inputs. Only the Python standard library;
deterministic output.
"""
import math
import struct
import sys


def read_obj(path):
    pos, tris = [], []
    with open(path) as f:
        for line in f:
            t = line.split()
            if not t:
                continue
            if t[0] == "v":
                pos.append((float(t[1]), float(t[2]), float(t[3])))
            elif t[0] == "f":
                idx = [int(c.split("/")[0]) for c in t[1:]]
                idx = [i - 1 if i > 0 else len(pos) + i for i in idx]
                for k in range(1, len(idx) - 1):
                    tris.append((idx[0], idx[k], idx[k + 1]))
    return pos, tris


def subdivide(pos, tris):
    nv = len(pos)
    edge = {}  # (lo, hi) -> [new index, opposite vertices]
    for a, b, c in tris:
        for u, v, w in ((a, b, c), (b, c, a), (c, a, b)):
            key = (u, v) if u < v else (v, u)
            e = edge.get(key)
            if e is None:
                edge[key] = [nv + len(edge), [w]]
            else:
                e[1].append(w)
    nbr = [set() for _ in range(nv)]
    bnbr = [[] for _ in range(nv)]
    for (u, v), (_, opp) in edge.items():
        nbr[u].add(v)
        nbr[v].add(u)
        if len(opp) == 1:
            bnbr[u].append(v)
            bnbr[v].append(u)
    out = [None] * (nv + len(edge))
    for i in range(nv):
        p = pos[i]
        if bnbr[i]:
            if len(bnbr[i]) == 2:
                q, r = pos[bnbr[i][0]], pos[bnbr[i][1]]
                out[i] = tuple(0.75 * p[k] + 0.125 * (q[k] + r[k]) for k in range(3))
            else:
                out[i] = p
            continue
        n = len(nbr[i])
        beta = (0.625 - (0.375 + 0.25 * math.cos(2 * math.pi / n)) ** 2) / n
        s = [0.0, 0.0, 0.0]
        for j in sorted(nbr[i]):
            for k in range(3):
                s[k] += pos[j][k]
        out[i] = tuple((1 - n * beta) * p[k] + beta * s[k] for k in range(3))
    for (u, v), (idx, opp) in edge.items():
        a, b = pos[u], pos[v]
        if len(opp) == 2:
            c, d = pos[opp[0]], pos[opp[1]]
            out[idx] = tuple(0.375 * (a[k] + b[k]) + 0.125 * (c[k] + d[k]) for k in range(3))
        else:
            out[idx] = tuple(0.5 * (a[k] + b[k]) for k in range(3))
    new_tris = []
    for a, b, c in tris:
        ab = edge[(a, b) if a < b else (b, a)][0]
        bc = edge[(b, c) if b < c else (c, b)][0]
        ca = edge[(c, a) if c < a else (a, c)][0]
        new_tris += [(a, ab, ca), (ab, b, bc), (ca, bc, c), (ab, bc, ca)]
    return out, new_tris


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    pos, tris = read_obj(sys.argv[1])
    for _ in range(int(sys.argv[2])):
        pos, tris = subdivide(pos, tris)
    out = sys.argv[3]
    if out.endswith(".ply"):
        with open(out, "wb") as f:
            f.write(("ply\nformat binary_little_endian 1.0\nelement vertex %d\n"
                     "property float x\nproperty float y\nproperty float z\nelement face %d\n"
                     "property list uchar int vertex_indices\nend_header\n" %
                     (len(pos), len(tris))).encode())
            f.write(b"".join(struct.pack("<3f", *p) for p in pos))
            f.write(b"".join(struct.pack("<B3i", 3, *t) for t in tris))
        return
    if out.endswith(".stl"):
        with open(out, "wb") as f:
            f.write(b"binary STL: Loop-subdivided".ljust(80, b" "))
            f.write(struct.pack("<I", len(tris)))
            f.write(b"".join(struct.pack("<12fH", 0, 0, 0, *pos[a], *pos[b], *pos[c], 0)
                             for a, b, c in tris))
        return
    with open(out, "w") as f:
        f.write("# %s, %d Loop steps: %d vertices, %d triangles\n" %
                (sys.argv[1].split("/")[-1], int(sys.argv[2]), len(pos), len(tris)))
        f.write("".join("v %.6f %.6f %.6f\n" % p for p in pos))
        f.write("".join("f %d %d %d\n" % (a + 1, b + 1, c + 1) for a, b, c in tris))


if __name__ == "__main__":
    main()
