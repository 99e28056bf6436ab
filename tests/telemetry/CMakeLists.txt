# The telemetry library's unit tests, and the independent reader: @mcap/core from the npm registry
# reads a `capstep run` MCAP log (skipped where node or npm are missing).
capstep_add_test_folder(telemetry_tests DEPS capstep_telemetry nlohmann_json::nlohmann_json)
add_test(NAME TelemetryNpm.McapCoreReadsARunLog
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mcap_npm_reader_test.sh $<TARGET_FILE:capstep>
                 ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/npm_reader)
# Alone: its 10 s real-time run and node's parse of 13,000 messages would load the 2-core CI
# machine under the other real-time end-to-end tests.
set_tests_properties(TelemetryNpm.McapCoreReadsARunLog PROPERTIES SKIP_RETURN_CODE 77
                     TIMEOUT 180 RUN_SERIAL TRUE)
# The live stream read by @foxglove/ws-protocol (npm): a 12 s run with a stalled second client.
add_test(NAME TelemetryNpm.FoxgloveClientReadsTheLiveStream
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/viz_npm_test.sh $<TARGET_FILE:capstep>
                 ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/npm_viz)
set_tests_properties(TelemetryNpm.FoxgloveClientReadsTheLiveStream PROPERTIES SKIP_RETURN_CODE 77
                     TIMEOUT 120 RUN_SERIAL TRUE)
