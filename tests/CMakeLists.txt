# GoogleTest suite.  tests/ mirrors the source tree; every test binary is
# registered with gtest_discover_tests and carries one of the CTest labels
#   unit        fast checks of one class or function
#   validation  comparisons with a published number or closed-form solution
#   mpi         run under `mpirun -np 2`
find_package(GTest REQUIRED)
include(GoogleTest)

set(SEEPFAIL_MPIEXEC ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 2
  --allow-run-as-root --oversubscribe --bind-to none)

# seepfail_add_test(NAME LABEL <unit|validation|mpi> SOURCES ... LIBRARIES ...
#                   [TIMEOUT s] [THREADS n])
# THREADS: OpenMP threads the test uses (OMP_NUM_THREADS, and the CTest
# PROCESSORS it occupies under ctest -j); an mpi test occupies 2.
# A test with LABEL mpi runs under mpirun -np 2 (discovery too, with only
# rank 0 printing: see tests/common/mpi_test_main.cc).
function(seepfail_add_test name)
  cmake_parse_arguments(T "" "LABEL;TIMEOUT;THREADS" "SOURCES;LIBRARIES" ${ARGN})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 600)
  endif()
  if(NOT T_THREADS)
    set(T_THREADS 1)
  endif()
  set(processors ${T_THREADS})
  if(T_LABEL STREQUAL "mpi")
    set(processors 2)
  endif()
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBRARIES} GTest::gtest)
  target_compile_definitions(${name} PRIVATE
    SEEPFAIL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SEEPFAIL_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
  seepfail_target_options(${name})
  # The precompiled header of the library whose compile flags the test has.
  if("seepfail_coupling" IN_LIST T_LIBRARIES)
    seepfail_reuse_precompiled_headers(${name} seepfail_coupling)
  elseif("seepfail_fem" IN_LIST T_LIBRARIES)
    seepfail_reuse_precompiled_headers(${name} seepfail_fem)
  elseif("seepfail_sph" IN_LIST T_LIBRARIES)
    seepfail_reuse_precompiled_headers(${name} seepfail_sph_test_pch)
  endif()
  if(T_LABEL STREQUAL "mpi")
    target_sources(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/common/mpi_test_main.cc)
    target_link_libraries(${name} PRIVATE seepfail_dealii MPI::MPI_CXX)
    set_target_properties(${name} PROPERTIES CROSSCOMPILING_EMULATOR "${SEEPFAIL_MPIEXEC}")
  else()
    target_link_libraries(${name} PRIVATE GTest::gtest_main)
  endif()
  gtest_discover_tests(${name}
    DISCOVERY_MODE PRE_TEST
    DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS ${T_LABEL} TIMEOUT ${T_TIMEOUT} PROCESSORS ${processors}
      ENVIRONMENT "OMP_NUM_THREADS=${T_THREADS}")
  # One environment entry only: PROPERTIES takes name-value pairs, so a
  # list value ("A=1;B=2;OMP_NUM_THREADS=1") kept only its first entry as
  # ENVIRONMENT and made the rest a property of their own; OMP_NUM_THREADS
  # then never reached the tests, which ran with every core each, two at a
  # time.  (mpirun is allowed to run as root by its --allow-run-as-root.)
endfunction()

# The SPH tests do not have the flags of seepfail_sph (-O3 -march=native):
# their precompiled header (with GoogleTest) is built by this object library,
# with the flags of a test linking seepfail_sph.
if(SEEPFAIL_PCH)
  add_library(seepfail_sph_test_pch OBJECT common/pch_anchor.cc)
  target_link_libraries(seepfail_sph_test_pch PRIVATE seepfail_sph GTest::gtest)
  seepfail_target_options(seepfail_sph_test_pch)
  seepfail_precompile_headers(seepfail_sph_test_pch <gtest/gtest.h>
    ${SEEPFAIL_PCH_EIGEN_HEADERS} ${SEEPFAIL_PCH_STD_HEADERS})
endif()

foreach(dir common fem sph coupling apps install)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
