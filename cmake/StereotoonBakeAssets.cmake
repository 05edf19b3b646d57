# stereotoon_bake_assets(TARGET name OUTPUT_DIR dir SOURCES mesh... [VIEWS views.json]
#                        [DRC] [OPTIONS extra bake options...])
#
# Adds one custom command per mesh: `stereotoon bake MESH -o OUTPUT_DIR/<stem>.glb`, with a
# depfile written by the tool (every file it read, the views file and the tool itself), so
# Ninja and Makefiles rebuild exactly the assets whose inputs changed. A target `name`
# (part of ALL) depends on every output. With DRC, a `<stem>.drc` is written as well.
# docs/pipeline.md has an example; byte-identical outputs make these steps cacheable.
function(stereotoon_bake_assets)
  cmake_parse_arguments(ARG "DRC" "TARGET;OUTPUT_DIR;VIEWS" "SOURCES;OPTIONS" ${ARGN})
  if(NOT ARG_TARGET OR NOT ARG_OUTPUT_DIR OR NOT ARG_SOURCES)
    message(FATAL_ERROR "stereotoon_bake_assets: TARGET, OUTPUT_DIR and SOURCES are required")
  endif()
  if(NOT TARGET stereotoon::stereotoon)
    message(FATAL_ERROR "stereotoon_bake_assets: run find_package(stereotoon) first")
  endif()
  set(outputs)
  set(views_args)
  set(views_dep)
  if(ARG_VIEWS)
    get_filename_component(views_abs "${ARG_VIEWS}" ABSOLUTE)
    set(views_args --views "${views_abs}")
    set(views_dep "${views_abs}")
  endif()
  file(MAKE_DIRECTORY "${ARG_OUTPUT_DIR}")
  foreach(src IN LISTS ARG_SOURCES)
    get_filename_component(abs "${src}" ABSOLUTE)
    get_filename_component(stem "${src}" NAME_WE)
    set(out "${ARG_OUTPUT_DIR}/${stem}.glb")
    set(byproducts)
    set(drc_args)
    if(ARG_DRC)
      set(drc_args --drc "${ARG_OUTPUT_DIR}/${stem}.drc")
      set(byproducts BYPRODUCTS "${ARG_OUTPUT_DIR}/${stem}.drc")
    endif()
    add_custom_command(
      OUTPUT "${out}"
      ${byproducts}
      COMMAND stereotoon::stereotoon bake "${abs}" -o "${out}" ${drc_args} ${views_args}
              --depfile "${out}.d" -q ${ARG_OPTIONS}
      DEPENDS "${abs}" ${views_dep} stereotoon::stereotoon
      DEPFILE "${out}.d"
      COMMENT "stereotoon: baking ${stem}"
      VERBATIM)
    list(APPEND outputs "${out}")
  endforeach()
  add_custom_target(${ARG_TARGET} ALL DEPENDS ${outputs})
endfunction()
