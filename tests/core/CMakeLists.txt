# Core unit tests: every *_test.cpp in this folder is one GoogleTest binary.
file(GLOB _core_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp")
foreach(_file ${_core_tests})
  get_filename_component(_name ${_file} NAME_WE)
  thermo_test(${_name} SOURCES ${_file} LIBS thermo_core thermo_core_fit LABELS unit)
endforeach()

# Monte Carlo convergence check of the Z estimators (labeling; not a *_test.cpp,
# so the glob above leaves it to this line): a few seconds, so part of the unit
# tier too; ctest -L convergence runs it alone.
thermo_test(convergence_check SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/convergence_check.cpp
            LIBS thermo_core LABELS unit convergence)
