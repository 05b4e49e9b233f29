# SPDX-License-Identifier: GPL-2.0-only
# Benchmark helper of bench/analysis/run.sh (not a test): bga_bench_gen generates large
# synthetic dumps, times the dump reader and the Delaunay construction (gen_dump.cpp).
# Added by the root CMakeLists.txt with the analysis tool (it links the library bga).
add_executable(bga_bench_gen ${CMAKE_CURRENT_SOURCE_DIR}/gen_dump.cpp)
target_link_libraries(bga_bench_gen PRIVATE bga)
# bga_cgal_floor (cgal_floor.cpp): memory bandwidth and CGAL's own Delaunay time on the
# benchmark's points, the floor the strain tool is measured against.
add_executable(bga_cgal_floor ${CMAKE_CURRENT_SOURCE_DIR}/cgal_floor.cpp)
target_link_libraries(bga_cgal_floor PRIVATE bga)
find_package(TBB QUIET)
if(TBB_FOUND)
  target_compile_definitions(bga_cgal_floor PRIVATE BGA_HAVE_TBB CGAL_LINKED_WITH_TBB NOMINMAX)
endif()
