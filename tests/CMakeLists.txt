find_package(GTest CONFIG REQUIRED)
include(GoogleTest)

# One GoogleTest program for core (links no Qt), one test case per file in unit/.
file(GLOB GLINT_UNIT_TEST_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp")
# The renderer's tests (an OpenGL context: Mesa llvmpipe on EGL) have their own program.
list(FILTER GLINT_UNIT_TEST_SOURCES EXCLUDE REGEX "/test_render[^/]*\\.cpp$")
add_executable(glint_unit_tests ${GLINT_UNIT_TEST_SOURCES})
target_link_libraries(glint_unit_tests PRIVATE Glint::core GTest::gtest_main GTest::gmock
                      nlohmann_json::nlohmann_json OpenImageIO::OpenImageIO)
# The glint command's own code (app/glint): farm plans and manifests (test_farm_plan.cpp).
target_link_libraries(glint_unit_tests PRIVATE glint_cli)
target_compile_definitions(glint_unit_tests PRIVATE
  GLINT_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  GLINT_RESOURCE_DIR="${GLINT_RESOURCE_BUILD_DIR}"
  GLINT_SOURCE_RESOURCE_DIR="${PROJECT_SOURCE_DIR}/resources"
  GLINT_CLI_PATH="$<TARGET_FILE:glint>"
  GLINT_SCRATCH_DIR="${CMAKE_CURRENT_BINARY_DIR}/scratch")
add_dependencies(glint_unit_tests glint glint_resources)
# The PNG and OpenEXR codecs' own tests (test_png_codec.cpp, test_exr_codec.cpp) include
# core's internal headers.
target_include_directories(glint_unit_tests PRIVATE "${PROJECT_SOURCE_DIR}/core/src")
target_link_libraries(glint_unit_tests PRIVATE OpenEXR::OpenEXR PNG::PNG)
glint_set_warnings(glint_unit_tests)
# tests/lsan.supp: OpenImageIO's own leak on damaged files (the sanitizer pass; the
# glint processes the tests start inherit it).
gtest_discover_tests(glint_unit_tests
  WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}"
  PROPERTIES LABELS unit ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp"
  DISCOVERY_TIMEOUT 60)

# glint-player under Xvfb (label player). Xvfb instances started at once race for a
# display number: the xvfb lock serialises them with the GUI tests.
# GPU tests: the renderer against the CPU reference, and `glint render`, on a headless
# EGL context (label gpu). Under the sanitizer pass their processes run without the exit
# leak check: LeakSanitizer's stop-the-world tracer can crash at exit while Mesa's
# llvmpipe threads are alive (seen once in CI), and the driver's own blocks are not ours.
# AddressSanitizer and UBSan stay on; every other test keeps the leak check.
add_executable(glint_gpu_tests unit/test_render.cpp unit/test_render_ops.cpp unit/test_render_cli.cpp
                               unit/test_render_character.cpp unit/test_render_textures.cpp)
target_link_libraries(glint_gpu_tests PRIVATE Glint::core GTest::gtest_main GTest::gmock
                      nlohmann_json::nlohmann_json OpenImageIO::OpenImageIO)
target_compile_definitions(glint_gpu_tests PRIVATE
  GLINT_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  GLINT_RESOURCE_DIR="${GLINT_RESOURCE_BUILD_DIR}"
  GLINT_SOURCE_RESOURCE_DIR="${PROJECT_SOURCE_DIR}/resources"
  GLINT_CLI_PATH="$<TARGET_FILE:glint>"
  GLINT_SCRATCH_DIR="${CMAKE_CURRENT_BINARY_DIR}/scratch")
add_dependencies(glint_gpu_tests glint glint_resources)
glint_set_warnings(glint_gpu_tests)
gtest_discover_tests(glint_gpu_tests
  WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}"
  PROPERTIES LABELS gpu ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1"
  DISCOVERY_TIMEOUT 60)

