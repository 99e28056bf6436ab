#include "tools/process/hil_rig.hpp"

#include <sys/socket.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "drivers/can/imu_can.hpp"
#include "drivers/dxl/bus_master.hpp"
#include "drivers/dxl/control_table.hpp"
#include "drivers/robot_hardware.hpp"
#include "drivers/serial_port.hpp"
#include "rt/clock.hpp"
#include "sim/emulators/can_imu_emulator.hpp"
#include "sim/hil/io_trace_join.hpp"
#include "sim/hil/ode_device_world.hpp"

namespace capstep::tools {

namespace {
/// Records kept per end: a minute at 1 kHz with a slow read every cycle, twice over.
constexpr std::size_t kTraceCapacity = 1u << 18;
}  // namespace

struct HilRig::Impl {
  std::unique_ptr<dxl::ReadTraceRing> driver_trace;
  std::unique_ptr<sim::InstructionTraceRing> emulator_trace;
  bool faults_injected = false;
  sim::OdeDeviceWorld world;
  sim::DxlBusEmulator bus_emulator;
  int fds[2] = {-1, -1};
  std::unique_ptr<sim::CanImuEmulator> imu_emulator;
  drivers::SerialPort port;
  std::unique_ptr<dxl::BusMaster> bus;
  std::unique_ptr<can::ImuCan> imu;
  std::unique_ptr<drivers::RobotHardware> hw;

  static std::vector<sim::EmulatedServoConfig> at_baud(std::vector<sim::EmulatedServoConfig> s,
                                                       std::uint32_t baud) {
    const int code = dxl::baud_code(baud);
    if (code < 0)
      throw std::invalid_argument("--baud " + std::to_string(baud) +
                                  ": not a Dynamixel rate (9600, 57600, 115200, 1000000, 2000000, "
                                  "3000000, 4000000, 4500000)");
    for (auto& e : s) e.baud_code = static_cast<std::uint8_t>(code);
    return s;
  }

  static sim::DxlBusEmulatorOptions emulator_options(const HilOptions& o) {
    sim::DxlBusEmulatorOptions eo;
    eo.model_wire_time = o.model_wire_time;
    eo.baud = o.baud;
    eo.rt_priority = o.emulator_priority;
    eo.rt_cpu = o.emulator_cpu;
    eo.transport = o.servo_transport;
    return eo;
  }

  Impl(const control::RobotModel& model, const sim::SimConfig& sim_config, const HilOptions& o)
      : world(model, sim_config),
        bus_emulator(at_baud(world.emulated_servos(), o.baud), world, emulator_options(o)) {
    faults_injected =
        o.faults.drop_status > 0 || o.faults.corrupt_byte > 0 || o.faults.delay_status > 0;
    if (o.io_trace) {
      driver_trace = std::make_unique<dxl::ReadTraceRing>(kTraceCapacity);
      emulator_trace = std::make_unique<sim::InstructionTraceRing>(kTraceCapacity);
      bus_emulator.set_trace(emulator_trace.get());  // before its thread starts
    }
    world.start(o.physics_priority);
    bus_emulator.start();
    if (socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_NONBLOCK, 0, fds) != 0)
      throw std::runtime_error("socketpair(AF_UNIX, SOCK_SEQPACKET) failed for the CAN IMU");
    sim::CanImuEmulatorOptions io;
    io.rate_hz = o.imu_rate_hz;
    io.drop_frame = o.imu_drop_frame;
    io.rt_priority = o.emulator_priority;
    imu_emulator = std::make_unique<sim::CanImuEmulator>(world, fds[1], io);
    imu_emulator->start();
    drivers::SerialOptions so;
    so.baud = o.baud;
    so.warn_latency_timer = false;  // a pty has no FTDI latency timer
    port = o.servo_transport == sim::DxlTransport::socket
               ? drivers::SerialPort::adopt(bus_emulator.take_client_fd(), o.baud,
                                            bus_emulator.slave_path())
               : drivers::SerialPort(bus_emulator.slave_path(), so);
    dxl::BusMasterConfig bc;
    bc.reply_margin_ns = 300 * rt::kNsPerUs;
    bus = std::make_unique<dxl::BusMaster>(port, world.servo_configs(), bc);
    bus->set_trace(driver_trace.get());
    imu = std::make_unique<can::ImuCan>(can::CanSocket::adopt(fds[0]));
    fds[0] = -1;  // owned by the socket now
    hw = std::make_unique<drivers::RobotHardware>(*bus, imu.get());
    hw->configure();
    hw->activate();
    // Faults only once configured: probing a bus that drops packets on purpose is not the test.
    bus_emulator.set_faults(o.faults);
  }
  ~Impl() {
    if (hw) hw->deactivate();
    if (imu_emulator) imu_emulator->stop();
    bus_emulator.stop();
    world.stop();
    if (fds[1] >= 0) close(fds[1]);
  }
};

HilRig::HilRig(const control::RobotModel& model, const sim::SimConfig& sim_config,
               const HilOptions& options)
    : impl_(std::make_unique<Impl>(model, sim_config, options)) {}

