#pragma once
/// run.mcap of `capstep run`: the run's channels (tools/telemetry/run_channels.hpp) in an MCAP
/// file. The logger thread hands it every CycleRecord and TelemetrySample it drains from the
/// loop's rings; RunMessages (run_messages.hpp) turns them into the channels' messages.
/// Logger thread, not the loop.
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "control/cycle/robot_cycle.hpp"
#include "tools/telemetry/json_writer.hpp"
#include "tools/telemetry/mcap_writer.hpp"
#include "tools/telemetry/run_channels.hpp"
#include "tools/telemetry/run_messages.hpp"
#include "tools/telemetry/telemetry_sample.hpp"

namespace capstep::telemetry {

class RunMcap {
 public:
  /// Creates `path` (throws naming it and the fix when it cannot) and writes the schemas, the
  /// channels and a "capstep_run" metadata record holding `run_info` (controller, rate, ...).
  /// `joint_names`: the model's joints in its joint order (the names of /joint_states, /servos).
  RunMcap(const std::filesystem::path& path, std::vector<std::string> joint_names,
          const StringMap& run_info, McapWriterOptions options = {});

  /// One cycle: /cycle, and /pushes, /falls, /events when its flags say so.
  void write_cycle(const control::CycleRecord& r, double true_y_m, double true_ydot_m_s) {
    messages_.write_cycle(r, true_y_m, true_ydot_m_s);
  }
  /// One telemetry sample: /joint_states, /attitude, /com; /servos every kServoEvery-th.
  void write_sample(const TelemetrySample& s) { messages_.write_sample(s); }
  /// One /events message at the robot time `t_s` (of the last cycle when negative).
  void write_event(std::string_view kind, std::string_view detail, double t_s = -1.0) {
    messages_.write_event(kind, detail, t_s);
  }
  /// Finishes the file (summary, footer). Throws on a write error.
  void close() { writer_.close(); }

  /// Messages written on `channel` so far.
  std::uint64_t count(RunChannel channel) const noexcept {
    return writer_.message_count(sink_.ids[static_cast<std::size_t>(channel)]);
  }
  std::uint64_t message_count() const noexcept { return writer_.message_count(); }
  std::uint64_t bytes_written() const noexcept { return writer_.bytes_written(); }
  const std::filesystem::path& path() const noexcept { return writer_.path(); }

 private:
  /// Every channel into the file.
  struct Sink : MessageSink {
    explicit Sink(McapWriter& w) : writer(w) {}
    void message(RunChannel c, std::uint64_t log_time_ns, std::string_view json) override {
      writer.write(ids[static_cast<std::size_t>(c)], log_time_ns, json);
    }
    McapWriter& writer;
    std::array<std::uint16_t, static_cast<std::size_t>(RunChannel::count)> ids{};
  };

  McapWriter writer_;
  Sink sink_;
  RunMessages messages_;
};

}  // namespace capstep::telemetry
