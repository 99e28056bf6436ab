# The one `capstep` command. Each subcommand lives in its own cmd_<name>.cpp and registers itself
# (tools/command_registry.hpp), so adding a subcommand needs no edit here or in main.cpp.
# tools/process/ (the robot process, its rigs, the hardware file and start-up) is a library of its
# own so its unit tests link it without the command.
# tools/telemetry/: the MCAP writer and reader, the run's channels and `capstep log`'s
# conversions; a library of its own so its tests link it without the robot process.
file(GLOB telemetry_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/telemetry/*.cpp)
add_library(capstep_telemetry STATIC ${telemetry_sources})
target_include_directories(capstep_telemetry PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(capstep_telemetry PUBLIC capstep_control
                      PRIVATE PkgConfig::ZSTD nlohmann_json::nlohmann_json capstep_options)
file(GLOB_RECURSE process_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/process/*.cpp)
add_library(capstep_process STATIC ${process_sources} ${CMAKE_CURRENT_SOURCE_DIR}/plot.cpp)
target_include_directories(capstep_process PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(capstep_process PUBLIC capstep_sim capstep_telemetry CLI11::CLI11
                      PRIVATE capstep_options)
target_compile_definitions(capstep_process PUBLIC CAPSTEP_DATA_DIR="${PROJECT_SOURCE_DIR}"
                           CAPSTEP_INSTALL_DATA_DIR="${CMAKE_INSTALL_FULL_DATADIR}/capstep")
file(GLOB tool_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM tool_sources ${CMAKE_CURRENT_SOURCE_DIR}/plot.cpp)
add_executable(capstep ${tool_sources})
target_link_libraries(capstep PRIVATE capstep_process nlohmann_json::nlohmann_json capstep_options)
install(TARGETS capstep RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
