// `capstep dxl`: the servo owner's everyday tool. Scan, ping, read/write control-table items by
// name, change ID and baud, reboot, torque on/off, factory reset, a live monitor, and `emulate`
// (emulated servos on a pty) to try all of it without hardware.
#include <signal.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <sys/socket.h>
#include <unistd.h>

#include "drivers/can/imu_can.hpp"
#include "drivers/dxl/bus_master.hpp"
#include "drivers/dxl/client.hpp"
#include "drivers/robot_hardware.hpp"
#include "rt/periodic_loop.hpp"
#include "rt/stop_signal.hpp"
#include "sim/emulators/can_imu_emulator.hpp"
#include "drivers/dxl/control_table.hpp"
#include "drivers/dxl/packet.hpp"
#include "drivers/serial_port.hpp"
#include "sim/emulators/dxl_bus_emulator.hpp"
#include "sim/emulators/servo_backend.hpp"
#include "tools/cli_checks.hpp"
#include "tools/command_registry.hpp"

namespace {

using capstep::tools::ExitCode;
namespace dxl = capstep::dxl;
namespace drivers = capstep::drivers;

volatile sig_atomic_t g_stop = 0;
void on_sigint(int) { g_stop = 1; }

struct Options {
  std::string port = "/dev/ttyUSB0";
  std::uint32_t baud = 1'000'000;
  int timeout_ms = 50;
};

[[noreturn]] void fail(int code, const std::string& message) {
  std::fprintf(stderr, "capstep: error: %s\n", message.c_str());
  throw ExitCode{code};
}

drivers::SerialPort open_port(const Options& o, std::uint32_t baud = 0) {
  drivers::SerialOptions so;
  so.baud = baud ? baud : o.baud;
  return drivers::SerialPort(o.port, so);
}

std::string where(const Options& o, std::uint32_t baud = 0) {
  return o.port + " at " + std::to_string(baud ? baud : o.baud) + " baud";
}

void check(dxl::TxResult r, const dxl::Client& c, int id, const Options& o) {
  switch (r) {
    case dxl::TxResult::ok:
      return;
    case dxl::TxResult::write_failed:
      fail(2, "could not write to " + o.port);
    case dxl::TxResult::no_reply:
      fail(2, "no reply from servo ID " + std::to_string(id) + " on " + where(o) +
                  " (check the ID and baud rate with `capstep dxl scan`, power and wiring)");
    case dxl::TxResult::status_error: {
      const std::uint8_t e = c.last_error() & dxl::kErrorNumberMask;
      std::string hint;
      if (e == static_cast<std::uint8_t>(dxl::StatusError::access))
        hint = " (read-only item, or EEPROM while torque is on: `capstep dxl torque " +
               std::to_string(id) + " off` first)";
      if (e == static_cast<std::uint8_t>(dxl::StatusError::data_range))
        hint = " (value or address out of range)";
      fail(3, "servo ID " + std::to_string(id) + " answered: " + dxl::status_error_name(e) + hint);
    }
  }
}

const dxl::ControlItem& item_or_fail(const std::string& name) {
  if (const auto* it = dxl::find_control_item(name)) return *it;
  std::string msg = "unknown control-table item '" + name + "'";
  const auto close = dxl::close_control_item_names(name);
  if (!close.empty()) {
    msg += "; did you mean";
    for (std::size_t i = 0; i < close.size(); ++i) msg += (i ? ", " : " ") + close[i];
    msg += "?";
  }
  msg += " (`capstep dxl items` lists them all)";
  fail(2, msg);
}

long long decode_value(const dxl::ControlItem& it, const std::vector<std::uint8_t>& d) {
  std::uint32_t u = 0;
  for (std::size_t i = 0; i < it.size; ++i) u |= static_cast<std::uint32_t>(d[i]) << (8 * i);
  if (!it.is_signed) return u;
  if (it.size == 1) return static_cast<std::int8_t>(u);
  if (it.size == 2) return static_cast<std::int16_t>(u);
  return static_cast<std::int32_t>(u);
}

std::string model_name(std::uint16_t m) {
  const auto* info = dxl::find_model(m);
  return info ? std::string(info->name) : "model " + std::to_string(m);
}

std::string hardware_error_text(std::uint8_t bits) {
  if (bits == 0) return "-";
  std::string s;
  auto add = [&](const char* t) { s += (s.empty() ? "" : ",") + std::string(t); };
  if (bits & 0x01) add("voltage");
  if (bits & 0x04) add("overheat");
  if (bits & 0x08) add("encoder");
  if (bits & 0x10) add("shock");
  if (bits & 0x20) add("overload");
  return s;
}

std::uint8_t parse_id(int id) {
  if (id < 0 || id > dxl::kMaxId) fail(2, "servo ID " + std::to_string(id) + " out of range 0..252");
  return static_cast<std::uint8_t>(id);
}

void cmd_scan(const Options& o, const std::vector<std::uint32_t>& bauds_in) {
  std::vector<std::uint32_t> bauds = bauds_in;
  if (bauds.empty())
    for (std::uint8_t c = 0; c < 8; ++c) bauds.push_back(dxl::baud_from_code(c));
  int found = 0;
  for (std::uint32_t b : bauds) {
    auto port = open_port(o, b);
    dxl::Client client(port, static_cast<std::int64_t>(o.timeout_ms) * 1'000'000);
    const auto servos = client.ping_all(std::max<std::int64_t>(20, o.timeout_ms) * 1'000'000);
    for (const auto& s : servos) {
      std::printf("ID %3d  %-12s  firmware %3d  %7u baud\n", s.id, model_name(s.model_number).c_str(),
                  s.firmware, b);
      ++found;
    }
  }
  if (found == 0) fail(2, "no servo answered on " + o.port + " at any scanned baud rate");
  std::printf("%d servo(s) found\n", found);
}

void cmd_ping(const Options& o, int id) {
  auto port = open_port(o);
  dxl::Client c(port, o.timeout_ms * 1'000'000LL);
  dxl::PingInfo info;
  check(c.ping(parse_id(id), info), c, id, o);
  std::printf("ID %d: %s (model %u), firmware %u%s\n", info.id, model_name(info.model_number).c_str(),
              info.model_number, info.firmware, (info.error & dxl::kAlertBit) ? ", ALERT" : "");
}

void cmd_read(const Options& o, int id, const std::string& name) {
  const auto& it = item_or_fail(name);
  auto port = open_port(o);
  dxl::Client c(port, o.timeout_ms * 1'000'000LL);
  std::vector<std::uint8_t> d;
  check(c.read(parse_id(id), it.address, it.size, d), c, id, o);
  const long long v = decode_value(it, d);
  std::printf("%s = %lld", std::string(it.name).c_str(), v);
  if (it.unit_scale != 0) std::printf("  (%.3f %s)", static_cast<double>(v) * it.unit_scale, std::string(it.unit).c_str());
  std::printf("\n");
}

void cmd_write(const Options& o, int id, const std::string& name, long long value) {
  const auto& it = item_or_fail(name);
  if (it.read_only) fail(2, "control-table item '" + name + "' is read-only");
  const long long lo = it.is_signed ? -(1LL << (8 * it.size - 1)) : 0;
  const long long hi = it.is_signed ? (1LL << (8 * it.size - 1)) - 1 : (1LL << (8 * it.size)) - 1;
  if (value < lo || value > hi)
    fail(2, "value " + std::to_string(value) + " does not fit '" + name + "' (" +
                std::to_string(lo) + " .. " + std::to_string(hi) + ")");
  std::vector<std::uint8_t> d(it.size);
  const auto u = static_cast<std::uint32_t>(value);
  for (std::size_t i = 0; i < it.size; ++i) d[i] = static_cast<std::uint8_t>(u >> (8 * i));
  auto port = open_port(o);
  dxl::Client c(port, o.timeout_ms * 1'000'000LL);
  check(c.write(parse_id(id), it.address, d), c, id, o);
  std::printf("ID %d: %s <- %lld\n", id, std::string(it.name).c_str(), value);
}

void cmd_monitor(const Options& o, std::vector<int> ids, bool once, int period_ms) {
  auto port = open_port(o);
  dxl::Client c(port, o.timeout_ms * 1'000'000LL);
  if (ids.empty()) {
    for (const auto& s : c.ping_all(std::max<std::int64_t>(20, o.timeout_ms) * 1'000'000))
      ids.push_back(s.id);
    if (ids.empty()) fail(2, "no servo answered a broadcast ping on " + where(o));
  }
  g_stop = 0;
  struct sigaction sa{};
  sa.sa_handler = on_sigint;
  sigaction(SIGINT, &sa, nullptr);
  do {
    if (!once) std::printf("\033[H\033[2J");
    std::printf("%4s %10s %9s %8s %8s %-8s %s\n", "ID", "pos[deg]", "vel[rpm]", "temp[C]", "volt[V]",
                "torque", "hw error");
    for (int id : ids) {
      std::vector<std::uint8_t> present, vt, hw, tq;
      const auto sid = parse_id(id);
      const bool ok = c.read(sid, 128, 8, present) == dxl::TxResult::ok &&
                      c.read(sid, 144, 3, vt) == dxl::TxResult::ok &&
                      c.read(sid, 70, 1, hw) == dxl::TxResult::ok &&
                      c.read(sid, 64, 1, tq) == dxl::TxResult::ok;
      if (!ok) {
        std::printf("%4d %10s\n", id, "no reply");
        continue;
      }
      const auto vel = static_cast<std::int32_t>(dxl::get_u32(present.data()));
      const auto pos = static_cast<std::int32_t>(dxl::get_u32(present.data() + 4));
      std::printf("%4d %10.2f %9.2f %8d %8.1f %-8s %s\n", id, pos * 360.0 / 4096.0, vel * 0.229, vt[2],
                  dxl::get_u16(vt.data()) * 0.1, tq[0] ? "on" : "off", hardware_error_text(hw[0]).c_str());
    }
    std::fflush(stdout);
    if (once) break;
    for (int t = 0; t < period_ms / 10 && !g_stop; ++t)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
  } while (!g_stop);
}

void cmd_emulate(int servos, int first_id, int model, std::uint32_t baud, double seconds, bool wire) {
  if (servos < 1 || first_id < 0 || first_id + servos - 1 > dxl::kMaxId)
    fail(2, "--servos/--first-id give IDs outside 0..252");
  const int code = dxl::baud_code(baud);
  if (code < 0) fail(2, "--baud " + std::to_string(baud) + " is not a Dynamixel baud rate");
  std::vector<capstep::sim::EmulatedServoConfig> cfg;
  for (int i = 0; i < servos; ++i) {
    capstep::sim::EmulatedServoConfig c;
    c.id = static_cast<std::uint8_t>(first_id + i);
    c.model_number = static_cast<std::uint16_t>(model);
    c.baud_code = static_cast<std::uint8_t>(code);
    cfg.push_back(c);
  }
  capstep::sim::SimpleServoBackend backend(static_cast<std::size_t>(servos));
  capstep::sim::DxlBusEmulatorOptions eo;
  eo.model_wire_time = wire;
  eo.baud = baud;
  capstep::sim::DxlBusEmulator emu(cfg, backend, eo);
  emu.start();
  std::printf("%s\n", emu.slave_path().c_str());
  std::fprintf(stderr,
               "capstep: serving %d emulated %s servo(s), IDs %d..%d at %u baud on %s; try `capstep "
               "dxl --port %s scan`; Ctrl-C stops\n",
               servos, model_name(static_cast<std::uint16_t>(model)).c_str(), first_id,
               first_id + servos - 1, baud, emu.slave_path().c_str(), emu.slave_path().c_str());
  std::fflush(stdout);
  g_stop = 0;
  struct sigaction sa{};
  sa.sa_handler = on_sigint;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  const auto t0 = std::chrono::steady_clock::now();
  while (!g_stop) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (seconds > 0 && std::chrono::steady_clock::now() - t0 > std::chrono::duration<double>(seconds)) break;
  }
  emu.stop();
}


