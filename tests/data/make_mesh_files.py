#!/usr/bin/env python3
"""Writes the reader test corpus: tests/data/good/* and tests/data/bad/* (run from anywhere;
the files are committed, this script records how they were made). One bad file per failure
mode per format; tests/mesh/test_read_*.cpp lists each with the message it must produce.

The cube is numbered so that its faces introduce the vertices in index order: STL (welded,
first appearance first) then gives the same vertex order as OBJ/PLY/OFF. Coordinates are
exact in float32 so binary float files equal the ascii ones bit for bit."""
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))
GOOD = os.path.join(HERE, "good")
BAD = os.path.join(HERE, "bad")

X = (-0.5, 1.5)
Y = (-0.25, 1.75)
Z = (0.125, 2.125)
V = [(X[0], Y[0], Z[0]), (X[0], Y[1], Z[0]), (X[1], Y[1], Z[0]), (X[1], Y[0], Z[0]),
     (X[0], Y[0], Z[1]), (X[1], Y[0], Z[1]), (X[1], Y[1], Z[1]), (X[0], Y[1], Z[1])]
# Quads, counter-clockwise seen from outside.
Q = [(0, 1, 2, 3), (4, 5, 6, 7), (0, 3, 5, 4), (3, 2, 6, 5), (2, 1, 7, 6), (1, 0, 4, 7)]
# Fan triangulation from the first corner, as the readers do.
T = [t for q in Q for t in ((q[0], q[1], q[2]), (q[0], q[2], q[3]))]


def fmt(x):
    return repr(float(x))


def write(folder, name, data):
    mode = "wb" if isinstance(data, bytes) else "w"
    with open(os.path.join(folder, name), mode, newline="" if mode == "w" else None) as f:
        f.write(data)


def ply_header(fmt_name, vertex_props, face_list, nv=len(V), nf=len(Q), before="", after=""):
    h = "ply\nformat %s 1.0\ncomment written by make_mesh_files.py\nobj_info cube\n" % fmt_name
    h += before
    h += "element vertex %d\n" % nv
    h += "".join("property %s %s\n" % p for p in vertex_props)
    h += "element face %d\n" % nf
    h += "property list %s %s vertex_indices\n" % face_list
    h += after
    h += "end_header\n"
    return h


def stl_binary(tris, header=b"solid cube (binary, but the header starts with solid)"):
    out = header.ljust(80, b" ") + struct.pack("<I", len(tris))
    for t in tris:
        out += struct.pack("<3f", 0, 0, 0)
        for c in t:
            out += struct.pack("<3f", *c)
        out += struct.pack("<H", 0)
    return out


def stl_ascii(tris):
    s = "solid cube\n"
    for t in tris:
        s += "  facet normal 0 0 0\n    outer loop\n"
        for c in t:
            s += "      vertex %s %s %s\n" % tuple(fmt(x) for x in c)
        s += "    endloop\n  endfacet\n"
    return s + "endsolid cube\n"


