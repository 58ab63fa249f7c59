# seepfail_sph: three-phase SPH (soil, water, air).  No deal.II here.
file(GLOB SEEPFAIL_SPH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/source/*.cc)
add_library(seepfail_sph ${SEEPFAIL_SPH_SOURCES})
add_library(seepfail::sph ALIAS seepfail_sph)
set_target_properties(seepfail_sph PROPERTIES EXPORT_NAME sph)
target_include_directories(seepfail_sph PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(seepfail_sph SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS} ${HDF5_INCLUDE_DIRS})
target_link_libraries(seepfail_sph
  PUBLIC seepfail_common Eigen3::Eigen OpenMP::OpenMP_CXX
  PRIVATE ${HDF5_C_LIBRARIES} ${HDF5_LIBRARIES} MPI::MPI_C)
seepfail_target_options(seepfail_sph)
# The particle kernels get -O3 (after the -O2 of seepfail_target_options:
# the last one wins) and, by default, this CPU's instruction set.
target_compile_options(seepfail_sph PRIVATE $<$<NOT:$<CONFIG:Debug>>:-O3>)
if(SEEPFAIL_NATIVE)
  target_compile_options(seepfail_sph PRIVATE $<$<NOT:$<CONFIG:Debug>>:-march=native>)
endif()
seepfail_precompile_headers(seepfail_sph ${SEEPFAIL_PCH_EIGEN_HEADERS} ${SEEPFAIL_PCH_STD_HEADERS})
seepfail_install_library(seepfail_sph ${CMAKE_CURRENT_SOURCE_DIR}/include)
