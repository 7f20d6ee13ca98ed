# Qt Test programs for Glint Studio, one per area, each run under Xvfb with CTest label
# `gui`. xvfb-run -a instances race for display numbers when started
# together, hence the shared RESOURCE_LOCK.
find_program(GLINT_XVFB_RUN xvfb-run)
set(GLINT_GUI_TEST_SOURCES)
foreach(_area IN ITEMS uv_canvas inspector files export preview usability custom_node_type walkthrough_operations
                       walkthrough_defects poses character)
  list(APPEND GLINT_GUI_TEST_SOURCES "${CMAKE_CURRENT_SOURCE_DIR}/test_${_area}.cpp")
endforeach()
set(GLINT_GUI_ENV
  "QT_QPA_PLATFORM=xcb"
  "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0"
  "LIBGL_ALWAYS_SOFTWARE=1")

function(glint_gui_program target source)
  add_executable(${target} ${source} gui_test_support.hpp)
  target_link_libraries(${target} PRIVATE Glint::ui Qt6::Test Qt6::Widgets nlohmann_json::nlohmann_json)
  target_compile_definitions(${target} PRIVATE
    GLINT_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
    GLINT_RESOURCE_DIR="${GLINT_RESOURCE_BUILD_DIR}"
    GLINT_DOC_DIR="${PROJECT_SOURCE_DIR}/docs"
    GLINT_CLI_PATH="$<TARGET_FILE:glint>"
    GLINT_STUDIO_PATH="$<TARGET_FILE:glint-studio>"
    GLINT_SCRATCH_DIR="${CMAKE_CURRENT_BINARY_DIR}/scratch")
  set_target_properties(${target} PROPERTIES AUTOMOC ON)
  add_dependencies(${target} glint glint-studio glint_resources)
  glint_set_warnings(${target})
endfunction()

foreach(_src IN LISTS GLINT_GUI_TEST_SOURCES)
  get_filename_component(_name "${_src}" NAME_WE)
  string(REGEX REPLACE "^test_" "" _area "${_name}")
  glint_gui_program(glint_gui_${_name} "${_src}")
  add_test(NAME gui_${_area}
    COMMAND ${GLINT_XVFB_RUN} -a -s "-screen 0 1600x1000x24" $<TARGET_FILE:glint_gui_${_name}>)
  set_tests_properties(gui_${_area} PROPERTIES LABELS gui RESOURCE_LOCK xvfb ENVIRONMENT "${GLINT_GUI_ENV}")
endforeach()

# glint-studio --screenshot renders the first-run window and exits.
add_test(NAME gui_studio_screenshot
  COMMAND ${GLINT_XVFB_RUN} -a -s "-screen 0 1600x1000x24" $<TARGET_FILE:glint-studio>
          --screenshot "${CMAKE_CURRENT_BINARY_DIR}/scratch/studio_screenshot.png" --size 1280x800)
set_tests_properties(gui_studio_screenshot PROPERTIES LABELS gui RESOURCE_LOCK xvfb ENVIRONMENT "${GLINT_GUI_ENV}")

# Edit-to-frame latency (docs/PERFORMANCE.md); a program to run by hand, not a test.
glint_gui_program(glint_studio_latency bench_edit_latency.cpp)

# The node editor, timeline and curve editor tests (issue 6) register themselves.
if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists_animation.cmake")
  include("${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists_animation.cmake")
endif()

# The new-user workflow with screenshots (docs/studio.md); a program to run by hand.
glint_gui_program(glint_studio_demo demo_workflow.cpp)
