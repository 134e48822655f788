# pybind11 module vamm._core. Within `pip install .` scikit-build-core provides Python and pybind11;
# in a plain CMake build the interpreter on PATH is used (PYBIND11_FINDPYTHON avoids a wrong pick).
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3.8 COMPONENTS Interpreter Development.Module REQUIRED)
find_package(pybind11 CONFIG REQUIRED)

# One bind_<concept>.cpp per core header; module.cpp calls each.
set(VAMM_BINDING_SOURCES
  src/module.cpp
  src/bind_status.cpp)

pybind11_add_module(_core ${VAMM_BINDING_SOURCES})
target_link_libraries(_core PRIVATE vamm::vamm vamm_warnings)
if(VAMM_HAVE_URDF)
  target_link_libraries(_core PRIVATE vamm::urdf)
  target_compile_definitions(_core PRIVATE VAMM_HAVE_URDF=1)
endif()
if(VAMM_HAVE_SIM)
  target_link_libraries(_core PRIVATE vamm::sim)
  target_compile_definitions(_core PRIVATE VAMM_HAVE_SIM=1)
endif()

# A ready-to-import package in the build tree (PYTHONPATH=<build>/python), as the wheel lays it out.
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
