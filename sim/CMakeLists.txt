# The MuJoCo 2.2 harness: a compiled library over Debian's libmujoco (target vamm::sim).
add_library(vamm_sim STATIC
  src/physics.cpp
  src/scene.cpp
  src/operator.cpp
  src/robot_model.cpp
  src/simulation.cpp
  src/sensitivity_calibration.cpp)
add_library(vamm::sim ALIAS vamm_sim)
set_target_properties(vamm_sim PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME sim)
target_include_directories(vamm_sim PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(vamm_sim PUBLIC vamm::vamm mujoco::mujoco PRIVATE vamm_warnings)
# Where the models are found by default; callers (the Python package) may pass another directory.
target_compile_definitions(vamm_sim PRIVATE VAMM_SIM_MODELS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/models")

# The build-tree Python package carries the models, as the wheel does.
file(GLOB_RECURSE VAMM_SIM_MODEL_FILES CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/models
     ${CMAKE_CURRENT_SOURCE_DIR}/models/*)
foreach(model ${VAMM_SIM_MODEL_FILES})
  configure_file(models/${model} ${PROJECT_BINARY_DIR}/python/vamm/models/${model} COPYONLY)
endforeach()
if(SKBUILD)
  install(DIRECTORY models/ DESTINATION vamm/models)
endif()

# Offscreen rendering (OSMesa, CPU): compiled into vamm_sim when VAMM_SIM_RENDER is on and OSMesa is
# found. The Simulation never calls it; VAMM_HAVE_SIM_RENDER tells users (tests, bindings) it is there.
if(VAMM_SIM_RENDER)
  find_path(VAMM_OSMESA_INCLUDE_DIR GL/osmesa.h)
  find_library(VAMM_OSMESA_LIBRARY OSMesa)
  if(VAMM_OSMESA_INCLUDE_DIR AND VAMM_OSMESA_LIBRARY)
    target_sources(vamm_sim PRIVATE src/render.cpp)
    target_include_directories(vamm_sim PRIVATE ${VAMM_OSMESA_INCLUDE_DIR})
    target_link_libraries(vamm_sim PRIVATE ${VAMM_OSMESA_LIBRARY})
    target_compile_definitions(vamm_sim PUBLIC VAMM_HAVE_SIM_RENDER=1)
  else()
    message(STATUS "vamm: OSMesa not found (Debian: libosmesa6-dev), vamm::sim is built without rendering")
  endif()
endif()
