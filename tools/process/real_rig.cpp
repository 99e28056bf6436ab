#include "tools/process/real_rig.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <thread>

#include "drivers/can/imu_can.hpp"
#include "drivers/dxl/bus_master.hpp"
#include "drivers/robot_hardware.hpp"
#include "drivers/serial_port.hpp"
#include "rt/clock.hpp"
#include "tools/process/servo_checks.hpp"

namespace capstep::tools {
namespace {

constexpr std::uint8_t kPositionMode = 3;
constexpr std::uint8_t kCurrentBasedPositionMode = 5;
constexpr std::int64_t kImuWaitNs = 1'000'000'000;

std::vector<BusServo> servos_of(const ServoBusConfig& bus, const control::RobotModel& model,
                                const control::ActuationConfig& actuation) {
  std::vector<BusServo> out;
  for (const std::uint32_t j : bus.joints) {
    const control::ServoSpec& s = model.joint(j).servo;
    for (std::uint32_t k = 0; k < s.count; ++k) {
      BusServo b;
      b.joint = model.joint(j).name;
      b.config.id = s.ids[k];
      b.config.model_number = control::dynamixel_model_number(s.model);
      b.config.direction = s.direction[k];
      b.config.zero_offset_rad = s.zero_offset_rad[k];
      b.config.joint_index = j;
      b.config.nominal_p_gain =
          static_cast<std::uint16_t>(std::lround(actuation.joints[j].position_p_gain));
      out.push_back(b);
    }
  }
  return out;
}

std::string imu_label(const HardwareConfig& hw) {
  return std::string(hw.imu.link == ImuLink::unix_socket ? "IMU on unix socket " : "IMU on CAN ") +
         hw.imu.endpoint + " (" + hw.file + ")";
}

}  // namespace

struct RealRig::Impl {
  std::vector<std::unique_ptr<drivers::SerialPort>> ports;
  std::vector<BusLabel> labels;
  std::vector<std::vector<BusServo>> servos;
  std::vector<std::unique_ptr<dxl::BusMaster>> buses;
  std::unique_ptr<can::ImuCan> imu;
  std::unique_ptr<drivers::RobotHardware> hw;
  std::int64_t return_delay_ns = 0;
  bool active = false;

  Impl(const control::RobotModel& model, const control::ActuationConfig& actuation,
       const HardwareConfig& cfg, const StateReport& report) {
    report(RobotState::open_devices, std::to_string(cfg.buses.size()) + " servo bus(es)" +
                                         (cfg.has_imu ? ", " + imu_label(cfg) : ", no IMU"));
    for (const auto& b : cfg.buses) {
      BusLabel label{"bus " + b.name + " (" + b.device + ", " + std::to_string(b.baud) + " baud)",
                     b.device, cfg.file};
      drivers::SerialOptions so;
      so.baud = b.baud;
      try {
        ports.push_back(std::make_unique<drivers::SerialPort>(b.device, so));
      } catch (const std::exception& e) {
        throw StartupError(RobotState::open_devices,
                           "bus " + b.name + " of " + cfg.file + ": " + e.what());
      }
      labels.push_back(label);
      servos.push_back(servos_of(b, model, actuation));
    }
    if (cfg.has_imu) {
      try {
        can::CanSocket socket = cfg.imu.link == ImuLink::unix_socket
                                    ? can::CanSocket::open_unix(cfg.imu.endpoint)
                                    : can::CanSocket::open_interface(cfg.imu.endpoint);
        can::ImuCanConfig ic;
        ic.ids = cfg.imu.ids;
        imu = std::make_unique<can::ImuCan>(std::move(socket), ic);
        imu->configure();
      } catch (const std::exception& e) {
        throw StartupError(RobotState::open_devices, "imu of " + cfg.file + ": " + e.what());
      }
    }

    std::size_t count = 0;
    for (const auto& s : servos) count += s.size();
    report(RobotState::probe_servos, std::to_string(count) + " servos");
    for (std::size_t b = 0; b < ports.size(); ++b)
      probe_servos(*ports[b], labels[b], servos[b], cfg.setup.probe_timeout_ns);
    if (imu) wait_for_imu(cfg);

    char limits[96];
    std::snprintf(limits, sizeof limits, "minimum %.1f V, temperature limit %.0f C",
                  cfg.supply_minimum_v, cfg.temperature_limit_c);
    report(RobotState::check_supply, limits);
    for (std::size_t b = 0; b < ports.size(); ++b) check_supply(*ports[b], labels[b], servos[b], cfg);

    const std::uint8_t mode = actuation.mode == control::ActuationMode::goal_current
                                  ? kCurrentBasedPositionMode
                                  : kPositionMode;
    report(RobotState::configure_servos, "operating mode " + std::to_string(mode) +
                                             ", return delay " +
                                             std::to_string(2 * cfg.setup.return_delay_2us) +
                                             " us, status return level " +
                                             std::to_string(cfg.setup.status_return_level));
    for (std::size_t b = 0; b < ports.size(); ++b)
      configure_servos(*ports[b], labels[b], servos[b], cfg.setup, mode);

    report(RobotState::enable_torque, "goals = present positions");
    std::vector<dxl::BusMaster*> masters;
    for (std::size_t b = 0; b < ports.size(); ++b) {
      std::vector<dxl::ServoConfig> sc;
      for (const auto& s : servos[b]) sc.push_back(s.config);
      dxl::BusMasterConfig bc;
      bc.return_delay_ns = 2000 * static_cast<std::int64_t>(cfg.setup.return_delay_2us);
      return_delay_ns = bc.return_delay_ns;
      bc.configure_timeout_ns = cfg.setup.probe_timeout_ns;
      buses.push_back(std::make_unique<dxl::BusMaster>(*ports[b], sc, bc));
      masters.push_back(buses.back().get());
    }
    hw = std::make_unique<drivers::RobotHardware>(masters, imu.get());
    try {
      hw->configure();
      hw->activate();
      active = true;
    } catch (const std::exception& e) {
      hw->deactivate();  // a bus that did switch torque on switches it off again
      throw StartupError(RobotState::enable_torque, e.what());
    }
  }

