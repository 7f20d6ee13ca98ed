# Glint::ui — Qt widgets (UV canvas, node editor, inspector, timeline, curve editor,
# preview) and the document session whose undoable edits they all go through.
if(NOT GLINT_BUILD_STUDIO)
  add_library(glint_ui INTERFACE)
  add_library(Glint::ui ALIAS glint_ui)
  target_link_libraries(glint_ui INTERFACE Glint::core)
  return()
endif()

file(GLOB_RECURSE GLINT_UI_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
file(GLOB_RECURSE GLINT_UI_HEADERS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/include/*.hpp"
                                                     "${CMAKE_CURRENT_SOURCE_DIR}/src/*.hpp")
add_library(glint_ui STATIC ${GLINT_UI_SOURCES} ${GLINT_UI_HEADERS})
add_library(Glint::ui ALIAS glint_ui)
set_target_properties(glint_ui PROPERTIES AUTOMOC ON AUTORCC ON)
target_include_directories(glint_ui PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include"
                                    PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/src")
target_link_libraries(glint_ui PUBLIC Glint::core Qt6::Core Qt6::Gui Qt6::Widgets Qt6::OpenGL
                                      Qt6::OpenGLWidgets)
target_compile_definitions(glint_ui PRIVATE GLINT_VERSION="${PROJECT_VERSION}")
glint_set_warnings(glint_ui)
