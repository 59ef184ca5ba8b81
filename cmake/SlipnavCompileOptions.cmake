# Warnings and sanitizers on a private interface target, never on global flags.
add_library(slipnav_warnings INTERFACE)
target_compile_options(slipnav_warnings INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion>)
if(SLIPNAV_SANITIZE)
  target_compile_options(slipnav_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                                    -fno-sanitize-recover=undefined)
  target_link_options(slipnav_warnings INTERFACE -fsanitize=address,undefined)
endif()
if(SLIPNAV_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SLIPNAV_FUZZ needs clang (libFuzzer): configure with the fuzz preset")
  endif()
  # Coverage feedback for libFuzzer in every library the targets read through.
  target_compile_options(slipnav_warnings INTERFACE -fsanitize=fuzzer-no-link)
endif()
# Linked as $<BUILD_INTERFACE:slipnav_warnings>: never exported to consumers.
