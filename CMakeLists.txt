cmake_minimum_required(VERSION 3.25)
project(Glint VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Parametric stylized highlights for character animation")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(GLINT_WERROR "Treat compiler warnings as errors (CI turns this on)" OFF)
option(GLINT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(GLINT_BUILD_TESTS "Build the test suite" ON)
option(GLINT_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(GLINT_BUILD_STUDIO "Build glint-studio and the Qt widgets (needs Qt 6)" ON)
option(GLINT_BUILD_PLAYER "Build glint-player (needs GLFW 3)" ON)
# The libFuzzer harnesses (tests/fuzz, docs/security.md): a separate tree built with
# clang-14, ASan and UBSan (scripts/fuzz.sh configures it); builds core and the harnesses only.
option(GLINT_FUZZ "Build the libFuzzer harnesses in tests/fuzz (clang only)" OFF)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(GlintDependencies)
include(GlintWarnings)

if(GLINT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "GLINT_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  # Every object is instrumented for coverage; only the harnesses link libFuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
elseif(GLINT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Where built programs find the bundled resources (presets, generated sample mesh).
set(GLINT_RESOURCE_BUILD_DIR "${CMAKE_BINARY_DIR}/resources")

add_subdirectory(core)
if(GLINT_FUZZ)
  add_subdirectory(app)   # glint_cli only: the plan and manifest harnesses
  add_subdirectory(tests/fuzz)
  return()
endif()
add_subdirectory(ui)
add_subdirectory(resources)
add_subdirectory(app)
include(GlintPackaging)   # cmake --install rules and the CPack DEB (README.md)

if(GLINT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
