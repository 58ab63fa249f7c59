seepfail_add_test(coupling_case_file LABEL unit
  SOURCES case_file_test.cc
  LIBRARIES seepfail_coupling)
