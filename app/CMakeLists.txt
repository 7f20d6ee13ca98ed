# Executables. glint: the headless command-line tool (links no Qt).
file(GLOB GLINT_CLI_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/glint/*.cpp")
add_executable(glint ${GLINT_CLI_SOURCES})
target_link_libraries(glint PRIVATE Glint::core CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(glint PRIVATE GLINT_VERSION="${PROJECT_VERSION}")
glint_set_warnings(glint)

# glint-studio: the Qt authoring app (app/studio).
if(GLINT_BUILD_STUDIO)
  add_subdirectory(studio)
endif()
# glint-player: the GLFW runtime player (app/player).
if(GLINT_BUILD_PLAYER)
  add_subdirectory(player)
endif()
