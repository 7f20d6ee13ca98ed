# Glint::core — the Qt-free library, in floors (docs/architecture.md): one static library
# per floor, each linking only the floors below it,
#
#   glint_base    math, anim, shape, rule (the per-texel rule and the lookup), error.hpp
#   glint_io      images, meshes, shot import
#   glint_bake    direction tables, the CPU baker, layouts, the layers' masks
#   glint_graph   the document, node types, evaluation, presets, a frame's inputs
#   glint_render  the OpenGL renderer and the headless EGL context (the only GL link)
#   glint_export  glint export's packages and the engine templates
#
# and Glint::core, the umbrella the programs, the Studio and the tests link. A floor sees
# only its own headers and those of the floors it links: each has an include root of its
# own in the build tree (floors/NAME/include, links to its folders of core/include/glint
# and core/src), so an #include that runs up a floor does not find the file and the build
# fails.

# Text files built in as string constants (cmake/EmbedText.cmake): `glint_embed_text(HEADER
# NAMESPACE DIR FILES...)` writes HEADER (a path in the build tree) from DIR/FILES.
function(glint_embed_text out namespace dir)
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
endfunction()

set(GLINT_FLOORS_DIR "${CMAKE_CURRENT_BINARY_DIR}/floors")

# A symbolic link at `link` to `target`, made anew (only the link is ever removed).
function(glint_link target link)
  if(IS_SYMLINK "${link}")
    file(REMOVE "${link}")
  endif()
  file(CREATE_LINK "${target}" "${link}" SYMBOLIC)
endfunction()