HilRig::~HilRig() = default;

HardwareInterface& HilRig::hardware() noexcept { return *impl_->hw; }
const std::string& HilRig::servo_port() const noexcept { return impl_->bus_emulator.slave_path(); }
const std::atomic<std::uint64_t>& HilRig::world_falls() const noexcept {
  return impl_->world.fall_counter();
}

void HilRig::print_counters() const {
  auto& i = *impl_;
  std::uint64_t ok = 0, timeouts = 0, crc = 0, errors = 0, alerts = 0;
  for (const auto& s : i.bus->states()) {
    ok += s.counters.reads_ok;
    timeouts += s.counters.timeouts;
    crc += s.counters.crc_errors;
    errors += s.counters.error_status;
    alerts += s.counters.alerts;
  }
  const auto& bc = i.bus->counters();
  const auto& pc = i.bus->parser_counters();
  const auto ec = i.bus_emulator.counters();
  const auto& cc = i.imu->socket().counters();
  const auto ic = i.imu_emulator->counters();
  std::printf("  servo bus           %zu servos on %s, %s\n", i.bus->servos().size(),
              i.bus_emulator.slave_path().c_str(),
              i.bus->using_fast_read() ? "Fast Sync Read" : "Sync Read");
  std::printf("  emulator faults     %llu status dropped, %llu corrupted (%llu bytes), %llu delayed"
              " of %llu sent\n",
              static_cast<unsigned long long>(ec.status_dropped),
              static_cast<unsigned long long>(ec.status_corrupted),
              static_cast<unsigned long long>(ec.bytes_corrupted),
              static_cast<unsigned long long>(ec.status_delayed),
              static_cast<unsigned long long>(ec.status_sent + ec.status_dropped));
  std::printf("  driver counted      %llu reads ok, %llu timeouts, %llu CRC errors, %llu error "
              "status, %llu alerts; parser: %llu garbage bytes, %llu bad headers\n",
              static_cast<unsigned long long>(ok), static_cast<unsigned long long>(timeouts),
              static_cast<unsigned long long>(crc), static_cast<unsigned long long>(errors),
              static_cast<unsigned long long>(alerts),
              static_cast<unsigned long long>(pc.garbage_bytes),
              static_cast<unsigned long long>(pc.bad_headers));
  std::printf("  bus cycles          %llu, reads cut by the deadline %llu, write failures %llu, "
              "late bytes %llu\n",
              static_cast<unsigned long long>(bc.cycles),
              static_cast<unsigned long long>(bc.deadline_hits),
              static_cast<unsigned long long>(bc.write_failures),
              static_cast<unsigned long long>(bc.late_bytes));
  // A timeout whose wait woke far past its bound is the host's stall, not the bus's.
  std::printf("  timeouts by cause   %llu in reads whose wait woke > %.0f us late (the host), %llu "
              "the bus's\n",
              static_cast<unsigned long long>(bc.timeouts_late_wake),
              static_cast<double>(dxl::kLateWakeNs) * 1e-3,
              static_cast<unsigned long long>(timeouts > bc.timeouts_late_wake
                                                  ? timeouts - bc.timeouts_late_wake
                                                  : 0));
  std::printf("  CAN IMU             %llu frames, %llu samples sent (%llu dropped frames), error "
              "frames %llu, bus-off %llu\n",
              static_cast<unsigned long long>(cc.frames),
              static_cast<unsigned long long>(ic.samples),
              static_cast<unsigned long long>(ic.frames_dropped),
              static_cast<unsigned long long>(cc.error_frames),
              static_cast<unsigned long long>(cc.bus_off));
  std::printf("  ODE world           %llu physics steps, %llu behind real time, %llu falls\n",
              static_cast<unsigned long long>(i.world.physics_steps()),
              static_cast<unsigned long long>(i.world.physics_lag_steps()),
              static_cast<unsigned long long>(i.world.falls()));
  const std::vector<double> falls = i.world.fall_times_s();
  if (!falls.empty()) {
    std::printf("  world falls at      %.2f s of world time, then ", falls[0]);
    for (std::size_t k = 0; k < falls.size() && k < 12; ++k)
      std::printf("%s%.2f", k ? ", " : "", falls[k] - falls[0]);
    std::printf("%s s after the first\n", falls.size() > 12 ? ", ..." : "");
  }
}

void HilRig::write_io_trace(const std::string& path) {
  auto& i = *impl_;
  if (!i.driver_trace) return;
  i.bus_emulator.stop();  // its ring is read below: no more writes into it
  const auto joined = sim::join_io_trace(*i.driver_trace, *i.emulator_trace, i.faults_injected);
  std::ofstream out(path);
  if (!out) throw std::runtime_error("--io-trace " + path + ": cannot open for writing");
  sim::write_io_trace_csv(out, joined);
  out.close();
  if (!out) throw std::runtime_error("--io-trace " + path + ": write failed");
  std::printf("  io trace            %s -> %s\n", sim::describe(sim::summarize(joined)).c_str(),
              path.c_str());
}

}  // namespace capstep::tools
