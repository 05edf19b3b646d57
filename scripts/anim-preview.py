#!/usr/bin/env python3
"""README's animated preview (issue 22), generated — never hand-made.

    python3 scripts/anim-preview.py [--stereotoon build/stereotoon] [--out docs/images]

Builds the skinned Spot of tests/anim/skinned_spot.cpp (assets/spot.obj, public domain; two
joints, the head nods 30 degrees about +X around the neck over 1 s, LINEAR keys at 0, 0.5,
1 s; Spot faces -Z; head weight = smoothstep of -z over the neck, z from -0.15 to -0.35) as OUT/../spot_nod.glb in a temporary
folder, bakes it with three "Nod" keyframes seen from the side, and renders
`render --frames 25 -o OUT/spot_nod.gif` (anaglyph, 320x320). Deterministic: same
stereotoon, same GIF bytes. `--asset GLB` writes only the skinned Spot (the web viewer's
animation test bakes it itself; `--influence-sets 2` the same skin split over two
JOINTS_n/WEIGHTS_n sets).
"""
import argparse
import json
import math
import pathlib
import struct
import subprocess
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parent.parent
PIVOT = (0.0, 0.45, -0.25)
NOD_DEG = 30.0


def read_obj(path):
    pos, tris = [], []
    for line in path.read_text().splitlines():
        f = line.split()
        if not f:
            continue
        if f[0] == "v":
            pos.append(tuple(float(x) for x in f[1:4]))
        elif f[0] == "f":
            idx = [int(x.split("/")[0]) - 1 for x in f[1:]]
            for i in range(1, len(idx) - 1):
                tris.append((idx[0], idx[i], idx[i + 1]))
    return pos, tris


def head_weight(p):
    u = min(max((-0.15 - p[2]) / 0.2, 0.0), 1.0)
    return u * u * (3 - 2 * u)


def nod_angle(t):
    return NOD_DEG * t / 0.5 if t <= 0.5 else NOD_DEG * (1 - t) / 0.5


