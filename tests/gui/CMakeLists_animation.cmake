# Qt Test programs of the node editor, timeline and curve editor (issue 6), label gui.
# Each runs under its own xvfb-run; RESOURCE_LOCK xvfb keeps parallel xvfb-run -a from
# racing for a display number.
if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
  set(GLINT_ANIM_LSAN_SUPP "${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
else()
  set(GLINT_ANIM_LSAN_SUPP "${CMAKE_CURRENT_SOURCE_DIR}/lsan_animation.supp")
endif()

foreach(glint_anim_test IN ITEMS test_node_editor test_timeline test_curve_editor)
  add_executable(${glint_anim_test} "${CMAKE_CURRENT_SOURCE_DIR}/${glint_anim_test}.cpp")
  target_link_libraries(${glint_anim_test} PRIVATE Glint::ui Qt6::Test)
  target_compile_definitions(${glint_anim_test} PRIVATE
    GLINT_CLI_PATH="$<TARGET_FILE:glint>"
    GLINT_GUI_SCRATCH_DIR="${CMAKE_CURRENT_BINARY_DIR}/scratch_${glint_anim_test}")
  add_dependencies(${glint_anim_test} glint)
  set_target_properties(${glint_anim_test} PROPERTIES AUTOMOC ON)
  glint_set_warnings(${glint_anim_test})
  string(REPLACE "test_" "gui_" glint_anim_test_name "${glint_anim_test}")
  add_test(NAME ${glint_anim_test_name}
           COMMAND xvfb-run -a -s "-screen 0 1600x1000x24" $<TARGET_FILE:${glint_anim_test}>)
  set_tests_properties(${glint_anim_test_name} PROPERTIES
    LABELS gui
    RESOURCE_LOCK xvfb
    ENVIRONMENT "QT_QPA_PLATFORM=xcb;LSAN_OPTIONS=suppressions=${GLINT_ANIM_LSAN_SUPP}:print_suppressions=0")
endforeach()
