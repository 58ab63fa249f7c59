seepfail_add_test(common_output_contract LABEL unit
  SOURCES output_contract_test.cc progress_test.cc
  LIBRARIES seepfail_common)
