// PLY reader (our own; contract in read_mesh.h, rules in docs/input.md "## Formats").
// Format after Turk's PLY description (1994) as written by Blender, MeshLab, VTK and the
// Stanford scanning repository:
// - `format ascii 1.0`, `binary_little_endian 1.0`, `binary_big_endian 1.0`;
// - scalar types char/uchar/short/ushort/int/uint/float/double and the int8/uint8/int16/
//   uint16/int32/uint32/float32/float64 spellings; `property list <count> <item> <name>`;
// - `comment` and `obj_info` header lines are ignored.
// The element `vertex` must have scalar x, y, z; nx, ny, nz (all three) are kept as unit
// normals. The element `face` must have a list `vertex_indices` (or `vertex_index`, VTK);
// polygons are fan-triangulated from their first corner like OBJ. Every other property and
// element (edge, material, colours, texture lists, ...) is read past and ignored.
//
// Counts in the header are checked against the ReadOptions budget and against the bytes that
// follow the header before anything is allocated, so a header that claims 4e9 vertices costs
// nothing. In ascii files each element is one line (as every writer does); that makes a wrong
// count show up at the line where it goes wrong instead of shifting every later value.

#include <omp.h>

#include <algorithm>
#include <bit>
#include <cstring>
#include <limits>
#include <type_traits>
#include <vector>

#include "core/huge_pages.h"
#include "mesh/read_detail.h"
#include "mesh/read_mesh.h"

