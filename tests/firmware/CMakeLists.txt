# The firmware proof: one controller cycle cross-compiled for a Cortex-M7 the way robot firmware builds
# the core (-Os, no exceptions, no RTTI, hard float). The build fails when the cycle's object references
# the heap, exceptions, RTTI or iostreams; it reports the .text size and stack use of one cycle.
cmake_minimum_required(VERSION 3.22)
project(vamm_firmware LANGUAGES CXX)

set(VAMM_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../..)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Python3 REQUIRED COMPONENTS Interpreter)
configure_file(${VAMM_SOURCE_DIR}/cmake/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/include/vamm/version.hpp @ONLY)

set(VAMM_FIRMWARE_FLAGS ${VAMM_MCU_FLAGS} -Os -fno-exceptions -fno-rtti -fno-math-errno -fno-threadsafe-statics
                        -ffunction-sections -fdata-sections -fcallgraph-info=su -Wall -Wextra -Werror)

# One translation unit per scalar type, as a firmware image builds the one it uses; both are checked.
add_library(controller_cycle OBJECT controller_cycle_float.cpp controller_cycle_double.cpp)
target_include_directories(controller_cycle PRIVATE ${VAMM_SOURCE_DIR}/include ${CMAKE_CURRENT_BINARY_DIR}/include)
target_link_libraries(controller_cycle PRIVATE Eigen3::Eigen)
target_compile_features(controller_cycle PRIVATE cxx_std_17)
target_compile_options(controller_cycle PRIVATE ${VAMM_FIRMWARE_FLAGS})
# Eigen's own run-time guard as a second line: any dynamic allocation would abort at run time.
target_compile_definitions(controller_cycle PRIVATE EIGEN_NO_MALLOC EIGEN_NO_IO NDEBUG)

# Link the cycle alone (entry point: the cycle functions, no C runtime) so that only what it really
# needs is kept; an undefined reference to the heap or to exception support fails the link check below.
string(JOIN " " VAMM_MCU_FLAGS_TEXT ${VAMM_MCU_FLAGS})
add_custom_command(
  OUTPUT controller_cycle.elf firmware_report.txt
  COMMAND ${CMAKE_COMMAND} "-DOBJECTS=$<JOIN:$<TARGET_OBJECTS:controller_cycle>, >" -DCXX=${CMAKE_CXX_COMPILER}
          "-DFLAGS=${VAMM_MCU_FLAGS_TEXT}" -DOUT=${CMAKE_CURRENT_BINARY_DIR} -DSTACK_DIR=${CMAKE_CURRENT_BINARY_DIR}
          -DPYTHON=${Python3_EXECUTABLE} -DSTACK_REPORT=${CMAKE_CURRENT_SOURCE_DIR}/stack_report.py
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_firmware.cmake
  DEPENDS controller_cycle $<TARGET_OBJECTS:controller_cycle> ${CMAKE_CURRENT_SOURCE_DIR}/check_firmware.cmake
          ${CMAKE_CURRENT_SOURCE_DIR}/stack_report.py
  COMMAND_EXPAND_LISTS VERBATIM)
add_custom_target(firmware_check ALL DEPENDS controller_cycle.elf firmware_report.txt)

# The check must be able to fail: the same check on an allocating object is expected to fail.
add_library(negative_control OBJECT negative_control.cpp)
target_compile_features(negative_control PRIVATE cxx_std_17)
target_compile_options(negative_control PRIVATE ${VAMM_MCU_FLAGS} -Os -fno-exceptions -fno-rtti)
enable_testing()
add_test(NAME firmware_check_rejects_heap
         COMMAND ${CMAKE_COMMAND} "-DOBJECTS=$<TARGET_OBJECTS:negative_control>" -DCXX=${CMAKE_CXX_COMPILER}
                 "-DFLAGS=${VAMM_MCU_FLAGS_TEXT}" -DOUT=${CMAKE_CURRENT_BINARY_DIR}/negative
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_firmware.cmake)
set_tests_properties(firmware_check_rejects_heap PROPERTIES WILL_FAIL TRUE)
add_test(NAME firmware_report COMMAND ${CMAKE_COMMAND} -E cat ${CMAKE_CURRENT_BINARY_DIR}/firmware_report.txt)
