# thermo_core_fit: fitting the labeling's free parameters on labelled windows
# (cross-entropy objectives, the Ceres L-BFGS driver). The only part of core
# that links Ceres; `thermo fit` and the fit tests use it, the pipeline never.
# It shares core's internal headers (core/src: seed derivation).
thermo_library(thermo_core_fit DEPS thermo_base thermo_core Eigen3::Eigen Ceres::ceres)
target_include_directories(thermo_core_fit PRIVATE "${PROJECT_SOURCE_DIR}/core/src")
