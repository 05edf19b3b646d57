// Wavefront OBJ reader (our own; see read_mesh.h for why not OpenMesh's).
// Supported: `v x y z [w]`, `vn`, `vt`, `f` with v, v/vt, v//vn, v/vt/vn corners, negative
// (relative) indices, polygons (fan-triangulated from the first corner), and `o`, `g`,
// `usemtl`, `mtllib`, `s`, `l`, `p`, `vp` accepted and ignored. Line continuation with a
// trailing backslash is honoured. Plain files (v and f lines only) are read in parallel
// chunks (ReadPlainObj below), with the same result. Asked for an ObjTexCoords, the general
// path also gathers the vt records, each vertex record's vt and the material names (for
// gltf/gltf_from_obj.h), so that the bake reads and parses an OBJ once.
// Normals: kept only when every corner of every face names a `vn` and each vertex is
// always paired with the same `vn` (one normal per vertex); otherwise they are dropped
// with a note and computed later.

#include <omp.h>

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "mesh/read_detail.h"
#include "mesh/read_mesh.h"

namespace st {
namespace {

using read_detail::IsSpace;
using read_detail::ParseDouble;
using read_detail::ParseInt;
using read_detail::Printable;
using read_detail::Where;

struct Cursor {
  const char* p;
  const char* end;
  void SkipSpace() {
    while (p < end && IsSpace(*p)) ++p;
  }
  bool AtEnd() {
    SkipSpace();
    return p >= end;
  }
  std::string_view Token() {
    SkipSpace();
    const char* b = p;
    while (p < end && !IsSpace(*p)) ++p;
    return {b, static_cast<size_t>(p - b)};
  }
};

// Fast paths for the two statements that make up nearly every byte of a large OBJ ("v x y z"
// and "f a b c" with optional /vt/vn). Each returns false, having changed nothing, whenever
// the line is anything but plain and valid; the general code below then reads the same line
// and reports the problem. So messages and accepted inputs are the general code's alone.

// OBJ white space (read_detail::IsSpace: ' ', \t, \r, \f, \v) as one mask test.
inline bool Blank(char c) {
  constexpr std::uint64_t kMask =
      (1ull << ' ') | (1ull << '\t') | (1ull << '\r') | (1ull << '\f') | (1ull << '\v');
  const auto u = static_cast<unsigned char>(c);
  return u <= ' ' && ((kMask >> u) & 1);
}

// A token ends at the end of the range, at white space or at a line's '\n' (the plain
// path's whole-line readers below scan to the chunk's end; elsewhere ranges end before '\n').
inline bool EndOfToken(const char* p, const char* end) {
  return p == end || Blank(*p) || *p == '\n';
}

inline const char* SkipBlank(const char* p, const char* end) {
  while (p < end && Blank(*p)) ++p;
  return p;
}

// ---- Digits eight at a time (SWAR): w holds 8 characters, the first in its lowest byte.
inline std::uint64_t Load8(const char* p) {
  std::uint64_t w;
  std::memcpy(&w, p, 8);
  if constexpr (std::endian::native == std::endian::big) w = __builtin_bswap64(w);
  return w;
}

// How many of w's characters, from the first, are decimal digits (0..8). A byte is a digit
// when its xor with '0' is 0..9: high nibble 0, and adding 6 does not carry into it. Carries
// out of a byte only leave bytes that are not digits, so they never reach an earlier byte.
inline int LeadingDigits(std::uint64_t w) {
  constexpr std::uint64_t kHigh = 0xF0F0F0F0F0F0F0F0ull;
  const std::uint64_t x = w ^ 0x3030303030303030ull;
  const std::uint64_t bad = (x & kHigh) | ((x + 0x0606060606060606ull) & kHigh);
  return bad ? std::countr_zero(bad) / 8 : 8;
}

// The value of w's first k (1..8) characters, all digits: shifted up so that the digits
// are preceded by zero bytes (leading zeros), then pairs, quads and the two halves joined.
inline std::uint64_t DigitsValue(std::uint64_t w, int k) {
  std::uint64_t d = (w - 0x3030303030303030ull) << (8 * (8 - k));  // byte j: digit j of 8
  d = d * 10 + (d >> 8);       // even bytes: 10 c_j + c_j+1 (<= 99)
  d &= 0x00FF00FF00FF00FFull;  // 16-bit lanes: pairs, first pair lowest
  d = d * 100 + (d >> 16);     // even lanes: 4-digit groups (<= 9999)
  d &= 0x0000FFFF0000FFFFull;  // 32-bit lanes: the two 4-digit halves
  return (d & 0xFFFFFFFFull) * 10000 + (d >> 32);
}

inline constexpr std::uint64_t kPow10U[9] = {1,      10,      100,      1000,     10000,
                                             100000, 1000000, 10000000, 100000000};

// Reads a run of digits at p into m (m = m * 10^len + run) and returns its length; stops
// after `max_len` + 1 digits at most (the caller refuses longer runs, so m cannot overflow
// when it starts below 10^(18 - max_len)). Loads 8 bytes at a time while `limit` allows;
// a digit run never crosses `end` unless end == limit (the character at end is a '\n').
inline int DigitRun(const char*& p, const char* end, const char* limit, int max_len,
                    std::uint64_t& m) {
  int len = 0;
  while (limit - p >= 8) {
    const std::uint64_t w = Load8(p);
    const int k = LeadingDigits(w);
    if (len + k > max_len) return max_len + 1;
    if (k) m = m * kPow10U[k] + DigitsValue(w, k);
    len += k;
    p += k;
    if (k < 8) return len;
  }
  while (p < end && static_cast<unsigned>(*p - '0') < 10) {
    if (++len > max_len) return len;
    m = 10 * m + static_cast<unsigned>(*p++ - '0');
  }
  return len;
}

// A plain decimal token "[-]ddd[.ddd]" of at most 18 digits, converted exactly as
// std::from_chars would: the digits as an integer m <= 2^53 and at most 22 decimals k, so
// m and 10^k are exact doubles and m / 10^k is one correctly rounded division (Clinger
// 1990's fast path), which is the correctly rounded value of the decimal. False, having
// read nothing, for anything else (exponents, long mantissas, inf/nan): the caller then
// asks std::from_chars. What most exporters write ("%.6f") takes this path. `limit` (>= end)
// is how far 8-byte loads may read.
inline bool FastDecimal(const char*& p, const char* end, const char* limit, double* out) {
  static constexpr double kPow10[23] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                        1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                        1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
  const char* s = p;
  const bool neg = s < end && *s == '-';
  if (neg) ++s;
  std::uint64_t m = 0;
  int digits = DigitRun(s, end, limit, 18, m), decimals = 0;
  if (digits > 18) return false;
  if (s < end && *s == '.') {
    ++s;
    decimals = DigitRun(s, end, limit, 18 - digits, m);
    digits += decimals;
  }
  if (digits == 0 || digits > 18 || m > (std::uint64_t{1} << 53) || !EndOfToken(s, end))
    return false;
  const double v = static_cast<double>(m) / kPow10[decimals];
  *out = neg ? -v : v;
  p = s;
  return true;
}

// "v x y z [...]" after the key: three finite numbers (whatever follows is ignored, as in
// the general code).
inline bool FastVertex(const char* p, const char* end, const char* limit, double xyz[3]) {
  for (int k = 0; k < 3; ++k) {
    p = SkipBlank(p, end);
    if (p == end || *p == '+') return false;
    if (FastDecimal(p, end, limit, &xyz[k])) continue;
    auto [q, ec] = std::from_chars(p, end, xyz[k]);
    if (ec != std::errc() || !EndOfToken(q, end) || !std::isfinite(xyz[k])) return false;
    p = q;
  }
  return true;
}

// An optional-sign decimal integer of at most 18 digits (no overflow); false when none.
inline bool FastInt(const char*& p, const char* end, long long* out) {
  bool neg = false;
  if (p < end && *p == '-') {
    neg = true;
    ++p;
  }
  const char* b = p;
  long long v = 0;
  while (p < end && static_cast<unsigned>(*p - '0') < 10 && p - b < 18) v = 10 * v + (*p++ - '0');
  if (p == b || (p < end && static_cast<unsigned>(*p - '0') < 10)) return false;
  *out = neg ? -v : v;
  return true;
}

// Resolves a 1-based or negative (relative) OBJ index against `count` defined so far; false
// when it is out of range. Returns the 0-based index in *out.
inline bool Resolve(long long i, long long count, long long* out) {
  if (i < 0) i = count + i + 1;
  if (i < 1 || i > count) return false;
  *out = i - 1;
  return true;
}

// "f c1 c2 c3 ..." after the key, corners v, v/vt, v//vn or v/vt/vn: fills fv (0-based), ft
// and fn (0-based, -1 when none).
inline bool FastFace(const char* p, const char* end, long long nv, long long nt, long long nn,
                     std::vector<long long>& fv, std::vector<long long>& ft,
                     std::vector<long long>& fn) {
  fv.clear();
  ft.clear();
  fn.clear();
  while (true) {
    p = SkipBlank(p, end);
    if (p == end) break;
    long long v, t = -1, n = -1;
    if (!FastInt(p, end, &v) || !Resolve(v, nv, &v)) return false;
    if (p < end && *p == '/') {
      ++p;
      if (p < end && *p != '/') {
        if (!FastInt(p, end, &t) || !Resolve(t, nt, &t)) return false;
      }
      if (p < end && *p == '/') {
        ++p;
        if (!FastInt(p, end, &n) || !Resolve(n, nn, &n)) return false;
      }
    }
    if (!EndOfToken(p, end)) return false;
    fv.push_back(v);
    ft.push_back(t);
    fn.push_back(n);
  }
  return fv.size() >= 3;
}

// One face's corners (fv, ft: 0-based vertex and vt, ft -1 when none) into uv's pairing of
// vertex records with vt records (ObjTexCoords, read_mesh.h).
void PairCornersWithVt(const std::vector<long long>& fv, const std::vector<long long>& ft,
                       std::size_t vertices, ObjTexCoords& uv) {
  if (uv.vertex_vt.size() < vertices) uv.vertex_vt.resize(vertices, -1);
  for (std::size_t k = 0; k < fv.size(); ++k) {
    const long long t = ft[k];
    if (t < 0) {
      uv.all_corners_have_vt = false;
      continue;
    }
    long long& slot = uv.vertex_vt[static_cast<std::size_t>(fv[k])];
    if (slot < 0)
      slot = t;
    else if (slot != t &&
             (uv.vt[2 * slot] != uv.vt[2 * t] || uv.vt[2 * slot + 1] != uv.vt[2 * t + 1]))
      uv.consistent = false;
  }
}

// ---- The plain path: files made only of "v x y z" and "f a b c ..." statements with
// positive indices (what most exporters write for a bare triangle mesh), plus comments,
// blank lines, "vt" and the grouping statements o/g/s/usemtl/mtllib, are read in parallel
// chunks of whole lines and concatenated in file order. Anything else anywhere in the file
// (vn, slashes, relative indices, a continuation, a bad number, an index out of range, a
// budget exceeded, no faces) makes the whole file go through the general reader below, so
// every message and every accepted input stays the general code's, and the mesh is the one
// the general code builds, for any thread count.

struct PlainChunk {
  std::vector<Eigen::Vector3d> positions;
  std::vector<Tri> triangles;         // 0-based (OBJ's positive indices are absolute)
  std::vector<std::uint32_t> source;  // line numbers within the chunk (1-based)
  std::size_t lines = 0;
  std::size_t polygons = 0;  // faces with more than 3 corners
  // The largest (index - vertices before the line in this chunk) of any face: the chunk's
  // faces are in range when the earlier chunks define at least this many vertices.
  long long need = 0;
  bool plain = true;
};

inline bool IsKey(const char* b, const char* e, const char* key, std::size_t n) {
  return static_cast<std::size_t>(e - b) == n && std::memcmp(b, key, n) == 0;
}

// ---- Whole lines without a line scan: the plain chunk reader first tries its two common
// lines here, reading from the key to the '\n' in one pass (no memchr for the line's end, no
// key scan). Each returns the start of the next line, or nullptr, having changed nothing,
// when the line is anything but the plain form below; the per-line code after it then reads
// the same line, so these only decide how fast a line is read, never what it means. A line
// these take ends in a number and optional blanks, so it is never a continuation.

// "v x y z" then optional blanks, from just after the 'v' (p) to the '\n' or `end`. Only
// FastDecimal's numbers (the others go to from_chars in FastVertex) and no fourth token.
inline const char* PlainVertexLine(const char* p, const char* end, double xyz[3]) {
  for (int k = 0; k < 3; ++k) {
    p = SkipBlank(p, end);
    if (p == end || !FastDecimal(p, end, end, &xyz[k])) return nullptr;
  }
  p = SkipBlank(p, end);
  if (p == end) return end;
  return *p == '\n' ? p + 1 : nullptr;
}

// "f a b c ..." with 3..kSmall positive indices (1..2^32 - 1) then optional blanks, from just
// after the 'f' (p): the 0-based corners in corner[0..*n), and `need` raised to the largest
// index minus `before` (PlainChunk::need).
constexpr std::size_t kSmall = 8;
inline const char* PlainFaceLine(const char* p, const char* end, long long before, long long& need,
                                 std::uint32_t corner[kSmall], std::size_t* n) {
  std::size_t k = 0;
  long long most = need;
  while (true) {
    p = SkipBlank(p, end);
    if (p == end || *p == '\n') break;
    std::uint64_t u = 0;
    const int len = DigitRun(p, end, end, 10, u);
    const auto v = static_cast<long long>(u);
    if (k == kSmall || len == 0 || len > 10 || v < 1 || v > 0xffffffffLL || !EndOfToken(p, end))
      return nullptr;
    most = std::max(most, v - before);
    corner[k++] = static_cast<std::uint32_t>(v - 1);
  }
  if (k < 3) return nullptr;
  need = most;
  *n = k;
  return p == end ? end : p + 1;
}

// The line at p by the whole-line readers above, appended to c, p moved to the next line;
// false, with nothing changed, when they do not take it.
inline bool TakePlainLine(const char*& p, const char* end, PlainChunk& c) {
  if (end - p < 2 || !Blank(p[1])) return false;
  if (p[0] == 'v') {
    double xyz[3];
    const char* next = PlainVertexLine(p + 2, end, xyz);
    if (!next) return false;
    ++c.lines;
    c.positions.emplace_back(xyz[0], xyz[1], xyz[2]);
    p = next;
    return true;
  }
  if (p[0] != 'f') return false;
  std::uint32_t corner[kSmall];
  std::size_t n = 0;
  const char* next =
      PlainFaceLine(p + 2, end, static_cast<long long>(c.positions.size()), c.need, corner, &n);
  if (!next) return false;
  ++c.lines;
  if (n > 3) ++c.polygons;
  for (std::size_t k = 1; k + 1 < n; ++k) {
    c.triangles.push_back({corner[0], corner[k], corner[k + 1]});
    c.source.push_back(static_cast<std::uint32_t>(c.lines));
  }
  p = next;
  return true;
}

void ReadPlainChunk(const char* p, const char* end, PlainChunk& c) {
  std::vector<std::uint32_t> fv;
  while (p < end) {
    if (TakePlainLine(p, end, c)) continue;
    const char* eol = static_cast<const char*>(std::memchr(p, '\n', static_cast<size_t>(end - p)));
    if (!eol) eol = end;
    const char* line_end = eol;
    // A continuation (even of a comment or a blank line) is the general code's.
    const std::size_t len = static_cast<std::size_t>(line_end - p);
    if (len > 0 &&
        (line_end[-1] == '\\' || (len >= 2 && line_end[-1] == '\r' && line_end[-2] == '\\'))) {
      c.plain = false;
      return;
    }
    const char* q = SkipBlank(p, line_end);
    p = eol < end ? eol + 1 : end;
    ++c.lines;
    if (q == line_end || *q == '#') continue;
    const char* kb = q;
    // The two keys of nearly every line first, without scanning the key.
    const bool one = q + 1 == line_end || Blank(q[1]);
    if (one && (*q == 'v' || *q == 'f'))
      ++q;
    else
      while (q < line_end && !IsSpace(*q)) ++q;
    if (IsKey(kb, q, "v", 1)) {
      double xyz[3];
      if (!FastVertex(q, line_end, end, xyz)) {
        c.plain = false;
        return;
      }
      c.positions.emplace_back(xyz[0], xyz[1], xyz[2]);
    } else if (IsKey(kb, q, "f", 1)) {
      // Corners go to a small array (registers and stack, no vector bookkeeping per corner);
      // a polygon with more than kSmall corners continues in fv.
      std::uint32_t small[kSmall];
      std::size_t n = 0;
      fv.clear();
      const long long before = static_cast<long long>(c.positions.size());
      long long need = c.need;
      while (true) {
        q = SkipBlank(q, line_end);
        if (q == line_end) break;
        std::uint64_t u = 0;
        const int len = DigitRun(q, line_end, end, 10, u);
        const long long v = static_cast<long long>(u);
        if (len == 0 || len > 10 || v < 1 || v > 0xffffffffLL || !EndOfToken(q, line_end)) {
          c.plain = false;  // relative, zero, slashed or not an index
          return;
        }
        need = std::max(need, v - before);
        if (n < kSmall) {
          small[n] = static_cast<std::uint32_t>(v - 1);
        } else {
          if (n == kSmall) fv.assign(small, small + kSmall);
          fv.push_back(static_cast<std::uint32_t>(v - 1));
        }
        ++n;
      }
      c.need = need;
      if (n < 3) {
        c.plain = false;
        return;
      }
      if (n > 3) ++c.polygons;
      const std::uint32_t* corner = n <= kSmall ? small : fv.data();
      for (std::size_t k = 1; k + 1 < n; ++k) {
        c.triangles.push_back({corner[0], corner[k], corner[k + 1]});
        c.source.push_back(static_cast<std::uint32_t>(c.lines));
      }
    } else if (!(IsKey(kb, q, "vt", 2) || IsKey(kb, q, "o", 1) || IsKey(kb, q, "g", 1) ||
                 IsKey(kb, q, "s", 1) || IsKey(kb, q, "usemtl", 6) || IsKey(kb, q, "mtllib", 6))) {
      c.plain = false;
      return;
    }
  }
}

}  // namespace

namespace read_detail {

bool ReadObjPlain(std::string_view bytes, const ReadOptions& options, std::size_t chunks,
                  Mesh* mesh, ReadInfo* info) {
  const std::size_t n = std::clamp<std::size_t>(chunks, 1, std::max<std::size_t>(bytes.size(), 1));
  // Chunk boundaries just after a '\n' (a chunk may be empty when a line is very long).
  std::vector<const char*> cut(n + 1);
  const char* b = bytes.data();
  const char* e = b + bytes.size();
  cut[0] = b;
  cut[n] = e;
  for (std::size_t i = 1; i < n; ++i) {
    const char* at = std::max(cut[i - 1], b + bytes.size() / n * i);
    const char* nl =
        at < e ? static_cast<const char*>(std::memchr(at, '\n', static_cast<size_t>(e - at)))
               : nullptr;
    cut[i] = nl ? nl + 1 : e;
  }
  std::vector<PlainChunk> chunk(n);
  for (std::size_t i = 0; i < n; ++i) {
    // Closed meshes: ~28 bytes per "v" line and twice as many ~20-byte "f" lines. The first
    // chunk reserves for the whole file (untouched capacity costs no pages): the others are
    // appended to it.
    const std::size_t bytes_i =
        i == 0 ? bytes.size() : static_cast<std::size_t>(cut[i + 1] - cut[i]);
    const std::size_t guess = bytes_i / 68 + 16;
    chunk[i].positions.reserve(guess);
    chunk[i].triangles.reserve(2 * guess);
    chunk[i].source.reserve(2 * guess);
  }
#pragma omp parallel for schedule(static, 1) num_threads(static_cast <int>(n)) if (n > 1)
  for (std::size_t i = 0; i < n; ++i) ReadPlainChunk(cut[i], cut[i + 1], chunk[i]);

  std::size_t nv = 0, nt = 0, polygons = 0;
  for (const PlainChunk& c : chunk) {
    if (!c.plain || c.need > static_cast<long long>(nv)) return false;
    nv += c.positions.size();
    nt += c.triangles.size();
    polygons += c.polygons;
  }
  if (nv == 0 || nt == 0 || nv > options.max_vertices || nt > options.max_faces) return false;
  mesh->positions = std::move(chunk[0].positions);
  mesh->triangles = std::move(chunk[0].triangles);
  mesh->triangle_source = std::move(chunk[0].source);
  mesh->positions.reserve(nv);
  mesh->triangles.reserve(nt);
  mesh->triangle_source.reserve(nt);
  std::size_t line0 = chunk[0].lines;
  for (std::size_t i = 1; i < n; ++i) {
    const PlainChunk& c = chunk[i];
    mesh->positions.insert(mesh->positions.end(), c.positions.begin(), c.positions.end());
    mesh->triangles.insert(mesh->triangles.end(), c.triangles.begin(), c.triangles.end());
    for (std::uint32_t l : c.source)
      mesh->triangle_source.push_back(static_cast<std::uint32_t>(line0 + l));
    line0 += c.lines;
  }
  info->polygons_triangulated = polygons;
  return true;
}

Result<Mesh> ReadObjGeneral(std::string_view bytes, const std::string& name,
                            const ReadOptions& options, ReadInfo* info, ObjTexCoords* uv) {
  ReadInfo local_info;
  if (!info) info = &local_info;
  Mesh mesh;
  std::vector<Eigen::Vector3d> vn;
  // Per-face-corner normal indices, checked at the end for one-normal-per-vertex.
  std::vector<long long> corner_normal;  // parallel to corner list of triangles
  bool all_corners_have_normals = true;
  size_t vt_count = 0;

  std::vector<long long> fv, ft, fn;
  size_t line_no = 0;
  const char* p = bytes.data();
  const char* end = p + bytes.size();
  std::string joined;  // only used for backslash continuations

  while (p < end) {
    ++line_no;
    const size_t this_line = line_no;
    const char* eol = p;
    while (eol < end && *eol != '\n') ++eol;
    std::string_view line(p, static_cast<size_t>(eol - p));
    p = eol < end ? eol + 1 : end;
    // Continuation lines: "f 1 2 \" + "3".
    if (!line.empty() && (line.back() == '\\' || (line.size() >= 2 && line.back() == '\r' &&
                                                  line[line.size() - 2] == '\\'))) {
      joined.assign(line.data(), line.size());
      while (!joined.empty() && (joined.back() == '\r' || joined.back() == '\\')) joined.pop_back();
      while (p < end) {
        const char* e2 = p;
        while (e2 < end && *e2 != '\n') ++e2;
        std::string_view next(p, static_cast<size_t>(e2 - p));
        p = e2 < end ? e2 + 1 : end;
        ++line_no;
        joined += ' ';
        bool cont = !next.empty() &&
                    (next.back() == '\\' ||
                     (next.size() >= 2 && next.back() == '\r' && next[next.size() - 2] == '\\'));
        joined.append(next.data(), next.size());
        if (!cont) break;
        while (!joined.empty() && (joined.back() == '\r' || joined.back() == '\\'))
          joined.pop_back();
      }
      line = joined;
    }
    Cursor c{line.data(), line.data() + line.size()};
    std::string_view key = c.Token();
    if (key.empty() || key[0] == '#') continue;

    bool fast_face = false;
    if (key == "v" && mesh.positions.size() < options.max_vertices) {
      double xyz[3];
      if (FastVertex(c.p, c.end, c.end, xyz)) {
        mesh.positions.emplace_back(xyz[0], xyz[1], xyz[2]);
        continue;
      }
    } else if (key == "f") {
      fast_face =
          FastFace(c.p, c.end, static_cast<long long>(mesh.positions.size()),
                   static_cast<long long>(vt_count), static_cast<long long>(vn.size()), fv, ft, fn);
      if (fast_face && mesh.triangles.empty()) {
        // Closed meshes have about twice as many triangles as vertices.
        mesh.triangles.reserve(
            std::min<std::size_t>(2 * mesh.positions.size() + 16, options.max_faces));
        mesh.triangle_source.reserve(mesh.triangles.capacity());
      }
    }

    if (key == "v") {
      if (mesh.positions.size() >= options.max_vertices) {
        return InvalidInput(Where(name, this_line) + "more than " +
                            std::to_string(options.max_vertices) +
                            " vertices: above the reader's budget (--max-triangles)");
      }
      double xyz[3];
      for (int k = 0; k < 3; ++k) {
        std::string_view t = c.Token();
        if (t.empty()) {
          return InvalidInput(Where(name, this_line) +
                              "vertex has fewer than 3 coordinates: expected 'v x y z'");
        }
        if (!ParseDouble(t, &xyz[k])) {
          return InvalidInput(Where(name, this_line) + "vertex coordinate '" + Printable(t) +
                              "' is not a number");
        }
        if (!std::isfinite(xyz[k])) {
          return InvalidInput(Where(name, this_line) + "vertex " +
                              std::to_string(mesh.positions.size() + 1) +
                              " has a non-finite coordinate '" + Printable(t) +
                              "': fix or remove the vertex in the modelling tool");
        }
      }
      // An optional w (rational curves) or vertex colour may follow: ignored, but it must be
      // numeric.
      mesh.positions.emplace_back(xyz[0], xyz[1], xyz[2]);
    } else if (key == "vn") {
      double xyz[3];
      for (int k = 0; k < 3; ++k) {
        std::string_view t = c.Token();
        if (!ParseDouble(t, &xyz[k])) {
          return InvalidInput(Where(name, this_line) + "normal coordinate '" + Printable(t) +
                              "' is not a number: expected 'vn x y z'");
        }
        if (!std::isfinite(xyz[k])) {
          return InvalidInput(Where(name, this_line) + "normal has a non-finite coordinate '" +
                              Printable(t) + "'");
        }
      }
      vn.emplace_back(xyz[0], xyz[1], xyz[2]);
    } else if (key == "vt") {
      ++vt_count;
      if (uv) {  // not validated: a token that is not a number reads as 0
        float u[2] = {0, 0};
        for (float& x : u) {
          const std::string_view t = c.Token();
          std::from_chars(t.data(), t.data() + t.size(), x);
        }
        uv->vt.insert(uv->vt.end(), u, u + 2);
      }
    } else if (key == "f") {
      if (!fast_face) {
        fv.clear();
        ft.clear();
        fn.clear();
      }
      while (!fast_face && !c.AtEnd()) {
        std::string_view t = c.Token();
        // v, v/vt, v//vn, v/vt/vn
        size_t s1 = t.find('/');
        std::string_view sv = t.substr(0, s1);
        std::string_view st_, sn;
        if (s1 != std::string_view::npos) {
          size_t s2 = t.find('/', s1 + 1);
          st_ =
              t.substr(s1 + 1, s2 == std::string_view::npos ? std::string_view::npos : s2 - s1 - 1);
          if (s2 != std::string_view::npos) sn = t.substr(s2 + 1);
        }
        long long vi;
        if (!ParseInt(sv, &vi)) {
          return InvalidInput(Where(name, this_line) + "face corner '" + Printable(t) +
                              "' is not a vertex index");
        }
        const long long nv = static_cast<long long>(mesh.positions.size());
        if (vi < 0) vi = nv + vi + 1;  // relative index: -1 is the last vertex so far
        if (vi == 0) {
          return InvalidInput(Where(name, this_line) +
                              "face uses vertex index 0: OBJ indices start at 1");
        }
        if (vi < 1 || vi > nv) {
          return InvalidInput(Where(name, this_line) + "face uses vertex " + Printable(sv) +
                              " but only " + std::to_string(nv) +
                              " vertices are defined before this line");
        }
        long long ti = 0;
        if (!st_.empty()) {
          if (!ParseInt(st_, &ti)) {
            return InvalidInput(Where(name, this_line) + "face corner '" + Printable(t) +
                                "' has a texture index that is not a number");
          }
          long long nt = static_cast<long long>(vt_count);
          if (ti < 0) ti = nt + ti + 1;
          if (ti < 1 || ti > nt) {
            return InvalidInput(Where(name, this_line) + "face corner '" + Printable(t) +
                                "' uses texture coordinate out of range (" + std::to_string(nt) +
                                " defined)");
          }
        }
        long long ni = 0;
        if (!sn.empty()) {
          if (!ParseInt(sn, &ni)) {
            return InvalidInput(Where(name, this_line) + "face corner '" + Printable(t) +
                                "' has a normal index that is not a number");
          }
          long long nn = static_cast<long long>(vn.size());
          if (ni < 0) ni = nn + ni + 1;
          if (ni < 1 || ni > nn) {
            return InvalidInput(Where(name, this_line) + "face corner '" + Printable(t) +
                                "' uses normal out of range (" + std::to_string(nn) + " defined)");
          }
        }
        fv.push_back(vi - 1);
        ft.push_back(ti - 1);  // -1: none
        fn.push_back(ni - 1);
      }
      if (fv.size() < 3) {
        return InvalidInput(Where(name, this_line) + "face has " + std::to_string(fv.size()) +
                            " corner(s): a face needs at least 3");
      }
      if (mesh.triangles.size() + (fv.size() - 2) > options.max_faces) {
        return InvalidInput(Where(name, this_line) + "more than " +
                            std::to_string(options.max_faces) +
                            " triangles: above the reader's budget (--max-triangles)");
      }
      if (fv.size() > 3) ++info->polygons_triangulated;
      if (uv) PairCornersWithVt(fv, ft, mesh.positions.size(), *uv);
      for (size_t k = 1; k + 1 < fv.size(); ++k) {
        mesh.triangles.push_back({static_cast<std::uint32_t>(fv[0]),
                                  static_cast<std::uint32_t>(fv[k]),
                                  static_cast<std::uint32_t>(fv[k + 1])});
        mesh.triangle_source.push_back(static_cast<std::uint32_t>(this_line));
        if (!all_corners_have_normals) continue;  // file normals are dropped anyway
        for (size_t q : {size_t{0}, k, k + 1}) {
          corner_normal.push_back(fn[q]);
          if (fn[q] < 0) all_corners_have_normals = false;
        }
      }
    } else if (key == "o" || key == "g" || key == "s" || key == "usemtl" || key == "mtllib" ||
               key == "l" || key == "p" || key == "vp" || key == "cstype" || key == "deg" ||
               key == "curv" || key == "surf" || key == "parm" || key == "end" || key == "mg" ||
               key == "lod" || key == "shadow_obj" || key == "trace_obj" || key == "bevel" ||
               key == "c_interp" || key == "d_interp" || key == "usemap" || key == "maplib") {
      // Grouping, materials and free-form geometry: accepted and ignored (material names
      // kept for the glTF when asked).
      if (uv && key == "mtllib") {
        while (!c.AtEnd()) uv->mtllibs.emplace_back(c.Token());
      } else if (uv && key == "usemtl" && uv->usemtl.empty()) {
        uv->usemtl = std::string(c.Token());
      }
    } else {
      return InvalidInput(Where(name, this_line) + "unknown OBJ statement '" + Printable(key) +
                          "': is this an OBJ file?");
    }
  }

  if (mesh.positions.empty()) return InvalidInput(name + ": no vertices ('v' lines) found");
  if (mesh.triangles.empty()) return InvalidInput(name + ": no faces ('f' lines) found");
  if (uv) uv->vertex_vt.resize(mesh.positions.size(), -1);

  // One normal per vertex?
  if (!vn.empty()) {
    if (!all_corners_have_normals) {
      info->notes.push_back("file normals ignored: some face corners have no normal index");
    } else {
      std::vector<long long> vnorm(mesh.positions.size(), -1);
      bool consistent = true;
      for (size_t t = 0; t < mesh.triangles.size() && consistent; ++t) {
        for (int k = 0; k < 3; ++k) {
          long long& slot = vnorm[mesh.triangles[t][k]];
          long long n = corner_normal[3 * t + k];
          if (slot < 0) {
            slot = n;
          } else if (slot != n && vn[slot] != vn[n]) {
            consistent = false;
            break;
          }
        }
      }
      if (!consistent) {
        info->notes.push_back(
            "file normals ignored: a vertex is paired with different normals (hard edges); "
            "normals are computed instead");
      } else {
        mesh.normals.resize(mesh.positions.size(), Eigen::Vector3d::Zero());
        bool ok = true;
        for (size_t i = 0; i < vnorm.size(); ++i) {
          if (vnorm[i] < 0) continue;  // unreferenced vertex
          double len = vn[vnorm[i]].norm();
          if (!(len > 0)) {
            ok = false;
            break;
          }
          mesh.normals[i] = vn[vnorm[i]] / len;
        }
        if (ok) {
          info->normals_from_file = true;
        } else {
          mesh.normals.clear();
          info->notes.push_back("file normals ignored: a zero-length normal is used");
        }
      }
    }
  }
  return mesh;
}

}  // namespace read_detail

Result<Mesh> ReadObj(std::string_view bytes, const std::string& name, const ReadOptions& options,
                     ReadInfo* info, ObjTexCoords* uv) {
  ReadInfo local_info;
  if (!info) info = &local_info;
  // One chunk per thread, at least 1 MB each.
  constexpr std::size_t kMinChunk = std::size_t{1} << 20;
  const std::size_t threads = static_cast<std::size_t>(std::max(1, omp_get_max_threads()));
  Mesh mesh;
  if (read_detail::ReadObjPlain(bytes, options, std::min(threads, bytes.size() / kMinChunk), &mesh,
                                info)) {
    // A plain file's faces name no vt: there are no texture coordinates to carry.
    if (uv) {
      *uv = ObjTexCoords{};
      uv->all_corners_have_vt = false;
    }
    return mesh;
  }
  ObjTexCoords found;
  Result<Mesh> r = read_detail::ReadObjGeneral(bytes, name, options, info, uv ? &found : nullptr);
  if (r.ok() && uv) *uv = std::move(found);
  return r;
}

}  // namespace st
