# The toon model (lib/toon): the evaluator against independent references (analytic sphere
# lighting, hand-counted ratios with offsets), and the CPU toon image against the GL render.
st_add_test(test_toon SOURCES test_toon_evaluator.cpp test_sphere_lighting.cpp
            LIBS st_toon st_light st_shading st_test_support)
# GL: the evaluator's toon image against the reference renderer's (OSMesa).
st_add_test(test_toon_gl SOURCES test_toon_gl.cpp
            LIBS st_toon st_render st_gbuffer st_segment st_bake st_curvature st_test_support)
