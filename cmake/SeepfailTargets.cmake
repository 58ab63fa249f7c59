# Helpers shared by the library, application and test CMakeLists.

# Compiler options of every seepfail target: warnings, -Werror and the
# sanitizers on request.
function(seepfail_target_options target)
  target_compile_options(${target} PRIVATE -Wall -Wextra)
  # deal_ii_initialize_cached_variables() empties CMAKE_CXX_FLAGS_RELEASE,
  # so the optimisation of a Release build is set here, per target.
  target_compile_options(${target} PRIVATE $<$<NOT:$<CONFIG:Debug>>:-O2>)
  target_compile_definitions(${target} PRIVATE $<$<NOT:$<CONFIG:Debug>>:NDEBUG>)
  if(SEEPFAIL_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(SEEPFAIL_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
endfunction()

# Install a library with its public headers under include/seepfail/<lib>.
function(seepfail_install_library target include_dir)
  install(TARGETS ${target} EXPORT seepfailTargets
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
    INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(DIRECTORY ${include_dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()

# deal.II as a normal CMake target.  deal.II 9.4's DEAL_II_SETUP_TARGET uses
# the plain target_link_libraries signature and private include paths, which
# does not mix with keyword-linked library targets; this interface target
# carries the same include paths, definitions and library instead.  Debian's
# packaging flags (-g, -ffile-prefix-map of their build tree) are left out:
# they only slow the build down.
if(NOT TARGET ${DEAL_II_TARGET_RELEASE})
  # deal.II 9.4 defines its imported targets only when this file is included.
  include(${DEAL_II_TARGET_CONFIG})
endif()
if(NOT TARGET seepfail_dealii)
  add_library(seepfail_dealii INTERFACE)
  target_include_directories(seepfail_dealii SYSTEM INTERFACE ${DEAL_II_INCLUDE_DIRS})
  target_compile_definitions(seepfail_dealii INTERFACE
    ${DEAL_II_USER_DEFINITIONS}
    $<$<CONFIG:Debug>:${DEAL_II_USER_DEFINITIONS_DEBUG}>
    $<$<NOT:$<CONFIG:Debug>>:${DEAL_II_USER_DEFINITIONS_RELEASE}>)
  target_compile_options(seepfail_dealii INTERFACE -Wno-psabi -Wno-class-memaccess
    -Wno-unused-local-typedefs)
  target_link_libraries(seepfail_dealii INTERFACE
    $<$<CONFIG:Debug>:${DEAL_II_TARGET_DEBUG}>
    $<$<NOT:$<CONFIG:Debug>>:${DEAL_II_TARGET_RELEASE}>)
  target_compile_features(seepfail_dealii INTERFACE cxx_std_17)
endif()
