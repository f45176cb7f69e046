# sim/ benchmarks: every *_bench.cpp in this folder becomes one Google Benchmark
# binary. They link Embree directly to compare against raw rtcIntersect calls.
file(GLOB sim_benches CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp")
foreach(source ${sim_benches})
  get_filename_component(name ${source} NAME_WE)
  thermo_benchmark(${name} SOURCES ${source} LIBS thermo_sim embree Threads::Threads)
endforeach()
