# The toon model (lib/toon): the evaluator against references computed by hand (a quad with a
# linear offset field, the in-range convention, lib/depth's feature pixels), and the CPU toon
# image against the GL render (OSMesa, the reference renderer).
st_add_test(test_toon SOURCES test_toon_evaluator.cpp LIBS st_toon st_test_support)
st_add_test(test_toon_gl SOURCES test_toon_gl.cpp
            LIBS st_toon st_render st_gbuffer st_bake st_curvature st_test_support)