# glint export's GLSL and HLSL packages (label engines): the exported shaders compiled as
# an engine would (HLSL through glslangValidator and spirv-cross, scripts/setup-deps.sh
# installs both) and rendered in the headless EGL context against Glint's own direct
# lookup. Not in the sanitizer pass, like the farm tests: the code under test is GLSL run
# by llvmpipe, and the C++ it goes through (the exporter, the masks, the reference) is
# covered there by the unit tests.
if(NOT GLINT_SANITIZE)
  # One program per target: glint_engine_tests (GLSL, HLSL, and the engine templates
  # checked by their languages' tools: test_templates.cpp), and the real clients
  # glint_godot_tests (godot3), glint_blender_tests (blender -b), glint_three_tests
  # (chromium --headless with three.js from tests/engines/web).
  # The shot matrix (tests/engines/engine_matrix.hpp): meshes, presets, every target's
  # packages and glint render's pictures, written once by the fixture engine_matrix_setup
  # for all the engines tests (CTest runs it first, also for one test picked with -R).
  add_executable(glint_engine_matrix engines/engine_matrix.cpp)
  target_link_libraries(glint_engine_matrix PRIVATE Glint::core GTest::gtest nlohmann_json::nlohmann_json)
  target_compile_definitions(glint_engine_matrix PRIVATE
    GLINT_CLI_PATH="$<TARGET_FILE:glint>"
    GLINT_RESOURCE_DIR="${GLINT_RESOURCE_BUILD_DIR}"
    GLINT_ENGINE_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/engines/data"
    GLINT_SCRATCH_DIR="${CMAKE_CURRENT_BINARY_DIR}/scratch")
  add_dependencies(glint_engine_matrix glint)
  glint_set_warnings(glint_engine_matrix)
  add_test(NAME engine_matrix_setup COMMAND glint_engine_matrix)
  set_tests_properties(engine_matrix_setup PROPERTIES LABELS engines FIXTURES_SETUP engine_matrix)
  foreach(_t IN ITEMS engine godot blender three)
    if(_t STREQUAL "engine")
      set(_src engines/test_engines.cpp engines/test_templates.cpp)
    else()
      set(_src engines/test_${_t}.cpp)
    endif()
    add_executable(glint_${_t}_tests ${_src})
    target_link_libraries(glint_${_t}_tests PRIVATE Glint::core GTest::gtest_main nlohmann_json::nlohmann_json PkgConfig::EPOXY ZLIB::ZLIB)
    target_compile_definitions(glint_${_t}_tests PRIVATE
      GLINT_RESOURCE_DIR="${GLINT_RESOURCE_BUILD_DIR}"
      GLINT_CLI_PATH="$<TARGET_FILE:glint>"
      GLINT_ENGINE_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/engines/data"
      GLINT_ENGINE_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/engines"
      GLINT_TEMPLATE_DIR="${PROJECT_SOURCE_DIR}/core/src/export/templates"
      GLINT_SCRATCH_DIR="${CMAKE_CURRENT_BINARY_DIR}/scratch")
    add_dependencies(glint_${_t}_tests glint glint_resources)
    glint_set_warnings(glint_${_t}_tests)
    # Godot, and Blender's EEVEE, run under xvfb-run -a, which races for display numbers
    # with the other tests that start one (the GUI and player tests): the same lock.
    if(_t STREQUAL "godot" OR _t STREQUAL "blender")
      set(_lock RESOURCE_LOCK xvfb)
    else()
      set(_lock)
    endif()
    gtest_discover_tests(glint_${_t}_tests
      WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}"
      PROPERTIES LABELS engines FIXTURES_REQUIRED engine_matrix ${_lock}
      DISCOVERY_TIMEOUT 60)
  endforeach()
endif()

