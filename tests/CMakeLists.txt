# BONDGRAN tests
find_program(SYSTEM_PYTHON /usr/bin/python3 NO_DEFAULT_PATH)
if(NOT SYSTEM_PYTHON)
  set(SYSTEM_PYTHON /usr/bin/python3)
endif()

# law unit tests: plain C++, no LAMMPS
add_executable(test_law unit/test_law.cpp)
target_include_directories(test_law PRIVATE ${CMAKE_SOURCE_DIR}/src/BONDGRAN)
target_link_libraries(test_law PRIVATE GTest::gtest GTest::gtest_main)
add_test(NAME law COMMAND test_law)
add_executable(test_wall_law unit/test_wall_law.cpp)
target_include_directories(test_wall_law PRIVATE ${CMAKE_SOURCE_DIR}/src/BONDGRAN)
target_link_libraries(test_wall_law PRIVATE GTest::gtest GTest::gtest_main)
add_test(NAME wall_law COMMAND test_wall_law)
add_executable(test_ae unit/test_ae.cpp)
target_include_directories(test_ae PRIVATE ${CMAKE_SOURCE_DIR}/src/BONDGRAN)
target_link_libraries(test_ae PRIVATE GTest::gtest GTest::gtest_main)
add_test(NAME ae COMMAND test_ae)

if(BONDGRAN_BUILD_LAMMPS_STYLES AND NOT BONDGRAN_PLUGIN_ONLY)
  set(_env "BONDGRAN_BUILD=${CMAKE_BINARY_DIR}" "BONDGRAN_SOURCE=${CMAKE_SOURCE_DIR}"
    "PYTHONPATH=${CMAKE_SOURCE_DIR}/python"
    "OMPI_ALLOW_RUN_AS_ROOT=1" "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1" "OMPI_MCA_rmaps_base_oversubscribe=1")
  # every DIR/test_NAME.py as the ctest PREFIX_NAME, run by Debian's python in the
  # build directory with the environment above (PYTHONPATH: this clone's bondgran
  # package, python/bondgran, whatever bondgran.pth says)
  function(bondgran_python_tests dir prefix timeout)
    file(GLOB _pytests CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/${dir}/test_*.py)
    foreach(t ${_pytests})
      get_filename_component(_name ${t} NAME_WE)
      string(REPLACE "test_" "" _name ${_name})
      add_test(NAME ${prefix}_${_name} COMMAND ${SYSTEM_PYTHON} ${t}
        WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
      set_tests_properties(${prefix}_${_name} PROPERTIES ENVIRONMENT "${_env}" TIMEOUT ${timeout})
    endforeach()
  endfunction()
  bondgran_python_tests(python python 600)   # the bondgran package itself
  bondgran_python_tests(lammps lammps 900)
  bondgran_python_tests(analysis analysis 900)   # bondgran-analyze end to end (python/bondgran/synthetic)
  # same-state comparison with YADE JCFpm (bench/yade/triaxial): 77 = yade not installed
  set_tests_properties(lammps_yade_triaxial PROPERTIES SKIP_RETURN_CODE 77)
endif()

# the LAMMPS-level tests again under LAMMPS 4Feb2025 through bondgranplugin.so
# (tests/modern-lammps.sh, ~1-2 min with a warm cache); skipped unless its LAMMPS
# build is already cached (/var/cache/bondgran/lammps-20250204)
option(BONDGRAN_TEST_MODERN "ctest test modern_lammps (tests/modern-lammps.sh --if-cached)" ON)
if(BONDGRAN_TEST_MODERN AND BONDGRAN_BUILD_LAMMPS_STYLES AND NOT BONDGRAN_PLUGIN_ONLY)
  add_test(NAME modern_lammps COMMAND ${CMAKE_SOURCE_DIR}/tests/modern-lammps.sh --if-cached)
  set_tests_properties(modern_lammps PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 1800
    ENVIRONMENT "BONDGRAN_MODERN_BUILD=${CMAKE_BINARY_DIR}/modern")
endif()

# reliability suite (issue 15): restart exactness, kill safety, conventions,
# the bad-input table; small systems, a few minutes in all
if(BONDGRAN_BUILD_LAMMPS_STYLES AND NOT BONDGRAN_PLUGIN_ONLY)
  bondgran_python_tests(reliability reliability 600)
endif()
