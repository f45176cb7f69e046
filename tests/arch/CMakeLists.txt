# Architecture rules (docs/architecture.md): core/ links and includes no simulator,
# image, rendering or scenario library, and neither core/ nor hw/ reaches
# scenarios/ (ground truth). The link lists are recorded at configure time.
foreach(lib thermo_core thermo_core_fit thermo_hw)
  get_target_property(_links ${lib} LINK_LIBRARIES)
  file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/${lib}_links.txt" "${_links}")
endforeach()

add_test(NAME arch_core_dependencies
  COMMAND ${CMAKE_COMMAND}
    -DLINKS_FILE=${CMAKE_CURRENT_BINARY_DIR}/thermo_core_links.txt
    -DSOURCE_DIR=${PROJECT_SOURCE_DIR}/core
    "-DFORBIDDEN_LINKS=embree;opencv;OSMESA;osmesa;yaml;ceres;thermo_sim;thermo_hw;thermo_scenarios"
    "-DFORBIDDEN_INCLUDES=embree3/;opencv2/;GL/;yaml-cpp/;nlohmann/;thermo/sim/;thermo/hw/;thermo/scenarios/"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/check_dependencies.cmake)
# The fits (core/fit/) may add Ceres and nothing else.
add_test(NAME arch_core_fit_dependencies
  COMMAND ${CMAKE_COMMAND}
    -DLINKS_FILE=${CMAKE_CURRENT_BINARY_DIR}/thermo_core_fit_links.txt
    -DSOURCE_DIR=${PROJECT_SOURCE_DIR}/core/fit
    "-DFORBIDDEN_LINKS=embree;opencv;OSMESA;osmesa;yaml;thermo_sim;thermo_hw;thermo_scenarios"
    "-DFORBIDDEN_INCLUDES=embree3/;opencv2/;GL/;yaml-cpp/;nlohmann/;thermo/sim/;thermo/hw/;thermo/scenarios/"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/check_dependencies.cmake)
add_test(NAME arch_hw_dependencies
  COMMAND ${CMAKE_COMMAND}
    -DLINKS_FILE=${CMAKE_CURRENT_BINARY_DIR}/thermo_hw_links.txt
    -DSOURCE_DIR=${PROJECT_SOURCE_DIR}/hw
    "-DFORBIDDEN_LINKS=thermo_scenarios;yaml"
    "-DFORBIDDEN_INCLUDES=thermo/scenarios/;yaml-cpp/"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/check_dependencies.cmake)
# The checker itself must fail on a violation: run it on a fixture that has one.
add_test(NAME arch_checker_detects_violation
  COMMAND ${CMAKE_COMMAND}
    -DLINKS_FILE=${CMAKE_CURRENT_SOURCE_DIR}/fixtures/bad_links.txt
    -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/fixtures/bad_core
    "-DFORBIDDEN_LINKS=embree"
    "-DFORBIDDEN_INCLUDES=embree3/"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/check_dependencies.cmake)
set_tests_properties(arch_checker_detects_violation PROPERTIES WILL_FAIL TRUE)
set_tests_properties(arch_core_dependencies arch_core_fit_dependencies arch_hw_dependencies
  arch_checker_detects_violation
  PROPERTIES LABELS unit)

# No core/ literal copies a simulator model constant or a scenario-generator
# default (check_copied_constants.py; the allow-list explains the numbers that
# are equal by coincidence or come from the paper).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  set(_check ${CMAKE_CURRENT_SOURCE_DIR}/check_copied_constants.py)
  add_test(NAME arch_copied_constants
    COMMAND Python3::Interpreter ${_check} ${PROJECT_SOURCE_DIR}
      ${CMAKE_CURRENT_SOURCE_DIR}/copied_constants_allow.txt)
  # The check fails on copies (fixture) and on an allow-list entry that
  # matches nothing.
  add_test(NAME arch_copied_constants_detects_copies
    COMMAND Python3::Interpreter ${_check} ${PROJECT_SOURCE_DIR}
      ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/empty_allow.txt
      ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/copied_core)
  add_test(NAME arch_copied_constants_detects_stale_entries
    COMMAND Python3::Interpreter ${_check} ${PROJECT_SOURCE_DIR}
      ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/stale_allow.txt
      ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/empty_core)
  # Each must report its problems (a crash of the script would not).
  set_tests_properties(arch_copied_constants_detects_copies PROPERTIES
    PASS_REGULAR_EXPRESSION "copies.h:6: literal 6e-2.*copies.h:7: literal 1.8.*copies.h:8: literal .35.* 3 problem")
  set_tests_properties(arch_copied_constants_detects_stale_entries PROPERTIES
    PASS_REGULAR_EXPRESSION "opening.cpp, 1.8\\) matches no literal.* 1 problem")
  set_tests_properties(arch_copied_constants arch_copied_constants_detects_copies
    arch_copied_constants_detects_stale_entries PROPERTIES LABELS unit)
else()
  message(WARNING "python3 not found: arch_copied_constants is not registered")
endif()
