# Glint::core — the Qt-free library: math, shape, bake, io, graph (DESIGN.md section 3).
file(GLOB_RECURSE GLINT_CORE_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
file(GLOB_RECURSE GLINT_CORE_HEADERS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/include/*.hpp")

# GLSL files embedded as C++ strings (core/src/rule/embed_glsl.cmake): OUT_VAR gets the
# generated header, which defines NAME from INPUT (relative to core/src).
function(glint_embed_glsl OUT_VAR INPUT NAME)
  get_filename_component(_stem "${INPUT}" NAME_WE)
  get_filename_component(_dir "${INPUT}" DIRECTORY)
  set(_in "${CMAKE_CURRENT_SOURCE_DIR}/src/${INPUT}")
  set(_out "${CMAKE_CURRENT_BINARY_DIR}/generated/${_dir}/${_stem}_glsl.hpp")
  add_custom_command(OUTPUT "${_out}"
    COMMAND ${CMAKE_COMMAND} -DINPUT=${_in} -DINPUT_NAME=core/src/${INPUT} -DOUTPUT=${_out} -DNAME=${NAME}
            -P "${CMAKE_CURRENT_SOURCE_DIR}/src/rule/embed_glsl.cmake"
    DEPENDS "${_in}" "${CMAKE_CURRENT_SOURCE_DIR}/src/rule/embed_glsl.cmake"
    COMMENT "Embedding core/src/${INPUT}")
  set(${OUT_VAR} "${_out}" PARENT_SCOPE)
endfunction()
# The per-texel rule (core/src/rule/highlight_rule.glsl) is C++ and GLSL at once: the
# baker includes it as code, the renderer takes it as this generated string.
glint_embed_glsl(GLINT_RULE_HEADER rule/highlight_rule.glsl kHighlightRuleGlsl)
# The renderer's vertex deformation (core/src/render/skinning.glsl).
glint_embed_glsl(GLINT_SKINNING_HEADER render/skinning.glsl kSkinningGlsl)

add_library(glint_core STATIC ${GLINT_CORE_SOURCES} ${GLINT_CORE_HEADERS} "${GLINT_RULE_HEADER}"
            "${GLINT_SKINNING_HEADER}")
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
