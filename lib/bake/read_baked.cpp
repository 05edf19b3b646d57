// The reader of baked files (issue 8; docs/format.md). Our own GLB parser (glTF 2.0 §4.4),
// Draco bitstreams through draco::Decoder with attributes mapped by unique id. Written to be
// fuzzed: every length, index and count from the file is checked before it is used, with
// 64-bit arithmetic so that no sum can wrap.
#include "bake/read_baked.h"

#include <draco/mesh/mesh.h>
#include <draco/metadata/geometry_metadata.h>

#include <cstring>
#include <nlohmann/json.hpp>

#include "bake/baked_detail.h"
#include "core/atomic_file.h"

namespace st {

using nlohmann::json;
using namespace bake_detail;

namespace {

constexpr std::uint32_t kGlbMagic = 0x46546C67u;
constexpr std::uint32_t kJsonChunk = 0x4E4F534Au;
constexpr std::uint32_t kBinChunk = 0x004E4942u;
// No real asset comes near these; they keep a lying header from allocating gigabytes.
constexpr std::uint64_t kMaxCount = 1ull << 28;

std::uint32_t Read32(const std::uint8_t* p) {
  return std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 |
         std::uint32_t(p[3]) << 24;
}

struct Span {
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;
};

struct Glb {
  json gltf;
  Span bin;
};

Glb ParseContainer(std::string_view bytes) {
  const auto* p = reinterpret_cast<const std::uint8_t*>(bytes.data());
  if (bytes.size() < 20)
    throw FormatError("too short for a GLB header (" + std::to_string(bytes.size()) + " bytes)");
  if (Read32(p) != kGlbMagic) throw FormatError("not a GLB file (magic is not \"glTF\")");
  if (Read32(p + 4) != 2)
    throw FormatError("GLB version " + std::to_string(Read32(p + 4)) + ", expected 2");
  const std::uint64_t length = Read32(p + 8);
  if (length != bytes.size())
    throw FormatError("GLB header says " + std::to_string(length) + " bytes, the file has " +
                      std::to_string(bytes.size()) + " (truncated or padded?)");
  Glb g;
  std::uint64_t pos = 12;
  bool have_json = false;
  int chunk = 0;
  while (pos < length) {
    if (length - pos < 8)
      throw FormatError("GLB chunk " + std::to_string(chunk) + " header is truncated");
    const std::uint64_t clen = Read32(p + pos);
    const std::uint32_t ctype = Read32(p + pos + 4);
    pos += 8;
    if (clen > length - pos)
      throw FormatError("GLB chunk " + std::to_string(chunk) + " claims " + std::to_string(clen) +
                        " bytes, only " + std::to_string(length - pos) + " remain");
    if (clen % 4)
      throw FormatError("GLB chunk " + std::to_string(chunk) + " length is not a multiple of 4");
    if (chunk == 0) {
      if (ctype != kJsonChunk) throw FormatError("GLB first chunk is not JSON");
      try {
        g.gltf = json::parse(bytes.substr(pos, clen));
      } catch (const json::exception& e) {
        throw FormatError(std::string("GLB JSON chunk does not parse: ") + e.what());
      }
      have_json = true;
    } else if (chunk == 1 && ctype == kBinChunk) {
      g.bin = {p + pos, static_cast<std::size_t>(clen)};
    }  // other chunks: ignored, as the specification asks
    pos += clen;
    ++chunk;
  }
  if (!have_json) throw FormatError("GLB has no JSON chunk");
  if (!g.gltf.is_object()) throw FormatError("GLB JSON is not an object");
  return g;
}

const json& ArrayItem(const json& gltf, const char* array, std::uint64_t i,
                      const std::string& what) {
  const json& arr = Member(gltf, array, "glTF");
  if (!arr.is_array() || i >= arr.size())
    throw FormatError(what + " refers to " + array + "[" + std::to_string(i) + "], which does " +
                      "not exist");
  return arr[i];
}

// The bytes of bufferView `v`, checked against the BIN chunk.
Span ViewBytes(const Glb& g, std::uint64_t v, const std::string& what) {
  const json& bv = ArrayItem(g.gltf, "bufferViews", v, what);
  const std::string w = "bufferViews[" + std::to_string(v) + "]";
  if (AsIndex(Member(bv, "buffer", w), w + " buffer") != 0)
    throw FormatError(w + " uses a buffer other than the GLB's BIN chunk");
  const json* off = OptionalMember(bv, "byteOffset");
  const std::uint64_t o = off ? AsIndex(*off, w + " byteOffset") : 0;
  const std::uint64_t len = AsIndex(Member(bv, "byteLength", w), w + " byteLength");
  if (o > g.bin.size || len > g.bin.size - o)
    throw FormatError(w + " (offset " + std::to_string(o) + ", length " + std::to_string(len) +
                      ") lies outside the BIN chunk of " + std::to_string(g.bin.size) + " bytes");
  return {g.bin.data + o, static_cast<std::size_t>(len)};
}

int Components(const std::string& type) {
  if (type == "SCALAR") return 1;
  if (type == "VEC2") return 2;
  if (type == "VEC3") return 3;
  if (type == "VEC4") return 4;
  return 0;
}

std::uint64_t AccessorCount(const json& acc, const std::string& w,
                            std::uint64_t budget = kMaxCount) {
  const std::uint64_t n = AsIndex(Member(acc, "count", w), w + " count");
  if (n == 0 || n > kMaxCount)
    throw FormatError(w + " count " + std::to_string(n) + " is out of range");
  if (n > budget)
    throw FormatError(w + " count " + std::to_string(n) + " is above the reader's budget of " +
                      std::to_string(budget) + " (--max-triangles)");
  return n;
}

// Float data of an uncompressed accessor (count × comps), stride-aware.
std::vector<float> ReadFloatAccessor(const Glb& g, std::uint64_t i, int comps,
                                     const std::string& what, std::uint64_t budget = kMaxCount) {
  const json& acc = ArrayItem(g.gltf, "accessors", i, what);
  const std::string w = "accessors[" + std::to_string(i) + "] (" + what + ")";
  if (AsIndex(Member(acc, "componentType", w), w) != 5126)
    throw FormatError(w + " must have componentType FLOAT (5126)");
  const json& type = Member(acc, "type", w);
  if (!type.is_string() || Components(type.get<std::string>()) != comps)
    throw FormatError(w + " must have " + std::to_string(comps) + " components");
  const std::uint64_t n = AccessorCount(acc, w, budget);
  const json* bvj = OptionalMember(acc, "bufferView");
  if (!bvj) throw FormatError(w + " has no bufferView");
  const std::uint64_t bvi = AsIndex(*bvj, w + " bufferView");
  const Span s = ViewBytes(g, bvi, w);
  const json* offj = OptionalMember(acc, "byteOffset");
  const std::uint64_t off = offj ? AsIndex(*offj, w + " byteOffset") : 0;
  const json& bv = g.gltf["bufferViews"][bvi];
  const json* sj = OptionalMember(bv, "byteStride");
  const std::uint64_t elem = 4ull * comps;
  const std::uint64_t stride = sj ? AsIndex(*sj, w + " byteStride") : elem;
  if (stride < elem || stride % 4) throw FormatError(w + " byteStride is invalid");
  if (off > s.size || (n - 1) * stride + elem > s.size - off)
    throw FormatError(w + " reaches beyond its bufferView");
  std::vector<float> out(n * comps);
  for (std::uint64_t e = 0; e < n; ++e)
    std::memcpy(&out[e * comps], s.data + off + e * stride, elem);
  return out;
}

std::vector<std::uint32_t> ReadIndexAccessor(const Glb& g, std::uint64_t i, std::uint64_t limit,
                                             const std::string& what, std::uint64_t budget) {
  const json& acc = ArrayItem(g.gltf, "accessors", i, what);
  const std::string w = "accessors[" + std::to_string(i) + "] (" + what + ")";
  const std::uint64_t ct = AsIndex(Member(acc, "componentType", w), w);
  const std::uint64_t size = ct == 5121 ? 1 : ct == 5123 ? 2 : ct == 5125 ? 4 : 0;
  if (!size) throw FormatError(w + " must be an unsigned integer type");
  const json& type = Member(acc, "type", w);
  if (!type.is_string() || type.get<std::string>() != "SCALAR")
    throw FormatError(w + " must be SCALAR");
  const std::uint64_t n = AccessorCount(acc, w, budget);
  const json* bvj = OptionalMember(acc, "bufferView");
  if (!bvj) throw FormatError(w + " has no bufferView");
  const Span s = ViewBytes(g, AsIndex(*bvj, w + " bufferView"), w);
  const json* offj = OptionalMember(acc, "byteOffset");
  const std::uint64_t off = offj ? AsIndex(*offj, w + " byteOffset") : 0;
  if (off > s.size || n * size > s.size - off)
    throw FormatError(w + " reaches beyond its bufferView");
  std::vector<std::uint32_t> out(n);
  for (std::uint64_t e = 0; e < n; ++e) {
    const std::uint8_t* q = s.data + off + e * size;
    const std::uint32_t v = size == 1   ? q[0]
                            : size == 2 ? std::uint32_t(q[0] | q[1] << 8)
                                        : Read32(q);
    if (v >= limit)
      throw FormatError(w + " index " + std::to_string(e) + " is " + std::to_string(v) +
                        ", out of range (" + std::to_string(limit) + ")");
    out[e] = v;
  }
  return out;
}

const json& Extras(const json& gltf) {
  const json& scenes = Member(gltf, "scenes", "glTF");
  std::uint64_t si = 0;
  if (const json* s = OptionalMember(gltf, "scene")) si = AsIndex(*s, "glTF scene");
  if (!scenes.is_array() || si >= scenes.size())
    throw FormatError("glTF has no scene " + std::to_string(si));
  const json* ex = OptionalMember(scenes[si], "extras");
  const json* st = ex ? OptionalMember(*ex, "stereotoon") : nullptr;
  if (!st) throw FormatError("glTF scene has no extras.stereotoon: not a stereotoon bake");
  return *st;
}

void ParseHeader(const json& root, BakedAsset& a) {
  const json& v = Member(root, "format_version", "stereotoon record");
  if (!v.is_number_integer()) throw FormatError("format_version must be an integer");
  a.format_version = v.get<int>();
  if (a.format_version != kBakedFormatVersion)
    throw FormatError("format version " + std::to_string(a.format_version) +
                      " is not supported (this reader knows version " +
                      std::to_string(kBakedFormatVersion) + "); re-bake the asset");
  const json& tv = Member(root, "tool_version", "stereotoon record");
  if (!tv.is_string()) throw FormatError("tool_version must be a string");
  a.tool_version = tv.get<std::string>();
  // Informative (docs/format.md): a missing or odd entry only means "not known".
  if (const json* q = OptionalMember(root, "quantization_bits"); q && q->is_object())
    if (const json* b = OptionalMember(*q, kAttrGaussSmooth);
        b && b->is_number_integer() && b->get<std::int64_t>() > 0 && b->get<std::int64_t>() <= 30)
      a.gauss_smooth_bits = b->get<int>();
  const json& ks = Member(root, "keyframes", "stereotoon record");
  if (!ks.is_array()) throw FormatError("keyframes must be an array");
  a.keyframes.resize(ks.size());
  for (std::size_t k = 0; k < ks.size(); ++k) ParseKeyframeJson(ks[k], k, a.keyframes[k]);
}

void FromFloats(const std::vector<float>& f, BakedPolylines& p) {
  p.points.resize(f.size() / 3);
  std::memcpy(static_cast<void*>(p.points.data()), f.data(), f.size() * sizeof(float));
}

// ---- Draco pre-parse (issue 11). Draco 1.5.5's decoder trusts declared counts: the
// Edgebreaker connectivity header's face count sizes the corner table (≈ 24 bytes per
// triangle) before a single symbol is read, and a metadata entry's declared size is
// allocated before the bytes are checked, as is one object per declared attribute metadata.
// A 40-byte file can thus ask for tens of gigabytes or loop for minutes. This walk reads the
// same fields (layout: Draco bitstream specification 2.2, "Header", "Metadata",
// "Connectivity"), with every length checked against the bytes that remain.

// Stereotoon writes one level of metadata; Draco itself has no depth limit (recursion).
constexpr int kMaxMetadataDepth = 32;

struct DracoReader {
  const std::uint8_t* p;
  std::size_t n;
  std::size_t pos = 0;

