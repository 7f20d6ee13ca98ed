# Glint::ui — Qt widgets (UV canvas, node editor, inspector, preview). The Qt code
# arrives with the Studio issue; until then the target only carries the include path so
# that app/ can already depend on it.
add_library(glint_ui INTERFACE)
add_library(Glint::ui ALIAS glint_ui)
target_link_libraries(glint_ui INTERFACE Glint::core)
