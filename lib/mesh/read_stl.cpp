// STL reader (our own; contract in read_mesh.h, rules in docs/input.md "## Formats").
// Format after 3D Systems' StereoLithography Interface Specification (1988/1989).
//
// Binary: 80-byte header, uint32 little-endian facet count n, then n 50-byte records
// (float32 normal, 3 x float32 xyz corners, uint16 attribute). Ascii:
//   solid [name] / facet normal nx ny nz / outer loop / vertex x y z (x3) / endloop /
//   endfacet / ... / endsolid [name]   (several solids in one file are accepted).
//
// Which one: many binary writers put "solid" at the start of the 80-byte header, so the word
// alone decides nothing. A file is binary when its size is exactly 84 + 50 n; otherwise it
// is ascii when it starts with "solid" and the next non-blank line starts with "facet" or
// "endsolid"; otherwise it is a binary file whose size does not match its count (truncated),
// reported with the expected and actual size.
//
// STL has no vertex records, only corners. Corners are welded when their coordinates are
// exactly equal after conversion to double (bitwise, with -0.0 taken as 0.0), and vertices are
// numbered in order of first appearance (facet order, corner order). No tolerance: moving
// geometry is the repair stage's decision, not the reader's. The facet normals of the file are
// ignored (they are per facet, and often wrong or nan); the corner order gives the
// orientation. Facets whose corners weld together are kept (the repair reports them as
// degenerate).

#include <omp.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <memory>
#include <vector>

#include "core/huge_pages.h"
#include "mesh/exact_position_table.h"
#include "mesh/read_detail.h"
#include "mesh/read_mesh.h"

namespace st {
namespace {

using read_detail::EqualsNoCase;
using read_detail::IsSpace;
using read_detail::ParseDouble;
using read_detail::Printable;
using read_detail::Where;

// Corners to vertices: exact coordinates, first appearance first (exact_position_table.h).
class Welder {
 public:
  explicit Welder(std::size_t expected_vertices) : table_(expected_vertices) {}

  // Index of the vertex at p, appending it to `positions` on first sight.
  std::uint32_t Add(Eigen::Vector3d p, std::vector<Eigen::Vector3d>& positions) {
    for (int k = 0; k < 3; ++k)
      if (p[k] == 0.0) p[k] = 0.0;  // -0.0 and 0.0 are the same point
    const auto idx = static_cast<std::uint32_t>(positions.size());
    const std::uint32_t found =
        table_.FindOrAdd(p, idx, positions.data(), detail::ExactPositionTable::Hash(p));
    if (found == idx) positions.push_back(p);
    return found;
  }