  std::size_t Remaining() const { return n - pos; }
  std::uint8_t U8(const char* what) {
    if (pos >= n) throw FormatError(std::string("Draco data ends inside the ") + what);
    return p[pos++];
  }
  // Draco's varint: little-endian base 128, at most 5 bytes for 32 bits; the value is taken
  // modulo 2^32 as Draco does.
  std::uint32_t Varint(const char* what) {
    std::uint64_t v = 0;
    for (int i = 0; i < 5; ++i) {
      const std::uint8_t b = U8(what);
      v |= std::uint64_t(b & 0x7F) << (7 * i);
      if (!(b & 0x80)) return static_cast<std::uint32_t>(v);
    }
    throw FormatError(std::string("Draco data: the ") + what + " is not a valid varint");
  }
  void Skip(std::uint64_t len, const char* what) {
    if (len > Remaining())
      throw FormatError(std::string("Draco data: the ") + what + " claims " + std::to_string(len) +
                        " bytes, only " + std::to_string(Remaining()) +
                        " remain (truncated or corrupt)");
    pos += static_cast<std::size_t>(len);
  }
  // A declared number of items, each of which takes at least `min_bytes`.
  std::uint32_t Count(const char* what, std::uint64_t min_bytes) {
    const std::uint32_t c = Varint(what);
    if (std::uint64_t(c) * min_bytes > Remaining())
      throw FormatError(std::string("Draco data declares ") + std::to_string(c) + " " + what +
                        ", more than the " + std::to_string(Remaining()) +
                        " remaining bytes can hold (corrupt)");
    return c;
  }
  void Name(const char* what) { Skip(U8(what), what); }
  void Metadata(int depth) {
    if (depth > kMaxMetadataDepth)
      throw FormatError("Draco metadata is nested more than " + std::to_string(kMaxMetadataDepth) +
                        " levels deep (corrupt)");
    // An entry: name length, value size, ≥ 1 value byte.
    const std::uint32_t entries = Count("metadata entries", 3);
    for (std::uint32_t i = 0; i < entries; ++i) {
      Name("metadata entry name");
      const std::uint32_t size = Varint("metadata entry size");
      if (size == 0) throw FormatError("Draco metadata entry has size 0 (corrupt)");
      Skip(size, "metadata entry value");
    }
    // A sub-metadata: name length and two counts.
    const std::uint32_t subs = Count("sub-metadata", 3);
    for (std::uint32_t i = 0; i < subs; ++i) {
      Name("sub-metadata name");
      Metadata(depth + 1);
    }
  }
};

std::string Plural(std::uint64_t n, const char* what) {
  return std::to_string(n) + " " + what;
}

DracoHeaderInfo PreparseDraco(const std::uint8_t* data, std::size_t size,
                              const ReadOptions& limits) {
  DracoReader r{data, size};
  DracoHeaderInfo h;
  if (size < 5 || std::memcmp(data, "DRACO", 5) != 0)
    throw FormatError("Draco data does not start with \"DRACO\"");
  r.pos = 5;
  h.version_major = r.U8("header");
  h.version_minor = r.U8("header");
  const std::uint8_t encoder_type = r.U8("header");
  const std::uint8_t method = r.U8("header");
  const std::uint16_t flags = std::uint16_t(r.U8("header") | r.U8("header") << 8);
  if (h.version_major != 2 || h.version_minor != 2)
    throw FormatError("Draco bitstream version " + std::to_string(h.version_major) + "." +
                      std::to_string(h.version_minor) +
                      " is not supported (stereotoon writes and reads 2.2)");
  if (encoder_type != 1)
    throw FormatError(encoder_type == 0
                          ? "Draco data is a point cloud, expected a triangle mesh"
                          : "Draco data has unknown geometry type " + std::to_string(encoder_type));
  if (method > 1)
    throw FormatError("Draco data has unknown encoding method " + std::to_string(method));
  h.edgebreaker = method == 1;
  if (flags & 0x8000) {  // METADATA_FLAG_MASK
    const std::size_t start = r.pos;
    // An attribute metadata: unique id and two counts.
    const std::uint32_t att = r.Count("attribute metadata", 3);
    for (std::uint32_t i = 0; i < att; ++i) {
      r.Varint("attribute unique id");
      r.Metadata(1);
    }
    r.Metadata(0);
    h.metadata_bytes = r.pos - start;
  }
  std::uint64_t symbols = 0, splits = 0;
  if (h.edgebreaker) {
    const std::uint8_t traversal = r.U8("Edgebreaker header");
    if (traversal != 0 && traversal != 2)  // standard, valence
      throw FormatError("Draco Edgebreaker traversal type " + std::to_string(traversal) +
                        " is unknown");
    h.vertices = r.Varint("vertex count");
    h.faces = r.Varint("face count");
    r.U8("attribute data count");
    symbols = r.Varint("symbol count");
    splits = r.Varint("split symbol count");
    if (symbols > h.faces || splits > symbols)
      throw FormatError("Draco connectivity header is inconsistent (" + Plural(symbols, "symbols") +
                        ", " + Plural(splits, "split symbols") + " for " +
                        Plural(h.faces, "faces") + ")");
    h.vertices += splits;
  } else {
    h.faces = r.Varint("face count");
    h.vertices = r.Varint("point count");
  }
  if (h.faces == 0) throw FormatError("Draco data holds no triangles");
  if (h.faces > limits.max_faces)
    throw FormatError("Draco data declares " + Plural(h.faces, "triangles") +
                      ", above the reader's budget of " + std::to_string(limits.max_faces) +
                      " (--max-triangles): the file is corrupt or too large");
  if (h.vertices > limits.max_vertices)
    throw FormatError("Draco data declares " + Plural(h.vertices, "vertices") +
                      ", above the reader's budget of " + std::to_string(limits.max_vertices) +
                      " (--max-triangles): the file is corrupt or too large");
  if (h.vertices > 3 * h.faces)
    throw FormatError("Draco data declares " + Plural(h.vertices, "vertices") + " for " +
                      Plural(h.faces, "triangles") + " (more than 3 per triangle: corrupt)");
  h.payload_bytes = r.Remaining();
  if (h.faces > kDracoMaxTrianglesPerByte * std::max<std::size_t>(r.Remaining(), 1))
    throw FormatError("Draco data declares " + Plural(h.faces, "triangles") + " in " +
                      Plural(r.Remaining(), "bytes") + " of connectivity and attribute data, " +
                      "more than any encoding can hold (truncated or corrupt)");
  return h;
}

// Pre-parse, then decode.
std::unique_ptr<draco::Mesh> DecodeDraco(const std::uint8_t* data, std::size_t size,
                                         const ReadOptions& limits) {
  PreparseDraco(data, size, limits);
  return DecodeDracoMesh(data, size);
}

BakedAsset ReadGlb(std::string_view bytes, BakedFileInfo& info, const ReadOptions& limits) {
  const Glb g = ParseContainer(bytes);
  const json& gltf = g.gltf;
  info.container = BakedContainer::kGlb;
  const json& root = Extras(gltf);
  BakedAsset a;
  ParseHeader(root, a);
  const std::uint64_t mi = AsIndex(Member(root, "mesh", "stereotoon record"), "stereotoon mesh");
  const json& mesh = ArrayItem(gltf, "meshes", mi, "stereotoon mesh");
  const json& prims = Member(mesh, "primitives", "meshes[" + std::to_string(mi) + "]");
  if (!prims.is_array() || prims.size() != 1)
    throw FormatError("the stereotoon mesh must have exactly one primitive");
  const json& prim = prims[0];
  const json& attrs = Member(prim, "attributes", "mesh primitive");
  if (!attrs.is_object()) throw FormatError("mesh primitive attributes is not an object");
  if (const json* mode = OptionalMember(prim, "mode"); mode && AsIndex(*mode, "mode") != 4)
    throw FormatError("the stereotoon mesh primitive must be TRIANGLES (mode 4)");
  const json* ext = OptionalMember(prim, "extensions");
  const json* dj = ext ? OptionalMember(*ext, "KHR_draco_mesh_compression") : nullptr;
  if (!attrs.contains(kAttrPosition)) throw FormatError("mesh primitive has no POSITION");
  if (dj) {
    info.draco = true;
    const Span s = ViewBytes(g,
                             AsIndex(Member(*dj, "bufferView", "KHR_draco_mesh_compression"),
                                     "KHR_draco_mesh_compression bufferView"),
                             "KHR_draco_mesh_compression");
    info.mesh_bytes = s.size;
    const std::unique_ptr<draco::Mesh> m = DecodeDraco(s.data, s.size, limits);
    CopyDracoGeometry(*m, a);
    const json& map = Member(*dj, "attributes", "KHR_draco_mesh_compression");
    if (!map.is_object())
      throw FormatError("KHR_draco_mesh_compression attributes is not an object");
    for (auto it = attrs.begin(); it != attrs.end(); ++it) {
      const std::string w = "attribute " + it.key();
      const json& acc = ArrayItem(gltf, "accessors", AsIndex(it.value(), w), w);
      if (AccessorCount(acc, w) != m->num_points())
        throw FormatError(w + " accessor count differs from the Draco point count " +
                          std::to_string(m->num_points()));
      if (!map.contains(it.key()))
        throw FormatError(w + " is missing from the Draco attributes map");
      const std::uint64_t uid = AsIndex(map[it.key()], w + " Draco unique id");
      if (uid > 0xFFFFFFFFu) throw FormatError(w + " Draco unique id is out of range");
      CopyDracoAttribute(*m, static_cast<std::uint32_t>(uid), it.key(), a);
    }
    if (const json* ij = OptionalMember(prim, "indices")) {
      const json& acc = ArrayItem(gltf, "accessors", AsIndex(*ij, "indices"), "indices");
      if (AccessorCount(acc, "indices accessor") != std::uint64_t(m->num_faces()) * 3)
        throw FormatError("indices accessor count differs from 3 × the Draco face count");
    }
  } else {
    // Positions first: their count is the vertex count for every other attribute.
    std::uint64_t n = 0;
    std::size_t bytes_before = 0;
    for (auto it = attrs.begin(); it != attrs.end(); ++it) {
      float* out = nullptr;
      const std::string w = "attribute " + it.key();
      BakedAsset probe;
      probe.keyframes.resize(a.keyframes.size());
      const int comps = AttributeStorage(probe, it.key(), 0, &out);
      if (comps == 0) continue;  // not ours: ignored
      const std::vector<float> f =
          ReadFloatAccessor(g, AsIndex(it.value(), w), comps, w, limits.max_vertices);
      if (n == 0) n = f.size() / comps;
      if (f.size() / comps != n)
        throw FormatError(w + " has " + std::to_string(f.size() / comps) + " values, expected " +
                          std::to_string(n));
      AttributeStorage(a, it.key(), n, &out);
      std::memcpy(out, f.data(), f.size() * sizeof(float));
      bytes_before += f.size() * sizeof(float);
    }
    const json* ij = OptionalMember(prim, "indices");
    if (!ij) throw FormatError("mesh primitive has no indices");
    const std::vector<std::uint32_t> idx =
        ReadIndexAccessor(g, AsIndex(*ij, "indices"), n, "indices",
                          limits.max_faces > kMaxCount / 3 ? kMaxCount : 3 * limits.max_faces);
    if (idx.size() % 3) throw FormatError("index count is not a multiple of 3");
    a.triangles.resize(idx.size() / 3);
    std::memcpy(a.triangles.data(), idx.data(), idx.size() * sizeof(std::uint32_t));
    info.mesh_bytes = bytes_before + idx.size() * 4;
  }
  // Lines: keyframe k's LINES primitives, positions from their POSITION accessors.
  const json& ks = root["keyframes"];
  for (std::size_t k = 0; k < a.keyframes.size(); ++k) {
    const std::string w = "keyframe " + std::to_string(k) + " lines";
    const json& lines = Member(ks[k], "lines", "keyframe " + std::to_string(k));
    const json* lm = OptionalMember(lines, "mesh");
    for (int kind = 0; kind < 3; ++kind) {
      const json* lk = OptionalMember(lines, LineKindName(kind));
      if (!lk) continue;
      const std::string wk = w + " " + LineKindName(kind);
      if (!lm) throw FormatError(w + " has line records but no mesh");
      const json& lmesh = ArrayItem(gltf, "meshes", AsIndex(*lm, w + " mesh"), w);
      const json& lprims = Member(lmesh, "primitives", w + " mesh");
      const std::uint64_t pi = AsIndex(Member(*lk, "primitive", wk), wk + " primitive");
      if (!lprims.is_array() || pi >= lprims.size()) throw FormatError(wk + " primitive missing");
      const json& pattrs = Member(lprims[pi], "attributes", wk + " primitive");
      const std::vector<float> f =
          ReadFloatAccessor(g, AsIndex(Member(pattrs, kAttrPosition, wk), wk), 3, wk);
      BakedPolylines& p = LineKind(a.keyframes[k], kind);
      FromFloats(f, p);
      p.offsets = ParseOffsets(Member(*lk, "offsets", wk), p.points.size(), wk);
    }
  }
  return a;
}

BakedAsset ReadDrc(std::string_view bytes, BakedFileInfo& info, const ReadOptions& limits) {
  info.container = BakedContainer::kDrc;
  info.draco = true;
  info.mesh_bytes = bytes.size();
  const std::unique_ptr<draco::Mesh> m =
      DecodeDraco(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size(), limits);
  const draco::GeometryMetadata* gm = m->GetMetadata();
  std::string text;
  if (!gm || !gm->GetEntryString("stereotoon", &text))
    throw FormatError("Draco geometry metadata has no \"stereotoon\" entry: not a stereotoon bake");
  json root;
  try {
    root = json::parse(text);
  } catch (const json::exception& e) {
    throw FormatError(std::string("the \"stereotoon\" metadata entry does not parse: ") + e.what());
  }
  BakedAsset a;
  ParseHeader(root, a);
  CopyDracoGeometry(*m, a);
  bool have_position = false;
  for (int i = 0; i < m->num_attributes(); ++i) {
    const draco::PointAttribute* pa = m->attribute(i);
    const draco::AttributeMetadata* am = gm->GetAttributeMetadataByUniqueId(pa->unique_id());
    std::string name;
    if (!am || !am->GetEntryString("name", &name))
      throw FormatError("Draco attribute " + std::to_string(i) + " has no \"name\" metadata");
    have_position |= name == kAttrPosition;
    CopyDracoAttribute(*m, pa->unique_id(), name, a);
  }
  if (!have_position) throw FormatError("Draco data has no POSITION attribute");
  const json& ks = root["keyframes"];
  for (std::size_t k = 0; k < a.keyframes.size(); ++k) {
    const std::string w = "keyframe " + std::to_string(k) + " lines";
    const json& lines = Member(ks[k], "lines", "keyframe " + std::to_string(k));
    for (int kind = 0; kind < 3; ++kind) {
      const json* lk = OptionalMember(lines, LineKindName(kind));
      if (!lk) continue;
      const std::string wk = w + " " + LineKindName(kind);
      const json& entry = Member(*lk, "metadata", wk);
      if (!entry.is_string()) throw FormatError(wk + " metadata must be a string");
      std::vector<double> xyz;
      if (!gm->GetEntryDoubleArray(entry.get<std::string>(), &xyz) || xyz.size() % 3 || xyz.empty())
        throw FormatError(wk + ": metadata entry " + entry.dump() +
                          " is missing or not a list of x,y,z");
      BakedPolylines& p = LineKind(a.keyframes[k], kind);
      p.points.resize(xyz.size() / 3);
      for (std::size_t i = 0; i < p.points.size(); ++i)
        p.points[i] = Eigen::Vector3d(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]).cast<float>();
      p.offsets = ParseOffsets(Member(*lk, "offsets", wk), p.points.size(), wk);
    }
  }
  return a;
}

}  // namespace

