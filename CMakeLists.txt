cmake_minimum_required(VERSION 3.20)
project(agmap VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(AGMAP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# The tests build by default only when agmap is the top project, not under add_subdirectory or
# FetchContent (CMake 3.21's PROJECT_IS_TOP_LEVEL, spelled out for 3.20).
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(agmap_top_level ON)
else()
  set(agmap_top_level OFF)
endif()
option(AGMAP_TESTS "Build the tests" ${agmap_top_level})
# libFuzzer targets of the loaders (tests/fuzz/CMakeLists.txt); needs clang (Debian's clang 14).
option(AGMAP_FUZZ "Build the loaders' libFuzzer targets (clang): -fsanitize=fuzzer,address,undefined" OFF)

add_compile_options(-Wall -Wextra)
if(AGMAP_SANITIZE)
  # -O1 -g1: fast enough to run every test, line numbers in reports, and a build that fits CI.
  add_compile_options(-O1 -g1 -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

if(AGMAP_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "AGMAP_FUZZ needs clang: -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  # Every library built here gets the fuzzer's coverage; only the loaders are built (target fuzz).
  add_compile_options(-O1 -g1 -fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(TinyGLTF REQUIRED)
find_package(tinyobjloader REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(TBB REQUIRED)
find_package(CGAL REQUIRED)
find_package(draco REQUIRED)
# Debian's OpenImageIO 2.4 CMake config names /usr/include/opencv4, which does not exist; pkg-config works.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)

# The CLI and the tests find the binaries and data through these.
set(AGMAP_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH "The shared/ folder with data and paper")

# One static library per pipeline stage; the link lines encode which stage may use which
# (solver never sees io, io never sees the solver).
function(agmap_stage name)
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/agmap/${name}/*.cpp)
  list(FILTER srcs EXCLUDE REGEX "_oiio\\.cpp$")  # the agmap_oiio module's, below
  if(srcs)
    add_library(agmap_${name} STATIC ${srcs})
    set(vis PUBLIC)
  else()
    add_library(agmap_${name} INTERFACE)
    set(vis INTERFACE)
  endif()
  target_include_directories(agmap_${name} ${vis} ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(agmap_${name} ${vis} ${ARGN})
endfunction()

configure_file(src/agmap/version.h.in ${PROJECT_BINARY_DIR}/generated/agmap/version.h @ONLY)
# The build's identity (commit, dirty flag; a source hash without git), refreshed on every build.
add_custom_target(agmap_build_id
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${PROJECT_BINARY_DIR}/generated/agmap/build_id.h
          -P ${PROJECT_SOURCE_DIR}/cmake/build_id.cmake
  BYPRODUCTS ${PROJECT_BINARY_DIR}/generated/agmap/build_id.h
  COMMENT "agmap build identity")
agmap_stage(mesh Eigen3::Eigen TBB::tbb)
target_include_directories(agmap_mesh PUBLIC ${PROJECT_BINARY_DIR}/generated)
agmap_stage(io agmap_mesh TinyGLTF::TinyGLTF tinyobjloader::tinyobjloader nlohmann_json::nlohmann_json draco::draco)
agmap_stage(geometry agmap_mesh CGAL::CGAL)
# CGAL's point set processing takes its Parallel_tag paths (TBB) only with this defined; it stays
# on the one TU that uses them (geometry/point_normals.cpp).
set_source_files_properties(src/agmap/geometry/point_normals.cpp PROPERTIES COMPILE_DEFINITIONS CGAL_LINKED_WITH_TBB)
agmap_stage(speed agmap_geometry)
agmap_stage(solver agmap_speed agmap_mesh)
agmap_stage(extract agmap_solver agmap_geometry)
agmap_stage(bake agmap_mesh CGAL::CGAL ${CMAKE_DL_LIBS})
# OpenImageIO lives in a module of its own, which agmap_bake opens with dlopen on the first image
# written (bake/texture_file_module.h): linked in, its ~250 libraries took 0.35-0.47 s of every
# start-up. The build tree's path is compiled in; an install puts the module in lib/agmap/.
add_library(agmap_oiio MODULE src/agmap/bake/texture_file_oiio.cpp)
target_include_directories(agmap_oiio PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(agmap_oiio PRIVATE PkgConfig::OIIO)
set_target_properties(agmap_oiio PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR} CXX_VISIBILITY_PRESET hidden)
target_compile_definitions(agmap_bake PRIVATE AGMAP_OIIO_MODULE_PATH="$<TARGET_FILE:agmap_oiio>")
add_dependencies(agmap_bake agmap_oiio)
agmap_stage(pipeline agmap_io agmap_extract agmap_bake nlohmann_json::nlohmann_json)
add_dependencies(agmap_pipeline agmap_build_id)

add_executable(agmap tools/agmap/main.cpp)
target_link_libraries(agmap PRIVATE agmap_pipeline CLI11::CLI11)
set_target_properties(agmap PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# The library, Python module, install rules and .deb (issue 18).
include(${PROJECT_SOURCE_DIR}/cmake/AgmapLibrary.cmake)

file(GLOB bench_srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tools/bench/*.cpp)
if(bench_srcs)
  add_executable(bench ${bench_srcs})
  target_link_libraries(bench PRIVATE agmap_pipeline CLI11::CLI11)
  target_compile_definitions(bench PRIVATE AGMAP_DEFAULT_DATA="${AGMAP_SHARED_DIR}/data")
  set_target_properties(bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
endif()

if(AGMAP_SANITIZE)
  # CGAL 5.5's Heat_method_3 reads a bool member before it is ever set (Surface_mesh_geodesic_distances_3,
  # update_kronecker_delta): not ours to fix, so UBSan's bool check is off for that one file.
  set_source_files_properties(src/agmap/geometry/reference_geodesic.cpp PROPERTIES COMPILE_OPTIONS -fno-sanitize=bool)
endif()

if(AGMAP_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(AGMAP_FUZZ AND NOT AGMAP_TESTS)
  add_subdirectory(tests/fuzz)
endif()