# glint_floor(NAME DIRS d... [PUBLIC_SRC d...] [SOURCES generated...] LINKS floors...):
# the library glint_NAME of core/src/D/*.cpp for each D, its public headers
# core/include/glint/D/ (included as "glint/D/..."), its own core/src/D/ for its sources
# ("D/..."); PUBLIC_SRC folders of core/src it shows the floors above too ("rule/...").
function(glint_floor name)
  cmake_parse_arguments(F "" "" "DIRS;PUBLIC_SRC;SOURCES;LINKS" ${ARGN})
  set(root "${GLINT_FLOORS_DIR}/${name}")
  file(MAKE_DIRECTORY "${root}/include/glint" "${root}/src" "${root}/public_src")
  set(sources ${F_SOURCES})
  foreach(d IN LISTS F_DIRS)
    file(GLOB_RECURSE s CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/${d}/*.cpp"
                                          "${CMAKE_CURRENT_SOURCE_DIR}/src/${d}/*.hpp"
                                          "${CMAKE_CURRENT_SOURCE_DIR}/include/glint/${d}/*.hpp")
    list(APPEND sources ${s})
    if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/include/glint/${d}")
      glint_link("${CMAKE_CURRENT_SOURCE_DIR}/include/glint/${d}" "${root}/include/glint/${d}")
    endif()
    if(d IN_LIST F_PUBLIC_SRC)
      glint_link("${CMAKE_CURRENT_SOURCE_DIR}/src/${d}" "${root}/public_src/${d}")
    else()
      glint_link("${CMAKE_CURRENT_SOURCE_DIR}/src/${d}" "${root}/src/${d}")
    endif()
  endforeach()
  add_library(glint_${name} STATIC ${sources})
  target_include_directories(glint_${name}
    PUBLIC "$<BUILD_INTERFACE:${root}/include>" "$<BUILD_INTERFACE:${root}/public_src>"
           "$<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated/${name}/public>"
    PRIVATE "${root}/src" "${CMAKE_CURRENT_BINARY_DIR}/generated/${name}/private")
  target_link_libraries(glint_${name} PUBLIC ${F_LINKS})
  target_compile_features(glint_${name} PUBLIC cxx_std_20)
  glint_set_warnings(glint_${name})
endfunction()

# The per-texel rule (core/src/rule/highlight_rule.glsl) is C++ and GLSL at once: the
# baker includes it as code, the renderer and the exports take it, and Glint's lookup
# (lookup.glsl), as text (rule/rule_glsl.hpp).
set(GLINT_RULE_TEXT "${CMAKE_CURRENT_BINARY_DIR}/generated/base/public/rule/rule_text.hpp")
glint_embed_text("${GLINT_RULE_TEXT}" glint::rule::text "${CMAKE_CURRENT_SOURCE_DIR}/src/rule"
                 highlight_rule.glsl texture_space.glsl lookup.glsl)

# The renderer's shaders (core/src/render/shaders/).
set(GLINT_SHADERS_HEADER "${CMAKE_CURRENT_BINARY_DIR}/generated/render/private/render/shader_files.hpp")
glint_embed_text("${GLINT_SHADERS_HEADER}" glint::render::shaders "${CMAKE_CURRENT_SOURCE_DIR}/src/render/shaders"
                 lookup_inputs.glsl cube.frag model.vert model.frag skinning.vert tile.vert fullscreen.vert line.vert line.frag
                 encode.frag)

# The engine templates: the code of the export packages in the engines' own languages
# (core/src/export/templates/, docs/architecture.md "Engine templates"). Every file there
# is built in; the writers in core/src/export put the package's values into them.
file(GLOB_RECURSE GLINT_TEMPLATE_FILES CONFIGURE_DEPENDS RELATIVE "${CMAKE_CURRENT_SOURCE_DIR}/src/export/templates"
     "${CMAKE_CURRENT_SOURCE_DIR}/src/export/templates/*")
list(FILTER GLINT_TEMPLATE_FILES EXCLUDE REGEX "__pycache__|\\.pyc$")
set(GLINT_TEMPLATES_HEADER "${CMAKE_CURRENT_BINARY_DIR}/generated/export/private/export/export_templates.hpp")
glint_embed_text("${GLINT_TEMPLATES_HEADER}" glint::export_detail::templates
                 "${CMAKE_CURRENT_SOURCE_DIR}/src/export/templates" ${GLINT_TEMPLATE_FILES})

# The floors, bottom up. GLM appears in public headers; the file-format libraries stay
# private to io, GL and EGL to render. OpenImageIO is not among them: it lives in
# glint-oiio.so, opened on first use (below).
glint_floor(base DIRS math anim shape rule PUBLIC_SRC rule SOURCES "${GLINT_RULE_TEXT}"
                 "${CMAKE_CURRENT_SOURCE_DIR}/src/error.cpp" "${CMAKE_CURRENT_SOURCE_DIR}/include/glint/error.hpp"
            LINKS glm::glm Threads::Threads)
glint_link("${CMAKE_CURRENT_SOURCE_DIR}/include/glint/error.hpp" "${GLINT_FLOORS_DIR}/base/include/glint/error.hpp")
target_compile_definitions(glint_base PUBLIC GLM_FORCE_XYZW_ONLY)

glint_floor(io DIRS io LINKS glint_base)
target_link_libraries(glint_io PRIVATE nlohmann_json::nlohmann_json PNG::PNG OpenEXR::OpenEXR OpenMeshCore
                                       assimp::assimp ${CMAKE_DL_LIBS})

# The shape operations, one file each in core/src/bake/operations/ (glint/bake/operation.hpp),
# listed for their registry (core/src/bake/operation.cpp) as bake/operation_list.inc: a new
# operation's file is found here, nothing else lists it.
file(GLOB GLINT_OPERATION_FILES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/bake/operations/*.cpp")
list(SORT GLINT_OPERATION_FILES)
set(GLINT_OPERATION_LIST "// Generated by core/CMakeLists.txt from core/src/bake/operations/: do not edit.\n")
foreach(f IN LISTS GLINT_OPERATION_FILES)
  get_filename_component(op "${f}" NAME_WE)
  string(APPEND GLINT_OPERATION_LIST "GLINT_OPERATION(${op})\n")
endforeach()
file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/operation_list.inc.new" "${GLINT_OPERATION_LIST}")
configure_file("${CMAKE_CURRENT_BINARY_DIR}/operation_list.inc.new"
               "${CMAKE_CURRENT_BINARY_DIR}/generated/bake/private/bake/operation_list.inc" COPYONLY)

glint_floor(bake DIRS bake LINKS glint_io)

glint_floor(graph DIRS graph LINKS glint_bake)
target_link_libraries(glint_graph PRIVATE nlohmann_json::nlohmann_json)

glint_floor(render DIRS render SOURCES "${GLINT_SHADERS_HEADER}" LINKS glint_graph)
target_link_libraries(glint_render PRIVATE PkgConfig::EPOXY PkgConfig::EGL)

glint_floor(export DIRS export SOURCES "${GLINT_TEMPLATES_HEADER}" LINKS glint_graph)
# zlib: Godot's baked faces and the Blender add-on's zip (src/export/archive.cpp).
target_link_libraries(glint_export PRIVATE nlohmann_json::nlohmann_json ZLIB::ZLIB)

add_library(glint_core INTERFACE)
add_library(Glint::core ALIAS glint_core)
target_link_libraries(glint_core INTERFACE glint_render glint_export)

# glint-oiio.so: the OpenImageIO adapter that glint_io opens the first time it reads a
# texture or a TIFF file (core/src/io/oiio_module.hpp; docs/architecture.md). Built into
# lib/glint/ of the build tree, the layout it is installed in (bin/../lib/glint/).
add_library(glint-oiio MODULE "${CMAKE_CURRENT_SOURCE_DIR}/oiio_module/glint_oiio.cpp")
set_target_properties(glint-oiio PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden
  LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/lib/glint")
target_include_directories(glint-oiio PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/src")
target_compile_features(glint-oiio PRIVATE cxx_std_20)
target_link_libraries(glint-oiio PRIVATE OpenImageIO::OpenImageIO)
glint_set_warnings(glint-oiio)
add_dependencies(glint_io glint-oiio)
target_compile_definitions(glint_io PRIVATE GLINT_OIIO_MODULE_BUILD_PATH="$<TARGET_FILE:glint-oiio>")
