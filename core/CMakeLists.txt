# thermo_core: the paper's detection and labeling pipeline. It sees point
# clouds and temperatures only: no simulator, no images, no scenario files and
# no ground truth, and the DEPS list below is all it can reach.
thermo_library(thermo_core DEPS thermo_base Eigen3::Eigen thermo_nanoflann Threads::Threads)
add_subdirectory(fit)

