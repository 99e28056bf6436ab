#include "tools/telemetry/run_mcap.hpp"

#include <cmath>
#include <utility>

namespace capstep::telemetry {
namespace {

std::int64_t stamp_of(double t_s) noexcept { return std::llround(t_s * 1e9); }

/// The flags whose changes are events: (flag, name when it sets, name when it clears).
struct FlagEvent {
  std::uint16_t flag;
  std::string_view on, off;
};
constexpr FlagEvent kFlagEvents[] = {
    {control::kCycleWalking, "walk_start", "walk_stop"},
    {control::kCycleThermalHold, "thermal_hold", "thermal_release"},
    {control::kCycleDeviceHold, "device_hold", "device_release"},
    {control::kCycleSupplyWarning, "supply_warning", "supply_ok"},
    {control::kCycleTemperatureWarning, "temperature_warning", "temperature_ok"},
};

}  // namespace

RunMcap::RunMcap(const std::filesystem::path& path, std::vector<std::string> joint_names,
                 const StringMap& run_info, McapWriterOptions options)
    : writer_(path, std::move(options)), names_(std::move(joint_names)) {
  const auto& specs = run_channels();
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const std::uint16_t schema =
        writer_.add_schema(specs[i].schema_name, "jsonschema", specs[i].schema);
    ids_[i] = writer_.add_channel(schema, specs[i].topic, "json");
  }
  writer_.add_metadata("capstep_run", run_info);
}

void RunMcap::write_cycle(const control::CycleRecord& r, double true_y_m, double true_ydot_m_s) {
  last_t_s_ = r.t_s;
  last_stamp_ns_ = stamp_of(r.t_s);
  const std::uint64_t t = clock_.to_log_time(last_stamp_ns_);
  encode_cycle(r, true_y_m, true_ydot_m_s, json_);
  write(RunChannel::cycle, t);
  if ((r.flags & control::kCyclePushed) != 0) {
    encode_push(r, json_);
    write(RunChannel::pushes, t);
  }
  if ((r.flags & control::kCycleFell) != 0) {
    encode_fall(r, json_);
    write(RunChannel::falls, t);
  }
  flag_events(r, t);
}

void RunMcap::flag_events(const control::CycleRecord& r, std::uint64_t log_time_ns) {
  const std::uint16_t changed = static_cast<std::uint16_t>(r.flags ^ prev_flags_);
  prev_flags_ = r.flags;
  if (changed == 0) return;
  for (const FlagEvent& e : kFlagEvents) {
    if ((changed & e.flag) == 0) continue;
    encode_event(r.t_s, (r.flags & e.flag) != 0 ? e.on : e.off, "", json_);
    write(RunChannel::events, log_time_ns);
  }
}

void RunMcap::write_sample(const TelemetrySample& s) {
  const std::uint64_t t = clock_.to_log_time(s.stamp_ns);
  encode_joint_states(s, t, names_, json_);
  write(RunChannel::joint_states, t);
  encode_attitude(s, t, json_);
  write(RunChannel::attitude, t);
  encode_com(s, static_cast<double>(s.stamp_ns) * 1e-9, json_);
  write(RunChannel::com, t);
  if (samples_++ % kServoEvery == 0) {
    encode_servos(s, t, names_, json_);
    write(RunChannel::servos, t);
  }
}

void RunMcap::write_event(std::string_view kind, std::string_view detail, double t_s) {
  const double at = t_s >= 0.0 ? t_s : last_t_s_;
  const std::uint64_t t = clock_.to_log_time(t_s >= 0.0 ? stamp_of(t_s) : last_stamp_ns_);
  encode_event(at, kind, detail, json_);
  write(RunChannel::events, t);
}

}  // namespace capstep::telemetry
