# Numbered C++ examples, each paired with a Python one of the same number; ctest runs them all.
function(vamm_add_example name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(example_${name} ${name}.cpp)
  target_link_libraries(example_${name} PRIVATE vamm::vamm vamm_warnings ${ARG_LIBS})
  target_compile_definitions(example_${name} PRIVATE VAMM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_test(NAME example_${name} COMMAND example_${name})
  set_tests_properties(example_${name} PROPERTIES LABELS example)
endfunction()