struct SoakOptions {
  int servos = 20;
  int model = 321;
  double seconds = 60.0;
  double rate_hz = 250.0;
  double drop = 0.01;
  double corrupt = 0.001;
  int remove_id = 0;
  int priority = 0;
  bool wire = false;
};

/// Hardware in the loop without hardware: the real drivers (RobotHardware = bus master + serial
/// port + CAN IMU) in a periodic loop against the emulators, with faults injected; prints the
/// counts. The I/O of each cycle is given 80 % of the period.
void cmd_soak(const SoakOptions& o, std::uint32_t baud) {
  namespace sim = capstep::sim;
  namespace rt = capstep::rt;
  if (o.servos < 1 || o.servos > static_cast<int>(capstep::kMaxJoints)) fail(2, "--servos must be 1..32");
  std::vector<sim::EmulatedServoConfig> ecfg;
  std::vector<dxl::ServoConfig> cfg;
  for (int i = 0; i < o.servos; ++i) {
    sim::EmulatedServoConfig e;
    e.id = static_cast<std::uint8_t>(i + 1);
    e.model_number = static_cast<std::uint16_t>(o.model);
    e.baud_code = static_cast<std::uint8_t>(std::max(0, dxl::baud_code(baud)));
    ecfg.push_back(e);
    dxl::ServoConfig c;
    c.id = e.id;
    c.joint_index = static_cast<std::uint32_t>(i);
    cfg.push_back(c);
  }
  sim::SimpleServoBackend backend(static_cast<std::size_t>(o.servos));
  sim::DxlBusEmulatorOptions eo;
  eo.model_wire_time = o.wire;
  eo.baud = baud;
  eo.rt_priority = o.priority > 0 ? std::min(o.priority + 1, 99) : 0;  // the "servos" answer first
  sim::DxlBusEmulator emu(ecfg, backend, eo);
  emu.start();
  drivers::SerialOptions so;
  so.baud = baud;
  drivers::SerialPort port(emu.slave_path(), so);
  dxl::BusMasterConfig bc;
  const auto period_ns = static_cast<std::int64_t>(1e9 / o.rate_hz);
  const std::int64_t budget_ns = period_ns * 8 / 10;
  bc.reply_margin_ns = std::min<std::int64_t>(2'000'000, budget_ns / 2);
  bc.require_all_servos = false;
  dxl::BusMaster bus(port, cfg, bc);
  int fds[2];
  if (socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_NONBLOCK, 0, fds) != 0) fail(1, "socketpair failed");
  sim::ConstantImuBackend imu_backend;
  sim::CanImuEmulatorOptions io;
  io.rate_hz = o.rate_hz;
  sim::CanImuEmulator imu_emu(imu_backend, fds[1], io);
  capstep::can::ImuCan imu(capstep::can::CanSocket::adopt(fds[0]));
  drivers::RobotHardware hw(bus, &imu);
  hw.configure();
  hw.activate();
  imu_emu.start();
  sim::DxlFaults f;
  f.drop_status = o.drop;
  f.corrupt_byte = o.corrupt;
  emu.set_faults(f);
  if (o.remove_id > 0) emu.remove_servo(static_cast<std::uint8_t>(o.remove_id));
  rt::LoopOptions lo;
  lo.period_ns = period_ns;
  lo.max_cycles = static_cast<std::uint64_t>(o.seconds * o.rate_hz);
  lo.realtime.priority = o.priority;
  rt::install_stop_signal_handlers();
  rt::PeriodicLoop loop(lo);
  capstep::SensorFrame frame;
  capstep::ActuatorCommand cmd;
  cmd.joint_count = static_cast<std::uint32_t>(o.servos);
  cmd.torque_enable = true;
  cmd.stiffness.fill(1.0);
  std::uint64_t io_late = 0, imu_stale = 0;
  std::int64_t worst_io_ns = 0;
  auto body = [&](const rt::CycleInfo& c) noexcept {
    const std::int64_t io_deadline = c.deadline_ns + budget_ns;
    hw.write(cmd, io_deadline);
    hw.read(frame, io_deadline);
    const std::int64_t end = rt::monotonic_now_ns();
    worst_io_ns = std::max(worst_io_ns, end - c.wake_ns);
    if (end > io_deadline) ++io_late;
    if (frame.imu.stale) ++imu_stale;
  };
  std::fprintf(stderr, "capstep: HIL soak: %d servos, %.0f Hz, %.0f s, %.2f %% status lost, %.3f %% bytes corrupted%s\n",
               o.servos, o.rate_hz, o.seconds, 100 * o.drop, 100 * o.corrupt,
               o.remove_id > 0 ? (", servo " + std::to_string(o.remove_id) + " removed").c_str() : "");
  // The removed servo's counters before the soak (it answered while the bus was configured).
  std::uint64_t removed_answers_before = 0, removed_misses_before = 0;
  for (std::size_t k = 0; k < bus.states().size(); ++k) {
    if (static_cast<int>(cfg[k].id) != o.remove_id) continue;
    const auto& c = bus.states()[k].counters;
    removed_answers_before += c.reads_ok;
    removed_misses_before += c.timeouts + c.crc_errors;
  }
  loop.run(body);
  imu_emu.stop();
  emu.set_faults({});
  const auto st = loop.stats();
  const auto ec = emu.counters();
  std::uint64_t timeouts = 0, crc = 0, reads_ok = 0, removed_misses = 0, removed_answers = 0;
  for (std::size_t k = 0; k < bus.states().size(); ++k) {
    const auto& c = bus.states()[k].counters;
    if (static_cast<int>(cfg[k].id) == o.remove_id) {
      removed_misses += c.timeouts + c.crc_errors;
      removed_answers += c.reads_ok;
      continue;
    }
    timeouts += c.timeouts;
    crc += c.crc_errors;
    reads_ok += c.reads_ok;
  }
  std::printf("cycles                 %llu (late wake-ups %llu, overruns %llu, allocations after warm-up %llu)\n",
              static_cast<unsigned long long>(st.cycles), static_cast<unsigned long long>(st.late_wakeups),
              static_cast<unsigned long long>(st.overrun_cycles),
              static_cast<unsigned long long>(st.allocations_after_warmup));
  std::printf("I/O past its deadline  %llu cycles (budget %.2f ms, worst I/O %.3f ms)\n",
              static_cast<unsigned long long>(io_late), budget_ns / 1e6, worst_io_ns / 1e6);
  std::printf("injected               %llu status packets dropped, %llu corrupted (%llu bytes)\n",
              static_cast<unsigned long long>(ec.status_dropped), static_cast<unsigned long long>(ec.status_corrupted),
              static_cast<unsigned long long>(ec.bytes_corrupted));
  std::printf("counted                %llu timeouts + %llu CRC errors = %llu (reads ok %llu)\n",
              static_cast<unsigned long long>(timeouts), static_cast<unsigned long long>(crc),
              static_cast<unsigned long long>(timeouts + crc), static_cast<unsigned long long>(reads_ok));
  if (o.remove_id > 0)
    std::printf("removed servo %-3d      %llu misses in %llu cycles, %llu answers\n", o.remove_id,
                static_cast<unsigned long long>(removed_misses - removed_misses_before),
                static_cast<unsigned long long>(st.cycles),
                static_cast<unsigned long long>(removed_answers - removed_answers_before));
  std::printf("IMU                    %llu samples, %llu stale cycles, %llu incomplete\n",
              static_cast<unsigned long long>(imu.decoder().counters().samples),
              static_cast<unsigned long long>(imu_stale),
              static_cast<unsigned long long>(imu.decoder().counters().incomplete_samples));
  hw.deactivate();
  emu.stop();
  ::close(fds[1]);
}

