#include "sim/hil/emulated_robot.hpp"

#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "drivers/dxl/control_table.hpp"

namespace capstep::sim {
namespace {

std::vector<EmulatedServoConfig> served(const OdeDeviceWorld& world,
                                        const EmulatedRobotOptions& o) {
  const int code = dxl::baud_code(o.baud);
  if (code < 0)
    throw std::invalid_argument("emulated robot: " + std::to_string(o.baud) +
                                " is not a Dynamixel baud rate");
  std::vector<EmulatedServoConfig> s = world.emulated_servos();
  for (auto& e : s) e.baud_code = static_cast<std::uint8_t>(code);
  if (o.edit_servos) o.edit_servos(s);
  return s;
}

DxlBusEmulatorOptions bus_options(const EmulatedRobotOptions& o) {
  DxlBusEmulatorOptions b;
  b.baud = o.baud;
  b.rt_priority = o.emulator_priority;
  b.model_wire_time = o.model_wire_time;
  b.transport = DxlTransport::pty;
  return b;
}

int listen_unix(const std::string& path) {
  sockaddr_un addr{};
  if (path.empty() || path.size() >= sizeof addr.sun_path)
    throw std::invalid_argument("emulated robot: IMU socket path '" + path + "' is empty or too long");
  const int fd = ::socket(AF_UNIX, SOCK_SEQPACKET | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) throw std::runtime_error("emulated robot: socket: " + std::string(std::strerror(errno)));
  addr.sun_family = AF_UNIX;
  std::memcpy(addr.sun_path, path.c_str(), path.size());
  ::unlink(path.c_str());
  if (::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0 || ::listen(fd, 4) != 0) {
    const int err = errno;
    ::close(fd);
    throw std::runtime_error("emulated robot: cannot serve the IMU on " + path + ": " +
                             std::strerror(err));
  }
  return fd;
}

}  // namespace

class EmulatedRobot::BusBackend final : public ServoBackend {
 public:
  BusBackend(ServoBackend& inner, std::size_t first) : inner_(inner), first_(first) {}
  double present_position_rad(std::size_t i) override { return inner_.present_position_rad(first_ + i); }
  double present_velocity_rad_s(std::size_t i) override { return inner_.present_velocity_rad_s(first_ + i); }
  double present_current_a(std::size_t i) override { return inner_.present_current_a(first_ + i); }
  double present_voltage_v(std::size_t i) override { return inner_.present_voltage_v(first_ + i); }
  double present_temperature_c(std::size_t i) override { return inner_.present_temperature_c(first_ + i); }
  void set_goal_position_rad(std::size_t i, double goal_rad) override {
    inner_.set_goal_position_rad(first_ + i, goal_rad);
  }
  void set_torque_enable(std::size_t i, bool enabled) override {
    inner_.set_torque_enable(first_ + i, enabled);
  }
  void set_position_p_gain(std::size_t i, std::uint16_t p) override {
    inner_.set_position_p_gain(first_ + i, p);
  }

