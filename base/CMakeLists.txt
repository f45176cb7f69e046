# thermo_base: header-only primitives every library may use (the one parallel
# loop, thermo/base/parallel.h). It depends on the C++ standard library and
# Threads only, so it sits below core/ and sim/ alike.
add_library(thermo_base INTERFACE)
target_include_directories(thermo_base INTERFACE "${CMAKE_CURRENT_SOURCE_DIR}/include")
target_link_libraries(thermo_base INTERFACE Threads::Threads)
