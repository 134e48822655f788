# Warning and sanitizer flags as an INTERFACE target, so no global CMAKE_CXX_FLAGS are edited.
add_library(vamm_warnings INTERFACE)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(vamm_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                                 -Wno-sign-conversion $<$<BOOL:${VAMM_WERROR}>:-Werror>)
  if(VAMM_SANITIZE)
    target_compile_options(vamm_warnings INTERFACE -fsanitize=address,undefined -fno-sanitize-recover=all
                                                   -fno-omit-frame-pointer)
    target_link_options(vamm_warnings INTERFACE -fsanitize=address,undefined)
  endif()
endif()