bool LooksLikeBakedFile(std::string_view bytes) {
  return bytes.substr(0, 4) == "glTF" || bytes.substr(0, 5) == "DRACO";
}

Result<DracoHeaderInfo> CheckDracoBitstream(std::string_view bytes, const ReadOptions& limits) {
  try {
    return PreparseDraco(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size(), limits);
  } catch (const FormatError& e) {
    return InvalidInput(e.what());
  }
}

Result<BakedAsset> ReadBaked(std::string_view bytes, const std::string& name,
                             BakedFileInfo* info_out, const ReadOptions& limits) {
  BakedFileInfo info;
  info.file_bytes = bytes.size();
  try {
    BakedAsset a;
    if (bytes.empty())
      throw FormatError("file is empty: expected a .glb or .drc written by `stereotoon bake`");
    if (bytes.substr(0, 4) == "glTF")
      a = ReadGlb(bytes, info, limits);
    else if (bytes.substr(0, 5) == "DRACO")
      a = ReadDrc(bytes, info, limits);
    else
      throw FormatError("neither a GLB (\"glTF\") nor a Draco (\"DRACO\") file");
    if (Status s = ValidateBakedAsset(a); !s.ok())
      throw FormatError(s.message().substr(s.message().find(':') + 2));
    if (info_out) *info_out = info;
    return a;
  } catch (const FormatError& e) {
    return InvalidInput(name + ": " + e.what() + " (re-bake the file with `stereotoon bake`)");
  } catch (const std::bad_alloc&) {
    return InvalidInput(name + ": counts in the file are too large to allocate");
  } catch (const std::exception& e) {
    return InvalidInput(name + ": cannot read the baked file: " + e.what());
  }
}

Result<BakedAsset> ReadBakedFile(const std::filesystem::path& path, BakedFileInfo* info,
                                 const ReadOptions& limits) {
  Result<std::string> bytes = ReadFileBytes(path);
  if (!bytes.ok()) return bytes.status();
  return ReadBaked(*bytes, path.string(), info, limits);
}

}  // namespace st
