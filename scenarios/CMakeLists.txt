# thermo_scenarios: scenario and suite files, the random room generator,
# ground truth, scoring, reports; and the `thermo` command.
thermo_library(thermo_scenarios
  DEPS thermo_base thermo_hw_sim thermo_hw thermo_sim thermo_core thermo_core_fit yaml-cpp nlohmann_json::nlohmann_json
       opencv_core opencv_imgproc opencv_imgcodecs PkgConfig::OSMESA Threads::Threads)
add_executable(thermo cli/main.cpp)
target_link_libraries(thermo PRIVATE thermo_scenarios CLI11::CLI11)
thermo_project_target(thermo)
