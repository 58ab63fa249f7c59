seepfail_add_test(coupling_case_file LABEL unit
  SOURCES case_file_test.cc
  LIBRARIES seepfail_coupling)
seepfail_add_test(coupling_particle_mesh_transfer LABEL validation
  SOURCES particle_mesh_transfer_test.cc
  LIBRARIES seepfail_coupling)
# The staged analysis: hand-off region, seeding, mapping, the staged sheet
# pile (one run of about 100 s on 2 threads).
seepfail_add_test(coupling_staged_analysis LABEL validation
  SOURCES ${PROJECT_SOURCE_DIR}/tests/fem/fem_test_main.cc staged_analysis_test.cc
  LIBRARIES seepfail_coupling
  THREADS 2 TIMEOUT 1200)