def skinned_spot_glb(obj, influence_sets=1):
    pos, tris = read_obj(obj)
    normals = [[0.0, 0.0, 0.0] for _ in pos]
    for a, b, c in tris:
        u = [pos[b][i] - pos[a][i] for i in range(3)]
        v = [pos[c][i] - pos[a][i] for i in range(3)]
        n = (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])
        for k in (a, b, c):
            for i in range(3):
                normals[k][i] += n[i]
    bin_ = bytearray()
    views, accessors = [], []

    def add(data, comp, count, typ, minmax=None):
        while len(bin_) % 4:
            bin_.append(0)
        views.append({"buffer": 0, "byteOffset": len(bin_), "byteLength": len(data)})
        bin_.extend(data)
        acc = {"bufferView": len(views) - 1, "componentType": comp, "count": count, "type": typ}
        if minmax:
            acc["min"], acc["max"] = minmax
        accessors.append(acc)
        return len(accessors) - 1

    flat = [c for p in pos for c in p]
    lo = [min(p[i] for p in pos) for i in range(3)]
    hi = [max(p[i] for p in pos) for i in range(3)]
    a_pos = add(struct.pack(f"<{len(flat)}f", *flat), 5126, len(pos), "VEC3", (lo, hi))
    nflat = []
    for n in normals:
        ln = math.sqrt(sum(x * x for x in n)) or 1.0
        nflat += [x / ln for x in n]
    a_nrm = add(struct.pack(f"<{len(nflat)}f", *nflat), 5126, len(pos), "VEC3")
    # One set: JOINTS_0 (body, head), WEIGHTS_0 (1 - h, h). Two sets, the same skinning: the
    # body in set 0, the head in set 1 (a head vertex has all-zero set-0 weights), so a reader
    # that normalises or reads set 0 alone poses it wrongly.
    skin = {}
    if influence_sets == 1:
        sets = [([0, 1, 0, 0], lambda h: [1 - h, h, 0.0, 0.0])]
    else:
        sets = [([0, 0, 0, 0], lambda h: [1 - h, 0.0, 0.0, 0.0]),
                ([1, 0, 0, 0], lambda h: [h, 0.0, 0.0, 0.0])]
    for k, (joints, weights) in enumerate(sets):
        skin[f"JOINTS_{k}"] = add(struct.pack(f"<{4 * len(pos)}H", *(joints * len(pos))), 5123,
                                  len(pos), "VEC4")
        w = [x for p in pos for x in weights(head_weight(p))]
        skin[f"WEIGHTS_{k}"] = add(struct.pack(f"<{len(w)}f", *w), 5126, len(pos), "VEC4")
    idx = [i for t in tris for i in t]
    a_idx = add(struct.pack(f"<{len(idx)}I", *idx), 5125, len(idx), "SCALAR")
    ibm = [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1] * 2
    ibm[16 + 12:16 + 15] = [-c for c in PIVOT]
    a_ibm = add(struct.pack("<32f", *ibm), 5126, 2, "MAT4")
    times = [0.0, 0.5, 1.0]
    a_in = add(struct.pack("<3f", *times), 5126, 3, "SCALAR", ([0.0], [1.0]))
    rot = []
    for t in times:
        a = math.radians(nod_angle(t))
        rot += [math.sin(a / 2), 0.0, 0.0, math.cos(a / 2)]
    a_out = add(struct.pack("<12f", *rot), 5126, 3, "VEC4")
    while len(bin_) % 4:
        bin_.append(0)
    doc = {
        "asset": {"version": "2.0", "generator": "stereotoon scripts/anim-preview.py"},
        "scene": 0, "scenes": [{"nodes": [0, 1]}],
        "nodes": [{"name": "spot", "mesh": 0, "skin": 0}, {"name": "body", "children": [2]},
                  {"name": "head", "translation": list(PIVOT)}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": a_pos, "NORMAL": a_nrm, **skin},
                                    "indices": a_idx}]}],
        "skins": [{"joints": [1, 2], "inverseBindMatrices": a_ibm, "skeleton": 1}],
        "animations": [{"name": "Nod",
                        "samplers": [{"input": a_in, "output": a_out, "interpolation": "LINEAR"}],
                        "channels": [{"sampler": 0, "target": {"node": 2, "path": "rotation"}}]}],
        "buffers": [{"byteLength": len(bin_)}], "bufferViews": views, "accessors": accessors,
    }
    js = json.dumps(doc, separators=(",", ":")).encode()
    while len(js) % 4:
        js += b" "
    total = 12 + 8 + len(js) + 8 + len(bin_)
    return (struct.pack("<III", 0x46546C67, 2, total) + struct.pack("<II", len(js), 0x4E4F534A) +
            js + struct.pack("<II", len(bin_), 0x004E4942) + bytes(bin_))


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--stereotoon", default=str(ROOT / "build" / "tools" / "stereotoon"))
    ap.add_argument("--out", default=str(ROOT / "docs" / "images"))
    ap.add_argument("--asset", metavar="GLB",
                    help="only write the skinned Spot (unbaked) to GLB (tests/web/anim_browser_test.mjs)")
    ap.add_argument("--influence-sets", type=int, choices=(1, 2), default=1,
                    help="with --asset: the same skin in 1 set or split over JOINTS_0/1, WEIGHTS_0/1")
    a = ap.parse_args(argv)
    if a.asset:
        pathlib.Path(a.asset).write_bytes(
            skinned_spot_glb(ROOT / "assets" / "spot.obj", a.influence_sets))
        return 0
    out = pathlib.Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp:
        tmp = pathlib.Path(tmp)
        (tmp / "spot_nod.glb").write_bytes(skinned_spot_glb(ROOT / "assets" / "spot.obj"))
        (tmp / "nod.json").write_text(json.dumps({
            "camera": {"eye": [3.0, 0.4, 0.6], "target": [0, 0.2, 0.1]},
            "keyframes": [{"time": t, "animation": "Nod"} for t in (0.0, 0.5, 1.0)]}))
        run = lambda *args: subprocess.run([a.stereotoon, *args], check=True)
        run("bake", str(tmp / "spot_nod.glb"), "--views", str(tmp / "nod.json"),
            "-o", str(tmp / "spot_nod.baked.glb"), "--size", "512x512")
        run("render", str(tmp / "spot_nod.baked.glb"), "--frames", "25", "--size", "320x320",
            "-o", str(out / "spot_nod.gif"))
    print(f"wrote {out / 'spot_nod.gif'}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
