# glint-studio: the Qt authoring app (docs/studio.md).
add_executable(glint-studio main.cpp)
target_link_libraries(glint-studio PRIVATE Glint::ui Qt6::Widgets)
file(RELATIVE_PATH _glint_studio_res "${CMAKE_CURRENT_BINARY_DIR}" "${GLINT_RESOURCE_BUILD_DIR}")
target_compile_definitions(glint-studio PRIVATE
  GLINT_VERSION="${PROJECT_VERSION}"
  GLINT_STUDIO_RESOURCE_RELDIR="${_glint_studio_res}"
  GLINT_STUDIO_RESOURCE_DIR="${GLINT_RESOURCE_BUILD_DIR}")
add_dependencies(glint-studio glint_resources)
glint_set_warnings(glint-studio)
