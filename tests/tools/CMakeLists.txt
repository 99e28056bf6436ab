# End-to-end tests of the capstep command; CAPSTEP_EXE points at the built binary.
capstep_add_test_folder(tools_tests DEPS capstep_process nlohmann_json::nlohmann_json TIMEOUT 900)
if(TARGET tools_tests)
  target_compile_definitions(tools_tests PRIVATE CAPSTEP_EXE="$<TARGET_FILE:capstep>")
  add_dependencies(tools_tests capstep)
endif()
