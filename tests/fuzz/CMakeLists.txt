# The loaders' fuzz targets (issue 20): each fuzz_<name>.cpp defines LLVMFuzzerTestOneInput.
# - Normal builds (gcc; Release and ASan+UBSan in scripts/test): fuzz_replay_<name> runs it on
#   the seed corpus and every crash ever found (seeds/<name>/, crashes/<name>/), as a ctest test.
# - -DAGMAP_FUZZ=ON with clang 14: fuzz_<name> linked with libFuzzer, over the loader libraries
#   only (agmap_io, agmap_mesh) plus tinygltf and tinyobjloader compiled in from their headers
#   (the manifest target: pipeline/manifest.cpp and options.cpp, speed/speed.cpp, not the bake);
#   `cmake --build B --target fuzz` builds them and tests/fuzz/run runs each for a bounded time.
set(fuzz_targets gltf obj ply draco manifest)
if(AGMAP_FUZZ)
  add_library(agmap_fuzz_third_party OBJECT third_party.cpp)
  target_compile_options(agmap_fuzz_third_party PRIVATE -w)  # their code, their warnings
  target_link_libraries(agmap_fuzz_third_party PRIVATE TinyGLTF::TinyGLTF tinyobjloader::tinyobjloader nlohmann_json::nlohmann_json)
  add_custom_target(fuzz)
endif()
foreach(name ${fuzz_targets})
  if(AGMAP_FUZZ)
    set(target fuzz_${name})
    add_executable(${target} fuzz_${name}.cpp $<TARGET_OBJECTS:agmap_fuzz_third_party>)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
    add_dependencies(fuzz ${target})
  else()
    set(target fuzz_replay_${name})
    add_executable(${target} fuzz_${name}.cpp replay_main.cpp)
    add_test(NAME "fuzz/${name}: replay the seeds and every crash found"
             COMMAND ${target} ${CMAKE_CURRENT_SOURCE_DIR}/seeds/${name} ${CMAKE_CURRENT_SOURCE_DIR}/crashes/${name})
    set_tests_properties("fuzz/${name}: replay the seeds and every crash found" PROPERTIES LABELS fuzz)
  endif()
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  if(name STREQUAL "manifest" AND AGMAP_FUZZ)
    target_sources(${target} PRIVATE ${PROJECT_SOURCE_DIR}/src/agmap/pipeline/manifest.cpp
                   ${PROJECT_SOURCE_DIR}/src/agmap/pipeline/options.cpp ${PROJECT_SOURCE_DIR}/src/agmap/speed/speed.cpp)
    target_link_libraries(${target} PRIVATE agmap_io CGAL::CGAL)
  elseif(name STREQUAL "manifest")
    target_link_libraries(${target} PRIVATE agmap_pipeline)
  else()
    target_link_libraries(${target} PRIVATE agmap_io)
  endif()
  set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
endforeach()

if(NOT AGMAP_FUZZ)
  # Regenerates seeds/ from the shared assets and tests/io/broken_inputs.h (by hand, see the file).
  add_executable(fuzz_make_seeds EXCLUDE_FROM_ALL make_seeds.cpp)
  target_include_directories(fuzz_make_seeds PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(fuzz_make_seeds PRIVATE nlohmann_json::nlohmann_json)
  set_target_properties(fuzz_make_seeds PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
endif()
