# Analytic and contract tests (fast) in test_curvature; the CGAL cross-check lives in exactly
# one translation unit of its own binary, test_curvature_cgal (CGAL costs ~15 s and ~1 GB to
# compile per file).
st_add_test(test_curvature SOURCES test_curvature.cpp test_subdivide_loop.cpp test_cli_curvature.cpp
  LIBS st_curvature)
find_package(CGAL REQUIRED)
st_add_test(test_curvature_cgal SOURCES test_curvature_cgal.cpp LIBS st_curvature CGAL::CGAL)
# Monge_via_jet_fitting's default SVD is Eigen's (CGAL_Eigen3_support adds the define).
target_compile_definitions(test_curvature_cgal PRIVATE CGAL_EIGEN3_ENABLED)
