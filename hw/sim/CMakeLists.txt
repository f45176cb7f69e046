# thermo_hw_sim: the simulated back-end of the hardware layer (over thermo_sim).
thermo_library(thermo_hw_sim DEPS thermo_base thermo_hw thermo_sim)
