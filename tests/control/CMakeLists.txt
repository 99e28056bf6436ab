capstep_add_test_folder(control_tests DEPS capstep_control)
# orocos-kdl + kdl_parser: the independent reference for the kinematics tests (tests only). Their
# pkg-config files require ROS packages Debian does not ship, so the libraries are found directly.
if(TARGET control_tests)
  find_package(orocos_kdl REQUIRED)
  find_library(CAPSTEP_KDL_PARSER_LIBRARY kdl_parser REQUIRED)
  find_library(CAPSTEP_TINYXML_LIBRARY tinyxml REQUIRED)
  target_include_directories(control_tests PRIVATE ${orocos_kdl_INCLUDE_DIRS})
  target_link_libraries(control_tests PRIVATE ${CAPSTEP_KDL_PARSER_LIBRARY} ${orocos_kdl_LIBRARIES}
                        ${CAPSTEP_TINYXML_LIBRARY})
endif()
