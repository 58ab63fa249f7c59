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
      ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMP_NUM_THREADS=${T_THREADS}")
endfunction()

foreach(dir common fem sph coupling apps install)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
