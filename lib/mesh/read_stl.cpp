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

#include <bit>
#include <cstring>
#include <vector>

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
        table_.FindOrAdd(p, idx, positions, detail::ExactPositionTable::Hash(p));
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

Result<Mesh> ReadBinaryStl(std::string_view bytes, const std::string& name,
                           const ReadOptions& options, std::uint64_t count) {
  Mesh mesh;
  mesh.triangles.reserve(count);
  mesh.triangle_source.reserve(count);
  mesh.positions.reserve(count / 2 + 3);  // closed meshes: V ~ F/2
  Welder weld(count / 2 + 3);
  const char* rec = bytes.data() + 84;
  for (std::uint64_t f = 0; f < count; ++f, rec += 50) {
    Tri t;
    for (int c = 0; c < 3; ++c) {
      double xyz[3];
      for (int k = 0; k < 3; ++k) {
        std::uint32_t u;
        std::memcpy(&u, rec + 12 + 12 * c + 4 * k, 4);
        if constexpr (std::endian::native == std::endian::big) u = __builtin_bswap32(u);
        xyz[k] = std::bit_cast<float>(u);
      }
      if (!std::isfinite(xyz[0]) || !std::isfinite(xyz[1]) || !std::isfinite(xyz[2])) {
        return InvalidInput(name + ": facet " + std::to_string(f) + " (byte offset " +
                            std::to_string(84 + 50 * f) + ") corner " + std::to_string(c) +
                            " has a non-finite coordinate " + NonFinite(xyz) +
                            ": fix or remove the facet in the modelling tool");
      }
      t[c] = weld.Add(Eigen::Vector3d(xyz[0], xyz[1], xyz[2]), mesh.positions);
    }
    mesh.triangles.push_back(t);
    mesh.triangle_source.push_back(static_cast<std::uint32_t>(f));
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
