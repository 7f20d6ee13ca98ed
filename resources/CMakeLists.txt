# glint_resources: bundled presets copied into the build tree, and the sample hair mesh,
# which the project generates itself (resources/tools/make_hair_sample.cpp) instead of
# keeping a binary in the repository.
file(GLOB GLINT_PRESETS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/presets/*.json")
set(_glint_copied "")
foreach(_p IN LISTS GLINT_PRESETS)
  get_filename_component(_n "${_p}" NAME)
  add_custom_command(OUTPUT "${GLINT_RESOURCE_BUILD_DIR}/${_n}"
    COMMAND ${CMAKE_COMMAND} -E copy_if_different "${_p}" "${GLINT_RESOURCE_BUILD_DIR}/${_n}"
    DEPENDS "${_p}" VERBATIM)
  list(APPEND _glint_copied "${GLINT_RESOURCE_BUILD_DIR}/${_n}")
endforeach()

# The sample mesh generator (deterministic; writes OBJ with normals through OpenMesh).
add_executable(glint_make_hair_sample tools/make_hair_sample.cpp)
target_link_libraries(glint_make_hair_sample PRIVATE OpenMeshCore glm::glm)
target_compile_features(glint_make_hair_sample PRIVATE cxx_std_20)
glint_set_warnings(glint_make_hair_sample)

set(GLINT_HAIR_SAMPLE "${GLINT_RESOURCE_BUILD_DIR}/hair_sample.obj")
add_custom_command(OUTPUT "${GLINT_HAIR_SAMPLE}"
  COMMAND ${CMAKE_COMMAND} -E make_directory "${GLINT_RESOURCE_BUILD_DIR}"
  COMMAND glint_make_hair_sample "${GLINT_HAIR_SAMPLE}"
  DEPENDS glint_make_hair_sample
  COMMENT "Generating the sample hair mesh hair_sample.obj"
  VERBATIM)
list(APPEND _glint_copied "${GLINT_HAIR_SAMPLE}")

add_custom_target(glint_resources ALL DEPENDS ${_glint_copied})
