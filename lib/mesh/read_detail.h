#pragma once
// Internal to the mesh readers (read_ply.cpp, read_off.cpp, read_stl.cpp): the text scanning
// and number parsing they share. Not part of the stage's interface; include only from
// lib/mesh/read_*.cpp.
//
// Numbers go through std::from_chars (locale-independent, no allocation, exact round trip),
// so "1e-4" reads the same on every machine and a hot loop never touches the heap.

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include "mesh/read_mesh.h"

namespace st::read_detail {

inline bool IsSpace(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v';
}

// "name:line: " for messages about text files.
inline std::string Where(const std::string& name, std::size_t line) {
  return name + ":" + std::to_string(line) + ": ";
}

// At most 40 characters of file content, non-printable bytes shown as '?', so that binary
// garbage or broken encodings never reach the terminal.
inline std::string Printable(std::string_view s) {
  std::string r;
  for (char c : s.substr(0, 40)) {
    unsigned char u = static_cast<unsigned char>(c);
    r += (u >= 32 && u < 127) ? c : '?';
  }
  if (s.size() > 40) r += "...";
  return r;
}

// Whole token must be a number. An overflowing value (1e999) becomes +-HUGE_VAL so the caller
// reports it as non-finite like "inf"; "nan"/"inf" themselves parse and are caught the same way.
// An underflowing one (1e-999) becomes 0 as in strtod: from_chars reports both as
// out_of_range without a value, so that rare path asks strtod which it was.
inline bool ParseDouble(std::string_view tok, double* out) {
  if (tok.empty()) return false;
  const char* b = tok.data();
  const char* e = b + tok.size();
  if (*b == '+') ++b;  // from_chars does not accept a leading '+'
  auto [ptr, ec] = std::from_chars(b, e, *out);
  if (ec == std::errc::result_out_of_range && ptr == e) {
    const std::string copy(b, e);
    *out = std::strtod(copy.c_str(), nullptr);  // +-HUGE_VAL, or 0 / the nearest subnormal
    return true;
  }
  return ec == std::errc() && ptr == e;
}

inline bool ParseInt(std::string_view tok, long long* out) {
  if (tok.empty()) return false;
  const char* b = tok.data();
  const char* e = b + tok.size();
  if (*b == '+') ++b;
  auto [ptr, ec] = std::from_chars(b, e, *out);
  return ec == std::errc() && ptr == e;
}

inline bool ParseU64(std::string_view tok, std::uint64_t* out) {
  if (tok.empty()) return false;
  const char* b = tok.data();
  const char* e = b + tok.size();
  if (*b == '+') ++b;
  auto [ptr, ec] = std::from_chars(b, e, *out);
  return ec == std::errc() && ptr == e;
}

// Walks a text buffer one line at a time; `line_no` is 1-based and counts every '\n', so
// messages point at the line an editor shows. A line is returned without its '\n' (a
// trailing '\r' stays and is treated as white space by Tokens).
struct LineReader {
  const char* p;
  const char* end;
  std::size_t line_no = 0;

  bool Next(std::string_view* line) {
    if (p >= end) return false;
    const char* eol = static_cast<const char*>(std::memchr(p, '\n', static_cast<size_t>(end - p)));
    if (!eol) eol = end;
    *line = std::string_view(p, static_cast<size_t>(eol - p));
    p = eol < end ? eol + 1 : end;
    ++line_no;
    return true;
  }
};

// Whitespace-separated tokens of one line.
struct Tokens {
  const char* p;
  const char* end;
  explicit Tokens(std::string_view s) : p(s.data()), end(s.data() + s.size()) {}
  void SkipSpace() {
    while (p < end && IsSpace(*p)) ++p;
  }
  bool AtEnd() {
    SkipSpace();
    return p >= end;
  }
  std::string_view Next() {
    SkipSpace();
    const char* b = p;
    while (p < end && !IsSpace(*p)) ++p;
    return {b, static_cast<size_t>(p - b)};
  }
  // The rest of the line, trimmed (PLY comments, STL solid names).
  std::string_view Rest() {
    SkipSpace();
    const char* e = end;
    while (e > p && IsSpace(e[-1])) --e;
    return {p, static_cast<size_t>(e - p)};
  }
};

// True when the line holds nothing but white space.
inline bool IsBlank(std::string_view line) {
  for (char c : line)
    if (!IsSpace(c)) return false;
  return true;
}

inline bool EqualsNoCase(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    char x = a[i], y = b[i];
    if (x >= 'A' && x <= 'Z') x = static_cast<char>(x - 'A' + 'a');
    if (y >= 'A' && y <= 'Z') y = static_cast<char>(y - 'A' + 'a');
    if (x != y) return false;
  }
  return true;
}

// Keeps per-vertex file normals (normalized) unless one of them has zero length, in which
// case all are dropped with a note and computed later (mesh.h: one unit normal per vertex
// or none).
inline void AdoptFileNormals(Mesh& mesh, std::vector<Eigen::Vector3d>&& normals, ReadInfo* info) {
  for (std::size_t i = 0; i < normals.size(); ++i) {
    const double len = normals[i].norm();
    if (!(len > 0)) {
      info->notes.push_back("file normals ignored: vertex " + std::to_string(i) +
                            " has a zero-length normal; normals are computed instead");
      return;
    }
    normals[i] /= len;
  }
  mesh.normals = std::move(normals);
  info->normals_from_file = true;
}

// The OBJ reader's two paths (read_obj.cpp; ReadObj tries the first, then the second).
// ReadObjPlain: a file of plain v/f lines only, read in `chunks` parallel chunks of whole
// lines; false (and *mesh untouched) when the file is anything else. ReadObjGeneral: every
// OBJ the reader accepts, and every message. Both give the same mesh on a plain file.
bool ReadObjPlain(std::string_view bytes, const ReadOptions& options, std::size_t chunks,
                  Mesh* mesh, ReadInfo* info);
Result<Mesh> ReadObjGeneral(std::string_view bytes, const std::string& name,
                            const ReadOptions& options, ReadInfo* info,
                            ObjTexCoords* uv = nullptr);

}  // namespace st::read_detail
