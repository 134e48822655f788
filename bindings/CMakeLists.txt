# pybind11 module vamm._core. Within `pip install .` scikit-build-core provides Python and pybind11;
# in a plain CMake build the interpreter on PATH is used (PYBIND11_FINDPYTHON avoids a wrong pick).
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3.8 COMPONENTS Interpreter Development.Module REQUIRED)
find_package(pybind11 CONFIG REQUIRED)

# One src/bind_<concept>.cpp per core header, each defining vamm::python::bind_<concept>(module);
# bind_all.cpp, generated here, calls them in alphabetical order.
file(GLOB VAMM_BINDING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/bind_*.cpp)
set(VAMM_BIND_DECLARATIONS "")
set(VAMM_BIND_CALLS "")
foreach(source ${VAMM_BINDING_SOURCES})
  get_filename_component(function ${source} NAME_WE)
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
