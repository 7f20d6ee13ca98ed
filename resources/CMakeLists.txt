# glint_resources: bundled presets copied into the build tree (the generated sample mesh
# joins them once its generator exists).
file(GLOB GLINT_PRESETS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/presets/*.json")
set(_glint_copied "")
foreach(_p IN LISTS GLINT_PRESETS)
  get_filename_component(_n "${_p}" NAME)
  add_custom_command(OUTPUT "${GLINT_RESOURCE_BUILD_DIR}/${_n}"
    COMMAND ${CMAKE_COMMAND} -E copy_if_different "${_p}" "${GLINT_RESOURCE_BUILD_DIR}/${_n}"
    DEPENDS "${_p}" VERBATIM)
  list(APPEND _glint_copied "${GLINT_RESOURCE_BUILD_DIR}/${_n}")
endforeach()
add_custom_target(glint_resources ALL DEPENDS ${_glint_copied})
