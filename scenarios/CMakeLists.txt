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
file(READ "${_label_model_json}" THERMO_LABEL_MODEL_JSON)
string(LENGTH "${THERMO_LABEL_MODEL_JSON}" _label_model_length)
if(_label_model_length GREATER 60000 OR THERMO_LABEL_MODEL_JSON MATCHES "\\)thermo_model")
  message(FATAL_ERROR "${_label_model_json}: longer than 60000 bytes or holds the raw-string "
                      "delimiter ')thermo_model'; it cannot be embedded as one literal")
endif()
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${_label_model_json}")
configure_file(src/label_model_default.h.in
               "${CMAKE_CURRENT_BINARY_DIR}/generated/label_model_default.h" @ONLY)
target_include_directories(thermo_scenarios PRIVATE "${CMAKE_CURRENT_BINARY_DIR}/generated")

# The report's 3D viewer (three.js from tools/report_assets, see cmake/ReportAssets.cmake).
include(ReportAssets)
thermo_report_assets(thermo_scenarios)
