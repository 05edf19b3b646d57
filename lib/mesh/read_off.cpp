// OFF reader (our own; contract in read_mesh.h, rules in docs/input.md "## Formats").
// Geomview's Object File Format as written by CGAL, MeshLab and the Princeton Shape Benchmark:
//
//   [ST][C][N]OFF          keyword: optional texture coords, colours, normals per vertex
//   nv nf [ne]             counts (may also follow the keyword on its line)
//   x y z [nx ny nz] [r g b [a]] [s t]     nv vertex lines
//   n i0 i1 ... i(n-1) [colour]            nf face lines, 0-based indices
//
// `#` starts a comment to the end of the line; blank lines are skipped. Every vertex and face
// is one line (what all writers do; Geomview's free-format token stream is not supported), so
// a wrong count is reported at the line where the data stops matching it. Face colours (0 to
// 4 numbers after the indices) are accepted and ignored; vertex colours and texture
// coordinates are ignored; NOFF normals are kept (unit length; all dropped with a note when
// one is zero). 4OFF and nOFF (other dimensions) are refused. Polygons are fan-triangulated
// from their first corner like OBJ.

#include <algorithm>
#include <limits>
#include <vector>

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

// Drops a '#' comment; returns false when nothing but white space is left.
bool Content(std::string_view* line) {
  size_t h = line->find('#');
  if (h != std::string_view::npos) *line = line->substr(0, h);
  return !IsBlank(*line);
}

// Next line with content, or false at end of file.
bool NextContent(LineReader& lr, std::string_view* line) {
  while (lr.Next(line)) {
    if (Content(line)) return true;
  }
  return false;
}

}  // namespace

