#!/usr/bin/env python3
"""Writes the bad views files and baked files of the robustness corpus (issue 11) into
tests/data/bad/: views_*.json, glb_*.glb, drc_*.drc (run from anywhere; the files are
committed, this script records how they were made). The mesh files of tests/data/bad/ come
from make_mesh_files.py. gltf_*.gltf/.glb are broken third-party-style glTF documents (issue 21):
a small triangle document written here, then edited. tests/robustness/bad_inputs.txt lists every file with the command
it is fed to and the message it must produce.

The broken baked files are edits of three small good bakes, committed as
tests/data/good/tiny.glb (Draco), tiny_raw.glb (uncompressed) and tiny.drc, made with

    stereotoon bake tests/data/good/features.obj -o tiny.glb --drc tiny.drc --size 64x64 -q
    stereotoon bake tests/data/good/features.obj -o tiny_raw.glb --no-draco --size 64x64 -q

The Draco edits follow the bitstream layout of version 2.2 (header, metadata, connectivity
header) that lib/bake/read_baked.cpp pre-parses; the script checks that the counts it finds
in the good file are the mesh's before it edits them."""
import json
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))
GOOD = os.path.join(HERE, "good")
BAD = os.path.join(HERE, "bad")


def write(name, data):
    mode = "wb" if isinstance(data, bytes) else "w"
    with open(os.path.join(BAD, name), mode, newline="" if mode == "w" else None) as f:
        f.write(data)


def read(name):
    with open(os.path.join(GOOD, name), "rb") as f:
        return f.read()


# ---------------------------------------------------------------- views files
KF = '{"eye": [0, 0, 3], "target": [0, 0, 0]}'


def views():
    write("views_not_json.json", '{ "keyframes": [ { eye: [0, 0, 3] } ] }\n')
    write("views_empty.json", "")
    write("views_truncated.json", '{ "keyframes": [ {"eye": [0, 0, 3], "tar')
    write("views_top_array.json", "[%s]\n" % KF)
    write("views_no_keyframes.json", '{ "ipd": 0.06 }\n')
    write("views_keyframes_empty.json", '{ "keyframes": [] }\n')
    write("views_keyframes_object.json", '{ "keyframes": %s }\n' % KF)
    write("views_keyframe_number.json", '{ "keyframes": [ 3 ] }\n')
    write("views_eye_string.json", '{ "keyframes": [ {"eye": "0,0,3", "target": [0, 0, 0]} ] }\n')
    write("views_eye_two_numbers.json", '{ "keyframes": [ {"eye": [0, 3], "target": [0, 0, 0]} ] }\n')
    write("views_target_null.json", '{ "keyframes": [ {"eye": [0, 0, 3], "target": [0, null, 0]} ] }\n')
    write("views_missing_target.json", '{ "keyframes": [ {"eye": [0, 0, 3]} ] }\n')
    # JSON has no NaN or Infinity; 1e999 overflows a double.
    write("views_nan.json", '{ "keyframes": [ {"eye": [NaN, 0, 3], "target": [0, 0, 0]} ] }\n')
    write("views_infinity.json", '{ "ipd": Infinity, "keyframes": [ %s ] }\n' % KF)
    write("views_overflow.json", '{ "keyframes": [ {"eye": [0, 0, 1e999], "target": [0, 0, 0]} ] }\n')
    write("views_ipd_string.json", '{ "ipd": "0.06", "keyframes": [ %s ] }\n' % KF)
    write("views_ipd_negative.json", '{ "ipd": -0.06, "keyframes": [ %s ] }\n' % KF)
    write("views_convergence_zero.json", '{ "convergence": 0, "keyframes": [ %s ] }\n' % KF)
    write("views_fov_out_of_range.json",
          '{ "keyframes": [ {"eye": [0, 0, 3], "target": [0, 0, 0], "fov_y_deg": 180} ] }\n')
    write("views_eye_is_target.json", '{ "keyframes": [ {"eye": [1, 2, 3], "target": [1, 2, 3]} ] }\n')
    write("views_up_parallel.json",
          '{ "keyframes": [ {"eye": [0, 0, 3], "target": [0, 0, 0], "up": [0, 0, 2]} ] }\n')
    write("views_time_missing.json", '{ "keyframes": [ %s, %s ] }\n' % (KF, KF))
    write("views_time_decreasing.json",
          '{ "keyframes": [ {"time": 1, "eye": [0, 0, 3], "target": [0, 0, 0]},'
          ' {"time": 0.5, "eye": [0, 1, 3], "target": [0, 0, 0]} ] }\n')
    # Latin-1 "é" inside a string: not UTF-8.
    write("views_non_utf8.json",
          b'{ "keyframes": [ {"eye": [0, 0, 3], "target": [0, 0, 0], "caf\xe9": 1} ] }\n')
    write("views_binary_garbage.json", bytes((i * 73 + 41) % 256 for i in range(512)))


