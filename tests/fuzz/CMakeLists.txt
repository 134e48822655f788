# libFuzzer targets, built apart from the main tree because they need clang (-fsanitize=fuzzer) and
# always run under AddressSanitizer + UndefinedBehaviorSanitizer:
#   cmake -S tests/fuzz -B build/fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++
# Each fuzz_<name>.cpp becomes an executable fuzz_<name>, seeded from corpus/<name>/ (and dictionaries
# <name>.dict where present). ctest replays every seed corpus once; `make test-fuzz` fuzzes for a bounded time.
cmake_minimum_required(VERSION 3.22)
project(vamm_fuzz LANGUAGES CXX)

if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "libFuzzer needs clang: configure with -DCMAKE_CXX_COMPILER=clang++")
endif()
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

# The library itself, as a subproject: only its targets (vamm::vamm, vamm::urdf), none of its tests.
add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/../.. vamm EXCLUDE_FROM_ALL)

set(VAMM_FUZZ_SANITIZERS -fsanitize=fuzzer,address,undefined)
enable_testing()

function(vamm_add_fuzzer source)
  get_filename_component(target ${source} NAME_WE)
  string(REGEX REPLACE "^fuzz_" "" name ${target})
  add_executable(${target} ${source})
  target_link_libraries(${target} PRIVATE vamm::vamm ${ARGN})
  target_compile_features(${target} PRIVATE cxx_std_17)
  target_compile_options(${target} PRIVATE ${VAMM_FUZZ_SANITIZERS} -fno-sanitize-recover=all
                                           -fno-omit-frame-pointer -Wall -Wextra -Wpedantic)
  target_link_options(${target} PRIVATE ${VAMM_FUZZ_SANITIZERS})
  target_compile_definitions(${target} PRIVATE VAMM_SOURCE_DIR="${PROJECT_SOURCE_DIR}/../..")
  # Replaying the committed corpus is a regression test: every seed once, no mutation.
  add_test(NAME ${target}_corpus COMMAND ${target} -runs=0 ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
endfunction()

file(GLOB VAMM_FUZZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
foreach(source ${VAMM_FUZZ_SOURCES})
  get_filename_component(target ${source} NAME_WE)
  if(target MATCHES "urdf")
    if(TARGET vamm::urdf)
      vamm_add_fuzzer(${source} vamm::urdf)
    endif()
  else()
    vamm_add_fuzzer(${source})
  endif()
endforeach()
