# One place for the compile options every project target gets (warnings, -march, sanitizers).
# Generated IDL code and third-party headers are exempt: they are linked as SYSTEM or built separately.
function(surveyor_target_defaults target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)
  if(SURVEYOR_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(SURVEYOR_NATIVE)
    target_compile_options(${target} PRIVATE -march=native)
  endif()
  if(SURVEYOR_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer
                                             -fno-sanitize-recover=undefined)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
  target_include_directories(${target} PUBLIC ${PROJECT_SOURCE_DIR})
endfunction()
