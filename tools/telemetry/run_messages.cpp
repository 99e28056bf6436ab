#include "tools/telemetry/run_messages.hpp"

#include <cmath>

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

void RunMessages::write_cycle(const control::CycleRecord& r, double true_y_m,
                              double true_ydot_m_s) {
  last_t_s_ = r.t_s;
  last_stamp_ns_ = stamp_of(r.t_s);
  const std::uint64_t t = clock_.to_log_time(last_stamp_ns_);
  if (sink_.wants(RunChannel::cycle)) {
    encode_cycle(r, true_y_m, true_ydot_m_s, json_);
    emit(RunChannel::cycle, t);
  }
  if ((r.flags & control::kCyclePushed) != 0 && sink_.wants(RunChannel::pushes)) {
    encode_push(r, json_);
    emit(RunChannel::pushes, t);
  }
  if ((r.flags & control::kCycleFell) != 0 && sink_.wants(RunChannel::falls)) {
    encode_fall(r, json_);
    emit(RunChannel::falls, t);
  }
  flag_events(r, t);
}

void RunMessages::flag_events(const control::CycleRecord& r, std::uint64_t log_time_ns) {
  const std::uint16_t changed = static_cast<std::uint16_t>(r.flags ^ prev_flags_);
  prev_flags_ = r.flags;
  if (changed == 0 || !sink_.wants(RunChannel::events)) return;
  for (const FlagEvent& e : kFlagEvents) {
    if ((changed & e.flag) == 0) continue;
    encode_event(r.t_s, (r.flags & e.flag) != 0 ? e.on : e.off, "", json_);
    emit(RunChannel::events, log_time_ns);
  }
}

void RunMessages::write_sample(const TelemetrySample& s) {
  const std::uint64_t t = clock_.to_log_time(s.stamp_ns);
  if (sink_.wants(RunChannel::joint_states)) {
    encode_joint_states(s, t, names_, json_);
    emit(RunChannel::joint_states, t);
  }
  if (sink_.wants(RunChannel::attitude)) {
    encode_attitude(s, t, json_);
    emit(RunChannel::attitude, t);
  }
  if (sink_.wants(RunChannel::com)) {
    encode_com(s, static_cast<double>(s.stamp_ns) * 1e-9, json_);
    emit(RunChannel::com, t);
  }
  if (samples_++ % kServoEvery == 0 && sink_.wants(RunChannel::servos)) {
    encode_servos(s, t, names_, json_);
    emit(RunChannel::servos, t);
  }
}

void RunMessages::write_event(std::string_view kind, std::string_view detail, double t_s) {
  if (!sink_.wants(RunChannel::events)) return;
  const double at = t_s >= 0.0 ? t_s : last_t_s_;
  const std::uint64_t t = clock_.to_log_time(t_s >= 0.0 ? stamp_of(t_s) : last_stamp_ns_);
  encode_event(at, kind, detail, json_);
  emit(RunChannel::events, t);
}

}  // namespace capstep::telemetry
