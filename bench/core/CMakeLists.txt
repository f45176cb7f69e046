# Core benchmarks: every *_bench.cpp in this folder is one Google Benchmark binary.
file(GLOB _core_benches CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp")
foreach(_file ${_core_benches})
  get_filename_component(_name ${_file} NAME_WE)
  thermo_benchmark(${_name} SOURCES ${_file} LIBS thermo_core)
endforeach()
# The convergence study also draws its plots (scenarios/plots.h).
target_link_libraries(convergence_bench PRIVATE thermo_scenarios)
# The labeling benchmarks run the default model (models/label_model.json,
# scenarios/label_model_file.h).
target_link_libraries(labeling_bench PRIVATE thermo_scenarios)
