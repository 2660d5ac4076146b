# A project whose build step bakes its assets with agmap:
#   cmake -S samples/cmake_project -B build-assets -DAGMAP_EXECUTABLE=$PWD/build/agmap
#   cmake --build build-assets
cmake_minimum_required(VERSION 3.20)
project(agmap_baked_assets NONE)

include(${CMAKE_CURRENT_LIST_DIR}/../../cmake/AgmapBake.cmake)

set(baked ${CMAKE_BINARY_DIR}/assets/duck_ag.glb)
agmap_bake(OUTPUT ${baked}
           INPUT ${CMAKE_CURRENT_LIST_DIR}/../duck/Duck.glb
           REPORT ${CMAKE_BINARY_DIR}/assets/duck_ag.json
           ARGS --source-vertex 0 --metric euclidean)
add_custom_target(baked_assets ALL DEPENDS ${baked})
