# Writes OUTPUT: a C++ header holding text files as constants, so that code in other
# languages lives in files of its own and is still built into the programs. Run by the
# build (core/CMakeLists.txt, glint_embed_text) whenever one of the files changes:
#   cmake -DOUTPUT=H -DNAMESPACE=NS -DROOT=DIR -DFILES=a,b/c.ext -DSOURCE=core/src/... -P EmbedText.cmake
# ROOT/a becomes `inline constexpr std::string_view kA` in namespace NS, ROOT/b/c.ext
# `kBCExt` (the path's letters and digits, each part capitalized), holding the file's
# bytes as they are. SOURCE names ROOT in the header's comment.
string(REPLACE "," ";" files "${FILES}")
set(body "")
foreach(f IN LISTS files)
  file(READ "${ROOT}/${f}" text)
  string(FIND "${text}" ")GLINT_EMBED\"" clash)
  if(NOT clash EQUAL -1)
    message(FATAL_ERROR "${ROOT}/${f} contains the raw-string terminator )GLINT_EMBED\"")
  endif()
  string(REGEX REPLACE "[^A-Za-z0-9]+" ";" parts "${f}")
  set(name "k")
  foreach(p IN LISTS parts)
    string(SUBSTRING "${p}" 0 1 first)
    string(SUBSTRING "${p}" 1 -1 rest)
    string(TOUPPER "${first}" first)
    string(APPEND name "${first}${rest}")
  endforeach()
  string(APPEND body "// ${SOURCE}/${f}\ninline constexpr std::string_view ${name} = R\"GLINT_EMBED(${text})GLINT_EMBED\";\n")
endforeach()
set(content "#pragma once\n// Generated from ${SOURCE} by cmake/EmbedText.cmake: do not edit.\n#include <string_view>\n\nnamespace ${NAMESPACE} {\n\n${body}\n}  // namespace ${NAMESPACE}\n")
if(EXISTS "${OUTPUT}")
  file(READ "${OUTPUT}" old)
endif()
if(NOT "${old}" STREQUAL "${content}")
  file(WRITE "${OUTPUT}" "${content}")
endif()
