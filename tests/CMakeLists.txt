find_package(Catch2 2 REQUIRED)
include(Catch)

# Debian's Catch2 main library is built for the host only; a cross build compiles main from the header.
if(CMAKE_CROSSCOMPILING)
  add_library(vamm_catch_main STATIC catch_main.cpp)
  target_link_libraries(vamm_catch_main PUBLIC Catch2::Catch2)
  set(VAMM_CATCH_MAIN vamm_catch_main)
else()
  set(VAMM_CATCH_MAIN Catch2::Catch2WithMain)
endif()

# One Catch2 executable per file. tests/core/test_<header>.cpp mirrors include/vamm/<header>.hpp and
# needs Eigen only (it is also cross-built for firmware targets); tests/integration/ may use urdfdom,
# MuJoCo and the simulation harness.
function(vamm_add_test source)
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE vamm::vamm vamm_warnings ${VAMM_CATCH_MAIN} ${ARGN})
  target_compile_definitions(${name} PRIVATE VAMM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  catch_discover_tests(${name} DISCOVERY_MODE PRE_TEST TEST_PREFIX "${name}: ")
endfunction()

file(GLOB VAMM_CORE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/test_*.cpp)
foreach(source ${VAMM_CORE_TESTS})
  vamm_add_test(${source})
endforeach()
# The firmware's two units (one per scalar type) are linked in and called through their entry points.
target_sources(test_firmware_cycle PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/firmware/controller_cycle_float.cpp
                                           ${CMAKE_CURRENT_SOURCE_DIR}/firmware/controller_cycle_double.cpp)
# Built the way firmware builds the core, so that configuration errors are shown refused without throwing.
target_compile_options(test_no_exceptions PRIVATE -fno-exceptions -fno-rtti)
target_compile_definitions(test_no_exceptions PRIVATE CATCH_CONFIG_DISABLE_EXCEPTIONS)

if(CMAKE_CROSSCOMPILING)
  return()
endif()

set(VAMM_INTEGRATION_LIBS)
if(VAMM_HAVE_URDF)
  list(APPEND VAMM_INTEGRATION_LIBS vamm::urdf)
endif()
if(VAMM_HAVE_SIM)
  list(APPEND VAMM_INTEGRATION_LIBS vamm::sim)
elseif(TARGET mujoco::mujoco)
  list(APPEND VAMM_INTEGRATION_LIBS mujoco::mujoco)
endif()
file(GLOB VAMM_INTEGRATION_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/integration/test_*.cpp)
foreach(source ${VAMM_INTEGRATION_TESTS})
  vamm_add_test(${source} ${VAMM_INTEGRATION_LIBS})
endforeach()
