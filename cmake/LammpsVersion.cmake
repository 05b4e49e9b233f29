# BONDGRAN: the LAMMPS version number (yyyymmdd) of a LAMMPS src/ tree, parsed from
# its version.h ("#define LAMMPS_VERSION "4 Feb 2025"" -> 20250204). The one parser
# of the version for the build (root CMakeLists.txt, which passes it to the sources
# as LAMMPS_VERSION_NUMBER) and for scripts/setup.sh:
#   include(cmake/LammpsVersion.cmake)
#   lammps_version_number(<src dir> <output variable>)     # "" when unreadable
#   cmake -D LAMMPS_SOURCE_DIR=<src dir> -P cmake/LammpsVersion.cmake   # prints it
# (In-tree builds, where LAMMPS's own build runs, take it from bondgran_version.h.)
# SPDX-License-Identifier: GPL-2.0-only

function(lammps_version_number dir out)
  set(${out} "" PARENT_SCOPE)
  if(NOT EXISTS "${dir}/version.h")
    return()
  endif()
  file(STRINGS "${dir}/version.h" _line REGEX "^#define LAMMPS_VERSION ")
  if(NOT _line MATCHES "\"([0-9]+) ([A-Za-z]+) ([0-9]+)\"")
    return()
  endif()
  set(_day "${CMAKE_MATCH_1}")
  set(_year "${CMAKE_MATCH_3}")
  set(_months Jan Feb Mar Apr May Jun Jul Aug Sep Oct Nov Dec)
  list(FIND _months "${CMAKE_MATCH_2}" _month)
  if(_month LESS 0)
    return()
  endif()
  math(EXPR _month "${_month} + 1")
  if(_month LESS 10)
    set(_month "0${_month}")
  endif()
  if(_day LESS 10)
    set(_day "0${_day}")
  endif()
  set(${out} "${_year}${_month}${_day}" PARENT_SCOPE)
endfunction()

# script mode: print the number (exit status 1 if there is none)
if(CMAKE_SCRIPT_MODE_FILE STREQUAL CMAKE_CURRENT_LIST_FILE)
  lammps_version_number("${LAMMPS_SOURCE_DIR}" _number)
  if(NOT _number)
    message(FATAL_ERROR "no LAMMPS_VERSION in ${LAMMPS_SOURCE_DIR}/version.h")
  endif()
  execute_process(COMMAND ${CMAKE_COMMAND} -E echo "${_number}")
endif()
