# SPDX-License-Identifier: GPL-2.0-only
# libFuzzer target for the dump reader. Needs clang (Debian: clang-14, libclang-rt-14-dev).
# Either configure the whole tree with CMAKE_CXX_COMPILER=clang++ and -DBGA_BUILD_FUZZ=ON,
# or build standalone:  cmake -S analysis/fuzz -B build-fuzz -DCMAKE_CXX_COMPILER=clang++-14
if(NOT CMAKE_PROJECT_NAME OR CMAKE_CURRENT_SOURCE_DIR STREQUAL CMAKE_SOURCE_DIR)
  cmake_minimum_required(VERSION 3.16)
  project(bga_fuzz LANGUAGES CXX)
  set(CMAKE_CXX_STANDARD 17)
  find_package(ZLIB REQUIRED)
  set(_bga_src ${CMAKE_CURRENT_SOURCE_DIR}/../src)
  # the dump reader alone: io/ (and the headers of core/)
  add_library(bga_reader_fuzz STATIC ${_bga_src}/io/dump_reader.cpp ${_bga_src}/io/dump_source.cpp
                                     ${_bga_src}/io/byte_source.cpp ${_bga_src}/io/frame.cpp)
  target_include_directories(bga_reader_fuzz PUBLIC ${_bga_src})
  target_link_libraries(bga_reader_fuzz PUBLIC ZLIB::ZLIB)
  target_compile_options(bga_reader_fuzz PUBLIC -g -O1 -fsanitize=fuzzer-no-link,address,undefined)
  set(_bga_fuzz_link bga_reader_fuzz)
else()
  set(_bga_fuzz_link bga)
endif()
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "BGA fuzz harness needs clang (libFuzzer); compiler is ${CMAKE_CXX_COMPILER_ID}")
endif()
add_executable(fuzz_dump_reader ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_dump_reader.cpp)
target_compile_options(fuzz_dump_reader PRIVATE -g -O1 -fsanitize=fuzzer,address,undefined)
target_link_options(fuzz_dump_reader PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(fuzz_dump_reader PRIVATE ${_bga_fuzz_link})
