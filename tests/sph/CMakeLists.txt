# Tests of the SPH library (tests/sph mirrors sph/).
seepfail_add_test(test_sph_kernel LABEL unit
  SOURCES kernel_test.cc LIBRARIES seepfail_sph)
seepfail_add_test(test_sph_neighbour_search LABEL unit
  SOURCES neighbour_search_test.cc LIBRARIES seepfail_sph)
seepfail_add_test(test_sph_materials LABEL unit
  SOURCES materials_test.cc LIBRARIES seepfail_sph)
seepfail_add_test(test_sph_conservation LABEL unit
  SOURCES conservation_test.cc LIBRARIES seepfail_sph)
seepfail_add_test(test_sph_case LABEL unit
  SOURCES case_test.cc LIBRARIES seepfail_sph)
seepfail_add_test(test_sph_hydrostatic LABEL validation
  SOURCES hydrostatic_test.cc LIBRARIES seepfail_sph)
seepfail_add_test(test_sph_dam_break LABEL validation
  SOURCES dam_break_test.cc LIBRARIES seepfail_sph)
seepfail_add_test(test_sph_bubble LABEL validation
  SOURCES bubble_test.cc LIBRARIES seepfail_sph)
seepfail_add_test(test_sph_soil_model LABEL unit
  SOURCES soil_model_test.cc LIBRARIES seepfail_sph)
seepfail_add_test(test_sph_drag LABEL unit
  SOURCES drag_test.cc LIBRARIES seepfail_sph)
seepfail_add_test(test_sph_soil_column LABEL validation
  SOURCES soil_column_test.cc LIBRARIES seepfail_sph)
seepfail_add_test(test_sph_dry_slope LABEL validation
  SOURCES dry_slope_test.cc LIBRARIES seepfail_sph)
seepfail_add_test(test_sph_darcy_column LABEL validation
  SOURCES darcy_column_test.cc LIBRARIES seepfail_sph)
seepfail_add_test(test_sph_consolidation LABEL validation
  SOURCES consolidation_test.cc LIBRARIES seepfail_sph)
seepfail_add_test(test_sph_upward_seepage LABEL validation
  SOURCES upward_seepage_test.cc LIBRARIES seepfail_sph)
seepfail_add_test(test_sph_soil_case_file LABEL validation
  SOURCES soil_case_file_test.cc LIBRARIES seepfail_coupling)
seepfail_add_test(test_sph_sheet_pile LABEL validation THREADS 2
  SOURCES sheet_pile_test.cc LIBRARIES seepfail_coupling)
seepfail_add_test(test_sph_permeability LABEL unit
  SOURCES permeability_test.cc LIBRARIES seepfail_coupling)
seepfail_add_test(test_sph_rainfall LABEL validation
  SOURCES rainfall_test.cc LIBRARIES seepfail_coupling)
seepfail_add_test(test_sph_capillary LABEL validation THREADS 2
  SOURCES capillary_rise_test.cc LIBRARIES seepfail_sph)
seepfail_add_test(test_sph_crest_monitor LABEL unit
  SOURCES crest_monitor_test.cc LIBRARIES seepfail_sph)
seepfail_add_test(test_sph_dike_overflow LABEL validation THREADS 2
  SOURCES dike_overflow_test.cc LIBRARIES seepfail_coupling)
seepfail_add_test(test_sph_surface_tension LABEL validation THREADS 2
  SOURCES surface_tension_test.cc LIBRARIES seepfail_sph)
