#!/usr/bin/env python3
"""Writes the example workspace's meshes (committed; this script records how they were made,
ours, no third-party licence):
- example/assets/models/trefoil.obj: a tube (radius 0.28) swept along a (2,3) trefoil knot
  with a rotation-minimizing frame, 160 x 16 quads, closed, genus 1.
- example/textured/trefoil_uv.gltf + trefoil_uv.bin + stripes.png: the same tube as glTF 2.0
  with external files: positions, texture coordinates (u along the knot, v around the tube;
  the seams are split, as exporters write them) and uint16 indices in the .bin, a material
  whose base colour texture is the 16x16 PNG."""
import json
import math
import os
import struct
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, "example", "assets", "models", "trefoil.obj")
TEXTURED = os.path.join(HERE, "example", "textured")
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


def tube():
    """rings[i][j]: the point of ring i (along the knot), angle j (around), i < N, j < M."""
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
    rings = []
    for i in range(N):
        t, n = tangents[i], normals[i]
        b = cross(t, n)
        ring = []
        for j in range(M):
            a = 2 * math.pi * j / M - twist * i / N
            c, s = math.cos(a), math.sin(a)
            ring.append(tuple(pts[i][k] + R * (c * n[k] + s * b[k]) for k in range(3)))
        rings.append(ring)
    return rings


def write_obj(rings):
    lines = ["# trefoil knot tube, tests/bazel/make_example_mesh.py"]
    for ring in rings:
        for p in ring:
            lines.append("v %.5f %.5f %.5f" % p)
    for i in range(N):
        for j in range(M):
            a = i * M + j + 1
            b = i * M + (j + 1) % M + 1
            c = ((i + 1) % N) * M + (j + 1) % M + 1
            d = ((i + 1) % N) * M + j + 1
            lines.append("f %d %d %d" % (a, c, d))
            lines.append("f %d %d %d" % (a, b, c))
    with open(OUT, "w", newline="\n") as f:
        f.write("\n".join(lines) + "\n")


def png(width, height, rgb_rows):
    def chunk(kind, data):
        c = kind + data
        return struct.pack(">I", len(data)) + c + struct.pack(">I", zlib.crc32(c) & 0xFFFFFFFF)
    raw = b"".join(b"\x00" + bytes(row) for row in rgb_rows)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0))
            + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))


def write_gltf(rings):
    # (N + 1) x (M + 1) vertices: ring N repeats ring 0 and column M repeats column 0, with
    # their own texture coordinates (u = i / N, v = j / M).
    pos, uv = [], []
    for i in range(N + 1):
        for j in range(M + 1):
            pos.append(rings[i % N][j % M])
            uv.append((i / N, j / M))
    idx = []
    for i in range(N):
        for j in range(M):
            a, b = i * (M + 1) + j, i * (M + 1) + j + 1
            c, d = (i + 1) * (M + 1) + j + 1, (i + 1) * (M + 1) + j
            idx += [a, c, d, a, b, c]
    pos_bytes = b"".join(struct.pack("<3f", *p) for p in pos)
    uv_bytes = b"".join(struct.pack("<2f", *t) for t in uv)
    idx_bytes = b"".join(struct.pack("<H", k) for k in idx)
    binary = pos_bytes + uv_bytes + idx_bytes
    lo = [min(p[k] for p in pos) for k in range(3)]
    hi = [max(p[k] for p in pos) for k in range(3)]
    doc = {
        "asset": {"version": "2.0", "generator": "tests/bazel/make_example_mesh.py"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0, "name": "trefoil"}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1},
                                    "indices": 2, "material": 0}]}],
        "materials": [{"name": "stripes", "pbrMetallicRoughness": {
            "baseColorTexture": {"index": 0}, "metallicFactor": 0.0}}],
        "textures": [{"source": 0, "sampler": 0}],
        "samplers": [{"magFilter": 9728, "minFilter": 9728}],
        "images": [{"uri": "stripes.png"}],
        "buffers": [{"uri": "trefoil_uv.bin", "byteLength": len(binary)}],
        "bufferViews": [
            {"buffer": 0, "byteOffset": 0, "byteLength": len(pos_bytes), "target": 34962},
            {"buffer": 0, "byteOffset": len(pos_bytes), "byteLength": len(uv_bytes), "target": 34962},
            {"buffer": 0, "byteOffset": len(pos_bytes) + len(uv_bytes),
             "byteLength": len(idx_bytes), "target": 34963}],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": len(pos), "type": "VEC3",
             "min": lo, "max": hi},
            {"bufferView": 1, "componentType": 5126, "count": len(uv), "type": "VEC2"},
            {"bufferView": 2, "componentType": 5123, "count": len(idx), "type": "SCALAR"}],
    }
    os.makedirs(TEXTURED, exist_ok=True)
    with open(os.path.join(TEXTURED, "trefoil_uv.gltf"), "w", newline="\n") as f:
        json.dump(doc, f, indent=1)
        f.write("\n")
    with open(os.path.join(TEXTURED, "trefoil_uv.bin"), "wb") as f:
        f.write(binary)
    # Four stripes along u: red, cream, teal, cream.
    colours = [(200, 60, 50), (240, 230, 200), (40, 140, 150), (240, 230, 200)]
    rows = [[c for x in range(16) for c in colours[x // 4]] for _ in range(16)]
    with open(os.path.join(TEXTURED, "stripes.png"), "wb") as f:
        f.write(png(16, 16, rows))


def main():
    rings = tube()
    write_obj(rings)
    write_gltf(rings)


if __name__ == "__main__":
    main()
