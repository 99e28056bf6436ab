#pragma once
/// The channels of a capstep run, shared by the MCAP log (run.mcap) and the live stream: topic,
/// schema name and JSON schema of each, and the encoders that turn the loop's records into JSON
/// messages. Foxglove reads JSON messages with a "jsonschema" schema; /attitude uses Foxglove's
/// own PoseInFrame layout so its 3D panel shows the trunk's estimated orientation.
///
/// Rates at 1 kHz (docs/telemetry.md): /cycle every cycle (one message per cycle, as each costs
/// a 16-byte index entry and a record header besides its JSON); /joint_states,
/// /attitude and /com at 100 Hz; /servos at 10 Hz; /pushes, /falls, /events when they happen.
/// Logger thread, not the loop.
#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "control/cycle/robot_cycle.hpp"
#include "tools/telemetry/json_writer.hpp"
#include "tools/telemetry/telemetry_sample.hpp"

namespace capstep::telemetry {

enum class RunChannel : std::uint8_t {
  cycle,
  joint_states,
  attitude,
  com,
  servos,
  pushes,
  falls,
  events,
  count
};

struct RunChannelSpec {
  std::string_view topic;
  std::string_view schema_name;
  std::string schema;  ///< JSON schema (the subset Foxglove reads: type, properties, items)
};

/// The spec of every channel, indexed by RunChannel.
const std::array<RunChannelSpec, static_cast<std::size_t>(RunChannel::count)>& run_channels();

/// A message's time: the frame's stamp moved onto the wall clock (ns since the Unix epoch) by an
/// offset fixed at the first message, so Foxglove shows the run at the time it ran.
struct RunClock {
  std::int64_t offset_ns = 0;
  bool set = false;
  std::uint64_t to_log_time(std::int64_t stamp_ns);
};

/// A Foxglove time field `"timestamp":{"sec":..,"nsec":..}` of `log_time_ns` (ns since the epoch).
void time_field(std::uint64_t log_time_ns, JsonWriter& w);

/// Encoders: each clears `w` and writes one message.
/// The whole CycleRecord, with the ground truth of the lateral CoM state (NaN: none).
void encode_cycle(const control::CycleRecord& r, double true_y_m, double true_ydot_m_s,
                  JsonWriter& w);
void encode_joint_states(const TelemetrySample& s, std::uint64_t log_time_ns,
                         const std::vector<std::string>& names, JsonWriter& w);
void encode_attitude(const TelemetrySample& s, std::uint64_t log_time_ns, JsonWriter& w);
void encode_com(const TelemetrySample& s, double t_s, JsonWriter& w);
void encode_servos(const TelemetrySample& s, std::uint64_t log_time_ns,
                   const std::vector<std::string>& names, JsonWriter& w);
void encode_push(const control::CycleRecord& r, JsonWriter& w);
void encode_fall(const control::CycleRecord& r, JsonWriter& w);
void encode_event(double t_s, std::string_view kind, std::string_view detail, JsonWriter& w);

}  // namespace capstep::telemetry
