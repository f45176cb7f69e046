# Google Benchmark binaries, mirroring the source tree.
foreach(dir core sim hw scenarios)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt")
    add_subdirectory(${dir})
  endif()
endforeach()
