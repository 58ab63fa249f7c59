# End-to-end tests of the seepfail command (run as a child process).
seepfail_add_test(apps_command LABEL unit
  SOURCES seepfail_command_test.cc
  LIBRARIES seepfail_common)
target_compile_definitions(apps_command PRIVATE SEEPFAIL_EXECUTABLE="$<TARGET_FILE:seepfail>")
add_dependencies(apps_command seepfail)
