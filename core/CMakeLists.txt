# Glint::core — the Qt-free library: math, shape, bake, io, graph (DESIGN.md section 3).
file(GLOB_RECURSE GLINT_CORE_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
file(GLOB_RECURSE GLINT_CORE_HEADERS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/include/*.hpp")

# Text files built in as string constants (cmake/EmbedText.cmake): `glint_embed_text(HEADER
# NAMESPACE DIR FILES...)` writes generated/HEADER from DIR/FILES (relative to DIR).
function(glint_embed_text header namespace dir)
  set(out "${CMAKE_CURRENT_BINARY_DIR}/generated/${header}")
  set(inputs)
  foreach(f IN LISTS ARGN)
    list(APPEND inputs "${dir}/${f}")
  endforeach()
  string(REPLACE ";" "," files "${ARGN}")
  file(RELATIVE_PATH source "${PROJECT_SOURCE_DIR}" "${dir}")
  add_custom_command(OUTPUT "${out}"
    COMMAND ${CMAKE_COMMAND} -DOUTPUT=${out} -DNAMESPACE=${namespace} -DROOT=${dir} -DFILES=${files}
            -DSOURCE=${source} -P "${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake"
    DEPENDS ${inputs} "${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake"
    COMMENT "Embedding ${source}" VERBATIM)
  set(GLINT_EMBEDDED_HEADERS ${GLINT_EMBEDDED_HEADERS} "${out}" PARENT_SCOPE)
endfunction()

# The per-texel rule (core/src/rule/highlight_rule.glsl) is C++ and GLSL at once: the
# baker includes it as code, the renderer and the exports take it, and Glint's lookup
# (lookup.glsl), as text (rule/rule_glsl.hpp).
glint_embed_text(rule/rule_text.hpp glint::rule::text "${CMAKE_CURRENT_SOURCE_DIR}/src/rule" highlight_rule.glsl lookup.glsl)

# The engine templates: the code of the export packages in the engines' own languages
# (core/src/export/templates/, docs/architecture.md "Engine templates"). Every file there
# is built in; the writers in core/src/export put the package's values into them.
file(GLOB_RECURSE GLINT_TEMPLATE_FILES CONFIGURE_DEPENDS RELATIVE "${CMAKE_CURRENT_SOURCE_DIR}/src/export/templates"
     "${CMAKE_CURRENT_SOURCE_DIR}/src/export/templates/*")
list(FILTER GLINT_TEMPLATE_FILES EXCLUDE REGEX "__pycache__|\\.pyc$")
glint_embed_text(export/export_templates.hpp glint::export_detail::templates
                 "${CMAKE_CURRENT_SOURCE_DIR}/src/export/templates" ${GLINT_TEMPLATE_FILES})

add_library(glint_core STATIC ${GLINT_CORE_SOURCES} ${GLINT_CORE_HEADERS} ${GLINT_EMBEDDED_HEADERS})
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