const capstep::tools::CommandRegistration kDxl{[](CLI::App& app) {
  auto opts = std::make_shared<Options>();
  auto* dxl_cmd = app.add_subcommand("dxl", "Dynamixel servo tool (Protocol 2.0)");
  dxl_cmd->require_subcommand(1);
  dxl_cmd->fallthrough();
  dxl_cmd->add_option("--port", opts->port, "Serial device")->capture_default_str();
  dxl_cmd->add_option("--baud", opts->baud, "Baud rate in bit/s")->capture_default_str();
  dxl_cmd->add_option("--timeout-ms", opts->timeout_ms, "Reply timeout")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();

  auto bauds = std::make_shared<std::vector<std::uint32_t>>();
  auto* scan = dxl_cmd->add_subcommand("scan", "Find servos: broadcast ping at each baud rate");
  scan->add_option("--bauds", *bauds, "Baud rates to try (default: all eight Dynamixel rates)");
  scan->callback([opts, bauds] { cmd_scan(*opts, *bauds); });

  auto id = std::make_shared<int>(1);
  auto* ping = dxl_cmd->add_subcommand("ping", "Ping one servo");
  ping->add_option("id", *id, "Servo ID")->required();
  ping->callback([opts, id] { cmd_ping(*opts, *id); });

  auto item = std::make_shared<std::string>();
  auto* rd = dxl_cmd->add_subcommand("read", "Read a control-table item by name");
  rd->add_option("id", *id, "Servo ID")->required();
  rd->add_option("item", *item, "Item name, e.g. present_position")->required();
  rd->callback([opts, id, item] { cmd_read(*opts, *id, *item); });

  auto value = std::make_shared<long long>(0);
  auto* wr = dxl_cmd->add_subcommand("write", "Write a control-table item by name (raw units)");
  wr->add_option("id", *id, "Servo ID")->required();
  wr->add_option("item", *item, "Item name, e.g. goal_position")->required();
  wr->add_option("value", *value, "Raw value")->required();
  wr->callback([opts, id, item, value] { cmd_write(*opts, *id, *item, *value); });

  auto new_id = std::make_shared<int>(1);
  auto* sid = dxl_cmd->add_subcommand("set-id", "Change a servo's ID (torque must be off)");
  sid->add_option("id", *id, "Current ID")->required();
  sid->add_option("new_id", *new_id, "New ID")->required();
  sid->callback([opts, id, new_id] { cmd_write(*opts, *id, "id", parse_id(*new_id)); });

  auto new_baud = std::make_shared<std::uint32_t>(1'000'000);
  auto* sb = dxl_cmd->add_subcommand("set-baud", "Change a servo's baud rate (torque must be off)");
  sb->add_option("id", *id, "Servo ID")->required();
  sb->add_option("baud", *new_baud, "New baud rate in bit/s (9600 ... 4500000)")->required();
  sb->callback([opts, id, new_baud] {
    const int code = dxl::baud_code(*new_baud);
    if (code < 0) fail(2, std::to_string(*new_baud) + " is not a Dynamixel baud rate (9600, 57600, "
                           "115200, 1000000, 2000000, 3000000, 4000000, 4500000)");
    cmd_write(*opts, *id, "baud_rate", code);
    std::printf("reopen with --baud %u to talk to it again\n", *new_baud);
  });

  auto* rb = dxl_cmd->add_subcommand("reboot", "Reboot a servo (clears a hardware error)");
  rb->add_option("id", *id, "Servo ID")->required();
  rb->callback([opts, id] {
    auto port = open_port(*opts);
    dxl::Client c(port, opts->timeout_ms * 1'000'000LL);
    check(c.reboot(parse_id(*id)), c, *id, *opts);
    std::printf("ID %d rebooted\n", *id);
  });

  auto state = std::make_shared<std::string>();
  auto* tq = dxl_cmd->add_subcommand("torque", "Torque on or off");
  tq->add_option("id", *id, "Servo ID")->required();
  tq->add_option("state", *state, "on or off")->required()->check(CLI::IsMember({"on", "off"}));
  tq->callback([opts, id, state] { cmd_write(*opts, *id, "torque_enable", *state == "on" ? 1 : 0); });

  auto keep = std::make_shared<std::string>("id");
  auto yes = std::make_shared<bool>(false);
  auto* fr = dxl_cmd->add_subcommand("factory-reset", "Reset a servo's control table to defaults");
  fr->add_option("id", *id, "Servo ID")->required();
  fr->add_option("--keep", *keep, "What to keep: id, id+baud or nothing")
      ->check(CLI::IsMember({"id", "id+baud", "nothing"}))->capture_default_str();
  fr->add_flag("--yes", *yes, "Really reset");
  fr->callback([opts, id, keep, yes] {
    if (!*yes) fail(2, "factory-reset erases the servo's settings; add --yes to confirm");
    const auto opt = *keep == "nothing" ? dxl::FactoryReset::all
                     : *keep == "id"    ? dxl::FactoryReset::all_but_id
                                        : dxl::FactoryReset::all_but_id_and_baud;
    auto port = open_port(*opts);
    dxl::Client c(port, opts->timeout_ms * 1'000'000LL);
    check(c.factory_reset(parse_id(*id), opt), c, *id, *opts);
    std::printf("ID %d reset to factory defaults (kept: %s)\n", *id, keep->c_str());
  });

  auto* items = dxl_cmd->add_subcommand("items", "List the control-table items (MX(2.0)/X series)");
  items->callback([] {
    std::printf("%-24s %5s %4s %-4s %s\n", "item", "addr", "size", "mode", "unit");
    for (const auto& it : dxl::control_table())
      std::printf("%-24s %5u %4u %-4s %s\n", std::string(it.name).c_str(), it.address, it.size,
                  it.read_only ? "r" : (it.address < 64 ? "rw*" : "rw"),
                  it.unit_scale != 0 ? (std::to_string(it.unit_scale) + " " + std::string(it.unit)).c_str() : "");
    std::printf("rw* = EEPROM: writable only with torque off\n");
  });

  auto ids = std::make_shared<std::vector<int>>();
  auto once = std::make_shared<bool>(false);
  auto period = std::make_shared<int>(200);
  auto* mon = dxl_cmd->add_subcommand("monitor", "Live table of position, temperature, voltage, errors");
  mon->add_option("ids", *ids, "Servo IDs (default: all that answer a broadcast ping)");
  mon->add_flag("--once", *once, "Print one table and exit");
  mon->add_option("--period-ms", *period, "Refresh period")
      ->check(CLI::Range(10, 60000))
      ->capture_default_str();
  mon->callback([opts, ids, once, period] { cmd_monitor(*opts, *ids, *once, *period); });

  auto servos = std::make_shared<int>(3);
  auto first = std::make_shared<int>(1);
  auto model = std::make_shared<int>(1030);
  auto seconds = std::make_shared<double>(0.0);
  auto wire = std::make_shared<bool>(false);
  auto* emu = dxl_cmd->add_subcommand("emulate", "Serve emulated servos on a pty and print its path");
  emu->add_option("--servos", *servos, "Number of servos")
      ->check(CLI::Range(1, 253))
      ->capture_default_str();
  emu->add_option("--first-id", *first, "ID of the first servo")
      ->check(CLI::Range(0, 252))
      ->capture_default_str();
  emu->add_option("--model", *model, "Model number (311 MX-64(2.0), 321 MX-106(2.0), 1020/1030 XM430, 1100 XH540)")
      ->capture_default_str();
  emu->add_option("--seconds", *seconds, "Stop after this long (0 = until Ctrl-C)")
      ->check(capstep::tools::finite_in(0.0, 1e6, "s"));
  emu->add_flag("--wire-time", *wire, "Model wire time at --baud");
  emu->callback([opts, servos, first, model, seconds, wire] {
    cmd_emulate(*servos, *first, *model, opts->baud, *seconds, *wire);
  });

  auto so = std::make_shared<SoakOptions>();
  auto* soak = dxl_cmd->add_subcommand(
      "hil-soak", "Run the real drivers in a periodic loop against emulated servos + IMU with faults");
  soak->add_option("--servos", so->servos, "Number of servos")
      ->check(CLI::Range(1, static_cast<int>(capstep::kMaxJoints)))
      ->capture_default_str();
  soak->add_option("--model", so->model, "Servo model number")->capture_default_str();
  soak->add_option("--seconds", so->seconds, "Duration")
      ->check(capstep::tools::finite_in(0.1, 1e6, "s"))
      ->capture_default_str();
  soak->add_option("--rate", so->rate_hz, "Loop rate in Hz")
      ->check(capstep::tools::finite_in(1.0, 4000.0, "Hz"))
      ->capture_default_str();
  soak->add_option("--drop", so->drop, "Fraction of status packets lost")
      ->check(capstep::tools::finite_in(0.0, 1.0, ""))
      ->capture_default_str();
  soak->add_option("--corrupt", so->corrupt, "Fraction of bytes corrupted")
      ->check(capstep::tools::finite_in(0.0, 1.0, ""))
      ->capture_default_str();
  soak->add_option("--remove", so->remove_id, "Remove this servo ID (0 = none)")
      ->check(CLI::Range(0, 252));
  soak->add_option("--priority", so->priority, "SCHED_FIFO priority of the loop (0 = normal)")
      ->check(CLI::Range(0, 99));
  soak->add_flag("--wire-time", so->wire, "Model wire time at --baud");
  soak->callback([opts, so] { cmd_soak(*so, opts->baud); });
}};

}  // namespace
