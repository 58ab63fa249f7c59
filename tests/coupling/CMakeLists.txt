seepfail_add_test(coupling_case_file LABEL unit
  SOURCES case_file_test.cc
  LIBRARIES seepfail_coupling)
seepfail_add_test(coupling_particle_mesh_transfer LABEL validation
  SOURCES particle_mesh_transfer_test.cc
  LIBRARIES seepfail_coupling)
