# Tests mirror the source tree; each folder registers its binaries with
# thermo_test(). Labels: unit, accuracy, convergence, slurm, slow. fuzz/ holds the
# libFuzzer targets and their corpus replay tests.
foreach(dir arch base core sim hw scenarios accuracy fuzz slurm)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt")
    add_subdirectory(${dir})
  endif()
endforeach()
