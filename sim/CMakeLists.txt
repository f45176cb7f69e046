# thermo_sim: Embree ray-cast world, Riegl-like scanner, thermal field,
# Optris-like camera and the OSMesa rasterizer. Knows nothing of core algorithms,
# hardware back-ends or scenario files.
thermo_library(thermo_sim
  DEPS thermo_base Eigen3::Eigen embree opencv_core opencv_imgproc PkgConfig::OSMESA Threads::Threads)
