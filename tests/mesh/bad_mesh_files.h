#pragma once
// The bad files of tests/data/bad/ (written by tests/data/make_mesh_files.py), one per failure
// mode of each reader, with what the message must say: shared by the readers' tests
// (tests/mesh/test_read_*.cpp, the library) and the same files through `stereotoon inspect`
// (tests/mesh/cli/test_mesh_cli.cpp), so that test_mesh links the mesh library only.

#include <gtest/gtest.h>

#include <cctype>
#include <string>

namespace st::test {

// One bad file: `location` is what must follow the path in the message (":12: " for text,
// ": face 4" / ": vertex 3" for binary), `what` a piece of the explanation.
struct BadFile {
  const char* file;
  const char* location;
  const char* what;
};

inline std::string BadFileTestName(const ::testing::TestParamInfo<BadFile>& p) {
  std::string n = p.param.file;
  for (char& c : n)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return n;
}

inline const BadFile kBadObjFiles[] = {
    BadFile{"nan_vertex.obj", ":3: ", "non-finite coordinate 'nan'"},
    BadFile{"inf_vertex.obj", ":4: ", "non-finite coordinate '-inf'"},
    BadFile{"index_out_of_range.obj", ":5: ", "face uses vertex 4"},
    BadFile{"index_zero.obj", ":4: ", "vertex index 0"},
    BadFile{"two_vertex_face.obj", ":5: ", "face has 2 corner(s)"},
    BadFile{"non_numeric.obj", ":2: ", "'zero' is not a number"},
    BadFile{"no_faces.obj", ": ", "no faces"},
    BadFile{"empty.obj", ": ", "file is empty"},
    BadFile{"binary_garbage.obj", ":1: ", "unknown OBJ statement"},
    BadFile{"non_utf8.obj", ":3: ", "'1?' is not a number"},
};

inline const BadFile kBadOffFiles[] = {
    BadFile{"bad_magic.off", ":1: ", "not an OFF file"},
    BadFile{"bad_counts.off", ":2: ", "bad counts line '3 one 0'"},
    BadFile{"too_few_vertices.off", ":7: ", "vertex 3 has 4 values"},
    BadFile{"too_few_faces.off", ":6: ", "end of file at face 1 of 2"},
    BadFile{"index_out_of_range.off", ":7: ", "face 1 uses vertex 3"},
    BadFile{"two_corner_face.off", ":7: ", "face 1 has 2 corner(s)"},
    BadFile{"nan_coordinate.off", ":4: ", "vertex 1 has a non-finite coordinate z = nan"},
    BadFile{"trailing_garbage.off", ":7: ", "after the last face"},
    BadFile{"no_faces.off", ":2: ", "0 faces"},
    BadFile{"huge_count.off", ":2: ", "4000000000 vertices, above the reader's budget"},
};

inline const BadFile kBadPlyFiles[] = {
    BadFile{"bad_magic.ply", ":1: ", "not a PLY file"},
    BadFile{"bad_format.ply", ":2: ", "unknown PLY format 'binary_middle_endian'"},
    BadFile{"missing_end_header.ply", ":9: ", "'end_header' missing"},
    BadFile{"unknown_property_type.ply", ":5: ", "unknown property type 'real'"},
    BadFile{"vertex_count_lies.ply", ":13: ", "vertex 3 has more values than the header"},
    BadFile{"face_index_out_of_range.ply", ":13: ", "face 0 uses vertex 3"},
    BadFile{"two_corner_face.ply", ":13: ", "face 0 has 2 corner(s)"},
    BadFile{"nan_coordinate.ply", ":11: ", "vertex 1 has a non-finite coordinate y = nan"},
    BadFile{"trailing_garbage.ply", ":14: ", "after the last element"},
    BadFile{"no_face_element.ply", ": ", "no 'face' element"},
    BadFile{"huge_count.ply", ":3: ", "4000000000 vertices, above the reader's budget"},
    BadFile{"count_exceeds_file.ply", ": vertex 3 of 50000000 (byte offset 36", "truncated"},
    BadFile{"binary_truncated.ply", ": face 5 of 6 (byte offset 181", "truncated"},
    BadFile{"binary_truncated_vertices.ply", ": vertex 5 of 8 (byte offset 60", "truncated"},
    BadFile{"binary_index_out_of_range.ply", ": face 4 ", "uses vertex 8"},
    BadFile{"binary_inf.ply", ": vertex 6 ", "non-finite coordinate x = inf"},
};

inline const BadFile kBadStlFiles[] = {
    BadFile{"binary_truncated.stl", ": binary STL header",
            "should be 84 + 50 x 12 = 684 bytes, but it is 664 bytes"},
    BadFile{"huge_count.stl", ": binary STL header",
            "declares 4000000000 facets, so the file should be 84 + 50 x 4000000000"},
    BadFile{"binary_nan.stl", ": facet 5 (byte offset 334)", "non-finite coordinate y = nan"},
    BadFile{"ascii_missing_endloop.stl", ":14: ", "expected 'endloop' after the third vertex"},
    BadFile{"nan_coordinate.stl", ":6: ", "facet 0 corner 2 has a non-finite coordinate"},
    BadFile{"ascii_no_endsolid.stl", ":16: ", "expected 'endsolid'"},
    BadFile{"too_short.stl", ": 14 bytes", "too short for a binary STL"},
};

}  // namespace st::test
