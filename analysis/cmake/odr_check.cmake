# SPDX-License-Identifier: GPL-2.0-only
# ctest analysis.odr_check: builds bondgran-analyze (every object of the bga library is
# linked into it) in a separate tree with link-time optimisation, where GCC compares the
# definitions of each type across translation units: -Werror=odr turns a One Definition
# Rule violation (two different types with one name, as once two bga::StrainField) into a
# build failure. -O0 keeps it cheap; the tree is reused, so later runs only rebuild what
# changed.  cmake -DSRC=<source root> -DBIN=<build dir> [-DJOBS=2] -P odr_check.cmake
if(NOT SRC OR NOT BIN)
  message(FATAL_ERROR "usage: cmake -DSRC=<root> -DBIN=<dir> -P odr_check.cmake")
endif()
if(NOT JOBS)
  set(JOBS 2)
endif()
set(flags "-O0 -flto=${JOBS} -Wodr -Werror=odr -Werror=lto-type-mismatch")
execute_process(
  COMMAND ${CMAKE_COMMAND} -S ${SRC} -B ${BIN} -DCMAKE_BUILD_TYPE=
          -DBONDGRAN_BUILD_LAMMPS_STYLES=OFF -DBONDGRAN_BUILD_TESTS=OFF
          "-DCMAKE_CXX_FLAGS=${flags}" "-DCMAKE_EXE_LINKER_FLAGS=${flags}"
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc)
  message(FATAL_ERROR "odr_check: configure failed:\n${out}\n${err}")
endif()
execute_process(
  COMMAND ${CMAKE_COMMAND} --build ${BIN} --target bondgran-analyze -j ${JOBS}
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc)
  message(FATAL_ERROR "odr_check: LTO build with -Werror=odr failed (One Definition Rule "
                      "violation?):\n${out}\n${err}")
endif()
message(STATUS "odr_check: bondgran-analyze links under -flto -Werror=odr")
