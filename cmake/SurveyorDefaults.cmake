# One place for the compile options every project target gets (warnings, -march, sanitizers, fuzzing).
# Generated IDL code and third-party headers are exempt: they are linked as SYSTEM or built separately.
# The flags and the reasons for the choices are in docs/QUALITY.md.

# The warnings every project target is held to. -Wconversion catches silent narrowing (double -> float,
# int64 -> int, int -> float); -Wsign-conversion catches int <-> size_t mix-ups (gcc's -Wconversion leaves
# them out in C++, clang's includes them). docs/QUALITY.md has the flags and what they found.
set(SURVEYOR_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wconversion -Wsign-conversion)

# Targets that SURVEYOR_WERROR does not (yet) hold to -Werror: their warnings are still reported. Each entry
# is work in progress owned elsewhere; docs/QUALITY.md lists the warnings. Remove an entry once it is clean.
set(SURVEYOR_WERROR_PENDING)

if(SURVEYOR_FUZZ AND NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SURVEYOR_FUZZ needs clang (libFuzzer): configure with CC=clang CXX=clang++")
endif()

function(surveyor_target_defaults target)
  target_compile_options(${target} PRIVATE ${SURVEYOR_WARNINGS})
  if(SURVEYOR_WERROR AND NOT target IN_LIST SURVEYOR_WERROR_PENDING)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(SURVEYOR_NATIVE)
    target_compile_options(${target} PRIVATE -march=native)
  endif()
  if(SURVEYOR_SANITIZE OR SURVEYOR_FUZZ)
    # UBSan aborts on the first error (no recovery), so a test or a fuzz run fails on it; libstdc++'s
    # assertions add bounds checks to operator[] that ASan cannot see (inside a vector's capacity).
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer
                                             -fno-sanitize-recover=undefined)
    target_compile_definitions(${target} PRIVATE _GLIBCXX_ASSERTIONS)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
  if(SURVEYOR_FUZZ)
    # Coverage instrumentation for libFuzzer in every project library; fuzz/ links -fsanitize=fuzzer itself.
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link)
  endif()
  target_include_directories(${target} PUBLIC ${PROJECT_SOURCE_DIR})
endfunction()
