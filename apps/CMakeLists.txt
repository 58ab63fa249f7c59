# The seepfail executable.
add_executable(seepfail seepfail.cc)
target_link_libraries(seepfail PRIVATE seepfail_coupling)
target_link_libraries(seepfail PRIVATE CLI11::CLI11)
target_compile_definitions(seepfail PRIVATE
  SEEPFAIL_SOURCE_REPORT_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/plot_report.py"
  SEEPFAIL_SOURCE_CASES_DIR="${CMAKE_CURRENT_SOURCE_DIR}/cases")
seepfail_target_options(seepfail)
seepfail_reuse_precompiled_headers(seepfail seepfail_coupling)
install(TARGETS seepfail RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY cases/ DESTINATION ${CMAKE_INSTALL_DATADIR}/seepfail/cases)
install(PROGRAMS plot_report.py DESTINATION ${CMAKE_INSTALL_DATADIR}/seepfail)
