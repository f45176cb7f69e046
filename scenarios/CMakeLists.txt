# thermo_scenarios: scenario and suite files, the random room generator,
# ground truth, scoring, reports; and the `thermo` command.
thermo_library(thermo_scenarios
  DEPS thermo_base thermo_hw_sim thermo_hw thermo_sim thermo_core thermo_core_fit yaml-cpp nlohmann_json::nlohmann_json
       opencv_core opencv_imgproc opencv_imgcodecs PkgConfig::OSMESA Threads::Threads)
add_executable(thermo cli/main.cpp)
target_link_libraries(thermo PRIVATE thermo_scenarios CLI11::CLI11)
thermo_project_target(thermo)

# The default robust labeling model: models/label_model.json, embedded as text
# in a generated header so that an installed binary needs no source tree
# (scenarios/src/label_model_file.cpp parses it with the `--model` reader).
set(_label_model_json "${PROJECT_SOURCE_DIR}/models/label_model.json")
# The text goes in as raw-string literals of at most 30000 bytes each (ISO C++
# compilers need support only 65536 per literal), joined at run time.
file(READ "${_label_model_json}" _label_model_text)
if(_label_model_text MATCHES "\\)thermo_model")
  message(FATAL_ERROR "${_label_model_json}: holds the raw-string delimiter ')thermo_model'; "
                      "it cannot be embedded")
endif()
string(LENGTH "${_label_model_text}" _label_model_length)
set(THERMO_LABEL_MODEL_CHUNKS "")
set(_offset 0)
while(_offset LESS _label_model_length)
  string(SUBSTRING "${_label_model_text}" ${_offset} 30000 _chunk)
  string(APPEND THERMO_LABEL_MODEL_CHUNKS "    R\"thermo_model(${_chunk})thermo_model\",\n")
  math(EXPR _offset "${_offset} + 30000")
endwhile()
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${_label_model_json}")
configure_file(src/label_model_default.h.in
               "${CMAKE_CURRENT_BINARY_DIR}/generated/label_model_default.h" @ONLY)
target_include_directories(thermo_scenarios PRIVATE "${CMAKE_CURRENT_BINARY_DIR}/generated")

# The simulation id (scenarios/src/sim_cache.cpp's cache key): a hash of every
# source that shapes a simulated room (the simulator, the recording and mapping
# code of hw, the mapped-cloud type, and the scenarios code that simulates a
# room, computes its truth and stores it in the cache), of the compiler, the
# flags and the versions of the libraries the simulation links. Any change to
# one of them gives a new id, so cached rooms are simulated again; a change
# elsewhere (the pipeline, scoring, reports) keeps the cached simulations.
file(GLOB_RECURSE _simulation_inputs CONFIGURE_DEPENDS
     "${PROJECT_SOURCE_DIR}/sim/*" "${PROJECT_SOURCE_DIR}/hw/*" "${PROJECT_SOURCE_DIR}/base/*")
list(FILTER _simulation_inputs EXCLUDE REGEX "README\\.md$")
list(SORT _simulation_inputs)
list(APPEND _simulation_inputs
     "${PROJECT_SOURCE_DIR}/core/include/thermo/core/thermal_cloud.h"
     "${CMAKE_CURRENT_SOURCE_DIR}/src/simulate_room.cpp"
     "${CMAKE_CURRENT_SOURCE_DIR}/src/ground_truth.cpp"
     "${CMAKE_CURRENT_SOURCE_DIR}/include/thermo/scenarios/ground_truth.h"
     "${CMAKE_CURRENT_SOURCE_DIR}/src/scenario.cpp"
     "${CMAKE_CURRENT_SOURCE_DIR}/src/sim_cache.cpp"
     "${PROJECT_SOURCE_DIR}/cmake/SimulationId.cmake")
string(REPLACE ";" "\n" _simulation_list "${_simulation_inputs}")
file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/simulation_inputs.txt" "${_simulation_list}\n")
string(TOUPPER "${CMAKE_BUILD_TYPE}" _build_type)
set(_simulation_toolchain
    "${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION} ${CMAKE_SYSTEM_PROCESSOR} \
${CMAKE_BUILD_TYPE} [${CMAKE_CXX_FLAGS}] [${CMAKE_CXX_FLAGS_${_build_type}}] \
sanitize [${THERMO_SANITIZE}] fuzz [${THERMO_FUZZ}] embree ${embree_VERSION} \
opencv ${OpenCV_VERSION} eigen ${Eigen3_VERSION} ceres ${Ceres_VERSION}")
set(_simulation_header "${CMAKE_CURRENT_BINARY_DIR}/generated/simulation_id.h")
add_custom_command(
  OUTPUT "${_simulation_header}"
  COMMAND "${CMAKE_COMMAND}" "-DINPUTS=${CMAKE_CURRENT_BINARY_DIR}/simulation_inputs.txt"
          "-DROOT=${PROJECT_SOURCE_DIR}" "-DEXTRA=${_simulation_toolchain}"
          "-DOUT=${_simulation_header}" -P "${PROJECT_SOURCE_DIR}/cmake/SimulationId.cmake"
  DEPENDS ${_simulation_inputs} "${CMAKE_CURRENT_BINARY_DIR}/simulation_inputs.txt"
  COMMENT "Hashing the simulation sources (simulation id)"
  VERBATIM)
target_sources(thermo_scenarios PRIVATE "${_simulation_header}")

# The report's 3D viewer (three.js from tools/report_assets, see cmake/ReportAssets.cmake).
include(ReportAssets)
thermo_report_assets(thermo_scenarios)
