# Checks the firmware object: no heap, exceptions, RTTI or iostreams among its symbols; links it with no
# C runtime and the cycle functions as roots; writes the .text size and stack use of the cycle.
separate_arguments(FLAGS UNIX_COMMAND "${FLAGS}")
separate_arguments(OBJECTS UNIX_COMMAND "${OBJECTS}")
get_filename_component(bin_dir ${CXX} DIRECTORY)
string(REGEX REPLACE "g\\+\\+$" "" prefix ${CXX})

execute_process(COMMAND ${prefix}nm -C ${OBJECTS} OUTPUT_VARIABLE symbols COMMAND_ERROR_IS_FATAL ANY)
set(forbidden "malloc|calloc|realloc|[^a-z_]free$|operator new|operator delete|__cxa_throw|__cxa_allocate_exception|__cxa_begin_catch|__gxx_personality|typeinfo|std::ios_base|std::cout|std::ostream|_Unwind_Resume")
function(reject_forbidden what symbols)
  string(REPLACE "\n" ";" lines "${symbols}")
  set(bad "")
  foreach(line ${lines})
    if(line MATCHES "${forbidden}")
      list(APPEND bad "${line}")
    endif()
  endforeach()
  if(bad)
    list(JOIN bad "\n  " bad_text)
    message(FATAL_ERROR "firmware: ${what} references forbidden symbols:\n  ${bad_text}")
  endif()
endfunction()
reject_forbidden("the controller cycle object" "${symbols}")

# Only the cycle and what it calls survive --gc-sections; libm, libgcc and libc (for libm's errno)
# resolve the rest, and the linked image is checked again: nothing it pulled in may allocate or throw.
execute_process(
  COMMAND ${CXX} ${FLAGS} -nostartfiles -nostdlib -Wl,--gc-sections -Wl,--no-undefined
          -Wl,-u,vamm_firmware_cycle_float -Wl,-u,vamm_firmware_cycle_double -Wl,-u,vamm_firmware_init_float
          -Wl,-u,vamm_firmware_init_double -Wl,-e,vamm_firmware_cycle_float
          ${OBJECTS} -lm -lc -lgcc -o ${OUT}/controller_cycle.elf
  RESULT_VARIABLE link_result ERROR_VARIABLE link_error)
if(NOT link_result EQUAL 0)
  message(FATAL_ERROR "firmware: linking the cycle alone failed (an undefined reference is a runtime the core must not need):\n${link_error}")
endif()

execute_process(COMMAND ${prefix}nm -C ${OUT}/controller_cycle.elf OUTPUT_VARIABLE linked_symbols COMMAND_ERROR_IS_FATAL ANY)
reject_forbidden("the linked cycle" "${linked_symbols}")

execute_process(COMMAND ${prefix}size -A ${OUT}/controller_cycle.elf OUTPUT_VARIABLE size_text COMMAND_ERROR_IS_FATAL ANY)
string(REGEX MATCH "\\.text +([0-9]+)" _ "${size_text}")
set(text_bytes ${CMAKE_MATCH_1})

file(GLOB_RECURSE callgraphs ${STACK_DIR}/*.ci)
execute_process(COMMAND ${PYTHON} ${STACK_REPORT} ${callgraphs} --entries vamm_firmware_cycle_float vamm_firmware_cycle_double
                        vamm_firmware_init_float vamm_firmware_init_double
                OUTPUT_VARIABLE stack_text COMMAND_ERROR_IS_FATAL ANY)

string(REPLACE ";" " " flags_text "${FLAGS}")
set(report "Cortex-M7 controller cycle (${flags_text} -Os -fno-exceptions -fno-rtti)\n.text of the linked cycle and init, float and double: ${text_bytes} bytes\nworst-case stack (-fcallgraph-info=su, deepest static call path):\n${stack_text}")
file(WRITE ${OUT}/firmware_report.txt "${report}")
message(STATUS "${report}")
