capstep_add_test_folder(sim_tests DEPS capstep_sim TIMEOUT 900)
