# The consumer side, rendering only: frame interpolation (no GL), the toon renderer (GL), the
# runtime-lines helpers and GPU posing (gpu_skinning.h, over st_anim's plain skinning
# records). No producer stage, except lines' feature size for the runtime
# ridge threshold of frames without a baked one (UniformRidgeT: the bake's own rule, so the
# two never drift); toon/surface_albedo.h (the albedo rule) is header-only.
add_library(st_render STATIC frame_state.cpp toon_renderer.cpp runtime_lines.cpp gpu_skinning.cpp)
target_link_libraries(st_render PUBLIC st_bake st_view st_gl st_image st_mesh st_lines st_anim)

# One stereo frame of a baked or enriched file, posed (render_frame.h): the renderer plus the
# glTF document's posing (st_gltf), in its own target so that st_render needs no glTF reader.
add_library(st_render_frame STATIC render_frame.cpp)
target_link_libraries(st_render_frame PUBLIC st_render st_gltf)

# `verify` (verify_baked.h, verify_poses.h): re-renders a bake with st_render and re-measures
# it with the producer stages it needs, in its own target so that a renderer-only consumer
# links none of them: gbuffer (the analysis G-buffer at the stored size), segment (the stored
# segmentation rule), toon (the evaluator's ratios), depth (both perceived-depth models of
# the GL renders). No curvature, light, shading or pipeline.
add_library(st_verify STATIC verify_baked.cpp verify_poses.cpp reanalyze_keyframe.cpp)
target_link_libraries(st_verify PUBLIC st_render st_gbuffer st_segment st_toon st_depth
                                        st_analysis_record)

# Guard (issue 18): the renderer's whole link closure holds no analysis stage; configuring
# fails when an edit makes st_render (not st_verify) pull one in.
function(st_link_closure target out)
  set(seen ${${out}})
  get_target_property(deps ${target} INTERFACE_LINK_LIBRARIES)
  foreach(d IN LISTS deps)
    if(TARGET ${d} AND NOT d IN_LIST seen AND d MATCHES "^st_")
      list(APPEND seen ${d})
      set(${out} ${seen})
      st_link_closure(${d} ${out})
      set(seen ${${out}})
    endif()
  endforeach()
  set(${out} ${seen} PARENT_SCOPE)
endfunction()
set(ST_RENDER_CLOSURE "")
st_link_closure(st_render ST_RENDER_CLOSURE)
foreach(stage st_gbuffer st_segment st_toon st_depth st_light st_shading st_pipeline st_verify)
  if(stage IN_LIST ST_RENDER_CLOSURE)
    message(FATAL_ERROR "st_render links ${stage} (through ${ST_RENDER_CLOSURE}): the renderer "
                        "links rendering only; put what needs ${stage} in st_verify")
  endif()
endforeach()