 private:
  detail::ExactPositionTable table_;
};

std::string Quoted(std::string_view s) {
  std::string r = "'";
  r += Printable(s);
  r += "'";
  return r;
}

std::string NonFinite(const double* c) {
  std::string r;
  static const char* kAxis[3] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k) {
    if (!std::isfinite(c[k])) {
      r = std::string(kAxis[k]) + " = " + (std::isnan(c[k]) ? "nan" : (c[k] > 0 ? "inf" : "-inf"));
      break;
    }
  }
  return r;
}

// Binary, in one parallel region and without allocations per corner: every corner decoded
// and hashed (threads split the facets); each thread then welds the corners whose hash falls
// in its share, with its own table and in file order, which gives every corner the first
// corner at its exact position whatever the thread count; finally the vertices are numbered
// in order of first appearance (a prefix count of the first appearances over the threads'
// blocks of corners) and the triangles filled.
std::string NonFiniteFacet(const std::string& name, std::uint64_t f, const detail::Float3* c) {
  for (int k = 0; k < 3; ++k) {
    const double xyz[3] = {c[k][0], c[k][1], c[k][2]};
    if (std::isfinite(xyz[0]) && std::isfinite(xyz[1]) && std::isfinite(xyz[2])) continue;
    return name + ": facet " + std::to_string(f) + " (byte offset " + std::to_string(84 + 50 * f) +
           ") corner " + std::to_string(k) + " has a non-finite coordinate " + NonFinite(xyz) +
           ": fix or remove the facet in the modelling tool";
  }
  return name + ": facet " + std::to_string(f) + ": non-finite coordinate";  // not reached
}

// The corner at `at` in the file, its coordinates with -0.0 taken as 0.0.
detail::Float3 StlCornerAt(const char* at) {
  detail::Float3 p;
  for (int k = 0; k < 3; ++k) {
    std::uint32_t u;
    std::memcpy(&u, at + 4 * k, 4);
    if constexpr (std::endian::native == std::endian::big) u = __builtin_bswap32(u);
    p[k] = std::bit_cast<float>(u) + 0.0f;
  }
  return p;
}

// The file's corners as the weld table's position array: [c] reads corner c, of facet c / 3
// (a 32-bit division by 3, which compiles to a multiply and a shift: corners < 2^32).
struct FileCorners {
  std::string_view bytes;
  detail::Float3 operator[](std::uint32_t c) const {
    const std::uint32_t f = c / 3;
    return StlCornerAt(bytes.data() + 84 + 50 * std::size_t{f} + 12 + 12 * (c - 3 * f));
  }
};

Result<Mesh> ReadBinaryStl(std::string_view bytes, const std::string& name,
                           const ReadOptions& options, std::uint64_t count) {
  using Table = detail::ExactPositionTableOf<detail::Float3>;
  const std::size_t corners = 3 * count;
  if (corners >= UINT32_MAX) {  // only a budget raised far above the default lets this through
    return InvalidInput(name + ": " + std::to_string(count) +
                        " facets: more corners than 32-bit vertex indices can number");
  }
  // 12 bytes per corner (the corners themselves are read from the file where needed), each
  // array uninitialized: every element is written before it is read. hash[c]: corner c's
  // hash until the weld is done, then, for a first corner, its vertex number.
  const FileCorners file{bytes};
  std::unique_ptr<std::uint64_t[]> hash(new std::uint64_t[corners]);
  // The first corner at each corner's position.
  std::unique_ptr<std::uint32_t[]> first(new std::uint32_t[corners]);
  AdviseHugePages(hash.get(), corners * sizeof(std::uint64_t));
  AdviseHugePages(first.get(), corners * sizeof(std::uint32_t));
  Mesh mesh;
  mesh.triangles.resize(count);
  mesh.triangle_source.resize(count);
  std::vector<std::size_t> firsts;  // per thread: first appearances in its block, then the base
  std::size_t bad = corners;        // the lowest corner with a non-finite coordinate
  const auto nf = static_cast<std::int64_t>(count);
#pragma omp parallel if (count >= 20000) reduction(min : bad)
  {
#pragma omp for schedule(static)
    for (std::int64_t f = 0; f < nf; ++f) {
      const char* at = bytes.data() + 84 + 50 * f + 12;
      for (std::int64_t k = 0; k < 3; ++k) {
        const detail::Float3 p = StlCornerAt(at + 12 * k);
        if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
          bad = std::min(bad, static_cast<std::size_t>(3 * f + k));
        hash[3 * f + k] = Table::Hash(p);
      }
    }
    const auto parts = static_cast<std::size_t>(omp_get_num_threads());
    const auto part = static_cast<std::size_t>(omp_get_thread_num());
    {
      detail::ExactFloat3Table table(corners / 6 / parts + 16);  // closed: V ~ F/2 = corners/6
      Table::ForEachOfPart(corners, hash.get(), parts, part, [&](std::uint32_t c) {
        first[c] = table.FindOrAdd(file[c], c, hash[c]);
      });
    }
#pragma omp single
    firsts.assign(parts + 1, 0);  // (its barrier: every hash has been used)
    const std::size_t b = corners * part / parts, e = corners * (part + 1) / parts;
    std::size_t mine = 0;
    for (std::size_t c = b; c < e; ++c) mine += first[c] == c;
    firsts[part + 1] = mine;
#pragma omp barrier
#pragma omp single
    {
      for (std::size_t k = 0; k < parts; ++k) firsts[k + 1] += firsts[k];
      mesh.positions.resize(firsts[parts]);  // Eigen's default constructor leaves them as they are
    }
    std::size_t next = firsts[part];
    for (std::size_t c = b; c < e; ++c) {
      if (first[c] != c) continue;
      hash[c] = next;  // the vertex number
      const detail::Float3 p = file[static_cast<std::uint32_t>(c)];
      mesh.positions[next++] = Eigen::Vector3d(p[0], p[1], p[2]);
    }
#pragma omp barrier
#pragma omp for schedule(static)
    for (std::int64_t f = 0; f < static_cast<std::int64_t>(count); ++f) {
      for (int k = 0; k < 3; ++k)
        mesh.triangles[f][k] = static_cast<std::uint32_t>(hash[first[3 * f + k]]);
      mesh.triangle_source[f] = static_cast<std::uint32_t>(f);
    }
  }
  if (bad < corners) {
    const auto c0 = static_cast<std::uint32_t>(bad / 3 * 3);
    const detail::Float3 facet[3] = {file[c0], file[c0 + 1], file[c0 + 2]};
    return InvalidInput(NonFiniteFacet(name, bad / 3, facet));
  }
  if (mesh.positions.size() > options.max_vertices) {
    return InvalidInput(name + ": " + std::to_string(mesh.positions.size()) +
                        " distinct vertices, above the reader's budget of " +
                        std::to_string(options.max_vertices) + " (--max-triangles)");
  }
  return mesh;
}

// Token stream over an ascii STL with line numbers (keywords may sit anywhere on a line).
struct StlLexer {
  const char* p;
  const char* end;
  std::size_t line = 1;
  std::size_t tok_line = 1;  // line of the last token returned

