capstep_add_library(capstep_sim DEPS capstep_control PkgConfig::ODE)
