#include "tools/process/viz_stream.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace capstep::tools {

std::unique_ptr<telemetry::VizServer> start_viz_stream(const RobotProcessOptions& o,
                                                       const control::RobotModel& model,
                                                       telemetry::ParamServer* params) {
  if (o.viz_port < 0) return nullptr;
  std::ifstream in(o.urdf_path);
  if (!in)
    throw std::runtime_error(o.urdf_path +
                             ": cannot read the URDF for the live stream's "
                             "/robot_description; check --urdf");
  std::stringstream urdf;
  urdf << in.rdbuf();
  telemetry::VizOptions vo;
  vo.address = o.viz_address;
  vo.port = o.viz_port;
  auto viz = std::make_unique<telemetry::VizServer>(model, urdf.str(), params, vo);
  const int port = viz->start();
  std::printf("live stream on ws://%s:%d (Foxglove: Open connection, Foxglove WebSocket)\n",
              o.viz_address.c_str(), port);
  std::fflush(stdout);
  return viz;
}

void note_viz_stats(const telemetry::VizServer& viz, RobotProcessSummary& s) {
  const telemetry::VizStats st = viz.stats();
  s.viz_port = viz.port();
  s.viz_clients = st.clients;
  s.viz_messages = st.messages;
  s.viz_bytes = st.bytes;
  s.viz_dropped = st.dropped;
  s.viz_feed_dropped = st.feed_dropped;
}

void print_viz_summary(const RobotProcessSummary& s) {
  if (s.viz_port < 0) return;
  std::printf(
      "  live stream         port %d: %llu client(s), %llu messages, %.1f MB (%.0f kB/s); "
      "%llu dropped by slow clients, %llu records not handed to the stream\n",
      s.viz_port, static_cast<unsigned long long>(s.viz_clients),
      static_cast<unsigned long long>(s.viz_messages), static_cast<double>(s.viz_bytes) * 1e-6,
      s.duration_s > 0.0 ? static_cast<double>(s.viz_bytes) * 1e-3 / s.duration_s : 0.0,
      static_cast<unsigned long long>(s.viz_dropped),
      static_cast<unsigned long long>(s.viz_feed_dropped));
}

}  // namespace capstep::tools