Result<Mesh> ReadOff(std::string_view bytes, const std::string& name, const ReadOptions& options,
                     ReadInfo* info) {
  ReadInfo local_info;  // the per-format entry points may be called without one
  if (!info) info = &local_info;
  LineReader lr{bytes.data(), bytes.data() + bytes.size()};
  std::string_view line;
  if (!NextContent(lr, &line)) {
    return InvalidInput(name + ": no content (only comments or blank lines): expected 'OFF'");
  }

  // ---- Keyword: [ST][C][N]OFF.
  Tokens t(line);
  std::string_view key = t.Next();
  bool has_st = false, has_c = false, has_n = false;
  {
    std::string_view k = key;
    if (k.size() >= 2 && k.substr(0, 2) == "ST") {
      has_st = true;
      k.remove_prefix(2);
    }
    if (!k.empty() && k[0] == 'C') {
      has_c = true;
      k.remove_prefix(1);
    }
    if (!k.empty() && k[0] == 'N') {
      has_n = true;
      k.remove_prefix(1);
    }
    if (k != "OFF") {
      if (k.size() > 3 && k.substr(k.size() - 3) == "OFF") {
        return InvalidInput(Where(name, lr.line_no) + "OFF variant '" + Printable(key) +
                            "' is not supported: only 3D [ST][C][N]OFF (no 4OFF or nOFF)");
      }
      return InvalidInput(Where(name, lr.line_no) +
                          "not an OFF file: expected the keyword 'OFF' "
                          "(or NOFF, COFF, CNOFF, STOFF, ...), found '" +
                          Printable(key) + "'");
    }
  }

  // ---- Counts line (possibly the rest of the keyword line).
  if (t.AtEnd()) {
    if (!NextContent(lr, &line)) {
      return InvalidInput(Where(name, lr.line_no) +
                          "end of file before the counts line 'vertices faces edges'");
    }
    t = Tokens(line);
  }
  const std::size_t counts_line = lr.line_no;
  std::uint64_t nv = 0, nf = 0, ne = 0;
  {
    std::string_view a = t.Next(), b = t.Next(), c = t.Next();
    if (!ParseU64(a, &nv) || !ParseU64(b, &nf) || (!c.empty() && !ParseU64(c, &ne)) || !t.AtEnd()) {
      return InvalidInput(Where(name, counts_line) + "bad counts line '" + Printable(line) +
                          "': expected 'vertices faces edges' as non-negative integers");
    }
  }
  if (nv > options.max_vertices || nv > std::numeric_limits<std::uint32_t>::max()) {
    return InvalidInput(Where(name, counts_line) + "the counts line declares " +
                        std::to_string(nv) + " vertices, above the reader's budget of " +
                        std::to_string(std::min<std::uint64_t>(
                            options.max_vertices, std::numeric_limits<std::uint32_t>::max())) +
                        " (--max-triangles): the file is corrupt or too large");
  }
  if (nf > options.max_faces) {
    return InvalidInput(Where(name, counts_line) + "the counts line declares " +
                        std::to_string(nf) + " faces, above the reader's budget of " +
                        std::to_string(options.max_faces) +
                        " (--max-triangles): the file is corrupt or too large");
  }
  if (nf == 0) {
    return InvalidInput(Where(name, counts_line) +
                        "the counts line declares 0 faces: a mesh with faces is needed");
  }
  // A vertex line takes at least 6 bytes ("0 0 0\n"): never reserve more than the file can
  // hold, so a lying count costs nothing and is reported at the line where the data ends.
  const std::uint64_t fit = (static_cast<std::uint64_t>(lr.end - lr.p) + 1) / 6;
  Mesh mesh;
  std::vector<Eigen::Vector3d> normals;
  mesh.positions.reserve(std::min(nv, fit));
  if (has_n) normals.reserve(std::min(nv, fit));
  mesh.triangles.reserve(std::min(nf, fit));
  mesh.triangle_source.reserve(std::min(nf, fit));

  // Values allowed on a vertex line: 3 + normals + (colour 3 or 4) + texture 2.
  const int base = 3 + (has_n ? 3 : 0) + (has_st ? 2 : 0);
  std::string expect = "x y z";
  if (has_n) expect += " nx ny nz";
  if (has_c) expect += " r g b [a]";
  if (has_st) expect += " s t";

  // ---- Vertices.
  for (std::uint64_t i = 0; i < nv; ++i) {
    if (!NextContent(lr, &line)) {
      return InvalidInput(Where(name, lr.line_no) + "end of file at vertex " + std::to_string(i) +
                          " of " + std::to_string(nv) + " declared on line " +
                          std::to_string(counts_line) +
                          ": the file is truncated or the count is wrong");
    }
    Tokens vt(line);
    double v[6] = {0, 0, 0, 0, 0, 0};
    int n = 0;
    while (!vt.AtEnd()) {
      std::string_view tok = vt.Next();
      double d;
      if (!ParseDouble(tok, &d)) {
        return InvalidInput(Where(name, lr.line_no) + "vertex " + std::to_string(i) + " value '" +
                            Printable(tok) + "' is not a number");
      }
      if (n < 6) v[n] = d;
      ++n;
    }
    const bool count_ok = has_c ? (n == base + 3 || n == base + 4) : n == base;
    if (!count_ok) {
      return InvalidInput(Where(name, lr.line_no) + "vertex " + std::to_string(i) + " has " +
                          std::to_string(n) + " values, expected '" + expect +
                          "': the counts line (line " + std::to_string(counts_line) +
                          ") or the keyword may be wrong");
    }
    const int check = has_n ? 6 : 3;
    static const char* kAxis[6] = {"x", "y", "z", "nx", "ny", "nz"};
    for (int k = 0; k < check; ++k) {
      if (!std::isfinite(v[k])) {
        return InvalidInput(Where(name, lr.line_no) + "vertex " + std::to_string(i) +
                            " has a non-finite " + (k < 3 ? "coordinate " : "normal component ") +
                            kAxis[k] + " = " +
                            (std::isnan(v[k]) ? "nan" : (v[k] > 0 ? "inf" : "-inf")) +
                            ": fix or remove the vertex in the modelling tool");
      }
    }
    mesh.positions.emplace_back(v[0], v[1], v[2]);
    if (has_n) normals.emplace_back(v[3], v[4], v[5]);
  }

  // ---- Faces.
  std::vector<long long> corners;
  corners.reserve(16);
  for (std::uint64_t f = 0; f < nf; ++f) {
    if (!NextContent(lr, &line)) {
      return InvalidInput(Where(name, lr.line_no) + "end of file at face " + std::to_string(f) +
                          " of " + std::to_string(nf) + " declared on line " +
                          std::to_string(counts_line) +
                          ": the file is truncated or the count is wrong");
    }
    const std::size_t ln = lr.line_no;
    Tokens ft(line);
    std::string_view tok = ft.Next();
    long long n;
    if (!ParseInt(tok, &n) || n < 0) {
      return InvalidInput(Where(name, ln) + "face " + std::to_string(f) + " starts with '" +
                          Printable(tok) + "': expected the corner count 'n i0 i1 ...'");
    }
    if (n < 3) {
      return InvalidInput(Where(name, ln) + "face " + std::to_string(f) + " has " +
                          std::to_string(n) +
                          " corner(s): a face needs at least 3; remove it in the modelling tool");
    }
    corners.clear();
    for (long long k = 0; k < n; ++k) {
      std::string_view it = ft.Next();
      long long vi;
      if (it.empty()) {
        return InvalidInput(Where(name, ln) + "face " + std::to_string(f) + " declares " +
                            std::to_string(n) + " corners but lists " + std::to_string(k));
      }
      if (!ParseInt(it, &vi)) {
        return InvalidInput(Where(name, ln) + "face " + std::to_string(f) + " corner '" +
                            Printable(it) + "' is not a vertex index");
      }
      if (vi < 0 || static_cast<std::uint64_t>(vi) >= nv) {
        return InvalidInput(Where(name, ln) + "face " + std::to_string(f) + " uses vertex " +
                            std::to_string(vi) + " but the file has " + std::to_string(nv) +
                            " vertices (OFF indices start at 0)");
      }
      corners.push_back(vi);
    }
    // An optional face colour: an index or 3-4 components.
    int extra = 0;
    while (!ft.AtEnd()) {
      std::string_view c = ft.Next();
      double d;
      if (!ParseDouble(c, &d) || ++extra > 4) {
        return InvalidInput(Where(name, ln) + "face " + std::to_string(f) +
                            " has unexpected text '" + Printable(c) + "' after its " +
                            std::to_string(n) +
                            " corners (only a colour may follow): is the corner count right?");
      }
    }
    if (mesh.triangles.size() + static_cast<std::uint64_t>(n - 2) > options.max_faces) {
      return InvalidInput(Where(name, ln) + "more than " + std::to_string(options.max_faces) +
                          " triangles: above the reader's budget (--max-triangles)");
    }
    if (n > 3) ++info->polygons_triangulated;
    for (long long k = 1; k + 1 < n; ++k) {
      mesh.triangles.push_back({static_cast<std::uint32_t>(corners[0]),
                                static_cast<std::uint32_t>(corners[k]),
                                static_cast<std::uint32_t>(corners[k + 1])});
      mesh.triangle_source.push_back(static_cast<std::uint32_t>(ln));
    }
  }
  if (NextContent(lr, &line)) {
    return InvalidInput(Where(name, lr.line_no) + "unexpected data '" + Printable(line) +
                        "' after the last face: the counts line (line " +
                        std::to_string(counts_line) + ") is too small or the file has garbage");
  }

  if (has_n) read_detail::AdoptFileNormals(mesh, std::move(normals), info);
  return mesh;
}

}  // namespace st
