# rockdem_set_warnings(target): the warning set every rockdem target is built with.
# -ffp-contract=off: no fused multiply-add contraction, so that the result of a step does not depend on
# what the compiler chose to fuse (bitwise determinism across builds of the same code and across threads).
function(rockdem_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wno-unknown-pragmas
                                           -ffp-contract=off)
  if(ROCKDEM_WARNINGS_AS_ERRORS)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
