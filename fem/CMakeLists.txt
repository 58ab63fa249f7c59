# seepfail_fem: saturated-unsaturated seepage (Richards) on deal.II.
file(GLOB SEEPFAIL_FEM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/source/*.cc)
add_library(seepfail_fem ${SEEPFAIL_FEM_SOURCES})
add_library(seepfail::fem ALIAS seepfail_fem)
set_target_properties(seepfail_fem PROPERTIES EXPORT_NAME fem)
target_include_directories(seepfail_fem PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(seepfail_fem PUBLIC seepfail_common seepfail_dealii MPI::MPI_CXX)
seepfail_target_options(seepfail_fem)
seepfail_precompile_headers(seepfail_fem ${SEEPFAIL_PCH_DEALII_HEADERS} ${SEEPFAIL_PCH_STD_HEADERS})
seepfail_install_library(seepfail_fem ${CMAKE_CURRENT_SOURCE_DIR}/include)
# The vectorised van Genuchten-Mualem k_r (van_genuchten_batch.cc): SIMD
# clones of exp/log/log1p/expm1 from glibc's libmvec; its own flags, hence
# no precompiled header.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/source/van_genuchten_batch.cc
  PROPERTIES SKIP_PRECOMPILE_HEADERS ON
  COMPILE_OPTIONS "-fopenmp-simd;-fno-math-errno;-fno-trapping-math;$<$<AND:$<BOOL:${SEEPFAIL_NATIVE}>,$<NOT:$<CONFIG:Debug>>>:-march=native>")
target_link_libraries(seepfail_fem PUBLIC m)
