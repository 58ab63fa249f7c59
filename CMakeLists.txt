# seepfail: staged seepage-to-failure analysis (deal.II FEM + three-phase SPH).
cmake_minimum_required(VERSION 3.16)

# Release unless the user asks otherwise (deal.II's macro below would pick
# Debug for a DebugRelease installation such as Debian's).
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Debug, Release or RelWithDebInfo" FORCE)
endif()

find_package(deal.II 9.4 REQUIRED HINTS ${DEAL_II_DIR} $ENV{DEAL_II_DIR})
deal_ii_initialize_cached_variables()

project(seepfail VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(SEEPFAIL_WERROR "Treat compiler warnings as errors" OFF)
option(SEEPFAIL_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SEEPFAIL_NATIVE "Optimise the SPH kernels for this CPU (-march=native)" ON)
option(SEEPFAIL_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SEEPFAIL_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(SEEPFAIL_PCH "Precompile the deal.II, Eigen, JSON and GoogleTest headers" ON)
set(SEEPFAIL_LINKER "gold" CACHE STRING
  "Linker the compiler is told to use (-fuse-ld=): gold (binutils), lld, bfd; empty for the compiler's default")

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)
include(SeepfailTargets)

# The linker.  GNU ld (bfd) takes 20-50 s to link one test program against
# deal.II, PETSc and the static seepfail libraries, and the suite has about
# 50 programs; gold, which binutils ships beside it, links the same program
# in about 2 s (coupling_staged_analysis: 48 s with bfd, 2.3 s with gold,
# 1.0 s with lld).  A linker the compiler cannot use is left out with a
# message.
if(SEEPFAIL_LINKER)
  include(CheckLinkerFlag)
  string(MAKE_C_IDENTIFIER "${SEEPFAIL_LINKER}" seepfail_linker_id)
  check_linker_flag(CXX "-fuse-ld=${SEEPFAIL_LINKER}" SEEPFAIL_HAVE_LINKER_${seepfail_linker_id})
  if(SEEPFAIL_HAVE_LINKER_${seepfail_linker_id})
    add_link_options("-fuse-ld=${SEEPFAIL_LINKER}")
  else()
    message(STATUS "seepfail: the compiler cannot link with -fuse-ld=${SEEPFAIL_LINKER}; using its default linker")
  endif()
endif()

find_package(MPI REQUIRED COMPONENTS C CXX)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
set(HDF5_PREFER_PARALLEL TRUE)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 2.1 REQUIRED CONFIG)

# Version string with the git revision, fixed at configure time.
find_package(Git QUIET)
set(SEEPFAIL_GIT_REVISION "unknown")
if(GIT_FOUND AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/.git)
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --dirty --abbrev=12
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
    OUTPUT_VARIABLE SEEPFAIL_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE
    ERROR_QUIET)
  if(NOT SEEPFAIL_GIT_REVISION)
    set(SEEPFAIL_GIT_REVISION "unknown")
  endif()
endif()
configure_file(cmake/version.h.in
  ${CMAKE_CURRENT_BINARY_DIR}/include/seepfail/common/version.h @ONLY)

# Header-only pieces shared by all three libraries (output contract, CSV,
# progress line).  Not a fourth library: nothing is compiled here.
add_library(seepfail_common INTERFACE)
add_library(seepfail::common ALIAS seepfail_common)
target_include_directories(seepfail_common INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/common/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(seepfail_common INTERFACE nlohmann_json::nlohmann_json)
target_compile_features(seepfail_common INTERFACE cxx_std_17)

add_subdirectory(sph)
add_subdirectory(fem)
add_subdirectory(coupling)
add_subdirectory(apps)

if(SEEPFAIL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# ---- install and the exported CMake package ------------------------------
install(DIRECTORY common/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/include/seepfail/common/version.h
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/seepfail/common)
install(TARGETS seepfail_common seepfail_dealii EXPORT seepfailTargets)
install(EXPORT seepfailTargets NAMESPACE seepfail::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/seepfail)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/seepfailConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/seepfailConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/seepfail)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/seepfailConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/seepfailConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/seepfailConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/seepfail)