def good():
    # OBJ, quads.
    obj = "# cube\n" + "".join("v %s %s %s\n" % tuple(fmt(x) for x in v) for v in V)
    obj += "".join("f %d %d %d %d\n" % tuple(i + 1 for i in q) for q in Q)
    write(GOOD, "cube.obj", obj)

    # PLY ascii with an extra element before the vertices, a skipped vertex colour, a face
    # colour and an edge element (with a list) after the faces.
    before = "element material 1\nproperty uchar ambient_red\nproperty list uchar float coeffs\n"
    after = ("property uchar red\nelement edge 2\nproperty int vertex1\nproperty int vertex2\n"
             "property list uchar int extra\n")
    h = ply_header("ascii", [("float", "x"), ("float", "y"), ("float", "z"), ("uchar", "red")],
                   ("uchar", "int"), before=before, after=after)
    body = "10 2 0.5 0.25\n"
    body += "".join("%s %s %s 200\n" % tuple(fmt(x) for x in v) for v in V)
    body += "".join("4 %d %d %d %d 7\n" % q for q in Q)
    body += "0 1 0\n1 2 3 9 9 9\n"
    write(GOOD, "cube.ply", h + body)

    # PLY binary little endian: float32 xyz, int8 skipped, uint8 count, int32 indices,
    # an edge element after the faces.
    h = ply_header("binary_little_endian",
                   [("float32", "x"), ("float32", "y"), ("float32", "z"), ("int8", "flags")],
                   ("uint8", "int32"), after="element edge 1\nproperty int vertex1\nproperty int vertex2\n")
    b = h.encode()
    for v in V:
        b += struct.pack("<3fb", *v, -3)
    for q in Q:
        b += struct.pack("<B4i", 4, *q)
    b += struct.pack("<2i", 0, 1)
    write(GOOD, "cube_le.ply", b)

    # PLY binary big endian: double xyz, a short before them, ushort count, uint indices;
    # face list named vertex_index (VTK).
    h = ("ply\nformat binary_big_endian 1.0\nelement vertex 8\nproperty short s\n"
         "property double x\nproperty double y\nproperty double z\nelement face 6\n"
         "property list ushort uint vertex_index\nend_header\n")
    b = h.encode()
    for v in V:
        b += struct.pack(">h3d", -7, *v)
    for q in Q:
        b += struct.pack(">H4I", 4, *q)
    write(GOOD, "cube_be.ply", b)

    # PLY ascii with normals (not unit length: the reader normalizes) as triangles.
    h = ply_header("ascii", [("double", "x"), ("double", "y"), ("double", "z"), ("float", "nx"),
                             ("float", "ny"), ("float", "nz")], ("uchar", "uint"), nf=len(T))
    body = "".join("%s %s %s 0 0 2\n" % tuple(fmt(x) for x in v) for v in V)
    body += "".join("3 %d %d %d\n" % t for t in T)
    write(GOOD, "cube_normals.ply", h + body)

    # OFF with comments and blank lines, counts on their own line.
    off = "OFF\n# a cube\n\n8 6 12\n" + "".join(
        "%s %s %s\n" % tuple(fmt(x) for x in v) for v in V)
    off += "".join("4 %d %d %d %d\n" % q for q in Q)
    write(GOOD, "cube.off", off)
    # NOFF (normals) with counts on the keyword line and face colours.
    off = "NOFF 8 6 0\n" + "".join("%s %s %s 0 3 0\n" % tuple(fmt(x) for x in v) for v in V)
    off += "".join("4 %d %d %d %d 255 0 0\n" % q for q in Q)
    write(GOOD, "cube_noff.off", off)
    # COFF with RGBA vertex colours, and a comment after data.
    off = "COFF\n8 6 0\n" + "".join(
        "%s %s %s 0.5 0.5 0.5 1  # colour\n" % tuple(fmt(x) for x in v) for v in V)
    off += "".join("4 %d %d %d %d\n" % q for q in Q)
    write(GOOD, "cube_coff.off", off)

    tris = [tuple(V[i] for i in t) for t in T]
    write(GOOD, "cube_ascii.stl", stl_ascii(tris))
    write(GOOD, "cube_binary.stl", stl_binary(tris))

    # OBJ features: polygons, negative indices, v//vn, v/vt/vn, v/vt, continuations,
    # o/g/usemtl/s/mtllib, comments, CRLF line.
    obj = ("# features\nmtllib none.mtl\no thing\ng part\nusemtl red\ns 1\n"
           "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 0.5 1\r\n"
           "vt 0 0\nvt 1 0\nvt 1 1\nvn 0 0 1\n"
           "f 1/1 2/2 3/3 4/1\n"             # quad, v/vt (2 triangles)
           "f -5//1 -4//1 -1//1\n"           # negative, v//vn
           "f 2/2/1 3/3/1 \\\n 5/1/1\n"      # continuation, v/vt/vn
           "s off\nf 3 4 5\n"
           "g other\nf 4 1 5 \n")
    write(GOOD, "features.obj", obj)


