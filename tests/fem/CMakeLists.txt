# FEM seepage tests (GoogleTest).  Validation tests compare with closed-form
# or published numbers; each test says where its number comes from.
seepfail_add_test(fem_validation_tests LABEL validation
  SOURCES fem_test_main.cc test_harr.cc
  LIBRARIES seepfail_fem)
