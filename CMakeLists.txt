cmake_minimum_required(VERSION 3.22)
# The one version source: pyproject.toml reads it from here, the headers get it through version.hpp.
project(vamm VERSION 0.1.0 LANGUAGES CXX)

if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(VAMM_TOP_LEVEL ON)
else()
  set(VAMM_TOP_LEVEL OFF)
endif()

option(VAMM_BUILD_TESTS "Build the Catch2 suite" ${VAMM_TOP_LEVEL})
option(VAMM_BUILD_SIM "Build the MuJoCo 2.2 harness (when MuJoCo is found)" ${VAMM_TOP_LEVEL})
option(VAMM_SIM_RENDER "Offscreen rendering in vamm::sim (when OSMesa is found)" ON)
option(VAMM_BUILD_PYTHON "Build the pybind11 module vamm._core" ${VAMM_TOP_LEVEL})
option(VAMM_BUILD_BENCHMARKS "Build the benchmark executables" ${VAMM_TOP_LEVEL})
option(VAMM_BUILD_EXAMPLES "Build the C++ examples" ${VAMM_TOP_LEVEL})
option(VAMM_WERROR "Treat warnings as errors (on under CI)" OFF)
option(VAMM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(VammWarnings)
include(GNUInstallDirs)

# Eigen from the system; where it has none (a pip build elsewhere), from PyPI's cmeel-eigen, which
# pyproject.toml lists among the build requirements.
find_package(Eigen3 3.3 QUIET NO_MODULE)
if(NOT Eigen3_FOUND)
  find_package(Python COMPONENTS Interpreter)
  execute_process(COMMAND ${Python_EXECUTABLE} -m cmeel cmake OUTPUT_VARIABLE VAMM_CMEEL_PREFIX
                  OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE VAMM_CMEEL_RESULT ERROR_QUIET)
  if(VAMM_CMEEL_RESULT EQUAL 0)
    list(APPEND CMAKE_PREFIX_PATH ${VAMM_CMEEL_PREFIX})
  endif()
  find_package(Eigen3 3.3 REQUIRED NO_MODULE)
endif()

configure_file(cmake/version.hpp.in ${PROJECT_BINARY_DIR}/include/vamm/version.hpp @ONLY)

# The firmware-safe, header-only core: Eigen only.
add_library(vamm INTERFACE)
add_library(vamm::vamm ALIAS vamm)
target_include_directories(vamm INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(vamm INTERFACE Eigen3::Eigen)
target_compile_features(vamm INTERFACE cxx_std_17)

# The URDF loader stands apart: urdfdom's headers need exceptions. A cross build (firmware targets)
# takes the core only: the host's urdfdom and MuJoCo libraries are of the wrong architecture.
if(NOT CMAKE_CROSSCOMPILING)
  find_package(urdfdom QUIET)
endif()
if(urdfdom_FOUND)
  add_library(vamm_urdf INTERFACE)
  add_library(vamm::urdf ALIAS vamm_urdf)
  set_target_properties(vamm_urdf PROPERTIES EXPORT_NAME urdf)
  target_link_libraries(vamm_urdf INTERFACE vamm urdfdom::urdfdom_model)
  set(VAMM_HAVE_URDF ON)
else()
  message(STATUS "vamm: urdfdom not found, vamm::urdf is not built")
  set(VAMM_HAVE_URDF OFF)
endif()

set(VAMM_HAVE_SIM OFF)
if(VAMM_BUILD_SIM AND NOT CMAKE_CROSSCOMPILING)
  find_package(mujoco 2.2 CONFIG QUIET)
  if(mujoco_FOUND)
    add_subdirectory(sim)
    if(TARGET vamm_sim)
      set(VAMM_HAVE_SIM ON)
    endif()
  else()
    message(STATUS "vamm: MuJoCo 2.2 not found, vamm::sim is not built")
  endif()
endif()

# The examples and the benchmarks register smoke runs with ctest as well, with or without the suite.
if(VAMM_BUILD_TESTS OR VAMM_BUILD_EXAMPLES OR VAMM_BUILD_BENCHMARKS)
  enable_testing()
endif()
if(VAMM_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(VAMM_BUILD_PYTHON)
  add_subdirectory(bindings)
endif()
if(VAMM_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(VAMM_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()

include(VammInstall)
