capstep_add_benchmarks(DEPS capstep_sim)
# orocos-kdl + kdl_parser as the reference side of kinematics_bench only (found directly: their
# pkg-config files require ROS packages Debian does not ship).
if(TARGET kinematics_bench)
  find_package(orocos_kdl REQUIRED)
  find_library(CAPSTEP_KDL_PARSER_LIBRARY kdl_parser REQUIRED)
  find_library(CAPSTEP_TINYXML_LIBRARY tinyxml REQUIRED)
  target_include_directories(kinematics_bench PRIVATE ${orocos_kdl_INCLUDE_DIRS})
  target_link_libraries(kinematics_bench PRIVATE ${CAPSTEP_KDL_PARSER_LIBRARY} ${orocos_kdl_LIBRARIES}
                        ${CAPSTEP_TINYXML_LIBRARY})
endif()