  void wait_for_imu(const HardwareConfig& cfg) {
    const std::int64_t until = rt::monotonic_now_ns() + kImuWaitNs;
    while (rt::monotonic_now_ns() < until) {
      if (imu->poll()) return;
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    throw StartupError(RobotState::probe_servos,
                       imu_label(cfg) + ": no complete sample in 1 s (" +
                           std::to_string(imu->socket().counters().frames) +
                           " frames); check the IMU's power and CAN wiring, the bus bitrate, and "
                           "that imu.message_ids match the device's");
  }

  ~Impl() {
    if (active) hw->deactivate();  // torque off whatever happened (the loop has done it already)
  }
};

RealRig::RealRig(const control::RobotModel& model, const control::ActuationConfig& actuation,
                 const HardwareConfig& hw, const StateReport& report)
    : impl_(std::make_unique<Impl>(model, actuation, hw, report)) {}

RealRig::~RealRig() = default;

HardwareInterface& RealRig::hardware() noexcept { return *impl_->hw; }

double RealRig::wire_time_per_cycle_s() const noexcept {
  std::int64_t ns = 0;  // the buses carry their traffic at the same time: the busiest one counts
  for (std::size_t b = 0; b < impl_->buses.size(); ++b) {
    const dxl::BusMaster& bus = *impl_->buses[b];
    ns = std::max(ns, impl_->ports[b]->wire_time_ns(bus.cycle_tx_bytes() + bus.cycle_rx_bytes()) +
                          static_cast<std::int64_t>(bus.servos().size()) * impl_->return_delay_ns);
  }
  return static_cast<double>(ns) * 1e-9;
}

void RealRig::print_counters() const {
  const auto& i = *impl_;
  for (std::size_t b = 0; b < i.buses.size(); ++b) {
    std::uint64_t ok = 0, timeouts = 0, crc = 0, errors = 0;
    for (const auto& s : i.buses[b]->states()) {
      ok += s.counters.reads_ok;
      timeouts += s.counters.timeouts;
      crc += s.counters.crc_errors;
      errors += s.counters.error_status;
    }
    const auto& bc = i.buses[b]->counters();
    std::printf("  %-19s %zu servos, %s; %llu reads ok, %llu timeouts, %llu CRC errors, %llu error "
                "status, %llu reads cut by the deadline, %llu write failures\n",
                i.labels[b].text.c_str(), i.buses[b]->servos().size(),
                i.buses[b]->using_fast_read() ? "Fast Sync Read" : "Sync Read",
                static_cast<unsigned long long>(ok), static_cast<unsigned long long>(timeouts),
                static_cast<unsigned long long>(crc), static_cast<unsigned long long>(errors),
                static_cast<unsigned long long>(bc.deadline_hits),
                static_cast<unsigned long long>(bc.write_failures));
  }
  if (i.imu) {
    const auto& cc = i.imu->socket().counters();
    std::printf("  IMU                 %llu frames, error frames %llu, bus-off %llu\n",
                static_cast<unsigned long long>(cc.frames),
                static_cast<unsigned long long>(cc.error_frames),
                static_cast<unsigned long long>(cc.bus_off));
  }
}

}  // namespace capstep::tools
