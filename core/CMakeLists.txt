# Glint::core — the Qt-free library: math, shape, bake, io, graph (DESIGN.md section 3).
file(GLOB_RECURSE GLINT_CORE_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
file(GLOB_RECURSE GLINT_CORE_HEADERS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/include/*.hpp")

# The per-texel rule (core/src/rule/highlight_rule.glsl) is C++ and GLSL at once: the
# baker includes it as code, the renderer takes it as this generated string.
set(GLINT_RULE_GLSL "${CMAKE_CURRENT_SOURCE_DIR}/src/rule/highlight_rule.glsl")
set(GLINT_RULE_HEADER "${CMAKE_CURRENT_BINARY_DIR}/generated/rule/highlight_rule_glsl.hpp")
add_custom_command(OUTPUT "${GLINT_RULE_HEADER}"
  COMMAND ${CMAKE_COMMAND} -DINPUT=${GLINT_RULE_GLSL} -DINPUT_NAME=core/src/rule/highlight_rule.glsl
          -DOUTPUT=${GLINT_RULE_HEADER} -DNAME=kHighlightRuleGlsl
          -P "${CMAKE_CURRENT_SOURCE_DIR}/src/rule/embed_glsl.cmake"
  DEPENDS "${GLINT_RULE_GLSL}" "${CMAKE_CURRENT_SOURCE_DIR}/src/rule/embed_glsl.cmake"
  COMMENT "Embedding the per-texel highlight rule")

add_library(glint_core STATIC ${GLINT_CORE_SOURCES} ${GLINT_CORE_HEADERS} "${GLINT_RULE_HEADER}")
add_library(Glint::core ALIAS glint_core)
target_include_directories(glint_core PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include"
                                      PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/src"
                                              "${CMAKE_CURRENT_BINARY_DIR}/generated")
target_compile_features(glint_core PUBLIC cxx_std_20)
# GLM appears in public headers; the file-format libraries stay private. OpenImageIO is
# not among them: it lives in glint-oiio.so, opened on first use (below).
target_link_libraries(glint_core
  PUBLIC glm::glm Threads::Threads
  PRIVATE nlohmann_json::nlohmann_json PNG::PNG OpenEXR::OpenEXR OpenMeshCore
          assimp::assimp PkgConfig::EPOXY PkgConfig::EGL ${CMAKE_DL_LIBS})
target_compile_definitions(glint_core PUBLIC GLM_FORCE_XYZW_ONLY)
glint_set_warnings(glint_core)

# glint-oiio.so: the OpenImageIO adapter that glint_core opens the first time it reads a
# texture or a TIFF file (core/src/io/oiio_module.hpp; docs/architecture.md). Built into
# lib/glint/ of the build tree, the layout it is installed in (bin/../lib/glint/).
add_library(glint-oiio MODULE "${CMAKE_CURRENT_SOURCE_DIR}/oiio_module/glint_oiio.cpp")
set_target_properties(glint-oiio PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden
  LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/lib/glint")
target_include_directories(glint-oiio PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/src")
target_compile_features(glint-oiio PRIVATE cxx_std_20)
target_link_libraries(glint-oiio PRIVATE OpenImageIO::OpenImageIO)
glint_set_warnings(glint-oiio)
add_dependencies(glint_core glint-oiio)
target_compile_definitions(glint_core PRIVATE GLINT_OIIO_MODULE_BUILD_PATH="$<TARGET_FILE:glint-oiio>")
