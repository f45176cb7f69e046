# Core unit tests: every *_test.cpp in this folder is one GoogleTest binary.
file(GLOB _core_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp")
foreach(_file ${_core_tests})
  get_filename_component(_name ${_file} NAME_WE)
  thermo_test(${_name} SOURCES ${_file} LIBS thermo_core LABELS unit)
endforeach()
