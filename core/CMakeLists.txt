# Glint::core — the Qt-free library: math, shape, bake, io, graph (DESIGN.md section 3).
file(GLOB_RECURSE GLINT_CORE_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
file(GLOB_RECURSE GLINT_CORE_HEADERS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/include/*.hpp")

add_library(glint_core STATIC ${GLINT_CORE_SOURCES} ${GLINT_CORE_HEADERS})
add_library(Glint::core ALIAS glint_core)
target_include_directories(glint_core PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include"
                                      PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/src")
target_compile_features(glint_core PUBLIC cxx_std_20)
# GLM appears in public headers; the file-format libraries stay private.
target_link_libraries(glint_core
  PUBLIC glm::glm Threads::Threads
  PRIVATE nlohmann_json::nlohmann_json OpenImageIO::OpenImageIO OpenMeshCore
          assimp::assimp PkgConfig::EPOXY PkgConfig::EGL)
target_compile_definitions(glint_core PUBLIC GLM_FORCE_XYZW_ONLY)
glint_set_warnings(glint_core)