if(GLINT_BUILD_PLAYER)
  add_executable(glint_player_tests player/test_player.cpp)
  target_link_libraries(glint_player_tests PRIVATE Glint::core GTest::gtest_main)
  target_compile_definitions(glint_player_tests PRIVATE
    GLINT_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    GLINT_RESOURCE_DIR="${GLINT_RESOURCE_BUILD_DIR}"
    GLINT_SOURCE_RESOURCE_DIR="${PROJECT_SOURCE_DIR}/resources"
    GLINT_PLAYER_PATH="$<TARGET_FILE:glint-player>"
    GLINT_SCRATCH_DIR="${CMAKE_CURRENT_BINARY_DIR}/scratch")
  add_dependencies(glint_player_tests glint-player glint_resources)
  glint_set_warnings(glint_player_tests)
  gtest_discover_tests(glint_player_tests
    WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}"
    PROPERTIES LABELS player RESOURCE_LOCK xvfb
    DISCOVERY_TIMEOUT 60)
endif()

# The tests' Blender character (tests/characters/make_character.py) in Glint (label
# engines: Blender is a real client). Not in the sanitizer pass, like the engine tests: the
# loader it goes through is covered there by the unit tests on the tests' own glTF.
if(NOT GLINT_SANITIZE)
  # test_characters.cpp (Glint on the character) and test_character_<engine>.cpp (each
  # engine's package following the head bone on it), sharing character_kit.hpp.
  file(GLOB _character_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/characters/test_*.cpp")
  add_executable(glint_character_tests ${_character_tests})
  target_link_libraries(glint_character_tests PRIVATE Glint::core GTest::gtest_main nlohmann_json::nlohmann_json PkgConfig::EPOXY)
  target_compile_definitions(glint_character_tests PRIVATE
    GLINT_CLI_PATH="$<TARGET_FILE:glint>"
    GLINT_CHARACTER_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/characters"
    GLINT_RESOURCE_DIR="${GLINT_RESOURCE_BUILD_DIR}"
    GLINT_ENGINE_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/engines/data"
    GLINT_ENGINE_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/engines"
    GLINT_TEMPLATE_DIR="${PROJECT_SOURCE_DIR}/core/src/export/templates"
    GLINT_SCRATCH_DIR="${CMAKE_CURRENT_BINARY_DIR}/scratch")
  add_dependencies(glint_character_tests glint glint_resources)
  glint_set_warnings(glint_character_tests)
  # Blender exports the character once (BlenderCharacterKit, the fixture blender_character)
  # for the tests that read it, which CTest runs after it and never beside it.
  gtest_discover_tests(glint_character_tests
    TEST_FILTER "BlenderCharacterKit.*"
    WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}"
    PROPERTIES LABELS engines FIXTURES_SETUP blender_character
    DISCOVERY_TIMEOUT 60)
  gtest_discover_tests(glint_character_tests
    TEST_FILTER "BlenderCharacter.*:-*Godot*:*Eevee*"
    WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}"
    PROPERTIES LABELS engines FIXTURES_REQUIRED blender_character
    DISCOVERY_TIMEOUT 60)
  # Godot and Blender's EEVEE run under xvfb-run -a: the xvfb lock, as the engine tests.
  gtest_discover_tests(glint_character_tests
    TEST_FILTER "BlenderCharacter.*Godot*:BlenderCharacter.*Eevee*"
    WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}"
    PROPERTIES LABELS engines FIXTURES_REQUIRED blender_character RESOURCE_LOCK xvfb
    DISCOVERY_TIMEOUT 60)
endif()

# glint farm on a local Slurm cluster (label farm). Not in the sanitizer pass: these
# tests orchestrate processes (sbatch, array tasks, verify), which the regular pass
# covers; the bake code they run is the one the unit tests check under ASan + UBSan.
if(NOT GLINT_SANITIZE)
  add_subdirectory(farm)
endif()

# Qt Test programs for the Studio, run under xvfb-run (label gui).
if(GLINT_BUILD_STUDIO)
  add_subdirectory(gui)
endif()

if(GLINT_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# The Debian package (label package): tests/package.
add_subdirectory(package)
