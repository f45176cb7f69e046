# Tests mirror the source tree; each folder registers its binaries with
# thermo_test(). Labels: unit, accuracy, convergence, slow.
foreach(dir arch base core sim hw scenarios accuracy)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt")
    add_subdirectory(${dir})
  endif()
endforeach()
