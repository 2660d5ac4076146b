# A program that calls agmap as a library, built against an installed agmap (cmake --install, or
# the .deb):
#   cmake -S samples/library_project -B build-consumer -DCMAKE_PREFIX_PATH=/where/agmap/is
#   cmake --build build-consumer
#   build-consumer/agmap_distance mesh.obj 0 > u.txt
# find_package also brings agmap_bake() (AgmapBake.cmake) with the installed binary.
cmake_minimum_required(VERSION 3.20)
project(agmap_library_consumer CXX)
set(CMAKE_CXX_STANDARD 17)

find_package(agmap 0.1 CONFIG REQUIRED)

add_executable(agmap_distance main.cpp)
target_link_libraries(agmap_distance PRIVATE agmap::agmap)

set(baked ${CMAKE_BINARY_DIR}/assets/duck_ag.glb)
agmap_bake(OUTPUT ${baked} INPUT ${CMAKE_CURRENT_LIST_DIR}/../duck/Duck.glb
           ARGS --source-vertex 0 --metric euclidean)
add_custom_target(baked_assets ALL DEPENDS ${baked})
