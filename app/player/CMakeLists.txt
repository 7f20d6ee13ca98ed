# glint-player: the GLFW runtime player (no Qt).
add_executable(glint-player main.cpp)
target_link_libraries(glint-player PRIVATE Glint::core glfw CLI11::CLI11)
glint_set_warnings(glint-player)
