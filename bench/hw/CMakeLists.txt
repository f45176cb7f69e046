# Benchmarks of the hardware layer: projection vs cv::projectPoints, thermal
# mapping throughput, dataset writing and reading.
thermo_benchmark(hw_bench SOURCES hw_bench.cpp LIBS thermo_hw)
