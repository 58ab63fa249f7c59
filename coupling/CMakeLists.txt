# seepfail_coupling: the case file, the analyses and the FEM<->SPH hand-off.
# The only library where deal.II types meet SPH types.
file(GLOB SEEPFAIL_COUPLING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/source/*.cc)
add_library(seepfail_coupling ${SEEPFAIL_COUPLING_SOURCES})
add_library(seepfail::coupling ALIAS seepfail_coupling)
set_target_properties(seepfail_coupling PROPERTIES EXPORT_NAME coupling)
target_include_directories(seepfail_coupling PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(seepfail_coupling PUBLIC seepfail_fem seepfail_sph seepfail_common)
seepfail_target_options(seepfail_coupling)
# Not the one of seepfail_fem: -fopenmp (from seepfail_sph) defines _OPENMP,
# which the headers test.
seepfail_precompile_headers(seepfail_coupling ${SEEPFAIL_PCH_DEALII_HEADERS}
  ${SEEPFAIL_PCH_EIGEN_HEADERS} ${SEEPFAIL_PCH_STD_HEADERS})
seepfail_install_library(seepfail_coupling ${CMAKE_CURRENT_SOURCE_DIR}/include)
