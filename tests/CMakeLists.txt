find_package(Catch2 2 REQUIRED)
include(Catch)

# One Catch2 executable per core header, tests/core/test_<name>.cpp, mirroring include/vamm/.
function(vamm_add_test name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(test_${name} ${CMAKE_CURRENT_SOURCE_DIR}/core/test_${name}.cpp)
  target_link_libraries(test_${name} PRIVATE vamm::vamm vamm_warnings Catch2::Catch2WithMain ${ARG_LIBS})
  target_compile_definitions(test_${name} PRIVATE VAMM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  catch_discover_tests(test_${name} DISCOVERY_MODE PRE_TEST)
endfunction()

vamm_add_test(error)