  std::string_view Next() {
    while (p < end && (IsSpace(*p) || *p == '\n')) {
      if (*p == '\n') ++line;
      ++p;
    }
    tok_line = line;
    const char* b = p;
    while (p < end && !IsSpace(*p) && *p != '\n') ++p;
    return {b, static_cast<size_t>(p - b)};
  }
  // Skips to the end of the current line (solid names may contain spaces).
  void SkipLine() {
    while (p < end && *p != '\n') ++p;
  }
};

Result<Mesh> ReadAsciiStl(std::string_view bytes, const std::string& name,
                          const ReadOptions& options, ReadInfo* info) {
  (void)info;
  StlLexer lx{bytes.data(), bytes.data() + bytes.size()};
  Mesh mesh;
  // Each ascii facet takes >= ~100 bytes; reserve from that, not from anything the file claims.
  const std::size_t guess = bytes.size() / 200 + 1;
  mesh.triangles.reserve(guess);
  mesh.triangle_source.reserve(guess);
  mesh.positions.reserve(guess / 2 + 3);
  Welder weld(guess / 2 + 3);

  auto expect = [&](std::string_view got, const char* want, const char* context) {
    std::string found = "end of file";
    if (!got.empty()) {
      found = "'";
      found += Printable(got);
      found += "'";
    }
    return InvalidInput(Where(name, lx.tok_line) + "expected '" + want + "' " + context +
                        ", found " + found + ": the file is truncated or not ascii STL");
  };

  std::string_view tok = lx.Next();
  if (!EqualsNoCase(tok, "solid")) return expect(tok, "solid", "at the start of the file");
  lx.SkipLine();
  std::uint64_t facet = 0;
  bool in_solid = true;
  while (true) {
    tok = lx.Next();
    if (tok.empty()) {
      if (in_solid) return expect(tok, "endsolid", "after the last facet");
      break;
    }
    if (!in_solid) {
      if (!EqualsNoCase(tok, "solid")) return expect(tok, "solid", "after 'endsolid'");
      lx.SkipLine();
      in_solid = true;
      continue;
    }
    if (EqualsNoCase(tok, "endsolid")) {
      lx.SkipLine();
      in_solid = false;
      continue;
    }
    if (!EqualsNoCase(tok, "facet")) return expect(tok, "facet", "or 'endsolid'");
    const std::size_t facet_line = lx.tok_line;
    // "normal nx ny nz": present, values ignored (per facet, and often nan in the wild).
    tok = lx.Next();
    if (!EqualsNoCase(tok, "normal")) return expect(tok, "normal", "after 'facet'");
    for (int k = 0; k < 3; ++k) {
      tok = lx.Next();
      double d;
      if (tok.empty() ||
          (!ParseDouble(tok, &d) && !EqualsNoCase(tok, "nan") && !EqualsNoCase(tok, "-nan"))) {
        return expect(tok, "a number", "in 'facet normal nx ny nz'");
      }
    }
    tok = lx.Next();
    if (!EqualsNoCase(tok, "outer")) return expect(tok, "outer", "after the facet normal");
    tok = lx.Next();
    if (!EqualsNoCase(tok, "loop")) return expect(tok, "loop", "after 'outer'");
    Tri t;
    for (int c = 0; c < 3; ++c) {
      tok = lx.Next();
      if (!EqualsNoCase(tok, "vertex")) {
        return expect(tok, "vertex", c == 0 ? "after 'outer loop'" : "(a facet has 3 vertices)");
      }
      double xyz[3];
      for (int k = 0; k < 3; ++k) {
        tok = lx.Next();
        if (!ParseDouble(tok, &xyz[k])) {
          return InvalidInput(
              Where(name, lx.tok_line) + "facet " + std::to_string(facet) + " vertex coordinate " +
              (tok.empty() ? std::string("missing") : Quoted(tok)) + " is not a number");
        }
      }
      if (!std::isfinite(xyz[0]) || !std::isfinite(xyz[1]) || !std::isfinite(xyz[2])) {
        return InvalidInput(Where(name, lx.tok_line) + "facet " + std::to_string(facet) +
                            " corner " + std::to_string(c) + " has a non-finite coordinate " +
                            NonFinite(xyz) + ": fix or remove the facet in the modelling tool");
      }
      t[c] = weld.Add(Eigen::Vector3d(xyz[0], xyz[1], xyz[2]), mesh.positions);
    }
    tok = lx.Next();
    if (!EqualsNoCase(tok, "endloop")) {
      return expect(tok, "endloop",
                    ("after the third vertex of facet " + std::to_string(facet) +
                     " (STL facets are triangles)")
                        .c_str());
    }
    tok = lx.Next();
    if (!EqualsNoCase(tok, "endfacet")) return expect(tok, "endfacet", "after 'endloop'");
    if (mesh.triangles.size() >= options.max_faces) {
      return InvalidInput(Where(name, facet_line) + "more than " +
                          std::to_string(options.max_faces) +
                          " facets: above the reader's budget (--max-triangles)");
    }
    if (mesh.positions.size() > options.max_vertices) {
      return InvalidInput(Where(name, facet_line) + "more than " +
                          std::to_string(options.max_vertices) +
                          " distinct vertices: above the reader's budget "
                          "(--max-triangles)");
    }
    mesh.triangles.push_back(t);
    mesh.triangle_source.push_back(static_cast<std::uint32_t>(facet_line));
    ++facet;
  }
  if (mesh.triangles.empty()) return InvalidInput(name + ": no facets found");
  return mesh;
}

// Ascii STL: "solid" first, then (after the name line) "facet" or "endsolid".
bool LooksAscii(std::string_view bytes) {
  StlLexer lx{bytes.data(), bytes.data() + bytes.size()};
  if (!EqualsNoCase(lx.Next(), "solid")) return false;
  lx.SkipLine();
  std::string_view t = lx.Next();
  return EqualsNoCase(t, "facet") || EqualsNoCase(t, "endsolid");
}

}  // namespace

