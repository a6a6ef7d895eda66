# Target-scoped warnings: our code is warnings-clean, third-party headers are included as SYSTEM.
function(rheoshape_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  if(RHEOSHAPE_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
