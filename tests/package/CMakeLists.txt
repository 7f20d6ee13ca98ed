# The Debian package, built, installed on this machine, run and removed (label package;
# README.md, "Install the package"). Needs root (dpkg -i); only in the regular build: a
# package of the sanitizer build would be of no use to anybody.
if(NOT GLINT_SANITIZE AND TARGET glint-studio AND TARGET glint-player)
  find_program(GLINT_XVFB_RUN_PKG xvfb-run)
  add_test(NAME package_deb
    COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/test_package.sh" "${PROJECT_BINARY_DIR}"
            "${CMAKE_CURRENT_BINARY_DIR}/scratch" "${PROJECT_VERSION}" "${GLINT_XVFB_RUN_PKG}")
  set_tests_properties(package_deb PROPERTIES LABELS package RESOURCE_LOCK xvfb SKIP_RETURN_CODE 77
    ENVIRONMENT "QT_QPA_PLATFORM=xcb;LIBGL_ALWAYS_SOFTWARE=1")
endif()
