# SPDX-License-Identifier: GPL-2.0-only
# bondgran-analyze: one static library `bga` built from the areas of analysis/src/
# (core io strain fractures faults output cli, each globbed: a new file in an area is
# picked up) and the front end src/cli/main.cpp. Headers are included by their path
# from src/ ("io/dump_reader.h"); which area may include which is checked by the test
# analysis.layering (cmake/check_layering.cmake, order in analysis/README.md).
set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)
find_package(CGAL 5.0 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(ZLIB REQUIRED)
find_package(Threads REQUIRED)

set(BGA_AREAS core io strain fractures faults events output cli)
set(BGA_LIB_SOURCES)
foreach(area ${BGA_AREAS})
  file(GLOB _sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/${area}/*.cpp)
  list(APPEND BGA_LIB_SOURCES ${_sources})
endforeach()
list(REMOVE_ITEM BGA_LIB_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/cli/main.cpp)
add_library(bga STATIC ${BGA_LIB_SOURCES})
target_include_directories(bga PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_features(bga PUBLIC cxx_std_17)
target_compile_definitions(bga PUBLIC
  BGA_PLOT_DIR="${CMAKE_CURRENT_SOURCE_DIR}/plot"
  BGA_VERSION="${PROJECT_VERSION}")
target_link_libraries(bga PUBLIC CGAL::CGAL Eigen3::Eigen ZLIB::ZLIB Threads::Threads)
# Intel TBB (Debian libtbb-dev): parallel CGAL Delaunay construction. Without it the
# tessellation is serial (same result).
find_package(TBB QUIET)
if(TBB_FOUND)
  message(STATUS "bondgran-analyze: TBB ${TBB_VERSION} found, parallel Delaunay")
  target_compile_definitions(bga PRIVATE BGA_HAVE_TBB CGAL_LINKED_WITH_TBB NOMINMAX)
  target_link_libraries(bga PUBLIC TBB::tbb TBB::tbbmalloc)
else()
  message(STATUS "bondgran-analyze: TBB not found (libtbb-dev), serial Delaunay")
endif()

add_executable(bondgran-analyze ${CMAKE_CURRENT_SOURCE_DIR}/src/cli/main.cpp)
target_link_libraries(bondgran-analyze PRIVATE bga)
set_target_properties(bondgran-analyze PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# Replay driver for the fuzz harness (plain main(), any compiler): runs the harness
# over files/directories given on the command line; used by a ctest on the seed corpus.
add_executable(bga_fuzz_replay ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/fuzz_dump_reader.cpp
                               ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/replay_main.cpp)
target_link_libraries(bga_fuzz_replay PRIVATE bga)

# libFuzzer build (needs clang with libclang-rt: Debian clang-14 + libclang-rt-14-dev).
# Off by default; the harness can also be built standalone, see analysis/README.md.
option(BGA_BUILD_FUZZ "Build the libFuzzer harness for the dump reader (needs clang)" OFF)
if(BGA_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()

if(BONDGRAN_BUILD_TESTS AND TARGET GTest::gtest_main)
  include(GoogleTest)
  find_program(BGA_LMP_EXECUTABLE NAMES lmp lmp_serial PATHS /usr/bin)
  set(BGA_TESTWORK ${CMAKE_CURRENT_BINARY_DIR}/testwork)
  file(GLOB BGA_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.cpp)
  foreach(src ${BGA_TEST_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    add_executable(bga_${name} ${src})
    target_link_libraries(bga_${name} PRIVATE bga GTest::gtest_main)
    target_include_directories(bga_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/tests)
    target_compile_definitions(bga_${name} PRIVATE
      BGA_EXE="$<TARGET_FILE:bondgran-analyze>"
      BGA_LMP="${BGA_LMP_EXECUTABLE}"
      BGA_TEST_SRC_DIR="${CMAKE_CURRENT_SOURCE_DIR}/tests"
      BGA_TESTWORK="${BGA_TESTWORK}/${name}")
    add_dependencies(bga_${name} bondgran-analyze)
    gtest_discover_tests(bga_${name} TEST_PREFIX "analysis." DISCOVERY_TIMEOUT 60
                         PROPERTIES LABELS analysis TIMEOUT 600)
  endforeach()
  add_test(NAME analysis.fuzz_replay_seed_corpus
           COMMAND bga_fuzz_replay ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus)
  set_tests_properties(analysis.fuzz_replay_seed_corpus PROPERTIES LABELS analysis)

  # Layering of analysis/src: an area includes only itself and the areas below it.
  add_test(NAME analysis.layering
           COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_CURRENT_SOURCE_DIR}/src
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/check_layering.cmake)
  set_tests_properties(analysis.layering PROPERTIES LABELS analysis)

  # Mutation fuzz of the real binary (dump reader, fracture-log reader, the three
  # commands): fixed seeds, bounded time; see fuzz/reliability_fuzz.cpp.
  add_executable(bga_reliability_fuzz ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/reliability_fuzz.cpp)
  target_link_libraries(bga_reliability_fuzz PRIVATE ZLIB::ZLIB)
  target_compile_features(bga_reliability_fuzz PRIVATE cxx_std_17)
  add_dependencies(bga_reliability_fuzz bondgran-analyze)
  add_test(NAME analysis.reliability_fuzz
           COMMAND bga_reliability_fuzz $<TARGET_FILE:bondgran-analyze> ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus
                   ${BGA_TESTWORK}/reliability_fuzz 40 150)
  set_tests_properties(analysis.reliability_fuzz PROPERTIES LABELS analysis TIMEOUT 400)

  # One Definition Rule check: LTO build of bondgran-analyze with -Werror=odr (GCC).
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_test(NAME analysis.odr_check
             COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DBIN=${CMAKE_BINARY_DIR}/odr-check -DJOBS=2
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/odr_check.cmake)
    set_tests_properties(analysis.odr_check PROPERTIES LABELS analysis TIMEOUT 1200 RUN_SERIAL TRUE)
  endif()
endif()
