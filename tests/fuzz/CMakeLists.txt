# Fuzz targets of the input parsers (docs/testing.md, "Fuzzing"). Every
# <target>_fuzz.cpp defines LLVMFuzzerTestOneInput and is built twice:
#  - with THERMO_FUZZ (clang): fuzz_<target>, a libFuzzer binary
#    (-fsanitize=fuzzer,address,undefined) to run by hand;
#  - with THERMO_BUILD_TESTS: fuzz_replay_<target>, the same function under
#    replay_main.cpp, registered as the unit test fuzz_replay_<target> that
#    runs it over corpus/<target>/ and crashes/<target>/ (seconds, any compiler).
# The target fuzz_targets builds every fuzz_<target> (the fuzz phase of
# tools/test.sh).
set(_fuzz_targets
    scenario suite ply threedtk_3d threedtk_pose label_model sweep camera_yaml ground_truth
    thermal_frame room_record)
set(_fuzz_libs_scenario thermo_scenarios)
set(_fuzz_libs_suite thermo_scenarios)
set(_fuzz_libs_label_model thermo_scenarios)
set(_fuzz_libs_sweep thermo_scenarios)
set(_fuzz_libs_ground_truth thermo_scenarios)
set(_fuzz_libs_room_record thermo_scenarios)
set(_fuzz_libs_ply thermo_hw)
set(_fuzz_libs_threedtk_3d thermo_hw)
set(_fuzz_libs_threedtk_pose thermo_hw)
set(_fuzz_libs_camera_yaml thermo_hw)
set(_fuzz_libs_thermal_frame thermo_hw)

foreach(t IN LISTS _fuzz_targets)
  set(_src "${CMAKE_CURRENT_SOURCE_DIR}/${t}_fuzz.cpp")
  if(THERMO_FUZZ)
    add_executable(fuzz_${t} ${_src})
    target_link_libraries(fuzz_${t} PRIVATE ${_fuzz_libs_${t}})
    thermo_project_target(fuzz_${t})
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer,address,undefined)
    if(NOT TARGET fuzz_targets)
      add_custom_target(fuzz_targets)
    endif()
    add_dependencies(fuzz_targets fuzz_${t})
  endif()
  if(THERMO_BUILD_TESTS)
    add_executable(fuzz_replay_${t} ${_src} "${CMAKE_CURRENT_SOURCE_DIR}/replay_main.cpp")
    target_link_libraries(fuzz_replay_${t} PRIVATE ${_fuzz_libs_${t}})
    thermo_project_target(fuzz_replay_${t})
    add_test(NAME fuzz_replay_${t}
             COMMAND fuzz_replay_${t} "${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t}"
                     "${CMAKE_CURRENT_SOURCE_DIR}/crashes/${t}")
    set_tests_properties(fuzz_replay_${t} PROPERTIES LABELS unit TIMEOUT 60)
    if(NOT TARGET unit_tests)
      add_custom_target(unit_tests)
    endif()
    add_dependencies(unit_tests fuzz_replay_${t})
  endif()
endforeach()
