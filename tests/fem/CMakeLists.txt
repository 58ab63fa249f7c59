# FEM seepage tests (GoogleTest).  Validation tests compare with closed-form
# or published numbers; each test says where its number comes from.
seepfail_add_test(fem_validation_tests LABEL validation
  SOURCES fem_test_main.cc test_harr.cc test_dupuit.cc test_celia.cc test_manufactured.cc
  LIBRARIES seepfail_fem)
seepfail_add_test(fem_unit_tests LABEL unit
  SOURCES fem_test_main.cc test_hydraulic_models.cc test_parameters.cc test_smoke.cc
  LIBRARIES seepfail_fem)
seepfail_add_test(fem_case_tests LABEL validation
  SOURCES fem_test_main.cc test_cases.cc
  LIBRARIES seepfail_fem)
seepfail_add_test(fem_mpi_tests LABEL mpi
  SOURCES test_parallel.cc test_bubble_parallel.cc
  LIBRARIES seepfail_fem seepfail_dealii)
# Dissolved air and the slow air-bubble model (seed Part 1), with the
# holding tests of P1 Table 2.1.2.
seepfail_add_test(fem_air_bubble_tests LABEL validation
  SOURCES dissolved_air_test.cc air_bubble_model_test.cc
  LIBRARIES seepfail_fem)
# The bubble model on the FEM cells, in the Richards time loop.
seepfail_add_test(fem_bubble_field_tests LABEL validation
  SOURCES fem_test_main.cc test_bubble_field.cc
  LIBRARIES seepfail_fem)