# ---------------------------------------------------------------- GLB
def glb_parse(data):
    magic, version, length = struct.unpack_from("<4sII", data, 0)
    assert magic == b"glTF" and version == 2 and length == len(data)
    jlen, jtype = struct.unpack_from("<II", data, 12)
    j = json.loads(data[20:20 + jlen].decode("utf-8"))
    pos = 20 + jlen
    blen, btype = struct.unpack_from("<II", data, pos)
    bin_ = data[pos + 8:pos + 8 + blen]
    views = [bin_[v.get("byteOffset", 0):v.get("byteOffset", 0) + v["byteLength"]]
             for v in j["bufferViews"]]
    return j, views


def pad(b, fill):
    return b + fill * ((4 - len(b) % 4) % 4)


def glb_build(j, views, json_bytes=None):
    """A consistent GLB from the JSON and the bufferViews' bytes (offsets recomputed)."""
    bin_ = b""
    for i, v in enumerate(views):
        j["bufferViews"][i]["byteOffset"] = len(bin_)
        j["bufferViews"][i]["byteLength"] = len(v)
        bin_ += pad(v, b"\0")
    j["buffers"][0]["byteLength"] = len(bin_)
    return glb_container(json_bytes if json_bytes is not None else json_dump(j), bin_)


def json_dump(j):
    return json.dumps(j, separators=(",", ":")).encode("utf-8")


def glb_container(json_bytes, bin_, json_type=b"JSON", version=2, length=None):
    jb = pad(json_bytes, b" ")
    body = struct.pack("<I4s", len(jb), json_type) + jb + struct.pack("<I4s", len(bin_), b"BIN\0") + bin_
    total = 12 + len(body)
    return struct.pack("<4sII", b"glTF", version, total if length is None else length) + body


def mesh_primitive(j):
    return j["meshes"][j["scenes"][0]["extras"]["stereotoon"]["mesh"]]["primitives"][0]


