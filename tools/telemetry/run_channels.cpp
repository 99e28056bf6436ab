#include "tools/telemetry/run_channels.hpp"

#include <chrono>
#include <cmath>
#include <initializer_list>

namespace capstep::telemetry {
namespace {

/// The JSON types of the schemas' fields.
enum class Type { number, integer, boolean, string, numbers, integers, strings, vec3, time, pose };

struct Field {
  std::string_view name;
  Type type;
};

void type_schema(Type t, JsonWriter& w);

/// {"type":"object","properties":{...}} of `fields`.
void object_schema(std::initializer_list<Field> fields, JsonWriter& w) {
  w.field("type", "object").key("properties").begin_object();
  for (const Field& f : fields) {
    w.key(f.name).begin_object();
    type_schema(f.type, w);
    w.end_object();
  }
  w.end_object();
}

void type_schema(Type t, JsonWriter& w) {
  auto items = [&](const char* type) {
    w.field("type", "array").key("items").begin_object().field("type", type).end_object();
  };
  switch (t) {
    case Type::number:
      w.field("type", "number");
      break;
    case Type::integer:
      w.field("type", "integer");
      break;
    case Type::boolean:
      w.field("type", "boolean");
      break;
    case Type::string:
      w.field("type", "string");
      break;
    case Type::numbers:
      items("number");
      break;
    case Type::integers:
      items("integer");
      break;
    case Type::strings:
      items("string");
      break;
    case Type::vec3:
      object_schema({{"x", Type::number}, {"y", Type::number}, {"z", Type::number}}, w);
      break;
    case Type::time:  // Foxglove's time: {sec, nsec}
      object_schema({{"sec", Type::integer}, {"nsec", Type::integer}}, w);
      break;
    case Type::pose: {
      w.field("type", "object").key("properties").begin_object();
      w.key("position").begin_object();
      type_schema(Type::vec3, w);
      w.end_object().key("orientation").begin_object();
      object_schema(
          {{"x", Type::number}, {"y", Type::number}, {"z", Type::number}, {"w", Type::number}}, w);
      w.end_object().end_object();
      break;
    }
  }
}

/// A message schema: its title (the schema name), what it holds, its fields.
std::string schema(std::string_view title, std::string_view description,
                   std::initializer_list<Field> fields) {
  JsonWriter w;
  w.begin_object().field("title", title).field("description", description);
  object_schema(fields, w);
  w.end_object();
  return std::string(w.view());
}

std::array<RunChannelSpec, static_cast<std::size_t>(RunChannel::count)> make_specs() {
  using T = Type;
  return {{
      {"/cycle", "capstep.Cycle",
       schema("capstep.Cycle",
              "One loop cycle (CycleRecord): timing, gait state, estimated trunk roll and pitch, "
              "flags (CycleFlags), and the lateral capture-step controller: CoM state in the "
              "support-sole frame, step time T and size F, the learned correction; true_*: the "
              "simulation's ground truth (null without one)",
              {{"t_s", T::number},
               {"cycle", T::integer},
               {"latency_us", T::number},
               {"compute_us", T::number},
               {"phase", T::number},
               {"support_sign", T::integer},
               {"steps", T::integer},
               {"walking", T::boolean},
               {"flags", T::integer},
               {"roll_rad", T::number},
               {"pitch_rad", T::number},
               {"com_y_in_support_m", T::number},
               {"com_ydot_in_support_m_s", T::number},
               {"com_z_in_support_m", T::number},
               {"T_s", T::number},
               {"F_model_m", T::number},
               {"step_size_m", T::number},
               {"correction_m", T::number},
               {"apex_error_m", T::number},
               {"controller_case", T::integer},
               {"true_com_y_in_support_m", T::number},
               {"true_com_ydot_in_support_m_s", T::number}})},
      {"/joint_states", "capstep.JointStates",
       schema("capstep.JointStates",
              "Measured joint positions, velocities and currents, the commanded goals and "
              "stiffness scales, in the model's joint order",
              {{"timestamp", T::time},
               {"name", T::strings},
               {"position_rad", T::numbers},
               {"velocity_rad_s", T::numbers},
               {"current_a", T::numbers},
               {"goal_position_rad", T::numbers},
               {"stiffness", T::numbers}})},
      {"/attitude", "foxglove.PoseInFrame",
       schema("foxglove.PoseInFrame",
              "The trunk's estimated orientation R_world_trunk (position not estimated: zero)",
              {{"timestamp", T::time}, {"frame_id", T::string}, {"pose", T::pose}})},
      {"/com", "capstep.CenterOfMass",
       schema("capstep.CenterOfMass",
              "CoM position and (filtered) velocity and the trunk origin in the support-sole "
              "frame, the trunk's angular rate in its own frame",
              {{"t_s", T::number},
               {"support_sign", T::integer},
               {"com_in_support_m", T::vec3},
               {"com_vel_in_support_m_s", T::vec3},
               {"trunk_in_support_m", T::vec3},
               {"omega_trunk_in_trunk_rad_s", T::vec3}})},
      {"/servos", "capstep.ServoStates",
       schema("capstep.ServoStates",
              "Servo temperatures, supply voltages, status (ok, stale, missing, hardware_error) "
              "and Dynamixel hardware error bits, in the model's joint order",
              {{"timestamp", T::time},
               {"name", T::strings},
               {"temperature_c", T::numbers},
               {"voltage_v", T::numbers},
               {"status", T::strings},
               {"hardware_error_bits", T::integers}})},
      {"/pushes", "capstep.Push",
       schema("capstep.Push", "A lateral push applied before this cycle (+y: to the robot's left)",
              {{"t_s", T::number},
               {"impulse_n_s", T::number},
               {"phase", T::number},
               {"support_sign", T::integer}})},
      {"/falls", "capstep.Fall",
       schema("capstep.Fall", "The robot fell (and was reset or got up)",
              {{"t_s", T::number}, {"cycle", T::integer}, {"steps", T::integer}})},
      {"/events", "capstep.Event",
       schema("capstep.Event",
              "Something that happened: walk_start, walk_stop, thermal_hold, thermal_release, "
              "device_hold, device_release, supply_warning, supply_ok, temperature_warning, "
              "temperature_ok, parameter, run_end",
              {{"t_s", T::number}, {"kind", T::string}, {"detail", T::string}})},
  }};
}


void vec3_field(std::string_view name, const std::array<float, 3>& v, int decimals, JsonWriter& w) {
  w.key(name).begin_object();
  w.key("x").fixed(v[0], decimals).key("y").fixed(v[1], decimals).key("z").fixed(v[2], decimals);
  w.end_object();
}

void array_field(std::string_view name, const std::array<float, kMaxJoints>& v, std::uint32_t n,
                 int decimals, JsonWriter& w) {
  w.key(name).begin_array();
  for (std::uint32_t j = 0; j < n; ++j) w.fixed(v[j], decimals);
  w.end_array();
}

void names_field(const std::vector<std::string>& names, std::uint32_t n, JsonWriter& w) {
  w.key("name").begin_array();
  for (std::uint32_t j = 0; j < n; ++j) w.value(j < names.size() ? std::string_view(names[j]) : "");
  w.end_array();
}

std::string_view status_text(std::uint8_t s) {
  switch (static_cast<JointStatus>(s)) {
    case JointStatus::ok:
      return "ok";
    case JointStatus::stale:
      return "stale";
    case JointStatus::missing:
      return "missing";
    case JointStatus::hardware_error:
      return "hardware_error";
  }
  return "unknown";
}

/// Resolutions of the numbers in messages, finer than the sensors resolve and the controller
/// needs, coarse enough that a 1 kHz run stays within ~300 MB per hour (docs/telemetry.md):
/// digits past them only add entropy the compressor cannot remove.
constexpr int kMetres = 5;      // 10 um
constexpr int kMetresPerS = 4;  // 0.1 mm/s
constexpr int kRadians = 5;     // 10 urad
constexpr int kRadPerS = 4;
constexpr int kSeconds = 4;  // 0.1 ms (step times)
constexpr int kPhase = 4;
constexpr int kMicros = 0;  // 1 us (latency, compute: the run's histogram bins)
constexpr int kAmperes = 3;
constexpr int kUnit = 3;  // stiffness scales

}  // namespace

const std::array<RunChannelSpec, static_cast<std::size_t>(RunChannel::count)>& run_channels() {
  static const auto specs = make_specs();
  return specs;
}

void time_field(std::uint64_t log_time_ns, JsonWriter& w) {
  w.key("timestamp").begin_object();
  w.field("sec", log_time_ns / 1000000000U).field("nsec", log_time_ns % 1000000000U);
  w.end_object();
}

std::uint64_t RunClock::to_log_time(std::int64_t stamp_ns) {
  if (!set) {
    const auto now = std::chrono::system_clock::now().time_since_epoch();
    offset_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(now).count() - stamp_ns;
    set = true;
  }
  const std::int64_t t = stamp_ns + offset_ns;
  return t > 0 ? static_cast<std::uint64_t>(t) : 0U;
}

void encode_cycle(const control::CycleRecord& r, double true_y_m, double true_ydot_m_s,
                  JsonWriter& w) {
  w.clear();
  w.begin_object();
  w.key("t_s").fixed(r.t_s, 6);
  w.field("cycle", r.cycle);
  // Cut (not rounded) to whole us: a value keeps its 1 us histogram bin when read back.
  w.key("latency_us").fixed(std::floor(static_cast<double>(r.latency_us)), kMicros);
  w.key("compute_us").fixed(std::floor(static_cast<double>(r.compute_us)), kMicros);
  w.key("phase").fixed(r.phase, kPhase);
  w.field("support_sign", int{r.support_sign}).field("steps", r.steps);
  w.field("walking", (r.flags & control::kCycleWalking) != 0).field("flags", unsigned{r.flags});
  w.key("roll_rad").fixed(r.roll_rad, kRadians).key("pitch_rad").fixed(r.pitch_rad, kRadians);
  w.key("com_y_in_support_m").fixed(r.y_m, kMetres);
  w.key("com_ydot_in_support_m_s").fixed(r.ydot_m_s, kMetresPerS);
  w.key("com_z_in_support_m").fixed(r.com_z_m, kMetres);
  w.key("T_s").fixed(r.T_s, kSeconds).key("F_model_m").fixed(r.F_model_m, kMetres);
  w.key("step_size_m").fixed(r.step_size_m, kMetres);
  w.key("correction_m").fixed(r.correction_m, kMetres);
  w.key("apex_error_m").fixed(r.apex_error_m, kMetres);
  w.field("controller_case", unsigned{r.controller_case});
  w.key("true_com_y_in_support_m").fixed(true_y_m, kMetres);
  w.key("true_com_ydot_in_support_m_s").fixed(true_ydot_m_s, kMetresPerS);
  w.end_object();
}

void encode_joint_states(const TelemetrySample& s, std::uint64_t log_time_ns,
                         const std::vector<std::string>& names, JsonWriter& w) {
  w.clear();
  w.begin_object();
  time_field(log_time_ns, w);
  names_field(names, s.joint_count, w);
  array_field("position_rad", s.q_rad, s.joint_count, kRadians, w);
  array_field("velocity_rad_s", s.dq_rad_s, s.joint_count, kRadPerS, w);
  array_field("current_a", s.current_a, s.joint_count, kAmperes, w);
  array_field("goal_position_rad", s.q_goal_rad, s.joint_count, kRadians, w);
  array_field("stiffness", s.stiffness, s.joint_count, kUnit, w);
  w.end_object();
}

void encode_attitude(const TelemetrySample& s, std::uint64_t log_time_ns, JsonWriter& w) {
  w.clear();
  w.begin_object();
  time_field(log_time_ns, w);
  w.field("frame_id", "world");
  w.key("pose").begin_object();
  w.key("position").begin_object().field("x", 0).field("y", 0).field("z", 0).end_object();
  // A unit quaternion's components to 1e-6: the orientation to ~2e-6 rad.
  const auto& q = s.q_world_trunk_wxyz;
  w.key("orientation").begin_object().key("x").fixed(q[1], 6).key("y").fixed(q[2], 6);
  w.key("z").fixed(q[3], 6).key("w").fixed(q[0], 6).end_object();
  w.end_object();
  w.end_object();
}

void encode_com(const TelemetrySample& s, double t_s, JsonWriter& w) {
  w.clear();
  w.begin_object();
  w.key("t_s").fixed(t_s, 6);
  w.field("support_sign", int{s.support_sign});
  vec3_field("com_in_support_m", s.com_in_support_m, kMetres, w);
  vec3_field("com_vel_in_support_m_s", s.com_vel_in_support_m_s, kMetresPerS, w);
  vec3_field("trunk_in_support_m", s.trunk_in_support_m, kMetres, w);
  vec3_field("omega_trunk_in_trunk_rad_s", s.omega_trunk_in_trunk_rad_s, kRadPerS, w);
  w.end_object();
}

void encode_servos(const TelemetrySample& s, std::uint64_t log_time_ns,
                   const std::vector<std::string>& names, JsonWriter& w) {
  w.clear();
  w.begin_object();
  time_field(log_time_ns, w);
  names_field(names, s.joint_count, w);
  array_field("temperature_c", s.temperature_c, s.joint_count, 1, w);
  array_field("voltage_v", s.voltage_v, s.joint_count, 2, w);
  w.key("status").begin_array();
  for (std::uint32_t j = 0; j < s.joint_count; ++j) w.value(status_text(s.status[j]));
  w.end_array();
  w.key("hardware_error_bits").begin_array();
  for (std::uint32_t j = 0; j < s.joint_count; ++j) w.value(unsigned{s.hardware_error_bits[j]});
  w.end_array();
  w.end_object();
}

void encode_push(const control::CycleRecord& r, JsonWriter& w) {
  w.clear();
  w.begin_object();
  w.key("t_s").fixed(r.t_s, 6);
  w.field("impulse_n_s", r.push_n_s).key("phase").fixed(r.phase, kPhase);
  w.field("support_sign", int{r.support_sign});
  w.end_object();
}

void encode_fall(const control::CycleRecord& r, JsonWriter& w) {
  w.clear();
  w.begin_object();
  w.key("t_s").fixed(r.t_s, 6);
  w.field("cycle", r.cycle).field("steps", r.steps);
  w.end_object();
}

void encode_event(double t_s, std::string_view kind, std::string_view detail, JsonWriter& w) {
  w.clear();
  w.begin_object();
  w.key("t_s").fixed(t_s, 6);
  w.field("kind", kind).field("detail", detail);
  w.end_object();
}

}  // namespace capstep::telemetry
