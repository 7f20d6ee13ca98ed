# glint_set_warnings(target): the project's warning set, PRIVATE to the target.
function(glint_set_warnings target)
  target_compile_options(${target} PRIVATE
    -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wsign-conversion
    -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual
    -Wdouble-promotion -Wimplicit-fallthrough)
  if(GLINT_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
