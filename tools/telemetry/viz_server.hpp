#pragma once
/// The live stream of `capstep run --viz`: a Foxglove WebSocket protocol server
/// (github.com/foxglove/ws-protocol, docs/spec.md; subprotocol foxglove.websocket.v1) on
/// loopback by default. It advertises the run's channels (run_channels.hpp, JSON with JSON
/// schemas, the same messages as run.mcap through RunMessages) and /tf and /robot_description
/// (tf_channel.hpp), and serves the live parameters (param_server.hpp) through getParameters /
/// setParameters with the same validation: a refused value is an error status and changes
/// nothing. /robot_description is also a read-only parameter, where Foxglove's 3D panel looks for
/// the URDF.
///
/// Threads: the logger thread offers it copies of what it drains from the loop's rings
/// (offer_*: wait-free pushes into SPSC rings, a full ring drops and counts); the server's own
/// thread (nice +10, below the logger) encodes and sends. Each client has a bounded queue: a slow
/// or stalled client loses data messages (counted in stats().dropped), it never blocks the
/// logger or the loop. Rates at 1 kHz: the run's channels at their rates (/cycle 1 kHz,
/// /joint_states 100 Hz, ...), /tf at VizOptions::tf_hz (50 Hz).
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "control/cycle/robot_cycle.hpp"
#include "control/model/robot_model.hpp"
#include "tools/telemetry/telemetry_sample.hpp"

namespace capstep::telemetry {

class ParamServer;

struct VizOptions {
  std::string address = "127.0.0.1";  ///< IPv4 address to listen on (0.0.0.0: every interface)
  int port = 8765;                    ///< Foxglove's default; 0: a free port (start() says which)
  std::size_t client_queue_bytes = 1u << 20;  ///< per client: ~1 s of every channel
  double tf_hz = 50.0;                        ///< /tf, from the 100 Hz telemetry samples
  std::size_t max_clients = 8;
};

/// Totals over the run (every client, also the ones gone).
struct VizStats {
  std::uint64_t clients = 0;       ///< connections accepted
  std::uint64_t messages = 0;      ///< frames sent
  std::uint64_t bytes = 0;         ///< bytes sent
  std::uint64_t dropped = 0;       ///< data messages dropped by full client queues
  std::uint64_t feed_dropped = 0;  ///< records the logger could not hand over (full feed ring)
};

class VizServer {
 public:
  /// `model` (outlives the server): the joints' names and the links of /tf. `urdf_text`: what
  /// /robot_description carries. `params`: the live parameters, or null for none.
  VizServer(const control::RobotModel& model, std::string urdf_text, ParamServer* params,
            VizOptions options);
  ~VizServer();
  VizServer(const VizServer&) = delete;
  VizServer& operator=(const VizServer&) = delete;

  /// Listens and starts the server's thread; returns the port. Throws naming the address and the
  /// fix when it cannot listen (in use, not an address of this host).
  int start();
  /// Stops the thread and closes every connection. Idempotent.
  void stop();

  /// Logger thread (the only producer): one cycle's record and the simulation's ground truth of
  /// the lateral CoM state (NaN: none). Wait-free, no allocation.
  void offer_cycle(const control::CycleRecord& r, double true_y_m, double true_ydot_m_s) noexcept;
  /// Logger thread: one telemetry sample. Wait-free, no allocation.
  void offer_sample(const TelemetrySample& s) noexcept;
  /// Logger thread: one /events message the logger wrote beside the records (a parameter
  /// change, the run's end) at robot time `t_s`; longer texts are cut. Wait-free, no allocation.
  void offer_event(std::string_view kind, std::string_view detail, double t_s) noexcept;

  /// The port it listens on (after start()).
  int port() const noexcept;
  /// Totals so far; any thread.
  VizStats stats() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace capstep::telemetry
