# Executables. glint: the headless command-line tool (links no Qt). Its commands are the
# library glint_cli (every file of glint/ but main.cpp), which the fuzz harnesses of
# Glint's own plan and manifest files link too (tests/fuzz).
file(GLOB GLINT_CLI_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/glint/*.cpp")
list(FILTER GLINT_CLI_SOURCES EXCLUDE REGEX "/main\\.cpp$")
if(GLINT_FUZZ)
  # The fuzz tree builds only what the plan and manifest readers need (CI compiles it
  # with ASan on every run).
  list(FILTER GLINT_CLI_SOURCES INCLUDE REGEX "/(farm_plan|farm_manifest|cli_support|bake_command|render_command|progress)\\.cpp$")
endif()
add_library(glint_cli STATIC ${GLINT_CLI_SOURCES})
target_include_directories(glint_cli PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/glint")
target_link_libraries(glint_cli PUBLIC Glint::core CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(glint_cli PUBLIC GLINT_VERSION="${PROJECT_VERSION}")
glint_set_warnings(glint_cli)
if(GLINT_FUZZ)
  return()
endif()

add_executable(glint "${CMAKE_CURRENT_SOURCE_DIR}/glint/main.cpp")
target_link_libraries(glint PRIVATE glint_cli)
glint_set_warnings(glint)

# glint-studio: the Qt authoring app (app/studio).
if(GLINT_BUILD_STUDIO)
  add_subdirectory(studio)
endif()
# glint-player: the GLFW runtime player (app/player).
if(GLINT_BUILD_PLAYER)
  add_subdirectory(player)
endif()
