# One Catch2 executable per test file: tests/<stage>/<name>.cpp -> test_<stage>_<name>, linked
# against the library of its stage, so a stage's tests build without the stages after it.
find_package(Catch2 2 REQUIRED)
include(Catch)

add_library(agmap_catch_main OBJECT catch_main.cpp)
target_link_libraries(agmap_catch_main PUBLIC Catch2::Catch2)

file(GLOB support_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
add_library(agmap_test_support STATIC ${support_srcs})
target_include_directories(agmap_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(agmap_test_support PUBLIC agmap_geometry agmap_mesh CGAL::CGAL Catch2::Catch2 nlohmann_json::nlohmann_json)
target_compile_definitions(agmap_test_support PUBLIC
  AGMAP_SHARED_DIR="${AGMAP_SHARED_DIR}"
  AGMAP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  AGMAP_BINARY="$<TARGET_FILE:agmap>"
  AGMAP_TEST_OUTPUT_DIR="${PROJECT_BINARY_DIR}/test-output")

set(stage_libs io mesh geometry speed solver extract bake pipeline api)
file(GLOB_RECURSE test_srcs CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} */*.cpp)
foreach(src ${test_srcs})
  get_filename_component(stage ${src} DIRECTORY)
  if(stage STREQUAL "support" OR stage STREQUAL "fuzz")
    continue()
  endif()
  get_filename_component(name ${src} NAME_WE)
  set(target test_${stage}_${name})
  add_executable(${target} ${src} $<TARGET_OBJECTS:agmap_catch_main>)
  if(stage IN_LIST stage_libs)
    target_link_libraries(${target} PRIVATE agmap_${stage})
  else()
    # tests/tools: end-to-end tests of the binaries
    target_link_libraries(${target} PRIVATE agmap_pipeline)
    add_dependencies(${target} agmap)
  endif()
  target_link_libraries(${target} PRIVATE agmap_test_support Catch2::Catch2)
  # --warn NoTests: a ctest entry whose name matches no test case fails instead of passing
  # with "No tests ran" (a ';' in a TEST_CASE name split it into two such entries, and 15
  # test cases never ran under ctest before this was found).
  catch_discover_tests(${target} TEST_PREFIX "${stage}/${name}: " EXTRA_ARGS --warn NoTests
    PROPERTIES LABELS ${stage} WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
endforeach()

# The Blender addon in Debian's Blender, headless (scripts/install-deps installs it).
add_test(NAME "blender/addon: install, compute, compare with --dump-values"
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/blender/run_addon_test.sh $<TARGET_FILE:agmap> ${AGMAP_SHARED_DIR}/data)
set_tests_properties("blender/addon: install, compute, compare with --dump-values" PROPERTIES LABELS "blender;slow" TIMEOUT 600)
# The gallery script still bakes and renders (one asset, 48 px, 1 sample; the pictures in docs/gallery are made by hand).
add_test(NAME "blender/gallery: scripts/gallery renders one asset at low resolution"
  COMMAND ${PROJECT_SOURCE_DIR}/scripts/gallery --agmap $<TARGET_FILE:agmap> --data ${AGMAP_SHARED_DIR}/data
          --only spot-ridges --size 48 --samples 1 --out ${PROJECT_BINARY_DIR}/gallery-check)
set_tests_properties("blender/gallery: scripts/gallery renders one asset at low resolution" PROPERTIES LABELS "blender;slow" TIMEOUT 600)

# Tests that read images back link OpenImageIO themselves: agmap_bake only opens it at run time,
# as the agmap_oiio module (src/agmap/bake/texture_file_module.h).
foreach(target test_bake_texture_file test_tools_texture_cli)
  if(TARGET ${target})
    target_link_libraries(${target} PRIVATE PkgConfig::OIIO)
  endif()
endforeach()

# Tests that compare the library with the bench's kept experiments (tools/bench/*.h).
foreach(target test_solver_segment_update test_pipeline_curvature_minimiser
               test_solver_curvature_maps)
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/tools)
endforeach()

# The loaders' fuzz targets, replayed over their seeds and every crash found (tests/fuzz/).
add_subdirectory(fuzz)

# The Python module against the CLI, and the installed package (cmake --install, a consumer
# project, cpack -G DEB, dpkg -x), with Debian's pytest. Release build only: the module is not
# built with the sanitizers (an ASan library cannot load into python3), and the package tests
# install what the Release build made.
if(TARGET agmap_python)
  set(agmap_pytest_env "PYTHONPATH=${PROJECT_BINARY_DIR}/python" "AGMAP_BINARY=${PROJECT_BINARY_DIR}/agmap"
      "AGMAP_SHARED_DIR=${AGMAP_SHARED_DIR}" "AGMAP_SOURCE_DIR=${PROJECT_SOURCE_DIR}" "AGMAP_BUILD_DIR=${PROJECT_BINARY_DIR}")
  add_test(NAME "python/agmap: the module against the CLI's --dump-values"
    COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider --basetemp=${PROJECT_BINARY_DIR}/test-output/pytest-python
            ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties("python/agmap: the module against the CLI's --dump-values" PROPERTIES
    ENVIRONMENT "${agmap_pytest_env}" LABELS python TIMEOUT 600)
  add_test(NAME "package: cmake --install, a consumer project, cpack -G DEB, dpkg -x"
    COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider --basetemp=${PROJECT_BINARY_DIR}/test-output/pytest-package
            ${CMAKE_CURRENT_SOURCE_DIR}/package)
  set_tests_properties("package: cmake --install, a consumer project, cpack -G DEB, dpkg -x" PROPERTIES
    ENVIRONMENT "${agmap_pytest_env}" LABELS "package;slow" TIMEOUT 600)
endif()
