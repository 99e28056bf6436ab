# The one `capstep` command. Each subcommand lives in its own cmd_<name>.cpp and registers itself
# (tools/command_registry.hpp), so adding a subcommand needs no edit here or in main.cpp.
file(GLOB_RECURSE tool_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(capstep ${tool_sources})
target_include_directories(capstep PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(capstep PRIVATE capstep_sim capstep_options CLI11::CLI11)
target_compile_definitions(capstep PRIVATE CAPSTEP_DATA_DIR="${PROJECT_SOURCE_DIR}"
                           CAPSTEP_INSTALL_DATA_DIR="${CMAKE_INSTALL_FULL_DATADIR}/capstep")
install(TARGETS capstep RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
