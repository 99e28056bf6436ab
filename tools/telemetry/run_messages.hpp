#pragma once
/// The messages of a run's channels (run_channels.hpp) from the loop's records, for any sink: the
/// MCAP log (run_mcap.hpp) and the live stream (viz_server.hpp) share this, so both carry the
/// same messages at the same times. From each CycleRecord it writes /cycle and derives /pushes,
/// /falls and the state changes on /events (walk, thermal and device holds, supply and
/// temperature warnings) from its flags; from each TelemetrySample /joint_states, /attitude, /com
/// and every kServoEvery-th /servos. A sink that does not want a channel is not encoded for.
/// Logger or stream thread, not the loop.
#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "control/cycle/robot_cycle.hpp"
#include "tools/telemetry/json_writer.hpp"
#include "tools/telemetry/run_channels.hpp"
#include "tools/telemetry/telemetry_sample.hpp"

namespace capstep::telemetry {

/// Where the messages go.
class MessageSink {
 public:
  virtual ~MessageSink() = default;
  /// Whether anyone reads `channel` (the stream: a subscriber); false skips its encoding.
  virtual bool wants(RunChannel /*channel*/) const { return true; }
  /// One JSON message at `log_time_ns` (ns since the epoch).
  virtual void message(RunChannel channel, std::uint64_t log_time_ns, std::string_view json) = 0;
};

class RunMessages {
 public:
  /// `joint_names`: the model's joints in its joint order (the names of /joint_states, /servos).
  RunMessages(std::vector<std::string> joint_names, MessageSink& sink)
      : names_(std::move(joint_names)), sink_(sink) {}

  /// One cycle: /cycle, and /pushes, /falls, /events when its flags say so.
  void write_cycle(const control::CycleRecord& r, double true_y_m, double true_ydot_m_s);
  /// One telemetry sample: /joint_states, /attitude, /com; /servos every kServoEvery-th.
  void write_sample(const TelemetrySample& s);
  /// One /events message at the robot time `t_s` (of the last cycle when negative).
  void write_event(std::string_view kind, std::string_view detail, double t_s = -1.0);
  /// A sensor frame's time (ns) on the wall clock, as the messages carry it.
  std::uint64_t log_time(std::int64_t stamp_ns) { return clock_.to_log_time(stamp_ns); }

 private:
  void emit(RunChannel c, std::uint64_t log_time_ns) {
    sink_.message(c, log_time_ns, json_.view());
  }
  void flag_events(const control::CycleRecord& r, std::uint64_t log_time_ns);

  std::vector<std::string> names_;
  MessageSink& sink_;
  JsonWriter json_;
  RunClock clock_;
  std::uint16_t prev_flags_ = 0;
  double last_t_s_ = 0.0;
  std::int64_t last_stamp_ns_ = 0;
  std::uint64_t samples_ = 0;
};

}  // namespace capstep::telemetry
