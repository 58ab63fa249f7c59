# Helpers shared by the library, application and test CMakeLists.

# Compiler options of every seepfail target: warnings, -Werror and the
# sanitizers on request.
function(seepfail_target_options target)
  target_compile_options(${target} PRIVATE -Wall -Wextra)
  # deal_ii_initialize_cached_variables() empties CMAKE_CXX_FLAGS_RELEASE,
  # so the optimisation of a Release build is set here, per target.
  target_compile_options(${target} PRIVATE $<$<NOT:$<CONFIG:Debug>>:-O2>)
  target_compile_definitions(${target} PRIVATE $<$<NOT:$<CONFIG:Debug>>:NDEBUG>)
  if(SEEPFAIL_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(SEEPFAIL_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
endfunction()

# Install a library with its public headers under include/seepfail/<lib>.
function(seepfail_install_library target include_dir)
  install(TARGETS ${target} EXPORT seepfailTargets
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
    INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(DIRECTORY ${include_dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()

# deal.II as a normal CMake target.  deal.II 9.4's DEAL_II_SETUP_TARGET uses
# the plain target_link_libraries signature and private include paths, which
# does not mix with keyword-linked library targets; this interface target
# carries the same include paths, definitions and library instead.  Debian's
# packaging flags (-g, -ffile-prefix-map of their build tree) are left out:
# they only slow the build down.
if(NOT TARGET ${DEAL_II_TARGET_RELEASE})
  # deal.II 9.4 defines its imported targets only when this file is included.
  include(${DEAL_II_TARGET_CONFIG})
endif()
if(NOT TARGET seepfail_dealii)
  add_library(seepfail_dealii INTERFACE)
  target_include_directories(seepfail_dealii SYSTEM INTERFACE ${DEAL_II_INCLUDE_DIRS})
  target_compile_definitions(seepfail_dealii INTERFACE
    ${DEAL_II_USER_DEFINITIONS}
    $<$<CONFIG:Debug>:${DEAL_II_USER_DEFINITIONS_DEBUG}>
    $<$<NOT:$<CONFIG:Debug>>:${DEAL_II_USER_DEFINITIONS_RELEASE}>)
  target_compile_options(seepfail_dealii INTERFACE -Wno-psabi -Wno-class-memaccess
    -Wno-unused-local-typedefs)
  target_link_libraries(seepfail_dealii INTERFACE
    $<$<CONFIG:Debug>:${DEAL_II_TARGET_DEBUG}>
    $<$<NOT:$<CONFIG:Debug>>:${DEAL_II_TARGET_RELEASE}>)
  target_compile_features(seepfail_dealii INTERFACE cxx_std_17)
endif()

# ---- precompiled headers (SEEPFAIL_PCH) -----------------------------------
# Parsing the deal.II headers (PETSc, p4est and boost behind them) takes
# 10-20 s of CPU per translation unit, deal.II/base/mpi.h alone 7 s; that
# was the larger part of a from-scratch build.  One precompiled header per
# set of compile flags is built once and reused (REUSE_FROM) by every target
# with the same flags: GCC takes a .gch only when -O, -march, -fopenmp and
# the macros the headers test agree, and CMake's -Winvalid-pch says when it
# does not.  Macros no precompiled header uses (SEEPFAIL_SOURCE_DIR, ...) do
# not matter.  The headers are the ones the sources include.
set(SEEPFAIL_PCH_STD_HEADERS
  <algorithm> <array> <chrono> <cmath> <cstdint> <cstdio> <cstring>
  <filesystem> <fstream> <functional> <iomanip> <iostream> <limits> <map>
  <memory> <set> <sstream> <stdexcept> <string> <tuple> <utility> <vector>
  <nlohmann/json.hpp>)
set(SEEPFAIL_PCH_DEALII_HEADERS
  <deal.II/base/exceptions.h> <deal.II/base/function.h>
  <deal.II/base/function_lib.h> <deal.II/base/geometry_info.h>
  <deal.II/base/index_set.h> <deal.II/base/mpi.h>
  <deal.II/base/parameter_handler.h> <deal.II/base/patterns.h>
  <deal.II/base/point.h> <deal.II/base/quadrature.h>
  <deal.II/base/quadrature_lib.h> <deal.II/base/tensor.h>
  <deal.II/base/utilities.h>
  <deal.II/distributed/grid_refinement.h>
  <deal.II/distributed/solution_transfer.h> <deal.II/distributed/tria.h>
  <deal.II/dofs/dof_handler.h> <deal.II/dofs/dof_tools.h>
  <deal.II/fe/fe_q.h> <deal.II/fe/fe_values.h> <deal.II/fe/mapping.h>
  <deal.II/fe/mapping_q.h> <deal.II/fe/mapping_q1.h>
  <deal.II/grid/grid_generator.h> <deal.II/grid/grid_in.h>
  <deal.II/grid/grid_tools.h> <deal.II/grid/tria.h>
  <deal.II/lac/affine_constraints.h> <deal.II/lac/dynamic_sparsity_pattern.h>
  <deal.II/lac/full_matrix.h> <deal.II/lac/petsc_sparse_matrix.h>
  <deal.II/lac/petsc_vector.h> <deal.II/lac/sparsity_tools.h>
  <deal.II/lac/vector.h>
  <deal.II/numerics/data_out.h> <deal.II/numerics/data_postprocessor.h>
  <deal.II/numerics/error_estimator.h> <deal.II/numerics/vector_tools.h>)
set(SEEPFAIL_PCH_EIGEN_HEADERS <Eigen/Core> <Eigen/LU> <Eigen/Cholesky>)

# seepfail_precompile_headers(target header...): a precompiled header of its
# own for target (PRIVATE: nothing of it is exported).
function(seepfail_precompile_headers target)
  if(SEEPFAIL_PCH)
    target_precompile_headers(${target} PRIVATE ${ARGN})
  endif()
endfunction()

# seepfail_reuse_precompiled_headers(target owner): target compiles with the
# precompiled header of owner; their compile flags must agree (see above).
function(seepfail_reuse_precompiled_headers target owner)
  if(SEEPFAIL_PCH)
    target_precompile_headers(${target} REUSE_FROM ${owner})
  endif()
endfunction()
