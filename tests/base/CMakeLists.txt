# thermo_base unit tests.
thermo_test(parallel_test SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/parallel_test.cpp
            LIBS thermo_base LABELS unit)
