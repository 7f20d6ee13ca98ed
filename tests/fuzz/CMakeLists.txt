# libFuzzer harnesses (configured only with -DGLINT_FUZZ=ON; scripts/fuzz.sh builds and
# runs them, docs/security.md describes them).
#
# Convention: every harness is a file fuzz_<name>.cpp here defining LLVMFuzzerTestOneInput;
# it builds the target fuzz_<name>; its seed corpus (small committed files, and every
# crash found, kept as a regression input) is corpus/<name>/; an optional libFuzzer
# dictionary is <name>.dict and optional extra libFuzzer flags (one per line, e.g.
# -max_len=65536) are <name>.options.
file(GLOB GLINT_FUZZ_HARNESSES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp")
add_custom_target(fuzz_all)
foreach(_src IN LISTS GLINT_FUZZ_HARNESSES)
  get_filename_component(_target "${_src}" NAME_WE)
  add_executable(${_target} "${_src}")
  target_link_libraries(${_target} PRIVATE Glint::core nlohmann_json::nlohmann_json OpenImageIO::OpenImageIO)
  # Glint's own files (farm plans, manifests) are read by the glint command's code.
  if(_target MATCHES "^fuzz_farm_")
    target_link_libraries(${_target} PRIVATE glint_cli)
  endif()
  target_link_options(${_target} PRIVATE -fsanitize=fuzzer)
  glint_set_warnings(${_target})
  add_dependencies(fuzz_all ${_target})
endforeach()