namespace st {
namespace {

using read_detail::IsBlank;
using read_detail::LineReader;
using read_detail::ParseDouble;
using read_detail::ParseInt;
using read_detail::ParseU64;
using read_detail::Printable;
using read_detail::Tokens;
using read_detail::Where;

enum class PType : std::uint8_t { kNone, kI8, kU8, kI16, kU16, kI32, kU32, kF32, kF64 };

PType ParseType(std::string_view t) {
  if (t == "char" || t == "int8") return PType::kI8;
  if (t == "uchar" || t == "uint8") return PType::kU8;
  if (t == "short" || t == "int16") return PType::kI16;
  if (t == "ushort" || t == "uint16") return PType::kU16;
  if (t == "int" || t == "int32") return PType::kI32;
  if (t == "uint" || t == "uint32") return PType::kU32;
  if (t == "float" || t == "float32") return PType::kF32;
  if (t == "double" || t == "float64") return PType::kF64;
  return PType::kNone;
}

int TypeSize(PType t) {
  switch (t) {
    case PType::kI8:
    case PType::kU8:
      return 1;
    case PType::kI16:
    case PType::kU16:
      return 2;
    case PType::kI32:
    case PType::kU32:
    case PType::kF32:
      return 4;
    case PType::kF64:
      return 8;
    default:
      return 0;
  }
}

// Role of a property in the reader: which output it feeds.
enum Slot : int { kSkip = -1, kX = 0, kY, kZ, kNx, kNy, kNz, kFaceList = 10 };

struct Property {
  std::string name;
  bool is_list = false;
  PType type = PType::kNone;        // scalar type, or the item type of a list
  PType count_type = PType::kNone;  // list count type
  int slot = kSkip;
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::size_t line = 0;  // header line, for messages
  std::vector<Property> props;
};

enum class Encoding { kAscii, kLittle, kBig };

// One binary scalar, byte-swapped when the file's order differs from the machine's.
inline std::uint64_t LoadRaw(const char* q, int size, bool swap) {
  switch (size) {
    case 1: {
      std::uint8_t v;
      std::memcpy(&v, q, 1);
      return v;
    }
    case 2: {
      std::uint16_t v;
      std::memcpy(&v, q, 2);
      return swap ? __builtin_bswap16(v) : v;
    }
    case 4: {
      std::uint32_t v;
      std::memcpy(&v, q, 4);
      return swap ? __builtin_bswap32(v) : v;
    }
    default: {
      std::uint64_t v;
      std::memcpy(&v, q, 8);
      return swap ? __builtin_bswap64(v) : v;
    }
  }
}

inline double LoadDouble(const char* q, PType t, bool swap) {
  std::uint64_t r = LoadRaw(q, TypeSize(t), swap);
  switch (t) {
    case PType::kI8:
      return static_cast<std::int8_t>(r);
    case PType::kU8:
      return static_cast<std::uint8_t>(r);
    case PType::kI16:
      return static_cast<std::int16_t>(r);
    case PType::kU16:
      return static_cast<std::uint16_t>(r);
    case PType::kI32:
      return static_cast<std::int32_t>(r);
    case PType::kU32:
      return static_cast<std::uint32_t>(r);
    case PType::kF32:
      return std::bit_cast<float>(static_cast<std::uint32_t>(r));
    default:
      return std::bit_cast<double>(r);
  }
}

// Integer value of a list count or index. Float-typed lists (seen in the wild, never for
// indices in practice) must hold integral values; otherwise *ok is false.
inline long long LoadInt(const char* q, PType t, bool swap, bool* ok) {
  std::uint64_t r = LoadRaw(q, TypeSize(t), swap);
  switch (t) {
    case PType::kI8:
      return static_cast<std::int8_t>(r);
    case PType::kU8:
      return static_cast<std::uint8_t>(r);
    case PType::kI16:
      return static_cast<std::int16_t>(r);
    case PType::kU16:
      return static_cast<std::uint16_t>(r);
    case PType::kI32:
      return static_cast<std::int32_t>(r);
    case PType::kU32:
      return static_cast<std::uint32_t>(r);
    default: {
      double d = LoadDouble(q, t, swap);
      if (!(d >= -9e18 && d <= 9e18) || d != std::floor(d)) {
        *ok = false;
        return 0;
      }
      return static_cast<long long>(d);
    }
  }
}

constexpr const char* kTypeList =
    "char, uchar, short, ushort, int, uint, float, double (or int8, uint8, int16, uint16, "
    "int32, uint32, float32, float64)";

// Everything the body loops need, built from the header.
struct Plan {
  const std::string* name;
  const ReadOptions* options;
  ReadInfo* info;
  std::uint64_t vertex_count = 0;
  bool has_normals = false;
  Mesh* mesh;
  std::vector<Eigen::Vector3d>* normals;
  std::vector<long long> corners;  // reused for every face: no per-face allocation
};

// Checks one face's corners and appends its triangles. `where` is only built on error.
template <class WhereFn>
Status AddFace(Plan& plan, std::uint64_t face_index, std::uint32_t source, WhereFn where) {
  const auto& c = plan.corners;
  if (c.size() < 3) {
    return InvalidInput(where() + "face " + std::to_string(face_index) + " has " +
                        std::to_string(c.size()) +
                        " corner(s): a face needs at least 3; remove it in the modelling tool");
  }
  for (long long v : c) {
    if (v < 0 || static_cast<std::uint64_t>(v) >= plan.vertex_count) {
      return InvalidInput(where() + "face " + std::to_string(face_index) + " uses vertex " +
                          std::to_string(v) + " but the file has " +
                          std::to_string(plan.vertex_count) + " vertices (indices 0.." +
                          std::to_string(plan.vertex_count == 0 ? 0 : plan.vertex_count - 1) +
                          "): the file is corrupt");
    }
  }
  Mesh& m = *plan.mesh;
  if (m.triangles.size() + (c.size() - 2) > plan.options->max_faces) {
    return InvalidInput(where() + "more than " + std::to_string(plan.options->max_faces) +
                        " triangles: above the reader's budget (--max-triangles)");
  }
  if (c.size() > 3) ++plan.info->polygons_triangulated;
  // Fan from the first corner, as for OBJ (docs/input.md).
  for (size_t k = 1; k + 1 < c.size(); ++k) {
    m.triangles.push_back({static_cast<std::uint32_t>(c[0]), static_cast<std::uint32_t>(c[k]),
                           static_cast<std::uint32_t>(c[k + 1])});
    m.triangle_source.push_back(source);
  }
  return Status::Ok();
}

// Stores a vertex's x y z (and normal); refuses non-finite coordinates.
template <class WhereFn>
Status StoreVertex(Plan& plan, std::uint64_t i, const double* v, WhereFn where) {
  static const char* kAxis[6] = {"x", "y", "z", "nx", "ny", "nz"};
  const int n = plan.has_normals ? 6 : 3;
  for (int k = 0; k < n; ++k) {
    if (!std::isfinite(v[k])) {
      return InvalidInput(where() + "vertex " + std::to_string(i) + " has a non-finite " +
                          (k < 3 ? "coordinate " : "normal component ") + kAxis[k] + " = " +
                          (std::isnan(v[k]) ? "nan" : (v[k] > 0 ? "inf" : "-inf")) +
                          ": fix or remove the vertex in the modelling tool");
    }
  }
  plan.mesh->positions[i] = Eigen::Vector3d(v[0], v[1], v[2]);
  if (plan.has_normals) (*plan.normals)[i] = Eigen::Vector3d(v[3], v[4], v[5]);
  return Status::Ok();
}

Status ReadAsciiBody(const std::vector<Element>& elements, const Element* vertex_el,
                     const Element* face_el, LineReader& lr, Plan& plan) {
  const std::string& name = *plan.name;
  std::string_view line;
  double v[6] = {0, 0, 0, 0, 0, 0};
  for (const Element& el : elements) {
    const bool is_vertex = &el == vertex_el;
    const bool is_face = &el == face_el;
    if (el.props.empty()) continue;  // nothing to read (see ReadPly)
    for (std::uint64_t i = 0; i < el.count; ++i) {
      // Next non-blank line: one element per line.
      bool got = false;
      while (lr.Next(&line)) {
        if (!IsBlank(line)) {
          got = true;
          break;
        }
      }
      if (!got) {
        return InvalidInput(Where(name, lr.line_no) + "end of file at " + el.name + " " +
                            std::to_string(i) + " of " + std::to_string(el.count) +
                            " declared in the header (line " + std::to_string(el.line) +
                            "): the file is truncated or the header's count is wrong");
      }
      const std::size_t ln = lr.line_no;
      auto where = [&] { return Where(name, ln); };
      Tokens t(line);
      if (is_face) plan.corners.clear();
      for (const Property& p : el.props) {
        if (!p.is_list) {
          std::string_view tok = t.Next();
          double d;
          if (tok.empty()) {
            return InvalidInput(where() + el.name + " " + std::to_string(i) +
                                " ends before property '" + p.name + "': the header declares " +
                                std::to_string(el.props.size()) + " properties per " + el.name);
          }
          if (!ParseDouble(tok, &d)) {
            return InvalidInput(where() + el.name + " " + std::to_string(i) + " property '" +
                                p.name + "' = '" + Printable(tok) + "' is not a number");
          }
          if (is_vertex && p.slot >= 0) v[p.slot] = d;
          continue;
        }
        std::string_view tok = t.Next();
        long long n;
        if (!ParseInt(tok, &n) || n < 0) {
          return InvalidInput(where() + el.name + " " + std::to_string(i) + " list '" + p.name +
                              "' has count '" + Printable(tok) +
                              "': expected a non-negative integer");
        }
        const bool indices = is_face && p.slot == kFaceList;
        for (long long k = 0; k < n; ++k) {
          std::string_view it = t.Next();
          if (it.empty()) {
            return InvalidInput(where() + el.name + " " + std::to_string(i) + " list '" + p.name +
                                "' declares " + std::to_string(n) + " items but has " +
                                std::to_string(k));
          }
          if (indices) {
            long long vi;
            if (!ParseInt(it, &vi)) {
              return InvalidInput(where() + "face " + std::to_string(i) + " corner '" +
                                  Printable(it) + "' is not a vertex index");
            }
            plan.corners.push_back(vi);
          } else {
            double d;
            if (!ParseDouble(it, &d)) {
              return InvalidInput(where() + el.name + " " + std::to_string(i) + " list '" + p.name +
                                  "' item '" + Printable(it) + "' is not a number");
            }
          }
        }
      }
      if (!t.AtEnd()) {
        return InvalidInput(where() + el.name + " " + std::to_string(i) +
                            " has more values than the header declares ('" + Printable(t.Rest()) +
                            "' left over): the header's counts or properties are wrong");
      }
      if (is_vertex) {
        if (Status s = StoreVertex(plan, i, v, where); !s.ok()) return s;
      } else if (is_face) {
        if (Status s = AddFace(plan, i, static_cast<std::uint32_t>(ln), where); !s.ok()) return s;
      }
    }
  }
  while (lr.Next(&line)) {
    if (!IsBlank(line)) {
      return InvalidInput(Where(name, lr.line_no) + "unexpected data '" + Printable(line) +
                          "' after the last element: the header's counts are too small or the "
                          "file has trailing garbage");
    }
  }
  return Status::Ok();
}

// Elements from which the fast paths below split their loop over the threads.
constexpr std::uint64_t kParallelElements = 20000;

// The first element of [b, e) that `take` refuses (take(i) stores element i and says whether
// it took it), or e: static blocks over the threads (each stops at its first refusal); the
// answer is the lowest refusal, the same for any thread count. Blocks after that refusal may
// have stored elements too; the caller treats everything from the answer on as not read.
template <class Take>
std::uint64_t FirstRefused(std::uint64_t b, std::uint64_t e, Take take) {
  if (e - b < kParallelElements) {
    for (std::uint64_t i = b; i < e; ++i)
      if (!take(i)) return i;
    return e;
  }
  std::uint64_t first = e;
#pragma omp parallel reduction(min : first)
  {
    const auto parts = static_cast<std::uint64_t>(omp_get_num_threads());
    const auto part = static_cast<std::uint64_t>(omp_get_thread_num());
    const std::uint64_t lo = b + (e - b) * part / parts, hi = b + (e - b) * (part + 1) / parts;
    for (std::uint64_t i = lo; i < hi; ++i)
      if (!take(i)) {
        first = i;
        break;
      }
  }
  return first;
}

// Fast paths of the binary body for what nearly every writer produces, in the machine's byte
// order: vertices whose x y z (and nx ny nz) are float, and faces that are exactly one list
// of uchar-counted int/uint indices. Each reads from element `i` on and returns the index at
// which it stops: the end, or the first element it does not take (a non-finite coordinate,
// a face that is not a triangle, an index out of range, the budget, the end of the bytes);
// the general loop then reads that element on, so every message stays the general code's.
// Both split their elements over the threads (FirstRefused): the same result for any count.
std::uint64_t FloatVertices(const Element& el, std::size_t stride, const char* q, std::uint64_t i,
                            Plan& plan) {
  std::size_t off[6] = {0, 0, 0, 0, 0, 0};
  bool all_float = true;
  std::size_t at = 0;
  for (const Property& p : el.props) {
    if (p.slot >= 0) {
      off[p.slot] = at;  // a repeated name: the last one wins, as in the general loop
      all_float = all_float && p.type == PType::kF32;
    }
    at += static_cast<std::size_t>(TypeSize(p.type));
  }
  if (!all_float) return i;
  Eigen::Vector3d* pos = plan.mesh->positions.data();
  Eigen::Vector3d* nrm = plan.has_normals ? plan.normals->data() : nullptr;
  // The value count as a constant (3, or 6 with normals): the loops below unrolled, the
  // finite test one mask of the exponent bits (session 14: ~57 instructions a vertex before).
  auto take = [&](auto count) {
    constexpr int n = decltype(count)::value;
    return FirstRefused(i, el.count, [=](std::uint64_t v) {
      const char* r = q + v * stride;
      std::uint32_t u[n];
      for (int k = 0; k < n; ++k) std::memcpy(&u[k], r + off[k], 4);
      bool finite = true;  // exponent not all ones: neither inf nor nan
      for (int k = 0; k < n; ++k) finite &= (u[k] & 0x7f800000u) != 0x7f800000u;
      if (!finite) return false;
      pos[v] = Eigen::Vector3d(std::bit_cast<float>(u[0]), std::bit_cast<float>(u[1]),
                               std::bit_cast<float>(u[2]));
      if constexpr (n == 6)
        nrm[v] = Eigen::Vector3d(std::bit_cast<float>(u[3]), std::bit_cast<float>(u[4]),
                                 std::bit_cast<float>(u[5]));
      return true;
    });
  };
  return nrm ? take(std::integral_constant<int, 6>{}) : take(std::integral_constant<int, 3>{});
}

// Triangles as 13-byte records (count 3, three indices) from face i on: the records that fit
// in the bytes left and in the triangle budget are decoded in parallel into triangles sized
// for them, then the arrays are cut back to the ones taken (FirstRefused).
std::uint64_t TriangleFaces(const Element& el, const char*& q, const char* end, std::uint64_t i,
                            Plan& plan) {
  if (el.props.size() != 1) return i;
  const Property& p = el.props[0];
  if (!p.is_list || p.slot != kFaceList || p.count_type != PType::kU8 ||
      (p.type != PType::kI32 && p.type != PType::kU32))
    return i;
  Mesh& m = *plan.mesh;
  const std::uint32_t sign = p.type == PType::kI32 ? 0x80000000u : 0u;  // negative: not taken
  const std::uint64_t nv = plan.vertex_count;
  const std::size_t base = m.triangles.size();
  const std::uint64_t room =
      plan.options->max_faces - std::min<std::uint64_t>(plan.options->max_faces, base);
  const std::uint64_t fit = static_cast<std::uint64_t>(end - q) / 13;
  const std::uint64_t last = i + std::min({el.count - i, room, fit});
  // A file of polygons (a quad first) goes to the general loop without sizing the arrays.
  if (last == i || static_cast<std::uint8_t>(*q) != 3) return i;
  m.triangles.resize(base + (last - i));
  m.triangle_source.resize(base + (last - i));
  Tri* tri = m.triangles.data() + base;
  std::uint32_t* src = m.triangle_source.data() + base;
  const char* r0 = q;
  // One test per record, of copies (session 14): nv < 2^32 (the header's budget check).
  const auto nv32 = static_cast<std::uint32_t>(nv);
  const std::uint64_t stop = FirstRefused(i, last, [=](std::uint64_t f) {
    const char* r = r0 + (f - i) * 13;
    std::uint32_t c[3];
    std::memcpy(c, r + 1, 12);
    const bool refused = (static_cast<std::uint8_t>(*r) != 3) |
                         (((c[0] | c[1] | c[2]) & sign) != 0) |
                         (std::max({c[0], c[1], c[2]}) >= nv32);
    if (refused) return false;
    tri[f - i] = {c[0], c[1], c[2]};
    src[f - i] = static_cast<std::uint32_t>(f);
    return true;
  });
  m.triangles.resize(base + (stop - i));
  m.triangle_source.resize(base + (stop - i));
  q += (stop - i) * 13;
  return stop;
}

Status ReadBinaryBody(const std::vector<Element>& elements, const Element* vertex_el,
                      const Element* face_el, const char* data, const char* end, bool swap,
                      Plan& plan) {
  const std::string& name = *plan.name;
  const char* q = data;
  double v[6] = {0, 0, 0, 0, 0, 0};
  for (const Element& el : elements) {
    const bool is_vertex = &el == vertex_el;
    const bool is_face = &el == face_el;
    if (el.props.empty()) continue;
    bool fixed = true;
    std::size_t fixed_size = 0;
    for (const Property& p : el.props) {
      if (p.is_list) fixed = false;
      fixed_size += static_cast<std::size_t>(TypeSize(p.type));
    }
    const char* start = q;  // of element instance i
    auto truncated = [&](std::uint64_t i) {
      return InvalidInput(name + ": " + el.name + " " + std::to_string(i) + " of " +
                          std::to_string(el.count) + " (byte offset " +
                          std::to_string(start - data) +
                          " after the header): the file ends inside the data: it is truncated "
                          "or the header's count is wrong");
    };
    // Fixed-size elements (vertices, almost always): one bounds check for all of them.
    if (fixed) {
      const std::uint64_t avail = static_cast<std::uint64_t>(end - q) / fixed_size;
      if (avail < el.count) {
        start = q + avail * fixed_size;
        return truncated(avail);
      }
    }
    std::uint64_t first = 0;
    if (!swap && is_vertex && fixed) {
      first = FloatVertices(el, fixed_size, q, 0, plan);
      q += first * fixed_size;
    } else if (!swap && is_face) {
      first = TriangleFaces(el, q, end, 0, plan);
    }
    for (std::uint64_t i = first; i < el.count; ++i) {
      start = q;
      if (is_face) plan.corners.clear();
      auto where = [&] { return name + ": "; };
      for (const Property& p : el.props) {
        const int sz = TypeSize(p.type);
        if (!p.is_list) {
          if (!fixed && end - q < sz) return truncated(i);
          if (is_vertex && p.slot >= 0) v[p.slot] = LoadDouble(q, p.type, swap);
          q += sz;
          continue;
        }
        const int csz = TypeSize(p.count_type);
        if (end - q < csz) return truncated(i);
        bool ok = true;
        long long n = LoadInt(q, p.count_type, swap, &ok);
        if (!ok || n < 0) {
          return InvalidInput(name + ": " + el.name + " " + std::to_string(i) + " (byte offset " +
                              std::to_string(q - data) + " after the header): list '" + p.name +
                              "' has an invalid count: the file is corrupt");
        }
        q += csz;
        if (static_cast<std::uint64_t>(end - q) / static_cast<std::uint64_t>(sz) <
            static_cast<std::uint64_t>(n)) {
          return truncated(i);
        }
        if (is_face && p.slot == kFaceList) {
          for (long long k = 0; k < n; ++k, q += sz) {
            long long vi = LoadInt(q, p.type, swap, &ok);
            if (!ok) {
              return InvalidInput(name + ": face " + std::to_string(i) +
                                  ": a vertex index is not an integer: the file is corrupt");
            }
            plan.corners.push_back(vi);
          }
        } else {
          q += n * sz;
        }
      }
      if (is_vertex) {
        if (Status s = StoreVertex(plan, i, v, where); !s.ok()) return s;
      } else if (is_face) {
        if (Status s = AddFace(plan, i, static_cast<std::uint32_t>(i), where); !s.ok()) return s;
      }
    }
  }
  if (q < end) {
    // Not an error: some writers pad. Said, not skipped silently.
    plan.info->notes.push_back(std::to_string(end - q) +
                               " byte(s) after the last PLY element ignored");
  }
  return Status::Ok();
}

}  // namespace

Result<Mesh> ReadPly(std::string_view bytes, const std::string& name, const ReadOptions& options,
                     ReadInfo* info) {
  ReadInfo local_info;  // the per-format entry points may be called without one
  if (!info) info = &local_info;
  LineReader lr{bytes.data(), bytes.data() + bytes.size()};
  std::string_view line;
  lr.Next(&line);
  {
    Tokens t(line);
    if (t.Next() != "ply" || !t.AtEnd()) {
      return InvalidInput(Where(name, 1) + "not a PLY file: the first line must be 'ply', found '" +
                          Printable(line) + "'");
    }
  }

  // ---- Header.
  Encoding enc = Encoding::kAscii;
  bool have_format = false;
  bool have_end = false;
  std::vector<Element> elements;
  while (lr.Next(&line)) {
    const std::size_t ln = lr.line_no;
    Tokens t(line);
    std::string_view key = t.Next();
    if (key.empty() || key == "comment" || key == "obj_info") continue;
    if (key == "end_header") {
      have_end = true;
      break;
    }
    if (key == "format") {
      std::string_view f = t.Next();
      std::string_view ver = t.Next();
      if (f == "ascii") {
        enc = Encoding::kAscii;
      } else if (f == "binary_little_endian") {
        enc = Encoding::kLittle;
      } else if (f == "binary_big_endian") {
        enc = Encoding::kBig;
      } else {
        return InvalidInput(Where(name, ln) + "unknown PLY format '" + Printable(f) +
                            "': expected ascii, binary_little_endian or binary_big_endian");
      }
      if (ver != "1.0" && ver != "1") {
        return InvalidInput(Where(name, ln) + "unsupported PLY version '" + Printable(ver) +
                            "': expected 1.0");
      }
      if (have_format) return InvalidInput(Where(name, ln) + "second 'format' line in the header");
      have_format = true;
    } else if (key == "element") {
      Element el;
      el.name = std::string(t.Next());
      std::string_view c = t.Next();
      el.line = ln;
      if (el.name.empty() || !ParseU64(c, &el.count) || !t.AtEnd()) {
        return InvalidInput(Where(name, ln) + "bad element line '" + Printable(line) +
                            "': expected 'element <name> <count>' with a non-negative count");
      }
      for (const Element& e : elements) {
        if (e.name == el.name) {
          return InvalidInput(Where(name, ln) + "element '" + Printable(el.name) +
                              "' declared twice (first on line " + std::to_string(e.line) + ")");
        }
      }
      elements.push_back(std::move(el));
    } else if (key == "property") {
      if (elements.empty()) {
        return InvalidInput(Where(name, ln) + "property before any 'element' line");
      }
      Property p;
      std::string_view ty = t.Next();
      if (ty == "list") {
        p.is_list = true;
        std::string_view ct = t.Next();
        std::string_view it = t.Next();
        p.count_type = ParseType(ct);
        p.type = ParseType(it);
        if (p.count_type == PType::kNone || p.type == PType::kNone) {
          return InvalidInput(Where(name, ln) + "unknown list type '" +
                              Printable(p.count_type == PType::kNone ? ct : it) +
                              "': expected one of " + kTypeList);
        }
      } else {
        p.type = ParseType(ty);
        if (p.type == PType::kNone) {
          return InvalidInput(Where(name, ln) + "unknown property type '" + Printable(ty) +
                              "': expected 'list' or one of " + kTypeList);
        }
      }
      p.name = std::string(t.Next());
      if (p.name.empty() || !t.AtEnd()) {
        return InvalidInput(Where(name, ln) + "bad property line '" + Printable(line) +
                            "': expected 'property <type> <name>' or 'property list <count type> "
                            "<item type> <name>'");
      }
      elements.back().props.push_back(std::move(p));
    } else {
      return InvalidInput(Where(name, ln) + "unknown PLY header keyword '" + Printable(key) +
                          "': expected format, element, property, comment or end_header (is "
                          "'end_header' missing?)");
    }
  }
  if (!have_end) {
    return InvalidInput(Where(name, lr.line_no) +
                        "end of file inside the PLY header: the 'end_header' line is missing");
  }
  if (!have_format) {
    return InvalidInput(Where(name, lr.line_no) +
                        "the PLY header has no 'format' line (ascii, binary_little_endian or "
                        "binary_big_endian)");
  }
  const std::size_t header_lines = lr.line_no;

  // ---- The two elements we use, and their roles.
  Element* vertex_el = nullptr;
  Element* face_el = nullptr;
  for (Element& e : elements) {
    if (e.name == "vertex") vertex_el = &e;
    if (e.name == "face") face_el = &e;
  }
  if (!vertex_el) {
    return InvalidInput(name +
                        ": the PLY header declares no 'vertex' element: expected "
                        "'element vertex <count>'");
  }
  if (!face_el) {
    return InvalidInput(name +
                        ": the PLY header declares no 'face' element: this is a point "
                        "cloud; a mesh with faces is needed");
  }
  int found[6] = {-1, -1, -1, -1, -1, -1};
  static const char* kAxis[6] = {"x", "y", "z", "nx", "ny", "nz"};
  for (size_t i = 0; i < vertex_el->props.size(); ++i) {
    Property& p = vertex_el->props[i];
    for (int k = 0; k < 6; ++k) {
      if (p.name == kAxis[k]) {
        if (p.is_list) {
          return InvalidInput(Where(name, vertex_el->line) + "vertex property '" + p.name +
                              "' is a list: expected a scalar");
        }
        if (found[k] < 0) {
          found[k] = static_cast<int>(i);
          p.slot = k;
        }
      }
    }
  }
  for (int k = 0; k < 3; ++k) {
    if (found[k] < 0) {
      return InvalidInput(Where(name, vertex_el->line) + "the vertex element has no '" + kAxis[k] +
                          "' property: x, y and z are required");
    }
  }
  const bool has_normals = found[3] >= 0 && found[4] >= 0 && found[5] >= 0;
  if (!has_normals) {
    if (found[3] >= 0 || found[4] >= 0 || found[5] >= 0) {
      info->notes.push_back("file normals ignored: the vertex element lacks some of nx, ny, nz");
    }
    for (Property& p : vertex_el->props)
      if (p.slot >= 3) p.slot = kSkip;
  }
  Property* list = nullptr;
  for (Property& p : face_el->props) {
    if (p.name == "vertex_indices" || p.name == "vertex_index") {
      if (!p.is_list) {
        return InvalidInput(Where(name, face_el->line) + "face property '" + p.name +
                            "' is not a list: expected 'property list <count type> <index type> " +
                            p.name + "'");
      }
      if (!list) {
        list = &p;
        p.slot = kFaceList;
      }
    }
  }
  if (!list) {
    return InvalidInput(Where(name, face_el->line) +
                        "the face element has no 'vertex_indices' list property");
  }

  // ---- Budgets and sizes, before allocating anything.
  const std::uint64_t nv = vertex_el->count;
  const std::uint64_t nf = face_el->count;
  if (nv > options.max_vertices || nv > std::numeric_limits<std::uint32_t>::max()) {
    return InvalidInput(Where(name, vertex_el->line) + "the header declares " + std::to_string(nv) +
                        " vertices, above the reader's budget of " +
                        std::to_string(std::min<std::uint64_t>(
                            options.max_vertices, std::numeric_limits<std::uint32_t>::max())) +
                        " (--max-triangles): the header is corrupt or the mesh is too "
                        "large; decimate it first");
  }
  if (nf > options.max_faces) {
    return InvalidInput(Where(name, face_el->line) + "the header declares " + std::to_string(nf) +
                        " faces, above the reader's budget of " +
                        std::to_string(options.max_faces) +
                        " (--max-triangles): the header is corrupt or the mesh is too "
                        "large; decimate it first");
  }
  if (nf == 0) {
    return InvalidInput(Where(name, face_el->line) +
                        "the header declares 0 faces: a mesh with faces is needed");
  }
  const char* data = lr.p;
  const char* end = bytes.data() + bytes.size();
  {
    // The fewest bytes each element can take: binary = sum of scalar sizes (a list at least
    // its count); ascii = one character and one separator per value.
    // (+1 in ascii: the last line may lack its '\n'.)
    const std::uint64_t avail =
        static_cast<std::uint64_t>(end - data) + (enc == Encoding::kAscii ? 1 : 0);
    std::uint64_t need = 0;
    for (const Element& e : elements) {
      std::uint64_t per = 0;
      for (const Property& p : e.props) {
        per += enc == Encoding::kAscii
                   ? 2
                   : static_cast<std::uint64_t>(TypeSize(p.is_list ? p.count_type : p.type));
      }
      if (per == 0) continue;
      if (e.count > (avail - need) / per) {
        if (enc != Encoding::kAscii) {
          // Exact for fixed-size elements before this one, a lower bound after lists.
          const std::uint64_t index = (avail - need) / per;
          return InvalidInput(name + ": " + e.name + " " + std::to_string(index) + " of " +
                              std::to_string(e.count) + " (byte offset " +
                              std::to_string(need + index * per) +
                              " after the header): the file ends inside the data: it is "
                              "truncated or the header's count (line " +
                              std::to_string(e.line) + ") is wrong");
        }
        return InvalidInput(Where(name, e.line) + "the header declares " + std::to_string(e.count) +
                            " " + e.name + " elements, which need at " + "least " +
                            std::to_string(e.count) + " x " + std::to_string(per) +
                            " bytes, but only " + std::to_string(end - data) +
                            " bytes follow the header: the file is truncated or the count is "
                            "wrong");
      }
      need += e.count * per;
    }
  }

  Mesh mesh;
  std::vector<Eigen::Vector3d> normals;
  // Advised before their first write (core/huge_pages.h); a file of polygons may outgrow the
  // triangles' reserve, whose reallocation is then not advised.
  mesh.positions.reserve(nv);
  mesh.triangles.reserve(nf);
  mesh.triangle_source.reserve(nf);
  AdviseHugePages(mesh.positions.data(), nv * sizeof(Eigen::Vector3d));
  AdviseHugePages(mesh.triangles.data(), nf * sizeof(Tri));
  AdviseHugePages(mesh.triangle_source.data(), nf * sizeof(std::uint32_t));
  mesh.positions.resize(nv);
  if (has_normals) normals.resize(nv);
  Plan plan{&name, &options, info, nv, has_normals, &mesh, &normals, {}};
  plan.corners.reserve(16);

  Status s;
  if (enc == Encoding::kAscii) {
    lr.line_no = header_lines;
    s = ReadAsciiBody(elements, vertex_el, face_el, lr, plan);
  } else {
    const bool file_little = enc == Encoding::kLittle;
    const bool swap = file_little != (std::endian::native == std::endian::little);
    s = ReadBinaryBody(elements, vertex_el, face_el, data, end, swap, plan);
  }
  if (!s.ok()) return s;
  if (mesh.triangles.empty()) return InvalidInput(name + ": no faces found");

  if (has_normals) read_detail::AdoptFileNormals(mesh, std::move(normals), info);
  return mesh;
}

}  // namespace st
