# install() and the exported package: install into a scratch prefix, then
# configure, build and run a consumer project with find_package(seepfail).
set(prefix ${CMAKE_CURRENT_BINARY_DIR}/prefix)
set(consumer_build ${CMAKE_CURRENT_BINARY_DIR}/consumer)
add_test(NAME install.FindPackageFromConsumerProject
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DPREFIX=${prefix}
    -DCONSUMER_SOURCE=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DCONSUMER_BUILD=${consumer_build}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/install_and_consume.cmake)
set_tests_properties(install.FindPackageFromConsumerProject PROPERTIES
  LABELS unit TIMEOUT 600 PASS_REGULAR_EXPRESSION "seepfail 0\\.[0-9.]+ \\(git [^)]*\\) fem")