 private:
  ServoBackend& inner_;
  std::size_t first_;
};

EmulatedRobot::EmulatedRobot(const control::RobotModel& model, const SimConfig& sim_config,
                             const EmulatedRobotOptions& options)
    : options_(options),
      world_(model, sim_config),
      record_(world_, world_.emulated_servos().size()) {
  const std::vector<EmulatedServoConfig> servos = served(world_, options);
  const std::size_t dof = model.dof();
  if (options_.buses < 1 || options_.buses > dof)
    throw std::invalid_argument("emulated robot: " + std::to_string(options_.buses) +
                                " buses for " + std::to_string(dof) + " joints");
  // Servo i of the world is the i-th of every joint's servos in joint order: a run of joints is
  // a run of servos.
  std::size_t servo = 0;
  for (std::size_t b = 0; b < options_.buses; ++b) {
    Bus bus;
    const std::size_t first = servo;
    for (std::size_t j = b * dof / options_.buses; j < (b + 1) * dof / options_.buses; ++j) {
      bus.joints.push_back(static_cast<std::uint32_t>(j));
      servo += model.joint(j).servo.count;
    }
    bus.backend = std::make_unique<BusBackend>(record_, first);
    bus.emulator = std::make_unique<DxlBusEmulator>(
        std::vector<EmulatedServoConfig>(servos.begin() + static_cast<std::ptrdiff_t>(first),
                                         servos.begin() + static_cast<std::ptrdiff_t>(servo)),
        *bus.backend, bus_options(options));
    buses_.push_back(std::move(bus));
  }
  listener_ = listen_unix(options_.imu_socket);
  world_.start(options_.physics_priority);
  for (auto& b : buses_) b.emulator->start();
  imu_thread_ = std::thread([this] { serve_imu(); });
}

EmulatedRobot::~EmulatedRobot() {
  running_.store(false);
  if (imu_thread_.joinable()) imu_thread_.join();
  if (imu_) imu_->stop();
  imu_.reset();
  if (client_ >= 0) ::close(client_);
  if (listener_ >= 0) ::close(listener_);
  ::unlink(options_.imu_socket.c_str());
  for (auto& b : buses_) b.emulator->stop();
  world_.stop();
}

// One client at a time, as one CAN controller: a new connection (the next run) replaces the last.
void EmulatedRobot::serve_imu() {
  while (running_.load()) {
    pollfd p{listener_, POLLIN, 0};
    if (::poll(&p, 1, 20) <= 0) continue;
    const int fd = ::accept4(listener_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (fd < 0) continue;
    if (imu_) imu_->stop();
    imu_.reset();
    if (client_ >= 0) ::close(client_);
    client_ = fd;
    CanImuEmulatorOptions io;
    io.rate_hz = options_.imu_rate_hz;
    io.rt_priority = options_.emulator_priority;
    imu_ = std::make_unique<CanImuEmulator>(world_, client_, io);
    imu_->start();
    ++connections_;
  }
}

std::string EmulatedRobot::hardware_yaml(const control::RobotModel& model,
                                         const std::string& template_yaml) const {
  std::string buses = "servo_buses:\n";
  for (std::size_t b = 0; b < buses_.size(); ++b) {
    std::string joints;
    for (const std::uint32_t j : buses_[b].joints)
      joints += (joints.empty() ? "" : ", ") + model.joint(j).name;
    buses += "  - name: emulated";
    if (buses_.size() > 1) buses.append("_").append(std::to_string(b));
    buses.append("\n    device: ").append(servo_port(b));
    buses.append("\n    baud: ").append(std::to_string(options_.baud));
    buses.append("\n    joints: [").append(joints).append("]\n");
  }
  const can::XsensIds ids{};  // what CanImuEmulatorOptions sends by default
  char imu[512];
  std::snprintf(imu, sizeof imu,
                "imu:\n  unix_socket: %s\n  message_ids:\n    sample_time: 0x%03x\n"
                "    status_word: 0x%03x\n    quaternion: 0x%03x\n    rate_of_turn: 0x%03x\n"
                "    acceleration: 0x%03x\n    magnetic_field: 0x%03x\n    temperature: 0x%03x\n",
                imu_socket().c_str(), ids.sample_time, ids.status_word, ids.quaternion,
                ids.rate_of_turn, ids.acceleration, ids.magnetic_field, ids.temperature);
  return replace_yaml_section(replace_yaml_section(template_yaml, "servo_buses", buses), "imu",
                              imu);
}

std::string replace_yaml_section(const std::string& text, const std::string& key,
                                 const std::string& block) {
  const std::string head = key + ":";
  std::size_t start = std::string::npos;
  for (std::size_t pos = 0; pos < text.size();) {
    if (text.compare(pos, head.size(), head) == 0) {
      start = pos;
      break;
    }
    const std::size_t nl = text.find('\n', pos);
    if (nl == std::string::npos) break;
    pos = nl + 1;
  }
  if (start == std::string::npos)
    throw std::invalid_argument("no top-level section '" + key + ":' to replace");
  std::size_t end = text.find('\n', start);
  while (end != std::string::npos && end + 1 < text.size()) {
    const char c = text[end + 1];
    if (c != ' ' && c != '\n') break;  // the next section (or its comment) at column 0
    end = text.find('\n', end + 1);
  }
  end = end == std::string::npos ? text.size() : end + 1;
  return text.substr(0, start) + block + text.substr(end);
}

}  // namespace capstep::sim
