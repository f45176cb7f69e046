# sim/ tests: every *_test.cpp in this folder becomes one GoogleTest binary
# linked against thermo_sim; files named *_slow_test.cpp get the `slow` label.
file(GLOB sim_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp")
foreach(source ${sim_tests})
  get_filename_component(name ${source} NAME_WE)
  if(name MATCHES "_slow_test$")
    thermo_test(${name} SOURCES ${source} LIBS thermo_sim LABELS slow)
  else()
    thermo_test(${name} SOURCES ${source} LIBS thermo_sim LABELS unit)
  endif()
endforeach()
# camera_model_test checks ProjectPoint against cv::projectPoints (OpenCV calib3d).
if(TARGET camera_model_test)
  target_link_libraries(camera_model_test PRIVATE opencv_calib3d)
endif()
# thermal_window_stats_test runs the simulate → map chain and the window statistic
# of scenarios/ (the per-state separation of the thermal field, sim/README.md, docs/z-math.md).
if(TARGET thermal_window_stats_test)
  target_link_libraries(thermal_window_stats_test PRIVATE thermo_scenarios)
endif()