def bad():
    cube_v = "".join("v %s %s %s\n" % tuple(fmt(x) for x in v) for v in V)
    cube_f = "".join("f %d %d %d %d\n" % tuple(i + 1 for i in q) for q in Q)
    # ---- OBJ
    write(BAD, "nan_vertex.obj", "v 0 0 0\nv 1 0 0\nv nan 1 0\nf 1 2 3\n")
    write(BAD, "inf_vertex.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -inf 1\nf 1 2 3\n")
    write(BAD, "index_out_of_range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 4\n")
    write(BAD, "index_zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n")
    write(BAD, "two_vertex_face.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2\n")
    write(BAD, "non_numeric.obj", "v 0 0 0\nv 1 zero 0\nv 0 1 0\nf 1 2 3\n")
    write(BAD, "no_faces.obj", "# only vertices\nv 0 0 0\nv 1 0 0\nv 0 1 0\n")
    write(BAD, "empty.obj", "")
    write(BAD, "binary_garbage.obj", bytes((i * 73 + 41) % 256 for i in range(600)))
    write(BAD, "non_utf8.obj", b"v 0 0 0\nv 1 0 0\nv 0 1\xe9 0\nf 1 2 3\n")
    # ---- PLY
    tri_v = "0 0 0\n1 0 0\n0 1 0\n"
    hdr3 = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n" \
           "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
    write(BAD, "bad_magic.ply", "plyx\n" + hdr3[4:] + tri_v + "3 0 1 2\n")
    write(BAD, "missing_end_header.ply", hdr3.replace("end_header\n", "") + tri_v + "3 0 1 2\n")
    write(BAD, "vertex_count_lies.ply", hdr3.replace("vertex 3", "vertex 4") + tri_v + "3 0 1 2\n")
    write(BAD, "face_index_out_of_range.ply", hdr3 + tri_v + "3 0 1 3\n")
    write(BAD, "two_corner_face.ply", hdr3 + tri_v + "2 0 1\n")
    write(BAD, "nan_coordinate.ply", hdr3 + "0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n")
    write(BAD, "unknown_property_type.ply", hdr3.replace("property float y", "property real y")
          + tri_v + "3 0 1 2\n")
    write(BAD, "trailing_garbage.ply", hdr3 + tri_v + "3 0 1 2\nthis is not PLY\n")
    write(BAD, "no_face_element.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
          "property float y\nproperty float z\nend_header\n" + tri_v)
    write(BAD, "bad_format.ply", hdr3.replace("format ascii", "format binary_middle_endian"))
    write(BAD, "huge_count.ply", hdr3.replace("vertex 3", "vertex 4000000000") + tri_v + "3 0 1 2\n")
    write(BAD, "count_exceeds_file.ply",
          hdr3.replace("format ascii", "format binary_little_endian").replace(
              "vertex 3", "vertex 50000000").encode() + struct.pack("<9f", *[0] * 9))
    hb = ("ply\nformat binary_little_endian 1.0\nelement vertex 8\nproperty float x\n"
          "property float y\nproperty float z\nelement face 6\n"
          "property list uchar int vertex_indices\nend_header\n").encode()
    body = b"".join(struct.pack("<3f", *v) for v in V)
    faces = b"".join(struct.pack("<B4i", 4, *q) for q in Q)
    write(BAD, "binary_truncated.ply", hb + body + faces[:-7])
    write(BAD, "binary_truncated_vertices.ply", hb + body[:12 * 5 + 4])
    bq = list(Q)
    bq[4] = (2, 1, 7, 8)
    write(BAD, "binary_index_out_of_range.ply",
          hb + body + b"".join(struct.pack("<B4i", 4, *q) for q in bq))
    bv = list(V)
    bv[6] = (float("inf"), 1, 1)
    write(BAD, "binary_inf.ply", hb + b"".join(struct.pack("<3f", *v) for v in bv) + faces)
    # ---- OFF
    tri_off_v = "0 0 0\n1 0 0\n0 1 0\n"
    write(BAD, "bad_counts.off", "OFF\n3 one 0\n" + tri_off_v + "3 0 1 2\n")
    write(BAD, "too_few_vertices.off", "OFF\n# declares 4\n4 1 0\n" + tri_off_v + "3 0 1 2\n")
    write(BAD, "index_out_of_range.off", "OFF\n3 2 0\n" + tri_off_v + "3 0 1 2\n3 0 2 3\n")
    write(BAD, "two_corner_face.off", "OFF\n3 2 0\n" + tri_off_v + "3 0 1 2\n2 0 1\n")
    write(BAD, "nan_coordinate.off", "OFF\n3 1 0\n0 0 0\n1 0 nan\n0 1 0\n3 0 1 2\n")
    write(BAD, "bad_magic.off", "OFFICE\n3 1 0\n" + tri_off_v + "3 0 1 2\n")
    write(BAD, "too_few_faces.off", "OFF\n3 2 0\n" + tri_off_v + "3 0 1 2\n")
    write(BAD, "trailing_garbage.off", "OFF\n3 1 0\n" + tri_off_v + "3 0 1 2\n3 2 1 0\n")
    write(BAD, "no_faces.off", "OFF\n3 0 0\n" + tri_off_v)
    write(BAD, "huge_count.off", "OFF\n4000000000 1 0\n" + tri_off_v + "3 0 1 2\n")
    # ---- STL
    tris = [tuple(V[i] for i in t) for t in T]
    full = stl_binary(tris)
    write(BAD, "binary_truncated.stl", full[:-20])
    write(BAD, "huge_count.stl", full[:80] + struct.pack("<I", 4000000000) + full[84:])
    bt = list(tris)
    bt[5] = (bt[5][0], (1.0, float("nan"), 0.0), bt[5][2])
    write(BAD, "binary_nan.stl", stl_binary(bt, header=b"binary"))
    a = stl_ascii(tris[:2])
    lines = a.split("\n")
    # Drop the second facet's endloop (line 14 of the file, 0-based 13).
    assert lines[13].strip() == "endloop"
    write(BAD, "ascii_missing_endloop.stl", "\n".join(lines[:13] + lines[14:]))
    write(BAD, "nan_coordinate.stl", a.replace("vertex 1.5 1.75 0.125", "vertex 1.5 nan 0.125", 1))
    write(BAD, "ascii_no_endsolid.stl", a.replace("endsolid cube\n", ""))
    write(BAD, "too_short.stl", b"\x00\x01\x02 not an stl")


if __name__ == "__main__":
    os.makedirs(GOOD, exist_ok=True)
    os.makedirs(BAD, exist_ok=True)
    good()
    bad()
