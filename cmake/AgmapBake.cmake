# agmap_bake(): bake an asset with agmap as a build step.
#
#   include(/path/to/agmap/cmake/AgmapBake.cmake)
#   agmap_bake(OUTPUT ${CMAKE_BINARY_DIR}/assets/duck.glb
#              INPUT  ${CMAKE_SOURCE_DIR}/assets/duck.glb
#              ARGS   --source-vertex 0 --metric curvature --isocontours 8
#              DEPENDS ${CMAKE_SOURCE_DIR}/assets/duck.bin)   # files the input refers to
#   add_custom_target(baked_assets ALL DEPENDS ${CMAKE_BINARY_DIR}/assets/duck.glb)
#
# The rule reruns when the input, a DEPENDS file or the agmap binary changes. The agmap binary
# is AGMAP_EXECUTABLE (a cache variable: found on PATH, or set it), or the `agmap` target when
# this file is used inside agmap's own build.
if(NOT AGMAP_EXECUTABLE)
  if(TARGET agmap)
    set(AGMAP_EXECUTABLE "$<TARGET_FILE:agmap>")
    set(_agmap_depends agmap)
  else()
    find_program(AGMAP_EXECUTABLE agmap DOC "The agmap binary")
  endif()
endif()

function(agmap_bake)
  cmake_parse_arguments(AB "" "OUTPUT;INPUT;REPORT" "ARGS;DEPENDS" ${ARGN})
  if(NOT AB_OUTPUT OR NOT AB_INPUT)
    message(FATAL_ERROR "agmap_bake: OUTPUT and INPUT are required")
  endif()
  if(NOT AGMAP_EXECUTABLE)
    message(FATAL_ERROR "agmap_bake: no agmap binary: set AGMAP_EXECUTABLE")
  endif()
  get_filename_component(input "${AB_INPUT}" ABSOLUTE)
  get_filename_component(output "${AB_OUTPUT}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_BINARY_DIR}")
  get_filename_component(output_dir "${output}" DIRECTORY)
  set(outputs "${output}")
  set(report_args)
  if(AB_REPORT)
    get_filename_component(report "${AB_REPORT}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_BINARY_DIR}")
    list(APPEND outputs "${report}")
    set(report_args --report "${report}")
  endif()
  set(binary_dep "${AGMAP_EXECUTABLE}")
  if(_agmap_depends)
    set(binary_dep ${_agmap_depends})
  endif()
  add_custom_command(
    OUTPUT ${outputs}
    COMMAND ${CMAKE_COMMAND} -E make_directory "${output_dir}"
    COMMAND "${AGMAP_EXECUTABLE}" bake "${input}" -o "${output}" ${report_args} ${AB_ARGS} --quiet
    DEPENDS "${input}" ${AB_DEPENDS} ${binary_dep}
    COMMENT "agmap: baking ${AB_INPUT}"
    VERBATIM)
endfunction()
