#pragma once
/// Start-up and summary of the robot process's live stream (tools/telemetry/viz_server.hpp):
/// what robot_process.cpp needs of it, kept beside it so the process only wires it in.
#include <memory>

#include "control/model/robot_model.hpp"
#include "tools/process/robot_process.hpp"
#include "tools/telemetry/param_server.hpp"
#include "tools/telemetry/viz_server.hpp"

namespace capstep::tools {

/// With o.viz_port >= 0: reads the URDF (o.urdf_path), listens and says where (the URL to open
/// in Foxglove). Null when off. Throws naming the file or the address and the fix.
std::unique_ptr<telemetry::VizServer> start_viz_stream(const RobotProcessOptions& o,
                                                       const control::RobotModel& model,
                                                       telemetry::ParamServer* params);
/// The stream's totals into the summary (after the server stopped).
void note_viz_stats(const telemetry::VizServer& viz, RobotProcessSummary& s);
/// The summary's live-stream line (nothing without a stream).
void print_viz_summary(const RobotProcessSummary& s);

}  // namespace capstep::tools
