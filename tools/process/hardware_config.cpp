#include "tools/process/hardware_config.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "control/model/yaml_checks.hpp"
#include "drivers/dxl/control_table.hpp"

namespace capstep::tools {
namespace {

using control::get_double;
using control::yaml_join;
using Ctx = control::YamlContext;

constexpr double kPi = 3.14159265358979323846;
constexpr double kRadPerDeg = kPi / 180.0;

/// A whole number in [lo, hi]; YAML's 0x prefix reads as hexadecimal (CAN IDs).
std::uint32_t get_uint(const Ctx& c, const YAML::Node& n, const std::string& path,
                       std::uint32_t lo, std::uint32_t hi) {
  if (!n.IsScalar()) c.fail(n, path, "expected a whole number", "write a plain number");
  const std::string& text = n.Scalar();
  std::size_t used = 0;
  unsigned long long v = 0;
  try {
    v = std::stoull(text, &used, 0);  // base 0: 0x.. hex, else decimal (a leading 0 is octal)
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || text.empty() || text[0] == '-')
    c.fail(n, path, "expected a whole number, got '" + text + "'",
           "write a plain number (0x prefix for hexadecimal)");
  if (v < lo || v > hi) {
    std::ostringstream s;
    s << "value " << text << " out of range";
    c.fail(n, path, s.str(), "use a value in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  return static_cast<std::uint32_t>(v);
}

std::string get_string(const Ctx& c, const YAML::Node& n, const std::string& path,
                       const std::string& what) {
  if (!n.IsScalar() || n.Scalar().empty()) c.fail(n, path, "expected " + what, "write " + what);
  return n.Scalar();
}

std::string joint_names(const control::RobotModel& model) {
  std::string s;
  for (std::size_t j = 0; j < model.dof(); ++j) s += (j ? ", " : "") + model.joint(j).name;
  return s;
}

std::uint32_t resolve_joint(const Ctx& c, const YAML::Node& n, const std::string& path,
                            const control::RobotModel& model) {
  const std::string name = get_string(c, n, path, "a joint name");
  const int j = model.find_joint(name);
  if (j < 0 || static_cast<std::size_t>(j) >= model.dof())
    c.fail(n, path, "no actuated joint '" + name + "' in the robot model",
           "use a joint of config/robot.yaml: " + joint_names(model));
  return static_cast<std::uint32_t>(j);
}

void parse_buses(const Ctx& c, const YAML::Node& list, const control::RobotModel& model,
                 HardwareConfig& hw) {
  if (!list.IsSequence() || list.size() == 0)
    c.fail(list, "servo_buses", "expected a list of buses",
           "write `- {name: ..., device: /dev/ttyUSB0, baud: 4000000, joints: [...]}` per bus");
  std::vector<int> bus_of_joint(model.dof(), -1);
  std::vector<std::string> devices;
  for (std::size_t b = 0; b < list.size(); ++b) {
    const YAML::Node n = list[b];
    const std::string path = "servo_buses[" + std::to_string(b) + "]";
    control::check_keys(c, n, path, {"name", "device", "baud", "joints"});
    ServoBusConfig bus;
    bus.name = get_string(c, n["name"], yaml_join(path, "name"), "a bus name");
    for (const auto& other : hw.buses)
      if (other.name == bus.name)
        c.fail(n["name"], yaml_join(path, "name"), "bus name '" + bus.name + "' used twice",
               "give every bus its own name");
    bus.device = get_string(c, n["device"], yaml_join(path, "device"), "a device path");
    for (const auto& other : hw.buses)
      if (other.device == bus.device)
        c.fail(n["device"], yaml_join(path, "device"),
               "device " + bus.device + " is also bus " + other.name + "'s",
               "one adapter per bus: list its joints under one bus");
    bus.baud = get_uint(c, n["baud"], yaml_join(path, "baud"), 9600, 4'500'000);
    if (dxl::baud_code(bus.baud) < 0)
      c.fail(n["baud"], yaml_join(path, "baud"), "not a Dynamixel baud rate",
             "use 9600, 57600, 115200, 1000000, 2000000, 3000000, 4000000 or 4500000");
    const YAML::Node joints = n["joints"];
    const std::string jpath = yaml_join(path, "joints");
    if (!joints.IsSequence() || joints.size() == 0)
      c.fail(joints, jpath, "expected a list of joint names",
             "write `joints: [" + model.joint(0).name + ", ...]`");
    for (std::size_t k = 0; k < joints.size(); ++k) {
      const std::string kpath = jpath + "[" + std::to_string(k) + "]";
      const std::uint32_t j = resolve_joint(c, joints[k], kpath, model);
      if (bus_of_joint[j] >= 0) {
        const auto other = static_cast<std::size_t>(bus_of_joint[j]);
        c.fail(joints[k], kpath,
               "joint " + model.joint(j).name + " is already on bus " +
                   (other < hw.buses.size() ? hw.buses[other].name : bus.name),
               "list every joint once, on the bus its servos are wired to");
      }
      bus_of_joint[j] = static_cast<int>(hw.buses.size());
      bus.joints.push_back(j);
    }
    hw.buses.push_back(std::move(bus));
  }
  std::string missing;
  for (std::size_t j = 0; j < model.dof(); ++j)
    if (bus_of_joint[j] < 0) missing += (missing.empty() ? "" : ", ") + model.joint(j).name;
  if (!missing.empty())
    c.fail(list, "servo_buses", "joint(s) " + missing + " on no bus",
           "add each to the joints of the bus its servos are wired to");
}

void parse_imu(const Ctx& c, const YAML::Node& n, HardwareConfig& hw) {
  control::check_keys(c, n, "imu", {"message_ids"}, {"interface", "unix_socket"});
  const bool iface = static_cast<bool>(n["interface"]);
  const bool sock = static_cast<bool>(n["unix_socket"]);
  if (iface == sock)
    c.fail(n, "imu", iface ? "both interface and unix_socket given" : "no interface given",
           "give `interface: can0` (or, for a test or an emulator, `unix_socket: PATH`)");
  hw.has_imu = true;
  hw.imu.link = iface ? ImuLink::can_interface : ImuLink::unix_socket;
  hw.imu.endpoint = iface ? get_string(c, n["interface"], "imu.interface", "an interface name")
                          : get_string(c, n["unix_socket"], "imu.unix_socket", "a socket path");
  const YAML::Node ids = n["message_ids"];
  can::XsensIds& x = hw.imu.ids;
  const std::pair<const char*, std::uint32_t*> fields[] = {
      {"error", &x.error},
      {"warning", &x.warning},
      {"sample_time", &x.sample_time},
      {"group_counter", &x.group_counter},
      {"utc", &x.utc},
      {"status_word", &x.status_word},
      {"quaternion", &x.quaternion},
      {"euler", &x.euler},
      {"delta_v", &x.delta_v},
      {"rate_of_turn", &x.rate_of_turn},
      {"delta_q", &x.delta_q},
      {"acceleration", &x.acceleration},
      {"free_acceleration", &x.free_acceleration},
      {"magnetic_field", &x.magnetic_field},
      {"temperature", &x.temperature},
      {"rate_of_turn_hr", &x.rate_of_turn_hr},
      {"acceleration_hr", &x.acceleration_hr}};
  control::check_keys(c, ids, "imu.message_ids", {},
                      {"error", "warning", "sample_time", "group_counter", "utc", "status_word",
                       "quaternion", "euler", "delta_v", "rate_of_turn", "delta_q",
                       "acceleration", "free_acceleration", "magnetic_field", "temperature",
                       "rate_of_turn_hr", "acceleration_hr"});
  for (const auto& [key, field] : fields)
    if (const YAML::Node v = ids[key])
      *field = get_uint(c, v, yaml_join("imu.message_ids", key), 0, can::kSffMask);
  for (std::size_t a = 0; a < std::size(fields); ++a)
    for (std::size_t b = a + 1; b < std::size(fields); ++b)
      if (*fields[a].second == *fields[b].second)
        c.fail(ids, "imu.message_ids",
               std::string(fields[a].first) + " and " + fields[b].first + " share the ID " +
                   std::to_string(*fields[a].second),
               "give every message its own CAN ID (as configured on the device)");
}

void parse_setup(const Ctx& c, const YAML::Node& n, HardwareConfig& hw) {
  control::check_keys(c, n, "servo_setup",
                      {"return_delay_us", "status_return_level", "position_i_gain",
                       "position_d_gain", "probe_timeout_ms"});
  const std::uint32_t delay_us =
      get_uint(c, n["return_delay_us"], "servo_setup.return_delay_us", 0, 508);
  if (delay_us % 2 != 0)
    c.fail(n["return_delay_us"], "servo_setup.return_delay_us", "not a multiple of 2 us",
           "the servo counts it in 2 us steps (addr 9)");
  hw.setup.return_delay_2us = static_cast<std::uint8_t>(delay_us / 2);
  hw.setup.status_return_level = static_cast<std::uint8_t>(
      get_uint(c, n["status_return_level"], "servo_setup.status_return_level", 1, 2));
  hw.setup.position_i_gain = static_cast<std::uint16_t>(
      get_uint(c, n["position_i_gain"], "servo_setup.position_i_gain", 0, 16383));
  hw.setup.position_d_gain = static_cast<std::uint16_t>(
      get_uint(c, n["position_d_gain"], "servo_setup.position_d_gain", 0, 16383));
  hw.setup.probe_timeout_ns = static_cast<std::int64_t>(
      get_double(c, n["probe_timeout_ms"], "servo_setup.probe_timeout_ms", 1.0, 1000.0) * 1e6);
}

void parse_shutdown(const Ctx& c, const YAML::Node& n, const control::RobotModel& model,
                    HardwareConfig& hw) {
  control::check_keys(c, n, "shutdown", {"stand_s", "crouch_pose_deg"});
  hw.shutdown_stand_s = get_double(c, n["stand_s"], "shutdown.stand_s", 0.0, 10.0);
  hw.dof = model.dof();
  for (std::size_t j = 0; j < model.dof(); ++j) hw.crouch_q_rad[j] = model.standing_pose()[j];
  const YAML::Node pose = n["crouch_pose_deg"];
  if (!pose.IsMap())
    c.fail(pose, "shutdown.crouch_pose_deg", "expected a mapping of joint names to degrees",
           "write `" + model.joint(0).name + ": 30.0` pairs, one per joint");
  std::vector<std::string> seen;
  for (const auto& kv : pose) {
    const std::string path = yaml_join("shutdown.crouch_pose_deg", kv.first.Scalar());
    const std::uint32_t j = resolve_joint(c, kv.first, path, model);
    for (const auto& s : seen)
      if (s == kv.first.Scalar())
        c.fail(kv.first, path, "duplicate key", "keep one entry per joint");
    seen.push_back(kv.first.Scalar());
    const control::Joint& joint = model.joint(j);
    const double lo = joint.lower_rad / kRadPerDeg, hi = joint.upper_rad / kRadPerDeg;
    hw.crouch_q_rad[j] = get_double(c, kv.second, path, lo, hi) * kRadPerDeg;
  }
}

}  // namespace

HardwareConfig parse_hardware_config(const std::string& yaml_text, const std::string& name,
                                     const control::RobotModel& model) {
  const std::string example = "config/hardware.yaml";
  const Ctx c{name, example};
  const YAML::Node root = control::load_yaml_text(c, yaml_text);
  control::check_keys(c, root, "",
                      {"servo_buses", "supply", "temperature_limit_c", "servo_setup", "motion",
                       "shutdown"},
                      {"imu"});
  HardwareConfig hw;
  hw.file = name;
  parse_buses(c, root["servo_buses"], model, hw);
  if (const YAML::Node imu = root["imu"]) parse_imu(c, imu, hw);

  const YAML::Node supply = root["supply"];
  control::check_keys(c, supply, "supply", {"nominal_v", "minimum_v"});
  hw.supply_nominal_v = get_double(c, supply["nominal_v"], "supply.nominal_v", 6.0, 24.0);
  if (std::abs(hw.supply_nominal_v - model.config().supply_voltage_v) > 1e-9) {
    std::ostringstream s;
    s << "nominal " << hw.supply_nominal_v << " V differs from the robot config's supply_voltage_v "
      << model.config().supply_voltage_v << " V";
    c.fail(supply["nominal_v"], "supply.nominal_v", s.str(),
           "make them equal (the servo ratings of config/robot.yaml assume its supply)");
  }
  hw.supply_minimum_v =
      get_double(c, supply["minimum_v"], "supply.minimum_v", 5.0, hw.supply_nominal_v);
  hw.temperature_limit_c =
      get_double(c, root["temperature_limit_c"], "temperature_limit_c", 20.0, 80.0);
  parse_setup(c, root["servo_setup"], hw);

  const YAML::Node motion = root["motion"];
  control::check_keys(c, motion, "motion",
                      {"max_joint_velocity_rad_s", "max_joint_acceleration_rad_s2"});
  hw.max_joint_velocity_rad_s =
      get_double(c, motion["max_joint_velocity_rad_s"], "motion.max_joint_velocity_rad_s", 0.01,
                 5.0);
  hw.max_joint_acceleration_rad_s2 = get_double(
      c, motion["max_joint_acceleration_rad_s2"], "motion.max_joint_acceleration_rad_s2", 0.01,
      50.0);
  parse_shutdown(c, root["shutdown"], model, hw);
  return hw;
}

HardwareConfig load_hardware_config(const std::string& path, const control::RobotModel& model) {
  std::ifstream in(path);
  if (!in)
    throw std::runtime_error(path + ": cannot read the hardware file; pass --hardware FILE (start "
                             "from config/hardware.yaml)");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_hardware_config(ss.str(), path, model);
}

}  // namespace capstep::tools
