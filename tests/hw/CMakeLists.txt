# Tests of the hardware layer (hw/ and hw/sim/), mirroring the source tree.
foreach(name threedtk dataset mapping devices sim_backend calibration registration)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${name}_test.cpp")
    thermo_test(hw_${name}_test SOURCES ${name}_test.cpp LIBS thermo_hw_sim LABELS unit)
  endif()
endforeach()
# The calibration accuracy study over many simulated cameras (the calibration targets).
thermo_test(hw_calibration_accuracy_test SOURCES calibration_accuracy_test.cpp LIBS thermo_hw_sim
            LABELS accuracy)
