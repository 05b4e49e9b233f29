# BONDGRAN: bonded-granular rock mechanics for LAMMPS
# SPDX-License-Identifier: GPL-2.0-only
cmake_minimum_required(VERSION 3.16)
project(bondgran LANGUAGES C CXX VERSION 0.1.0)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O2 -g -DNDEBUG")
add_compile_options(-Wall -Wextra)

option(BONDGRAN_BUILD_TESTS "Build the tests" ON)
option(BONDGRAN_BUILD_LAMMPS_STYLES "Build the LAMMPS styles (needs LAMMPS)" ON)
option(BONDGRAN_BUILD_ANALYSIS "Build bondgran-analyze (needs CGAL, Eigen)" ON)

enable_testing()

if(BONDGRAN_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()

# ---------------------------------------------------------------- LAMMPS styles
if(BONDGRAN_BUILD_LAMMPS_STYLES)
  find_package(MPI REQUIRED COMPONENTS C CXX)
  find_package(LAMMPS)    # not required for a plugin-only build (see BONDGRAN_PLUGIN)
  set(LAMMPS_SOURCE_DIR "" CACHE PATH "LAMMPS src/ tree with the headers liblammps-dev lacks")
  if(NOT LAMMPS_SOURCE_DIR OR NOT EXISTS "${LAMMPS_SOURCE_DIR}/fix_neigh_history.h")
    message(FATAL_ERROR "LAMMPS_SOURCE_DIR='${LAMMPS_SOURCE_DIR}' is not a LAMMPS src/ tree "
      "(no fix_neigh_history.h). Run scripts/setup.sh, which prints the directory to use.")
  endif()
  # LAMMPS_VERSION_NUMBER (yyyymmdd) from version.h, passed to the sources
  include(${CMAKE_SOURCE_DIR}/cmake/LammpsVersion.cmake)
  lammps_version_number("${LAMMPS_SOURCE_DIR}" LAMMPS_VERSION_NUMBER)
  if(NOT LAMMPS_VERSION_NUMBER)
    message(FATAL_ERROR "Cannot read LAMMPS_VERSION from ${LAMMPS_SOURCE_DIR}/version.h")
  endif()
  message(STATUS "LAMMPS headers: ${LAMMPS_SOURCE_DIR} (version ${LAMMPS_VERSION_NUMBER}); library ${LAMMPS_VERSION}")
  # bondgranplugin.so for a LAMMPS built with the PLUGIN package (doc/modern_lammps.md)
  if(EXISTS "${LAMMPS_SOURCE_DIR}/lammpsplugin.h")
    set(_plugin_default ON)
  else()
    set(_plugin_default OFF)
  endif()
  option(BONDGRAN_PLUGIN "Build bondgranplugin.so (default: when the headers have lammpsplugin.h)"
    ${_plugin_default})
  set(LAMMPS_SIZES SMALLBIG CACHE STRING "Integer sizes LAMMPS was built with (SMALLBIG, BIGBIG)")
  # lmp_bondgran needs the installed library of the headers' version; a plugin only the headers
  set(BONDGRAN_PLUGIN_ONLY OFF)
  if(NOT LAMMPS_FOUND OR (LAMMPS_VERSION AND NOT LAMMPS_VERSION STREQUAL LAMMPS_VERSION_NUMBER))
    if(BONDGRAN_PLUGIN)
      message(STATUS "No installed LAMMPS library of version ${LAMMPS_VERSION_NUMBER}: "
        "building only bondgranplugin.so")
      set(BONDGRAN_PLUGIN_ONLY ON)
    elseif(NOT LAMMPS_FOUND)
      message(FATAL_ERROR "No installed LAMMPS library (liblammps-dev) found")
    else()
      message(FATAL_ERROR "Installed LAMMPS library is ${LAMMPS_VERSION} but the headers in "
        "${LAMMPS_SOURCE_DIR} are ${LAMMPS_VERSION_NUMBER}: they must match.")
    endif()
  endif()

  # the styles, compiled once for libbondgran.so and bondgranplugin.so
  file(GLOB BONDGRAN_STYLE_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/BONDGRAN/*.cpp)
  add_library(bondgran_styles OBJECT ${BONDGRAN_STYLE_SOURCES})
  target_include_directories(bondgran_styles BEFORE PUBLIC ${LAMMPS_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/src/BONDGRAN)
  target_compile_definitions(bondgran_styles PUBLIC OMPI_SKIP_MPICXX LAMMPS_${LAMMPS_SIZES}
    LAMMPS_VERSION_NUMBER=${LAMMPS_VERSION_NUMBER})
  target_link_libraries(bondgran_styles PUBLIC MPI::MPI_CXX)
  # off by default, so the binary runs on any x86-64; with AVX2/FMA (-march=x86-64-v3)
  # the pair loop needs fewer instructions (bench/pair/README.md)
  option(BONDGRAN_NATIVE "Compile the styles for this machine's CPU (-march=native)" OFF)
  if(BONDGRAN_NATIVE)
    target_compile_options(bondgran_styles PRIVATE -march=native)
  elseif(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # no fused multiply-adds: the pair loop's x86-64-v3 and -v4 versions (chosen
    # at load time on CPUs with AVX2 or AVX-512, pair_bondgran.h) give the
    # generic one's bits
    target_compile_options(bondgran_styles PRIVATE -ffp-contract=off)
    target_compile_definitions(bondgran_styles PRIVATE BONDGRAN_NO_FP_CONTRACT)
  endif()
  # the pair loop's square root needs no errno (its argument is never negative:
  # without the flag every sqrt carries a test and a call to the library's), and
  # the library's own inline functions cannot be interposed (bench/pair/README.md)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(bondgran_styles PRIVATE -fno-math-errno -fno-semantic-interposition)
  endif()
  # the pair loop at -O3 whatever the build type (the same results: no
  # reassociation; fewer instructions, bench/results/pair_issue20.md)
  set_source_files_properties(${CMAKE_SOURCE_DIR}/src/BONDGRAN/pair_bondgran.cpp PROPERTIES
    COMPILE_OPTIONS "-O3")

  if(BONDGRAN_PLUGIN)
    add_library(bondgranplugin MODULE src/plugin/bondgranplugin.cpp)
    target_link_libraries(bondgranplugin PRIVATE bondgran_styles)
    set_target_properties(bondgranplugin PROPERTIES PREFIX "" SUFFIX ".so"
      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
  endif()
endif()

if(BONDGRAN_BUILD_LAMMPS_STYLES AND NOT BONDGRAN_PLUGIN_ONLY)
  add_library(bondgran SHARED src/bondgran_register.cpp)
  target_link_libraries(bondgran PUBLIC bondgran_styles)
  target_include_directories(bondgran BEFORE PUBLIC ${LAMMPS_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/src/BONDGRAN)
  target_compile_definitions(bondgran PUBLIC OMPI_SKIP_MPICXX LAMMPS_VERSION_NUMBER=${LAMMPS_VERSION_NUMBER})
  target_link_libraries(bondgran PUBLIC LAMMPS::lammps MPI::MPI_CXX)
  set_target_properties(bondgran PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

  add_executable(lmp_bondgran src/main.cpp)
  target_link_libraries(lmp_bondgran PRIVATE bondgran)
  set_target_properties(lmp_bondgran PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}
    BUILD_RPATH ${CMAKE_BINARY_DIR})
endif()

# -------------------------------------------------------------- analysis tool
if(BONDGRAN_BUILD_ANALYSIS AND EXISTS ${CMAKE_SOURCE_DIR}/analysis/CMakeLists.txt)
  add_subdirectory(analysis)
  add_subdirectory(bench/analysis)  # bga_bench_gen, the benchmark's dump generator
endif()

# ---------------------------------------------------------------------- tests
if(BONDGRAN_BUILD_TESTS)
  add_subdirectory(tests)
endif()