def glbs():
    draco = read("tiny.glb")
    raw = read("tiny_raw.glb")
    jd, vd = glb_parse(draco)
    jr, vr = glb_parse(raw)
    # Round trip first: the builder reproduces the good files byte for byte.
    assert glb_build(json.loads(json.dumps(jr)), list(vr)) == raw, "raw GLB layout differs"

    def edit(base_j, base_v, f):
        j = json.loads(json.dumps(base_j))
        v = list(base_v)
        f(j, v)
        return glb_build(j, v)

    # Container.
    write("glb_empty.glb", b"")
    write("glb_bad_magic.glb", b"gLTF" + raw[4:])
    write("glb_version_1.glb", raw[:4] + struct.pack("<I", 1) + raw[8:])
    write("glb_header_only.glb", raw[:12])
    write("glb_truncated.glb", raw[:len(raw) // 2])
    write("glb_length_lies.glb", raw[:8] + struct.pack("<I", len(raw) + 4096) + raw[12:])
    jlen = struct.unpack_from("<I", raw, 12)[0]
    write("glb_chunk_too_long.glb", raw[:12] + struct.pack("<I", len(raw)) + raw[16:])
    write("glb_chunk_unaligned.glb", raw[:12] + struct.pack("<I", jlen - 1) + raw[16:])
    write("glb_first_chunk_bin.glb", raw[:16] + b"BIN\0" + raw[20:])
    j = json_dump(jr)
    write("glb_json_truncated.glb", glb_container(j[:len(j) // 2], raw[20 + jlen + 8:]))
    write("glb_json_not_object.glb", glb_container(b"[1, 2, 3]", raw[20 + jlen + 8:]))
    write("glb_json_non_utf8.glb",
          glb_container(j.replace(b'"stereotoon"', b'"stereot\xf6\xf6n"', 1), raw[20 + jlen + 8:]))
    write("glb_garbage_after_magic.glb", b"glTF" + bytes((i * 151 + 7) % 256 for i in range(1020)))

    # glTF content.
    def no_extras(j, v):
        del j["scenes"][0]["extras"]
    write("glb_not_stereotoon.glb", edit(jr, vr, no_extras))

    def version(j, v):
        j["scenes"][0]["extras"]["stereotoon"]["format_version"] = 99
    write("glb_format_version.glb", edit(jr, vr, version))

    def keyframes_string(j, v):
        j["scenes"][0]["extras"]["stereotoon"]["keyframes"] = "all"
    write("glb_keyframes_wrong_type.glb", edit(jr, vr, keyframes_string))

    def count_lies(j, v):
        acc = j["accessors"][mesh_primitive(j)["attributes"]["POSITION"]]
        acc["count"] = acc["count"] + 1000
    write("glb_accessor_count_lies.glb", edit(jr, vr, count_lies))

    def count_huge(j, v):
        j["accessors"][mesh_primitive(j)["indices"]]["count"] = 4_000_000_000
    write("glb_accessor_count_huge.glb", edit(jr, vr, count_huge))

    def count_negative(j, v):
        j["accessors"][mesh_primitive(j)["attributes"]["NORMAL"]]["count"] = -5
    write("glb_accessor_count_negative.glb", edit(jr, vr, count_negative))

    def view_outside(j, v):
        pass
    data = edit(jr, vr, view_outside)
    jj, _ = glb_parse(data)
    acc = jj["accessors"][mesh_primitive(jj)["attributes"]["POSITION"]]
    jj["bufferViews"][acc["bufferView"]]["byteLength"] += 1 << 20
    bin_start = 20 + struct.unpack_from("<I", data, 12)[0] + 8
    write("glb_bufferview_outside.glb", glb_container(json_dump(jj), data[bin_start:]))

    def index_out_of_range(j, v):
        prim = mesh_primitive(j)
        acc = j["accessors"][prim["indices"]]
        n = j["accessors"][prim["attributes"]["POSITION"]]["count"]
        assert acc["componentType"] == 5125, "expected 32-bit indices"
        b = bytearray(v[acc["bufferView"]])
        struct.pack_into("<I", b, acc.get("byteOffset", 0) + 4 * 7, n + 3)
        v[acc["bufferView"]] = bytes(b)
    write("glb_index_out_of_range.glb", edit(jr, vr, index_out_of_range))

    def nan_position(j, v):
        acc = j["accessors"][mesh_primitive(j)["attributes"]["POSITION"]]
        b = bytearray(v[acc["bufferView"]])
        struct.pack_into("<f", b, acc.get("byteOffset", 0) + 4 * 4, float("nan"))
        v[acc["bufferView"]] = bytes(b)
    write("glb_nan_position.glb", edit(jr, vr, nan_position))

    def inf_normal(j, v):
        acc = j["accessors"][mesh_primitive(j)["attributes"]["NORMAL"]]
        b = bytearray(v[acc["bufferView"]])
        struct.pack_into("<f", b, acc.get("byteOffset", 0) + 4 * 2, float("inf"))
        v[acc["bufferView"]] = bytes(b)
    write("glb_inf_normal.glb", edit(jr, vr, inf_normal))

    # Draco inside GLB.
    def draco_view(j):
        return mesh_primitive(j)["extensions"]["KHR_draco_mesh_compression"]["bufferView"]

    def draco_cut(j, v):
        i = draco_view(j)
        v[i] = v[i][:len(v[i]) // 2]
    write("glb_draco_cut_short.glb", edit(jd, vd, draco_cut))

    def draco_count(j, v):
        acc = j["accessors"][mesh_primitive(j)["attributes"]["POSITION"]]
        acc["count"] = acc["count"] + 1
    write("glb_draco_count_mismatch.glb", edit(jd, vd, draco_count))

    def draco_huge(j, v):
        i = draco_view(j)
        v[i] = drc_with_counts(v[i], faces=400_000_000)
    write("glb_draco_huge_faces.glb", edit(jd, vd, draco_huge))

    def draco_garbage(j, v):
        i = draco_view(j)
        v[i] = b"DRACO" + bytes((k * 97 + 13) % 256 for k in range(len(v[i]) - 5))
    write("glb_draco_garbage.glb", edit(jd, vd, draco_garbage))


# ---------------------------------------------------------------- Draco
def varint(v):
    out = b""
    while True:
        b = v & 0x7F
        v >>= 7
        if v:
            out += bytes([b | 0x80])
        else:
            return out + bytes([b])


class Cursor:
    def __init__(self, data, pos=0):
        self.d, self.p = data, pos

    def u8(self):
        self.p += 1
        return self.d[self.p - 1]

    def varint(self):
        v, shift = 0, 0
        while True:
            b = self.u8()
            v |= (b & 0x7F) << shift
            shift += 7
            if not b & 0x80:
                return v

    def skip(self, n):
        self.p += n

    def metadata(self):
        for _ in range(self.varint()):
            self.skip(self.u8())      # name
            self.skip(self.varint())  # value
        for _ in range(self.varint()):
            self.skip(self.u8())      # name
            self.metadata()


def drc_layout(data):
    """Offsets of the fields the reader pre-parses (Draco 2.2 mesh, Edgebreaker)."""
    assert data[:5] == b"DRACO" and data[5:7] == b"\x02\x02" and data[7] == 1 and data[8] == 1
    flags = struct.unpack_from("<H", data, 9)[0]
    c = Cursor(data, 11)
    out = {"metadata": c.p}
    assert flags & 0x8000, "expected metadata"
    out["num_att_metadata"] = c.p
    for _ in range(c.varint()):
        c.varint()
        c.metadata()
    c.metadata()
    out["connectivity"] = c.p
    c.u8()  # traversal decoder type
    out["vertices"] = c.p
    out["num_vertices"] = c.varint()
    out["faces"] = c.p
    out["num_faces"] = c.varint()
    out["after_faces"] = c.p
    return out


def drc_with_counts(data, faces=None, vertices=None):
    L = drc_layout(data)
    nv = L["num_vertices"] if vertices is None else vertices
    nf = L["num_faces"] if faces is None else faces
    return data[:L["vertices"]] + varint(nv) + varint(nf) + data[L["after_faces"]:]


def first_entry_size_offset(data):
    """Offset of the first metadata entry's size varint (attribute metadata 0, entry 0)."""
    c = Cursor(data, 11)
    n_att = c.varint()
    assert n_att > 0
    c.varint()  # unique id
    n_entries = c.varint()
    assert n_entries > 0
    c.skip(c.u8())  # name
    return c.p


def drcs():
    drc = read("tiny.drc")
    L = drc_layout(drc)
    faces = L["num_faces"]
    assert 4 <= faces <= 100000, faces
    write("drc_empty.drc", b"")
    write("drc_magic_only.drc", b"DRACO")
    write("drc_header_only.drc", drc[:11])
    write("drc_truncated.drc", drc[:len(drc) // 2])
    write("drc_cut_in_metadata.drc", drc[:L["metadata"] + 12])
    write("drc_garbage.drc", b"DRACO" + bytes((i * 89 + 3) % 256 for i in range(600)))
    write("drc_version_9.drc", drc[:5] + b"\x09\x09" + drc[7:])
    write("drc_point_cloud.drc", drc[:7] + b"\x00" + drc[8:])
    write("drc_huge_faces.drc", drc_with_counts(drc, faces=1_000_000_000))
    write("drc_huge_vertices.drc", drc_with_counts(drc, vertices=1_000_000_000))
    # Below the default budget, above what the remaining bytes can encode.
    write("drc_faces_above_bytes.drc", drc_with_counts(drc, faces=50_000_000))
    # A metadata entry declaring 4 GB, and 4 billion attribute metadata records: Draco 1.5.5
    # allocates the first and loops over the second before looking at the buffer.
    o = first_entry_size_offset(drc)
    c = Cursor(drc, o)
    c.varint()
    write("drc_metadata_entry_huge.drc", drc[:o] + varint(0xFFFFFFF0) + drc[c.p:])
    c = Cursor(drc, L["num_att_metadata"])
    c.varint()
    write("drc_metadata_count_huge.drc", drc[:L["num_att_metadata"]] + varint(0xFFFFFFFF) + drc[c.p:])
    # Nested sub-metadata 1000 levels deep (each: no entries, one sub-metadata named "x").
    nested = varint(0) + b"".join(varint(0) + varint(1) + b"\x01x" for _ in range(1000))
    nested += varint(0) + varint(0)
    write("drc_metadata_too_deep.drc", drc[:11] + nested + drc[L["connectivity"]:])
    write("drc_no_stereotoon_metadata.drc",
          drc[:9] + struct.pack("<H", struct.unpack_from("<H", drc, 9)[0] & 0x7FFF) +
          drc[L["connectivity"]:])


# ---------------------------------------------------------------- glTF documents (issue 21)
def glb_pack(doc, bin_bytes):
    js = json.dumps(doc).encode()
    js += b" " * (-len(js) % 4)
    bin_bytes += b"\0" * (-len(bin_bytes) % 4)
    total = 12 + 8 + len(js) + 8 + len(bin_bytes)
    return (struct.pack("<III", 0x46546C67, 2, total) + struct.pack("<II", len(js), 0x4E4F534A) + js +
            struct.pack("<II", len(bin_bytes), 0x004E4942) + bin_bytes)


def tetra_doc():
    """A closed tetrahedron: positions (4 x VEC3 float) then indices (12 x uint16)."""
    pos = [0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1]
    idx = [0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3]
    b = struct.pack("<12f", *pos) + struct.pack("<12H", *idx)
    doc = {
        "asset": {"version": "2.0"},
        "buffers": [{"byteLength": len(b)}],
        "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 48},
                        {"buffer": 0, "byteOffset": 48, "byteLength": 24}],
        "accessors": [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3",
                       "min": [0, 0, 0], "max": [1, 1, 1]},
                      {"bufferView": 1, "componentType": 5123, "count": 12, "type": "SCALAR"}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
        "nodes": [{"mesh": 0}],
        "scenes": [{"nodes": [0]}],
        "scene": 0,
    }
    return doc, b


def gltfs():
    import base64
    import copy
    doc, b = tetra_doc()
    uri = "data:application/octet-stream;base64," + base64.b64encode(b).decode()

    def text(d):
        d = copy.deepcopy(d)
        d["buffers"][0]["uri"] = uri
        return json.dumps(d, indent=1)

    bad = copy.deepcopy(doc)
    bb = bytearray(b)
    struct.pack_into("<H", bb, 48 + 2 * 5, 9)  # index 5 -> vertex 9 of 4
    write("gltf_index_out_of_range.glb", glb_pack(bad, bytes(bb)))
    bad = copy.deepcopy(doc)
    bad["extensionsUsed"] = ["EXT_meshopt_compression"]
    bad["extensionsRequired"] = ["EXT_meshopt_compression"]
    write("gltf_required_extension.gltf", text(bad))
    bad = copy.deepcopy(doc)
    bad["accessors"][0]["count"] = 4000000
    write("gltf_accessor_count_lies.glb", glb_pack(bad, b))
    bad = copy.deepcopy(doc)
    bad["nodes"] = [{"mesh": 0, "children": [1]}, {"children": [0]}]
    write("gltf_node_cycle.gltf", text(bad))
    bb = bytearray(b)
    struct.pack_into("<f", bb, 4 * 4, float("nan"))  # vertex 1 y
    write("gltf_nan_position.glb", glb_pack(doc, bytes(bb)))
    bad = copy.deepcopy(doc)
    del bad["buffers"][0]["byteLength"]
    bad["buffers"][0] = {"byteLength": len(b), "uri": "missing.bin"}
    write("gltf_missing_buffer.gltf", json.dumps(bad, indent=1))
    bad = copy.deepcopy(doc)
    bad["accessors"][0]["sparse"] = {"count": 1, "indices": {"bufferView": 1, "componentType": 5123},
                                     "values": {"bufferView": 0}}
    bb = bytearray(b)
    struct.pack_into("<H", bb, 48, 7)  # sparse index 7 of 4
    write("gltf_sparse_index_out_of_range.glb", glb_pack(bad, bytes(bb)))
    bad = copy.deepcopy(doc)
    bad["bufferViews"].append({"buffer": 0, "byteOffset": 0, "byteLength": 72})
    bad["meshes"][0]["primitives"][0]["extensions"] = {
        "KHR_draco_mesh_compression": {"bufferView": 2, "attributes": {"POSITION": 0}}}
    bad["extensionsUsed"] = ["KHR_draco_mesh_compression"]
    bad["extensionsRequired"] = ["KHR_draco_mesh_compression"]
    write("gltf_draco_garbage.glb", glb_pack(bad, b))
    write("gltf_truncated.glb", glb_pack(doc, b)[:100])
    write("gltf_deep_json.gltf", '{"asset": {"version": "2.0"}, "extras": ' + "[" * 5000 + "]" * 5000 + "}")
    bad = copy.deepcopy(doc)
    bad["accessors"][0]["type"] = "VEC2"
    write("gltf_position_vec2.gltf", text(bad))


if __name__ == "__main__":
    os.makedirs(BAD, exist_ok=True)
    views()
    glbs()
    drcs()
    gltfs()
