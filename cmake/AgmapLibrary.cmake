# agmap as a library (issue 18): libagmap (<agmap/agmap.h>, agmap::agmap once installed), the
# Python module `agmap`, the install rules with a CMake package config, and the .deb (cpack -G DEB).
# Included once from the top CMakeLists.txt, after the stage libraries and the agmap binary.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# One shared library made of src/agmap/api and the stages below pipeline; its link exports only
# the public API (--exclude-libs keeps the stages' symbols inside), so consumers need Eigen alone.
# The stages go into a shared object and so are position independent; -fno-semantic-interposition
# keeps GCC inlining their calls within a file as it does without -fPIC.
foreach(stage mesh geometry speed solver extract)
  set_target_properties(agmap_${stage} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_compile_options(agmap_${stage} PRIVATE -fno-semantic-interposition)
endforeach()
file(GLOB agmap_api_srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/agmap/api/*.cpp)
add_library(agmap_api SHARED ${agmap_api_srcs})
target_include_directories(agmap_api PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>
                                            $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(agmap_api PUBLIC Eigen3::Eigen PRIVATE agmap_extract agmap_solver agmap_speed agmap_geometry agmap_mesh)
target_link_options(agmap_api PRIVATE -Wl,--exclude-libs,ALL)
set_target_properties(agmap_api PROPERTIES OUTPUT_NAME agmap EXPORT_NAME agmap VERSION ${PROJECT_VERSION}
                      CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
                      SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
                      LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)

# The Python module, with Debian's pybind11 and Debian's python3 (a python3 earlier on PATH, such
# as a pyenv shim, would build for an interpreter the .deb does not depend on). Not in the
# sanitizer or fuzz builds: an ASan library cannot be loaded into an uninstrumented python3.
option(AGMAP_PYTHON "Build the Python module agmap" ON)
set(AGMAP_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE STRING "Where the Python module is installed, under the prefix")
if(AGMAP_PYTHON AND NOT AGMAP_SANITIZE AND NOT AGMAP_FUZZ)
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 CONFIG REQUIRED)
  # NO_EXTRAS: without pybind11's -flto (one file gains nothing, and GCC warns about serial LTRANS).
  pybind11_add_module(agmap_python MODULE NO_EXTRAS ${PROJECT_SOURCE_DIR}/python/agmap_module.cpp)
  target_link_libraries(agmap_python PRIVATE agmap_api)
  file(RELATIVE_PATH agmap_python_to_lib /${AGMAP_PYTHON_INSTALL_DIR} /${CMAKE_INSTALL_LIBDIR})
  set_target_properties(agmap_python PROPERTIES OUTPUT_NAME agmap LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python
                        CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
                        INSTALL_RPATH "$ORIGIN/${agmap_python_to_lib}")
  install(TARGETS agmap_python LIBRARY DESTINATION ${AGMAP_PYTHON_INSTALL_DIR})
endif()

# cmake --install BUILD --prefix P: the binary, the library, its header and the package config
# (find_package(agmap CONFIG REQUIRED) -> agmap::agmap, agmap_bake(), AGMAP_EXECUTABLE).
# Installing and packaging never build: `cmake --build` first (cpack would otherwise rebuild the
# whole tree, tests included, from inside the package test).
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY ON)
set(agmap_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/agmap)
install(TARGETS agmap RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The OpenImageIO module agmap dlopens for textures, where bake/texture_file.cpp looks for it
# (<prefix>/lib/agmap/ beside <prefix>/bin/agmap: "lib" whatever CMAKE_INSTALL_LIBDIR is).
if(TARGET agmap_oiio)
  install(TARGETS agmap_oiio LIBRARY DESTINATION lib/agmap)
endif()
install(TARGETS agmap_api EXPORT agmapTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(FILES ${PROJECT_SOURCE_DIR}/src/agmap/agmap.h ${PROJECT_SOURCE_DIR}/src/agmap/error.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/agmap)
install(EXPORT agmapTargets NAMESPACE agmap:: DESTINATION ${agmap_cmake_dir})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/agmapConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/agmapConfig.cmake INSTALL_DESTINATION ${agmap_cmake_dir}
                              PATH_VARS CMAKE_INSTALL_BINDIR)
# 0.x: a minor release may change the API.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/agmapConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/agmapConfig.cmake ${PROJECT_BINARY_DIR}/agmapConfigVersion.cmake
              ${PROJECT_SOURCE_DIR}/cmake/AgmapBake.cmake DESTINATION ${agmap_cmake_dir})
install(FILES ${PROJECT_SOURCE_DIR}/LICENSE DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/agmap RENAME copyright)

# cpack -G DEB in the build folder (only when agmap is the top project: a parent packages itself): agmap_<version>_amd64.deb. The shared-library Depends come
# from dpkg-shlibdeps (Debian's package names for every library an installed ELF file needs); the
# Python module adds python3 of the version it was built for and numpy; the header wants Eigen.
if(NOT agmap_top_level)
  return()
endif()
set(CPACK_PACKAGE_NAME agmap)
set(CPACK_PACKAGE_VENDOR agmap)
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Anisotropic geodesic maps for 3D asset pipelines (CLI, C++ library, Python module)")
set(CPACK_PACKAGE_CONTACT "agmap developers <agmap@localhost>")
set(CPACK_RESOURCE_FILE_LICENSE ${PROJECT_SOURCE_DIR}/LICENSE)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_GENERATE_SHLIBS ON)
set(agmap_deb_depends)
if(TARGET agmap_python)
  math(EXPR agmap_python_next "${Python_VERSION_MINOR} + 1")
  set(agmap_deb_depends "python3 (>= ${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}~), python3 (<< ${Python_VERSION_MAJOR}.${agmap_python_next}), python3-numpy")
endif()
set(CPACK_DEBIAN_PACKAGE_DEPENDS "${agmap_deb_depends}")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "libeigen3-dev, cmake")
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION "${CPACK_PACKAGE_DESCRIPTION_SUMMARY}
 agmap computes anisotropic geodesic maps (the triangulation-invariant ordered
 upwind method) on glTF, OBJ and PLY assets and extracts curves from them.
 This package holds the agmap command, libagmap with <agmap/agmap.h> and its
 CMake package (find_package(agmap)), and the Python module agmap.")
set(CPACK_GENERATOR DEB)
include(CPack)
