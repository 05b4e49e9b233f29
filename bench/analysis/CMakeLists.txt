# SPDX-License-Identifier: GPL-2.0-only
# Benchmark helper of bench/analysis/run.sh (not a test): bga_bench_gen generates large
# synthetic dumps, times the dump reader and the Delaunay construction (gen_dump.cpp).
# Added by the root CMakeLists.txt with the analysis tool (it links the library bga).
add_executable(bga_bench_gen ${CMAKE_CURRENT_SOURCE_DIR}/gen_dump.cpp)
target_link_libraries(bga_bench_gen PRIVATE bga)
