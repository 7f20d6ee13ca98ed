# All dependencies come from Debian 12 packages (scripts/setup-deps.sh installs them).
find_package(Threads REQUIRED)
find_package(glm CONFIG REQUIRED)
find_package(nlohmann_json 3.10 CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(OpenImageIO CONFIG REQUIRED)
find_package(PNG REQUIRED)
find_package(ZLIB REQUIRED)
find_package(OpenEXR CONFIG REQUIRED)
find_package(OpenMesh CONFIG REQUIRED)
find_package(assimp CONFIG REQUIRED)

# The renderer (core/render): OpenGL through libepoxy, headless contexts through EGL.
find_package(PkgConfig REQUIRED)
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
if(GLINT_BUILD_PLAYER)
  find_package(glfw3 3.3 CONFIG REQUIRED)
endif()
if(GLINT_BUILD_STUDIO)
  find_package(Qt6 6.4 REQUIRED COMPONENTS Core Gui Widgets OpenGL OpenGLWidgets Test)
endif()

# Debian 12's OpenImageIO package lists /usr/include/opencv4 in its imported target's
# include directories although OpenCV is not a dependency; CMake then refuses to
# configure when that folder does not exist. Keep only the directories that exist.
foreach(_glint_oiio_target OpenImageIO::OpenImageIO OpenImageIO::OpenImageIO_Util)
  if(TARGET ${_glint_oiio_target})
    foreach(_glint_prop INTERFACE_INCLUDE_DIRECTORIES INTERFACE_SYSTEM_INCLUDE_DIRECTORIES)
      get_target_property(_glint_dirs ${_glint_oiio_target} ${_glint_prop})
      if(_glint_dirs)
        set(_glint_kept "")
        foreach(_glint_dir IN LISTS _glint_dirs)
          if(NOT _glint_dir MATCHES "opencv" AND EXISTS "${_glint_dir}")
            list(APPEND _glint_kept "${_glint_dir}")
          endif()
        endforeach()
        set_target_properties(${_glint_oiio_target} PROPERTIES ${_glint_prop} "${_glint_kept}")
      endif()
    endforeach()
  endif()
endforeach()