Result<Mesh> ReadStl(std::string_view bytes, const std::string& name, const ReadOptions& options,
                     ReadInfo* info) {
  ReadInfo local_info;  // the per-format entry points may be called without one
  if (!info) info = &local_info;
  // Both readers make the vertices by the exact weld (read_mesh.h ReadInfo); a failed read
  // gives no mesh the flag could describe.
  info->positions_distinct = true;
  std::uint64_t count = 0;
  if (bytes.size() >= 84) {
    std::uint32_t u;
    std::memcpy(&u, bytes.data() + 80, 4);
    if constexpr (std::endian::native == std::endian::big) u = __builtin_bswap32(u);
    count = u;
    if (84 + 50 * count == bytes.size()) {
      if (count == 0) return InvalidInput(name + ": binary STL with 0 facets: no mesh");
      if (count > options.max_faces) {
        return InvalidInput(name + ": binary STL header declares " + std::to_string(count) +
                            " facets, above the reader's budget of " +
                            std::to_string(options.max_faces) + " (--max-triangles)");
      }
      return ReadBinaryStl(bytes, name, options, count);
    }
  }
  if (LooksAscii(bytes)) return ReadAsciiStl(bytes, name, options, info);
  if (bytes.size() < 84) {
    return InvalidInput(name + ": " + std::to_string(bytes.size()) +
                        " bytes: too short for a binary STL (84-byte header) and not ascii STL "
                        "('solid' followed by 'facet'): the file is truncated or not STL");
  }
  return InvalidInput(name + ": binary STL header (byte offset 80) declares " +
                      std::to_string(count) + " facets, so the file should be 84 + 50 x " +
                      std::to_string(count) + " = " + std::to_string(84 + 50 * count) +
                      " bytes, but it is " + std::to_string(bytes.size()) +
                      " bytes: the file is truncated or not STL");
}

}  // namespace st
