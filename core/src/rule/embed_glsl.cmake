# Writes OUTPUT: a C++ header holding INPUT (a GLSL file) as a raw string named NAME.
# Run by the build (core/CMakeLists.txt) whenever INPUT changes.
file(READ "${INPUT}" text)
string(FIND "${text}" ")GLSL\"" clash)
if(NOT clash EQUAL -1)
  message(FATAL_ERROR "${INPUT} contains the raw-string terminator )GLSL\"")
endif()
set(content "#pragma once\n// Generated from ${INPUT_NAME} by core/src/rule/embed_glsl.cmake: do not edit.\nnamespace glint::render::detail {\ninline constexpr const char* ${NAME} = \"#define RULE_FN\\n\" R\"GLSL(${text})GLSL\";\n}\n")
if(EXISTS "${OUTPUT}")
  file(READ "${OUTPUT}" old)
endif()
if(NOT "${old}" STREQUAL "${content}")
  file(WRITE "${OUTPUT}" "${content}")
endif()
