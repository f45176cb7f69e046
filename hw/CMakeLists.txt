# thermo_hw: device interfaces, dataset files, replay, calibration,
# registration and thermal mapping. thermo_hw_sim adds the simulated back-end.
thermo_library(thermo_hw
  DEPS thermo_base thermo_core Eigen3::Eigen opencv_core opencv_imgproc opencv_imgcodecs opencv_calib3d
       Ceres::ceres thermo_nanoflann Threads::Threads)
add_subdirectory(sim)
