# `cmake --install` rules and the CPack Debian package (README.md, "Install the package").
#
#   bin/          glint, glint-studio, glint-player
#   share/glint/  the bundled presets and the generated sample hair mesh
#   share/doc/glint/  README, docs/*.md and their images (Help ▸ User Guide shows studio.md)
#   share/applications/glint-studio.desktop, share/icons/hicolor/scalable/apps/glint-studio.svg,
#   share/mime/packages/glint-preset.xml (application/x-glint-preset: a double-click on a
#   preset opens Studio)
#
# Debian's shared-mime-info, desktop-file-utils and hicolor-icon-theme update their caches
# through dpkg triggers, so the package needs no maintainer scripts.
include(GNUInstallDirs)

set(GLINT_INSTALL_DATADIR "${CMAKE_INSTALL_DATADIR}/glint")
set(GLINT_INSTALL_DOCDIR "${CMAKE_INSTALL_DATADIR}/doc/glint")

install(TARGETS glint RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}" COMPONENT glint)
# The OpenImageIO module, where the programs look for it: bin/../lib/glint/
# (core/src/io/oiio_loader.cpp).
install(TARGETS glint-oiio LIBRARY DESTINATION "lib/glint" COMPONENT glint)
if(TARGET glint-studio)
  install(TARGETS glint-studio RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}" COMPONENT glint)
endif()
if(TARGET glint-player)
  install(TARGETS glint-player RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}" COMPONENT glint)
endif()

file(GLOB _glint_install_presets CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/resources/presets/*.json")
install(FILES ${_glint_install_presets} "${GLINT_RESOURCE_BUILD_DIR}/hair_sample.obj"
        DESTINATION "${GLINT_INSTALL_DATADIR}" COMPONENT glint)

file(GLOB _glint_install_docs CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/docs/*.md" "${PROJECT_SOURCE_DIR}/docs/*.json")
install(FILES "${PROJECT_SOURCE_DIR}/README.md" ${_glint_install_docs} DESTINATION "${GLINT_INSTALL_DOCDIR}" COMPONENT glint)
install(DIRECTORY "${PROJECT_SOURCE_DIR}/docs/images" DESTINATION "${GLINT_INSTALL_DOCDIR}" COMPONENT glint)

install(FILES "${PROJECT_SOURCE_DIR}/packaging/glint-studio.desktop"
        DESTINATION "${CMAKE_INSTALL_DATADIR}/applications" COMPONENT glint)
install(FILES "${PROJECT_SOURCE_DIR}/packaging/glint-studio.svg"
        DESTINATION "${CMAKE_INSTALL_DATADIR}/icons/hicolor/scalable/apps" COMPONENT glint)
install(FILES "${PROJECT_SOURCE_DIR}/packaging/glint-preset.xml"
        DESTINATION "${CMAKE_INSTALL_DATADIR}/mime/packages" COMPONENT glint)

# The installed Studio finds its resources and docs relative to its own folder.
file(RELATIVE_PATH GLINT_INSTALL_DATA_FROM_BIN "/${CMAKE_INSTALL_BINDIR}" "/${GLINT_INSTALL_DATADIR}")
file(RELATIVE_PATH GLINT_INSTALL_DOC_FROM_BIN "/${CMAKE_INSTALL_BINDIR}" "/${GLINT_INSTALL_DOCDIR}")
if(TARGET glint-studio)
  target_compile_definitions(glint-studio PRIVATE
    GLINT_STUDIO_INSTALLED_RESOURCE_RELDIR="${GLINT_INSTALL_DATA_FROM_BIN}"
    GLINT_STUDIO_INSTALLED_DOC_RELDIR="${GLINT_INSTALL_DOC_FROM_BIN}"
    GLINT_STUDIO_SOURCE_DOC_DIR="${PROJECT_SOURCE_DIR}/docs")
endif()

set(CPACK_GENERATOR "DEB")
set(CPACK_PACKAGE_NAME "glint")
set(CPACK_PACKAGE_VENDOR "Glint")
set(CPACK_PACKAGE_CONTACT "Glint developers <glint@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Parametric stylized hair highlights: Glint Studio, the glint CLI and glint-player")
set(CPACK_PACKAGE_DESCRIPTION
    "Glint authors stylized anime highlights (the angel ring on hair) after Tanaka et al., SIGGRAPH 2014: "
    "draw them in Glint Studio, bake cube-map sequences with the glint command line on a farm, play them "
    "with glint-player. Includes the sample hair and its presets.")
set(CPACK_PACKAGE_VERSION "${PROJECT_VERSION}")
set(CPACK_PACKAGING_INSTALL_PREFIX "/usr")
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION "graphics")
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)   # dpkg-shlibdeps (dpkg-dev) names the library packages
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "xvfb, xauth, shared-mime-info, desktop-file-utils")
set(CPACK_DEBIAN_COMPRESSION_TYPE "gzip")
include(CPack)
