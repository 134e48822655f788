# vamm_benchmarks: Google Benchmark cases of the core and, measured side by side in the same run, the
# peers (Orocos KDL through kdl_parser, a plain Eigen::JacobiSVD pseudo-inverse). Built with the
# project's default flags (portable, no -march=native); `make bench` runs it and writes JSON results
# under benchmarks/results/. The smoke test below only checks that it runs, that the cross-checks pass
# and that ours do not allocate.
find_package(benchmark QUIET)
find_package(orocos_kdl QUIET)
find_path(VAMM_KDL_PARSER_INCLUDE_DIR kdl_parser/kdl_parser.hpp)
find_library(VAMM_KDL_PARSER_LIBRARY kdl_parser)
find_library(VAMM_OROCOS_KDL_LIBRARY NAMES orocos-kdl HINTS ${orocos_kdl_LIBRARY_DIRS})
find_library(VAMM_TINYXML_LIBRARY tinyxml)
find_library(VAMM_TINYXML2_LIBRARY tinyxml2)

set(VAMM_BENCH_MISSING)
foreach(item benchmark_FOUND VAMM_KDL_PARSER_INCLUDE_DIR VAMM_KDL_PARSER_LIBRARY VAMM_OROCOS_KDL_LIBRARY
             VAMM_TINYXML_LIBRARY VAMM_TINYXML2_LIBRARY)
  if(NOT ${item})
    list(APPEND VAMM_BENCH_MISSING ${item})
  endif()
endforeach()
if(VAMM_BENCH_MISSING OR CMAKE_CROSSCOMPILING)
  message(STATUS "vamm: benchmarks not built (missing: ${VAMM_BENCH_MISSING}; "
                 "Debian libbenchmark-dev liborocos-kdl-dev libkdl-parser-dev)")
  return()
endif()

add_library(vamm_kdl_peer INTERFACE)
target_include_directories(vamm_kdl_peer SYSTEM INTERFACE ${VAMM_KDL_PARSER_INCLUDE_DIR} ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(vamm_kdl_peer INTERFACE ${VAMM_KDL_PARSER_LIBRARY} ${VAMM_OROCOS_KDL_LIBRARY}
                                              ${VAMM_TINYXML_LIBRARY} ${VAMM_TINYXML2_LIBRARY})

file(GLOB VAMM_BENCH_CASES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
set(VAMM_BENCH_SOURCES main.cpp allocation_counter.cpp kdl_peer.cpp ${VAMM_BENCH_CASES})

string(TOUPPER "${CMAKE_BUILD_TYPE}" VAMM_BENCH_CONFIG)
function(vamm_add_benchmark_executable name flags)
  add_executable(${name} ${VAMM_BENCH_SOURCES})
  target_link_libraries(${name} PRIVATE vamm::vamm vamm_warnings vamm_kdl_peer benchmark::benchmark)
  target_compile_options(${name} PRIVATE ${flags})
  string(JOIN " " recorded ${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${VAMM_BENCH_CONFIG}} ${flags})
  target_compile_definitions(${name} PRIVATE VAMM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             VAMM_BENCH_COMPILER="${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}"
                             VAMM_BENCH_FLAGS="${recorded}")
endfunction()

vamm_add_benchmark_executable(vamm_benchmarks "")
# The same cases built for this machine's instruction set, reported beside the portable numbers by
# `make bench`; not part of the default build.
# Eigen's alignment stays at the 16 bytes that Debian's KDL was built with: KDL allocates the
# Eigen vectors it shares with us, and a wider alignment assumed here crashes on them. GCC 12 reports
# a false maybe-uninitialized inside its own AVX-512 intrinsics under Eigen.
vamm_add_benchmark_executable(vamm_benchmarks_native "-march=native;-DEIGEN_MAX_ALIGN_BYTES=16;-Wno-maybe-uninitialized")
set_target_properties(vamm_benchmarks_native PROPERTIES EXCLUDE_FROM_ALL ON)

# The controller in the loop of the MuJoCo door scene, timed as a real-time factor.
if(VAMM_HAVE_SIM)
  add_executable(vamm_sim_closed_loop sim_closed_loop.cpp)
  target_link_libraries(vamm_sim_closed_loop PRIVATE vamm::vamm vamm::sim vamm_warnings)
  add_test(NAME vamm_sim_closed_loop_smoke COMMAND vamm_sim_closed_loop --seconds=0.5 --repetitions=1)
  set_tests_properties(vamm_sim_closed_loop_smoke PROPERTIES LABELS benchmark TIMEOUT 120)
endif()

add_test(NAME vamm_benchmarks_smoke COMMAND vamm_benchmarks --benchmark_min_time=0.002 --benchmark_filter=.)
set_tests_properties(vamm_benchmarks_smoke PROPERTIES LABELS benchmark TIMEOUT 120)
