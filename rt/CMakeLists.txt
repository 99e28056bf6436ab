capstep_add_library(capstep_rt DEPS Threads::Threads)
