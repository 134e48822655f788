# pybind11 module vamm._core. Within `pip install .` scikit-build-core provides Python and pybind11;
# in a plain CMake build the interpreter on PATH is used (PYBIND11_FINDPYTHON avoids a wrong pick).
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3.8 COMPONENTS Interpreter Development.Module REQUIRED)
# numpy 2 needs pybind11 >= 2.12: with older casters (Debian bookworm's 2.10) every call that takes an
# array dereferences a null pointer. Prefer the pybind11 installed for the interpreter we build for.
if(NOT pybind11_DIR OR pybind11_DIR MATCHES "NOTFOUND")
  execute_process(COMMAND ${Python_EXECUTABLE} -m pybind11 --cmakedir OUTPUT_VARIABLE VAMM_PIP_PYBIND11
                  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(VAMM_PIP_PYBIND11)
    set(pybind11_DIR ${VAMM_PIP_PYBIND11} CACHE PATH "pybind11's CMake package" FORCE)
  endif()
endif()
find_package(pybind11 2.12 CONFIG)
if(NOT pybind11_FOUND)
  message(FATAL_ERROR "vamm's Python module needs pybind11 >= 2.12 (numpy 2); considered versions "
                      "'${pybind11_CONSIDERED_VERSIONS}' in '${pybind11_CONSIDERED_CONFIGS}'. "
                      "`${Python_EXECUTABLE} -m pip install "
                      "pybind11` (tests/requirements.txt pins it), or pass -Dpybind11_DIR=<its cmakedir>.")
endif()

# One src/bind_<concept>.cpp per core header, each defining vamm::python::bind_<concept>(module);
# bind_all.cpp, generated here, calls them lowest layer first (a type must be registered before another
# binding uses it in a signature or a default argument), then any others alphabetically.
set(VAMM_BINDING_LAYERS quaternion admittance base chain mobile_manipulator redundancy estimation
                        torque_sensitivity door controller sim)
file(GLOB VAMM_BINDING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/bind_*.cpp)
set(VAMM_BINDING_FUNCTIONS "")
foreach(layer ${VAMM_BINDING_LAYERS})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/bind_${layer}.cpp)
    list(APPEND VAMM_BINDING_FUNCTIONS bind_${layer})
  endif()
endforeach()
foreach(source ${VAMM_BINDING_SOURCES})
  get_filename_component(function ${source} NAME_WE)
  if(NOT function IN_LIST VAMM_BINDING_FUNCTIONS)
    list(APPEND VAMM_BINDING_FUNCTIONS ${function})
  endif()
endforeach()
set(VAMM_BIND_DECLARATIONS "")
set(VAMM_BIND_CALLS "")
foreach(function ${VAMM_BINDING_FUNCTIONS})
  string(APPEND VAMM_BIND_DECLARATIONS "void ${function}(pybind11::module_& m);\n")
  string(APPEND VAMM_BIND_CALLS "  ${function}(m);\n")
endforeach()
configure_file(src/bind_all.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/bind_all.cpp @ONLY)

pybind11_add_module(_core src/module.cpp ${CMAKE_CURRENT_BINARY_DIR}/bind_all.cpp ${VAMM_BINDING_SOURCES})
target_include_directories(_core PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(_core PRIVATE vamm::vamm vamm_warnings)
if(VAMM_HAVE_URDF)
  target_link_libraries(_core PRIVATE vamm::urdf)
  target_compile_definitions(_core PRIVATE VAMM_HAVE_URDF=1)
endif()
if(VAMM_HAVE_SIM)
  target_link_libraries(_core PRIVATE vamm::sim)
  target_compile_definitions(_core PRIVATE VAMM_HAVE_SIM=1)
endif()

# A ready-to-import package in the build tree (PYTHONPATH=<build>/python), laid out as the wheel is.
set(VAMM_PY_STAGE ${PROJECT_BINARY_DIR}/python/vamm)
set_target_properties(_core PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${VAMM_PY_STAGE})
file(GLOB_RECURSE VAMM_PY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/vamm/*.py)
foreach(source ${VAMM_PY_SOURCES})
  file(RELATIVE_PATH rel ${CMAKE_CURRENT_SOURCE_DIR}/python/vamm ${source})
  configure_file(${source} ${VAMM_PY_STAGE}/${rel} COPYONLY)
endforeach()

if(SKBUILD)
  install(TARGETS _core LIBRARY DESTINATION vamm)
endif()
