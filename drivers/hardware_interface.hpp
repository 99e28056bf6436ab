#pragma once
/// The hardware interface between the control loop and its devices: one `SensorFrame` read and one
/// `ActuatorCommand` written per cycle. Real drivers (Dynamixel bus + CAN IMU), the in-process ODE
/// simulation and the hardware-in-the-loop emulators all implement `HardwareInterface`, so the loop
/// cannot tell which it drives.
///
/// Units are SI at this boundary (rad, rad/s, A, V, degC, m/s^2); servo ticks and CAN fixed point
/// are converted inside the drivers. Joints are indexed in the robot model's joint order; the
/// mapping to servo IDs is resolved at configure time, never in the loop.
/// Both structs are trivially copyable with fixed capacity, so they travel through lock-free
/// channels by value.
#include <array>
#include <cstdint>
#include <type_traits>

namespace capstep {

/// Upper bound on actuated joints; a model with more is rejected at load time with a clear error.
inline constexpr std::size_t kMaxJoints = 32;

/// Per-joint fault and freshness flags reported by a driver.
enum class JointStatus : std::uint8_t {
  ok = 0,
  stale = 1,          ///< no fresh reading this cycle: values are the last good ones
  missing = 2,        ///< servo did not answer for longer than the configured fault time
  hardware_error = 3  ///< servo reports a hardware error (see hardware_error_bits)
};

/// One IMU + compass sample in the IMU's own frame.
struct ImuSample {
  std::array<double, 3> gyro_in_imu_rad_s{};  ///< rate of turn
  std::array<double, 3> acc_in_imu_m_s2{};    ///< specific force (reads +g up when at rest)
  std::array<double, 3> mag_in_imu{};         ///< magnetic field, normalised units (a.u.)
  double temperature_c = 0.0;
  std::int64_t sample_time_ns = 0;  ///< CLOCK_MONOTONIC time the sample was received/taken
  std::uint32_t age_cycles = 0;     ///< cycles since the last complete sample
  bool valid = false;               ///< false until the first complete sample
  bool stale = true;                ///< no new complete sample this cycle
  /// Orientation estimate of the IMU's own filter (w, x, y, z), when the device sends one.
  std::array<double, 4> orientation_wxyz{1.0, 0.0, 0.0, 0.0};
  bool has_orientation = false;
  std::uint32_t status_word = 0;  ///< device status bits (Xsens: bit 0 self test, bit 1 filter valid)
};

/// Everything the loop reads from the devices in one cycle.
struct SensorFrame {
  std::int64_t stamp_ns = 0;  ///< CLOCK_MONOTONIC time of the read (sim: simulated time)
  std::uint32_t joint_count = 0;
  std::array<double, kMaxJoints> q_rad{};
  std::array<double, kMaxJoints> dq_rad_s{};
  std::array<double, kMaxJoints> current_a{};
  std::array<double, kMaxJoints> voltage_v{};
  std::array<double, kMaxJoints> temperature_c{};
  std::array<std::uint8_t, kMaxJoints> hardware_error_bits{};  ///< Dynamixel addr 70 layout
  std::array<JointStatus, kMaxJoints> status{};
  std::array<std::uint32_t, kMaxJoints> age_cycles{};  ///< cycles since the joint's last fresh read
  ImuSample imu;
};

/// Everything the loop writes to the devices in one cycle.
struct ActuatorCommand {
  std::uint32_t joint_count = 0;
  std::array<double, kMaxJoints> q_goal_rad{};
  /// Stiffness scale in [0, 1] applied to each servo's configured P gain (1 = nominal).
  std::array<double, kMaxJoints> stiffness{};
  bool torque_enable = false;
  /// Optional goal currents (current-based position mode); sent only when use_goal_current.
  std::array<double, kMaxJoints> goal_current_a{};
  bool use_goal_current = false;
};

static_assert(std::is_trivially_copyable_v<SensorFrame>);
static_assert(std::is_trivially_copyable_v<ActuatorCommand>);

/// Device lifecycle after ros2_control's hardware component, without its hot-path costs:
/// configure (open, probe, allocate) -> activate (torque on, fade in) -> read/write per cycle ->
/// deactivate. configure/activate/deactivate may allocate and may throw with a clear message;
/// read/write are loop functions: noexcept, allocation-free, and bounded by `deadline_ns`
/// (CLOCK_MONOTONIC; the time by which the call must return).
class HardwareInterface {
 public:
  virtual ~HardwareInterface() = default;
  virtual void configure() = 0;
  virtual void activate() = 0;
  virtual void deactivate() noexcept = 0;
  /// Fills `frame` with the freshest data available before `deadline_ns`; returns false when no
  /// device delivered anything new (the frame then holds the last values, flagged stale).
  virtual bool read(SensorFrame& frame, std::int64_t deadline_ns) noexcept = 0;
  /// Sends `command`; returns false when it could not be sent before `deadline_ns`.
  virtual bool write(const ActuatorCommand& command, std::int64_t deadline_ns) noexcept = 0;
  /// How long the last read() sat in a kernel wait past the deadline that bounded the wait: the
  /// scheduler woke it late (a late host, not a late device). 0 when it never did. Loop function.
  virtual std::int64_t read_wait_lateness_ns() const noexcept { return 0; }
};

}  // namespace capstep
